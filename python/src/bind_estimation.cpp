// The estimators of the core (paper eqs. 23-27), double versions: the r-order momentum-based
// wrench estimator with its Butterworth tuning, and the mass estimate of eq. (27).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "geoflight/estimation/butterworth.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/wrench.hpp"

namespace geoflight::python {
namespace py = pybind11;

namespace {

using estimation::EstimatorGains;
using estimation::kMaxEstimatorOrder;
using estimation::PolyCoefficients;

/// Up to kMaxEstimatorOrder values, the rest zero: the C++ arrays are fixed at that size, while
/// a user gives K_1..K_r (or c_0..c_{r-1}) for the order r at hand.
std::array<double, kMaxEstimatorOrder> padded(const std::vector<double>& v, const char* field) {
  if (v.size() > static_cast<std::size_t>(kMaxEstimatorOrder))
    throw py::value_error(std::string(field) + ": at most " + std::to_string(kMaxEstimatorOrder) + " values");
  std::array<double, kMaxEstimatorOrder> out{};
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i];
  return out;
}

void bind_butterworth(py::module_& m) {
  m.attr("kMaxEstimatorOrder") = kMaxEstimatorOrder;
  m.def("butterworth_gains", py::overload_cast<int, double>(&estimation::butterworth_gains), py::arg("order"),
        py::arg("cutoff_radps"),
        "Gains K_1..K_r (1/s) of an order-r Butterworth estimator of cut-off omega_c (rad/s), eqs. (25)-(26): "
        "a list of kMaxEstimatorOrder values, K_i at index i-1, zero beyond r. ValueError (naming order or "
        "cutoff_radps) for an order outside [1, 8] or a cut-off that is not finite and > 0.");
  m.def("butterworth_coefficients", py::overload_cast<int, double>(&estimation::butterworth_coefficients),
        py::arg("order"), py::arg("cutoff_radps"),
        "Denominator coefficients c_0..c_{r-1} of the order-r Butterworth low-pass of cut-off omega_c "
        "(rad/s), eq. (26) (c_r = 1 implied; c_0 = omega_c^r): kMaxEstimatorOrder values, zero beyond r-1.");
  m.def(
      "coefficients_from_gains",
      [](int order, const std::vector<double>& K) {
        return estimation::coefficients_from_gains(order, padded(K, "gains"));
      },
      py::arg("order"), py::arg("gains"), "c_j = prod_{i=j+1..r} K_i, eq. (25); gains K_1..K_r (1/s)");
  m.def(
      "gains_from_coefficients",
      [](int order, const std::vector<double>& c) {
        return estimation::gains_from_coefficients(order, padded(c, "coefficients"));
      },
      py::arg("order"), py::arg("coefficients"),
      "inverse of eq. (25): K_r = c_{r-1}, K_j = c_{j-1} / c_j; ValueError unless every c_j is finite and > 0");
  m.def(
      "is_hurwitz",
      [](int order, const std::vector<double>& c) { return estimation::is_hurwitz(order, padded(c, "coefficients")); },
      py::arg("order"), py::arg("coefficients"),
      "Routh-Hurwitz test of s^r + c_{r-1} s^{r-1} + ... + c_0: True iff every root has a negative real part");
}

void bind_wrench_estimator(py::module_& m) {
  using estimation::EstimatorStatus;
  using estimation::WrenchEstimator;
  using estimation::WrenchEstimatorInput;
  using estimation::WrenchEstimatorParams;
  using Vector3 = Eigen::Vector3d;
  using Matrix3 = Eigen::Matrix3d;

  py::class_<WrenchEstimatorParams> p(m, "WrenchEstimatorParams",
                                      "Configuration of the r-order momentum-based wrench estimator (eqs. 23-26), "
                                      "checked once when the estimator is built.");
  p.def(py::init<>(), "mass_kg 0 and inertia 0 (to be set), g 9.81, order 1, no cut-off or gains")
      .def_readwrite("mass_kg", &WrenchEstimatorParams::mass_kg, "nominal mass m, kg")
      .def_readwrite("gravity_mps2", &WrenchEstimatorParams::gravity_mps2, "g, m/s^2, along +z (NED)")
      .def_readwrite("order", &WrenchEstimatorParams::order, "r, 1..kMaxEstimatorOrder")
      .def_readwrite("cutoff_radps", &WrenchEstimatorParams::cutoff_radps,
                     "> 0: Butterworth gains of this cut-off (rad/s, eqs. 25-26); 0: use `gains` instead")
      .def_property(
          "gains", [](const WrenchEstimatorParams& self) { return self.gains; },
          [](WrenchEstimatorParams& self, const std::vector<double>& K) { self.gains = padded(K, "gains"); },
          "explicit K_1..K_r (1/s), used only when cutoff_radps == 0; set from up to 8 values (the rest "
          "zero), read as a list of 8 (a copy)")
      .def_readwrite("nominal_dt_s", &WrenchEstimatorParams::nominal_dt_s,
                     "sample time (s) to discretise for at construction; 0 = on the first step")
      .def(
          "check", [](const WrenchEstimatorParams& self) { return check_result(self.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &WrenchEstimatorParams::validate, "raises ValueError naming the first offending field");
  def_eigen(p, "inertia_kgm2", &WrenchEstimatorParams::inertia_kgm2, "I_b, 3x3, body frame (FRD), kg m^2");
  copyable(p);

  py::class_<WrenchEstimatorInput> in(m, "WrenchEstimatorInput",
                                      "One estimator sample: the measured state at the end of the step and the "
                                      "command held over it.");
  in.def(py::init<>(), "at rest, R = identity, zero command")
      .def(py::init([](const Vector3& v, const Vector3& omega, const Matrix3& R, double u_T, const Vector3& tau) {
             return WrenchEstimatorInput{v, omega, R, u_T, tau};
           }),
           py::arg("velocity_world_mps") = Vector3::Zero(), py::arg("omega_body_radps") = Vector3::Zero(),
           py::arg("R_body_to_world") = Matrix3::Identity(), py::arg("thrust_N") = 0.0,
           py::arg("torque_body_Nm") = Vector3::Zero(), "a sample from its fields")
      .def_readwrite("thrust_N", &WrenchEstimatorInput::thrust_N,
                     "u_T (N, along -z_b) held over the step that ends at this sample (zero-order hold)");
  in.def_static(
      "from_state",
      [](const state::RigidBodyState& x, const state::Wrench& w) {
        return WrenchEstimatorInput{x.v, x.omega, x.R, w.u_T_N, w.tau_Nm};
      },
      py::arg("x"), py::arg("command"),
      "The sample of a state x (RigidBodyState: its v, omega and R) and the command held over the step "
      "that ended there (a Wrench, e.g. AllocationResult.achieved or Allocator.wrench_from_speeds of the "
      "rotor speeds), in one call");
  def_eigen(in, "velocity_world_mps", &WrenchEstimatorInput::velocity_world_mps, "v, world NED, m/s");
  def_eigen(in, "omega_body_radps", &WrenchEstimatorInput::omega_body_radps, "omega, body FRD, rad/s");
  def_eigen(in, "R_body_to_world", &WrenchEstimatorInput::R_body_to_world, "R: body FRD to world NED");
  def_eigen(in, "torque_body_Nm", &WrenchEstimatorInput::torque_body_Nm,
            "tau (N m, body FRD) held over the step that ends at this sample");
  copyable(in);

  py::enum_<EstimatorStatus>(m, "EstimatorStatus", "What the wrench estimator did with the last sample.")
      .value("kNotStarted", EstimatorStatus::kNotStarted, "no sample yet: the next valid one anchors q(0)")
      .value("kOk", EstimatorStatus::kOk, "last sample accepted")
      .value("kInputRejected", EstimatorStatus::kInputRejected,
             "last sample had a non-finite value or dt <= 0: estimate held")
      .value("kResultRejected", EstimatorStatus::kResultRejected,
             "last update would have been non-finite (overflow): estimate held");

  using Reset2 = void (WrenchEstimator::*)(const Vector3&, const Vector3&);
  using Reset3 = void (WrenchEstimator::*)(const Vector3&, const Vector3&, const Matrix3&);
  py::class_<WrenchEstimator> e(
      m, "WrenchEstimator",
      "r-order momentum-based estimator of the external wrench w_e = [f_e (world NED, N); tau_e (body FRD, "
      "N m)], eqs. (23)-(26), on the momentum q = [m v; I_b omega]; w_hat = G(s) w_e with a Butterworth (or "
      "given) G. Accessors return copies.");
  e.def(py::init<const WrenchEstimatorParams&>(), py::arg("params"),
        "Raises ValueError (naming the field) when the parameters fail their check.")
      .def_static(
          "check", [](const WrenchEstimatorParams& prm) { return check_result(WrenchEstimator::check(prm)); },
          py::arg("params"), "None when the estimator can be built, else the first offending field")
      .def("reset", static_cast<Reset2>(&WrenchEstimator::reset), py::arg("v_world_mps"),
           py::arg("omega_body_radps"),
           "start from a measured state: q(0) = [m v; I_b omega] (v world NED m/s, omega body rad/s), "
           "estimate zero; the attitude of this instant is taken from the next sample")
      .def("reset", static_cast<Reset3>(&WrenchEstimator::reset), py::arg("v_world_mps"), py::arg("omega_body_radps"),
           py::arg("R_body_to_world"), "as above, with the attitude R (body FRD to world NED) at that instant too")
      .def("update", &WrenchEstimator::update, py::arg("input"), py::arg("dt_s"),
           "One step of length dt_s (s) on a WrenchEstimatorInput. A rejected sample keeps the previous "
           "estimate (status() says why) and the next valid one re-anchors; a new dt_s re-discretises.")
      .def(
          "step", [](WrenchEstimator& self, const WrenchEstimatorInput& x, double dt_s) -> estimation::Vector6d {
            return self.step(x, dt_s);
          },
          py::arg("input"), py::arg("dt_s"), "update, then return wrench() (a copy)")
      .def(
          "wrench", [](const WrenchEstimator& self) -> estimation::Vector6d { return self.wrench(); },
          "w_hat = gamma_r = [f_e_hat (world NED, N); tau_e_hat (body FRD, N m)], 6 values (a copy)")
      .def("force_world_N", &WrenchEstimator::force_world_N, "f_e_hat, world NED, N (a copy)")
      .def("torque_body_Nm", &WrenchEstimator::torque_body_Nm, "tau_e_hat, body FRD, N m (a copy)")
      .def(
          "gamma",
          [](const WrenchEstimator& self, int i) -> estimation::Vector6d {
            if (i < 1 || i > self.order())
              throw py::index_error("gamma: i must be in [1, order()] = [1, " + std::to_string(self.order()) + "]");
            return self.gamma(i);
          },
          py::arg("i"), "gamma_i, i = 1..r: the internal states of eq. (23), unit of a wrench (a copy)")
      .def("status", &WrenchEstimator::status, "EstimatorStatus of the last sample")
      .def("rejected_samples", &WrenchEstimator::rejected_samples,
           "samples rejected since construction (input or result)")
      .def("order", &WrenchEstimator::order, "r")
      .def("gains", &WrenchEstimator::gains, "K_1..K_r (1/s) as computed at construction, 8 values (a copy)")
      .def("params", &WrenchEstimator::params, py::return_value_policy::copy, "the parameters (a copy)");
  copyable(e);
}

void bind_mass_estimator(py::module_& m) {
  using estimation::MassEstimator;
  using estimation::MassEstimatorParams;

  py::class_<MassEstimatorParams> p(m, "MassEstimatorParams", "Configuration of the mass estimate of eq. (27).");
  p.def(py::init<>(), "nominal_mass_kg 0 (to be set), g 9.81, window 1 s, tolerance 1 g")
      .def_readwrite("nominal_mass_kg", &MassEstimatorParams::nominal_mass_kg,
                     "m, the mass the estimator and controller assume, kg")
      .def_readwrite("gravity_mps2", &MassEstimatorParams::gravity_mps2, "g, m/s^2")
      .def_readwrite("window_s", &MassEstimatorParams::window_s, "settling window length, s")
      .def_readwrite("tolerance_kg", &MassEstimatorParams::tolerance_kg,
                     "largest spread of eq. (27) within a window to call it settled, kg")
      .def(
          "check", [](const MassEstimatorParams& self) { return check_result(self.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &MassEstimatorParams::validate, "raises ValueError naming the first offending field");
  copyable(p);

  py::class_<MassEstimator> e(m, "MassEstimator",
                              "Online mass estimate from the estimated external force, eq. (27): m_real = m + "
                              "f_ez / g (NED: f_ez > 0 for a heavier vehicle), reported once it has settled "
                              "within a window.");
  e.def(py::init<const MassEstimatorParams&>(), py::arg("params"),
        "Raises ValueError (naming the field) when the parameters fail their check.")
      .def("reset", &MassEstimator::reset, "back to the nominal mass, not converged")
      .def("update", &MassEstimator::update, py::arg("f_e_hat_world_N"), py::arg("dt_s"),
           "feed the estimated external force (world NED, N) of a step of dt_s seconds; non-finite samples "
           "are ignored")
      .def("mass_kg", &MassEstimator::mass_kg, "the last settled value, kg; the nominal mass until one settles")
      .def("raw_mass_kg", &MassEstimator::raw_mass_kg, "eq. (27) on the latest sample, unfiltered, kg")
      .def("converged", &MassEstimator::converged, "the last complete window met the settling criterion")
      .def("has_estimate", &MassEstimator::has_estimate, "some window has settled (mass_kg() is an estimate)");
  copyable(e);
}

}  // namespace

void bind_estimation(py::module_& m) {
  bind_butterworth(m);
  bind_wrench_estimator(m);
  bind_mass_estimator(m);
}

}  // namespace geoflight::python
