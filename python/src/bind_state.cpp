// State types and vehicle parameters. Eigen members are read as NumPy views into the object
// (writing an element writes the field) and set from any array of the right shape.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/flat_reference.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/wrench.hpp"

namespace geoflight::python {
namespace py = pybind11;

namespace {

std::string vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::ostringstream s;
  s << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << "]";
  return s.str();
}

}  // namespace

void bind_state(py::module_& m) {
  using state::ExternalWrench;
  using state::FlatReference;
  using state::RigidBodyState;
  using state::Wrench;

  py::class_<RigidBodyState> x(m, "RigidBodyState",
                               "The vehicle's state: position p (m) and velocity v (m/s) in the world "
                               "frame (NED), attitude R (body FRD to world), body rates omega (rad/s, "
                               "body frame) and the four rotor speeds (rad/s).");
  x.def(py::init<>())
      .def(py::init([](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& omega, const model::RotorVector& rotor_speed_radps) {
             return RigidBodyState{p, v, R, omega, rotor_speed_radps};
           }),
           py::arg("p") = Eigen::Vector3d::Zero(), py::arg("v") = Eigen::Vector3d::Zero(),
           py::arg("R") = Eigen::Matrix3d::Identity(), py::arg("omega") = Eigen::Vector3d::Zero(),
           py::arg("rotor_speed_radps") = model::RotorVector::Zero())
      .def("all_finite", &RigidBodyState::all_finite)
      .def("__repr__", [](const RigidBodyState& s) {
        return "RigidBodyState(p=" + vec(s.p) + ", v=" + vec(s.v) + ", omega=" + vec(s.omega) + ")";
      });
  def_eigen(x, "p", &RigidBodyState::p, "position, world NED, m");
  def_eigen(x, "v", &RigidBodyState::v, "velocity, world NED, m/s");
  def_eigen(x, "R", &RigidBodyState::R, "attitude: body (FRD) to world (NED) rotation");
  def_eigen(x, "omega", &RigidBodyState::omega, "body rates, body frame, rad/s");
  def_eigen(x, "rotor_speed_radps", &RigidBodyState::rotor_speed_radps, "rotor speeds, rad/s");
  copyable(x);

  py::class_<FlatReference> r(m, "FlatReference",
                              "A flat-output reference: position p (m) and its derivatives v, a, j "
                              "(jerk), s (snap) in the world frame (NED), heading yaw (rad) and its "
                              "rate and acceleration.");
  r.def(py::init<>())
      .def(py::init([](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& j, const Eigen::Vector3d& s, double yaw, double yaw_rate,
                       double yaw_acc) { return FlatReference{p, v, a, j, s, yaw, yaw_rate, yaw_acc}; }),
           py::arg("p") = Eigen::Vector3d::Zero(), py::arg("v") = Eigen::Vector3d::Zero(),
           py::arg("a") = Eigen::Vector3d::Zero(), py::arg("j") = Eigen::Vector3d::Zero(),
           py::arg("s") = Eigen::Vector3d::Zero(), py::arg("yaw") = 0.0, py::arg("yaw_rate") = 0.0,
           py::arg("yaw_acc") = 0.0)
      .def_readwrite("yaw", &FlatReference::yaw, "rad")
      .def_readwrite("yaw_rate", &FlatReference::yaw_rate, "rad/s")
      .def_readwrite("yaw_acc", &FlatReference::yaw_acc, "rad/s^2")
      .def("__repr__", [](const FlatReference& f) {
        return "FlatReference(p=" + vec(f.p) + ", v=" + vec(f.v) + ", a=" + vec(f.a) +
               ", yaw=" + std::to_string(f.yaw) + ")";
      });
  def_eigen(r, "p", &FlatReference::p, "m");
  def_eigen(r, "v", &FlatReference::v, "m/s");
  def_eigen(r, "a", &FlatReference::a, "m/s^2");
  def_eigen(r, "j", &FlatReference::j, "m/s^3");
  def_eigen(r, "s", &FlatReference::s, "m/s^4");
  copyable(r);

  py::class_<Wrench> w(m, "Wrench", "Total thrust u_T_N (N, along -z_b) and body torque tau_Nm (N m, FRD).");
  w.def(py::init<>())
      .def(py::init([](double u_T_N, const Eigen::Vector3d& tau_Nm) { return Wrench{u_T_N, tau_Nm}; }),
           py::arg("u_T_N"), py::arg("tau_Nm") = Eigen::Vector3d::Zero())
      .def_readwrite("u_T_N", &Wrench::u_T_N, "N")
      .def("__repr__", [](const Wrench& v) {
        return "Wrench(u_T_N=" + std::to_string(v.u_T_N) + ", tau_Nm=" + vec(v.tau_Nm) + ")";
      });
  def_eigen(w, "tau_Nm", &Wrench::tau_Nm, "body frame, N m");
  copyable(w);

  py::class_<ExternalWrench> e(m, "ExternalWrench",
                               "An external force f_e_N (world NED, N) and torque tau_e_Nm (body, N m).");
  e.def(py::init<>())
      .def(py::init([](const Eigen::Vector3d& f, const Eigen::Vector3d& tau) { return ExternalWrench{f, tau}; }),
           py::arg("f_e_N") = Eigen::Vector3d::Zero(), py::arg("tau_e_Nm") = Eigen::Vector3d::Zero());
  def_eigen(e, "f_e_N", &ExternalWrench::f_e_N, "world frame, N");
  def_eigen(e, "tau_e_Nm", &ExternalWrench::tau_e_Nm, "body frame, N m");
  copyable(e);

  using model::QuadrotorParams;
  using model::Rotor;
  py::class_<Rotor> rotor(m, "Rotor",
                          "One rotor: thrust c_T w^2 along -z_b at the arm tip, drag torque c_Q w^2 "
                          "about z_b with the sign of spin_direction.");
  rotor.def(py::init<>())
      .def_readwrite("angle_rad", &Rotor::angle_rad, "arm direction from x_b towards y_b, rad")
      .def_readwrite("arm_length_m", &Rotor::arm_length_m)
      .def_readwrite("spin_direction", &Rotor::spin_direction, "+1 or -1")
      .def_readwrite("c_T", &Rotor::c_T, "thrust coefficient, N/(rad/s)^2")
      .def_readwrite("c_Q_over_c_T_m", &Rotor::c_Q_over_c_T_m, "moment/force ratio, m")
      .def_readwrite("speed_min_radps", &Rotor::speed_min_radps)
      .def_readwrite("speed_max_radps", &Rotor::speed_max_radps)
      .def_readwrite("spin_up_time_constant_s", &Rotor::spin_up_time_constant_s)
      .def_readwrite("spin_down_time_constant_s", &Rotor::spin_down_time_constant_s)
      .def_property_readonly("c_Q", &Rotor::c_Q, "drag coefficient, N m/(rad/s)^2");
  copyable(rotor);

  py::class_<QuadrotorParams> q(m, "QuadrotorParams",
                                "Vehicle parameters: mass, inertia (body FRD), gravity and four rotors. "
                                "The default is the paper's ArDrone body; ardrone() gives its X layout.");
  q.def(py::init<>())
      .def_readwrite("mass_kg", &QuadrotorParams::mass_kg)
      .def_readwrite("gravity_mps2", &QuadrotorParams::gravity_mps2)
      .def_property(
          "rotors",
          [](py::object self) {
            auto& p = self.cast<QuadrotorParams&>();
            py::list out;
            for (Rotor& rr : p.rotors) out.append(py::cast(&rr, py::return_value_policy::reference_internal, self));
            return out;
          },
          [](QuadrotorParams& p, const std::vector<Rotor>& rotors) {
            if (rotors.size() != p.rotors.size()) throw py::value_error("rotors: expected a list of 4 Rotor");
            for (std::size_t i = 0; i < rotors.size(); ++i) p.rotors[i] = rotors[i];
          },
          "the four rotors (elements write through)")
      .def(
          "check", [](const QuadrotorParams& p) { return check_result(p.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &QuadrotorParams::validate, "raises ValueError naming the first offending field")
      .def("allocation_matrix", [](const QuadrotorParams& p) { return model::allocation_matrix(p); },
           "eq. (4): [tau_x, tau_y, tau_z, u_T] = A [w_1^2 .. w_4^2]");
  def_eigen(q, "inertia_kgm2", &QuadrotorParams::inertia_kgm2, "3x3, body frame, kg m^2");
  copyable(q);

  using control::ControllerParams;
  using control::GeometricGains;
  py::class_<GeometricGains> g(m, "GeometricGains",
                               "Diagonal gains of eqs. (11) and (13), entries x, y, z (roll, pitch, yaw); "
                               "defaults: the paper's Table I.");
  g.def(py::init<>());
  def_eigen(g, "K_p", &GeometricGains::K_p, "N/m");
  def_eigen(g, "K_v", &GeometricGains::K_v, "N s/m");
  def_eigen(g, "K_R", &GeometricGains::K_R, "N m");
  def_eigen(g, "K_omega", &GeometricGains::K_omega, "N m s");
  copyable(g);
  py::class_<ControllerParams> c(m, "ControllerParams",
                                 "The geometric controller's gains, rates and limits (0 limits are filled "
                                 "from the rotors).");
  c.def(py::init<>())
      .def_readwrite("gains", &ControllerParams::gains)
      .def_readwrite("outer_rate_hz", &ControllerParams::outer_rate_hz)
      .def_readwrite("inner_rate_hz", &ControllerParams::inner_rate_hz)
      .def_readwrite("max_approach_speed_mps", &ControllerParams::max_approach_speed_mps)
      .def_readwrite("max_approach_accel_mps2", &ControllerParams::max_approach_accel_mps2, "0 = from the vehicle")
      .def_readwrite("max_velocity_error_mps", &ControllerParams::max_velocity_error_mps)
      .def_readwrite("max_tilt_rad", &ControllerParams::max_tilt_rad)
      .def_readwrite("thrust_min_N", &ControllerParams::thrust_min_N, "0 = from the rotors")
      .def_readwrite("thrust_max_N", &ControllerParams::thrust_max_N, "0 = from the rotors, inf = no guard")
      .def(
          "check", [](const ControllerParams& p) { return check_result(p.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &ControllerParams::validate);
  def_eigen(c, "torque_max_Nm", &ControllerParams::torque_max_Nm, "body x, y, z; 0 = from the rotors");
  copyable(c);
  py::class_<sim::SimParams> sp(m, "SimParams", "The RK4 plant's settings.");
  sp.def(py::init<>())
      .def_readwrite("dt_s", &sim::SimParams::dt_s, "fixed RK4 step, s")
      .def_readwrite("ground_enabled", &sim::SimParams::ground_enabled, "the plane z = 0")
      .def_readwrite("motor_dynamics", &sim::SimParams::motor_dynamics, "first-order rotor lag");
  copyable(sp);

  m.def("ardrone", &model::ardrone, "the paper's ArDrone, X layout (REFERENCE.md section 1)");
  m.def("plus_layout", &model::plus_layout, py::arg_v("base", model::ardrone(), "ardrone()"),
        "the '+' layout of eq. (4) with the base's body and rotor coefficients");
}

}  // namespace geoflight::python
