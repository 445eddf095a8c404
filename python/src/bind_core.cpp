// The core's per-step classes, for a loop written in Python: allocation, the geometric
// controller and the RK4 plant here; the estimators (bind_estimation.cpp), the trajectory and
// the APF laws (bind_planning.cpp) beside it. Only the double instantiations are bound.
//
// Every call is the C++ one. What a user keeps (state(), output(), the AllocationResult) is
// returned as a copy, so that it does not change under the user's feet on the next step; the
// Eigen fields of such a copy are NumPy views into it (writing an element writes the copy).
// The calls of a loop's step (state, update, allocate, set_achieved_thrust, step) are fast-call
// methods that refill a result nobody holds any more instead of making a new one (fastcall.hpp).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>

#include "bindings.hpp"
#include "fastcall.hpp"
#include "geoflight/control/controller_status.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"

namespace geoflight::python {
namespace py = pybind11;

namespace {

/// A float from any Python number, or TypeError with `what`.
double number(const py::handle& h, const char* what) {
  try {
    return h.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error(what);
  }
}

/// Four rotor values from an array or a sequence, or TypeError naming `field`. A float64 array
/// of 4 (an AllocationResult's speed_radps, say) is read in place: pybind11's Eigen caster makes
/// a converted copy of the array first, which cost more than the RK4 step.
model::RotorVector rotor_vector(const py::handle& h, const char* field) {
  if (py::isinstance<py::array_t<double>>(h)) {
    const auto a = py::reinterpret_borrow<py::array_t<double>>(h);
    if (a.ndim() == 1 && a.shape(0) == model::kRotors) {
      const auto r = a.unchecked<1>();
      return model::RotorVector(r(0), r(1), r(2), r(3));
    }
  }
  try {
    return h.cast<model::RotorVector>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(field) + ": expected 4 rotor speeds (rad/s) or an AllocationResult");
  }
}

void bind_allocation(py::module_& m) {
  using model::AllocationResult;
  using model::Allocator;
  using state::Wrench;

  py::class_<AllocationResult> r(m, "AllocationResult",
                                 "What Allocator.allocate computed: rotor speeds within their limits, the "
                                 "wrench they produce and what could not be allocated.");
  r.def(py::init<>(), "zero speeds, zero wrenches, no limit flags")
      .def_readwrite("achieved", &AllocationResult::achieved,
                     "the wrench those speeds produce: u_T_N (N, along -z_b), tau_Nm (N m, body FRD)")
      .def_readwrite("unallocated", &AllocationResult::unallocated,
                     "demanded minus achieved wrench (N; N m, body FRD); zero when the demand was feasible")
      .def_readwrite("saturated_rotors", &AllocationResult::saturated_rotors,
                     "bit set: bit i set when rotor i sits at its min or max speed")
      .def_readwrite("thrust_limited", &AllocationResult::thrust_limited,
                     "the total thrust was moved to the feasible value nearest the demand")
      .def_readwrite("roll_pitch_limited", &AllocationResult::roll_pitch_limited,
                     "the roll/pitch torque was scaled down along its own direction")
      .def_readwrite("yaw_limited", &AllocationResult::yaw_limited, "the yaw torque was (partly) given up")
      .def_readwrite("demand_nonfinite", &AllocationResult::demand_nonfinite,
                     "a non-finite demand component was replaced by zero")
      .def("saturated", &AllocationResult::saturated, "thrust_limited or roll_pitch_limited or yaw_limited")
      .def("__repr__", [](const AllocationResult& a) {
        return "AllocationResult(speed_radps=[" + std::to_string(a.speed_radps(0)) + ", " +
               std::to_string(a.speed_radps(1)) + ", " + std::to_string(a.speed_radps(2)) + ", " +
               std::to_string(a.speed_radps(3)) + "], saturated=" + (a.saturated() ? "True" : "False") + ")";
      });
  def_eigen(r, "speed_radps", &AllocationResult::speed_radps,
            "commanded rotor speeds, rad/s, within each rotor's [speed_min, speed_max]");
  copyable(r);

  py::class_<Allocator> a(m, "Allocator",
                          "Inverse of eq. (4): wrench (u_T, tau) -> rotor speeds within the rotor speed limits. "
                          "When the demand cannot be met exactly, roll/pitch torque is kept first, then the "
                          "total thrust (the feasible value nearest the demand), and yaw torque is given up "
                          "first (PX4's mixer priorities); what could not be allocated is reported.");
  a.def(py::init<const model::QuadrotorParams&>(), py::arg("vehicle"),
        "Raises ValueError (naming the field) unless the vehicle passes its check and every rotor carries "
        "a share of a pure thrust demand.")
      .def_static(
          "check", [](const model::QuadrotorParams& p) { return check_result(Allocator::check(p)); },
          py::arg("vehicle"), "None when an Allocator can be built for `vehicle`, else the first offending field")
      .def("wrench_from_speeds", &Allocator::wrench_from_speeds, py::arg("speeds_radps"),
           "Eq. (4) forward: four rotor speeds (rad/s) -> Wrench (N; N m, body FRD)")
      .def(
          "matrix", [](const Allocator& self) -> Eigen::Matrix4d { return self.matrix(); },
          "eq. (4) (a copy): [tau_x, tau_y, tau_z, u_T] = A [w_1^2 .. w_4^2], N m and N per (rad/s)^2")
      .def("thrust_min_N", &Allocator::thrust_min_N, "least total thrust reachable with zero torque, N")
      .def("thrust_max_N", &Allocator::thrust_max_N, "largest total thrust reachable with zero torque, N");
  struct AllocateTag;
  fastcall::def<AllocateTag, Allocator>(
      a, "allocate", std::array<const char*, 1>{"demand"}, 1,
      [](Allocator& self, const std::array<PyObject*, 1>& arg) {
        // A ControllerOutput is allocated as its wrench: one call fewer per step than out.wrench.
        if (const auto* out = fastcall::exact<control::ControllerOutput>(arg[0]))
          return fastcall::recycled(self.allocate(out->wrench));
        if (py::isinstance<control::ControllerOutput>(arg[0]))
          return fastcall::recycled(
              self.allocate(py::handle(arg[0]).cast<const control::ControllerOutput&>().wrench));
        return fastcall::recycled(
            self.allocate(fastcall::arg<Wrench>(arg[0], "allocate", "demand", "a Wrench or a ControllerOutput")));
      },
      "allocate(self: geoflight._geoflight.Allocator, demand: Wrench | "
      "ControllerOutput) -> geoflight._geoflight.AllocationResult\n\n"
      "Wrench (u_T_N in N along -z_b, tau_Nm in N m body FRD), or a ControllerOutput's wrench -> "
      "AllocationResult (a copy, yours to keep). Exact when feasible; otherwise thrust, then roll/pitch, then yaw.");
  copyable(a);
}

void bind_controller(py::module_& m) {
  using control::ControllerOutput;
  using control::ControllerParams;
  using control::GeometricController;
  using state::FlatReference;
  using state::RigidBodyState;

  // The status bits of ControllerOutput.status, one per guard.
  m.attr("kStatusOk") = static_cast<std::uint32_t>(control::kStatusOk);
  m.attr("kStatusNonfiniteState") = static_cast<std::uint32_t>(control::kStatusNonfiniteState);
  m.attr("kStatusNonfiniteReference") = static_cast<std::uint32_t>(control::kStatusNonfiniteReference);
  m.attr("kStatusHeadingSingular") = static_cast<std::uint32_t>(control::kStatusHeadingSingular);
  m.attr("kStatusThrustClamped") = static_cast<std::uint32_t>(control::kStatusThrustClamped);
  m.attr("kStatusTiltLimited") = static_cast<std::uint32_t>(control::kStatusTiltLimited);
  m.attr("kStatusPositionErrorSaturated") = static_cast<std::uint32_t>(control::kStatusPositionErrorSaturated);
  m.attr("kStatusVelocityErrorSaturated") = static_cast<std::uint32_t>(control::kStatusVelocityErrorSaturated);

  py::class_<ControllerOutput> o(m, "ControllerOutput",
                                 "What one controller cycle computed, for logging and for the estimator.");
  o.def(py::init<>(), "zero errors and command, R_d = identity, status kStatusOk")
      .def_readwrite("wrench", &ControllerOutput::wrench,
                     "the command: u_T_N (N, along -z_b) and tau_Nm (N m, body FRD)")
      .def_readwrite("status", &ControllerOutput::status,
                     "bit set of the guards that acted (kStatus* module constants); kStatusOk = 0");
  def_eigen(o, "e_p", &ControllerOutput::e_p, "position error p - p_d, eq. (9), world NED, m (before saturation)");
  def_eigen(o, "e_v", &ControllerOutput::e_v, "velocity error v - v_d, eq. (9), world NED, m/s");
  def_eigen(o, "e_R", &ControllerOutput::e_R, "attitude error, eq. (10), body frame, dimensionless");
  def_eigen(o, "e_omega", &ControllerOutput::e_omega, "angular velocity error, eq. (10), body frame, rad/s");
  def_eigen(o, "F_d", &ControllerOutput::F_d, "desired thrust vector -A, world NED, N");
  def_eigen(o, "R_d", &ControllerOutput::R_d, "desired attitude, eq. (8): desired body (FRD) to world (NED)");
  def_eigen(o, "omega_d", &ControllerOutput::omega_d, "desired body rates, in the R_d frame, rad/s");
  def_eigen(o, "omega_dot_d", &ControllerOutput::omega_dot_d,
            "desired body angular acceleration, in the R_d frame, rad/s^2");
  copyable(o);

  py::class_<GeometricController> c(
      m, "GeometricController",
      "The SO(3) geometric controller, eqs. (8)-(13), in NED: the outer loop turns position/velocity errors "
      "into the thrust vector F_d and R_d with its feed-forward rates; the inner loop gives u_T and the body "
      "torque. The cycle methods return the ControllerOutput as a copy.");
  c.def(py::init<const model::QuadrotorParams&, const ControllerParams&>(), py::arg("nominal"), py::arg("params"),
        "`nominal` is what the controller believes about the vehicle (mass, inertia, gravity). Raises "
        "ValueError (naming the field) when the vehicle or the parameters fail their checks.")
      .def_static(
          "check",
          [](const model::QuadrotorParams& n, const ControllerParams& p) {
            return check_result(GeometricController::check(n, p));
          },
          py::arg("nominal"), py::arg("params"),
          "None when the controller can be built, else the first offending field")
      .def("update_outer", &GeometricController::update_outer, py::arg("x"), py::arg("ref"),
           "Outer loop only (eqs. 9, 11, 12, 8): thrust vector F_d, R_d and its feed-forward rates")
      .def("update_inner", &GeometricController::update_inner, py::arg("x"), py::return_value_policy::copy,
           "Inner loop only (eqs. 10, 11, 13): u_T along the current attitude and the body torque -> "
           "ControllerOutput (a copy)")
      .def("update_attitude", &GeometricController::update_attitude, py::arg("x"), py::arg("R_d"),
           py::arg("omega_d"), py::arg("omega_dot_d"), py::arg("u_T_N"), py::return_value_policy::copy,
           "Attitude mode: the inner loop alone, tracking R_d (desired body FRD to world NED) with its rates "
           "omega_d (rad/s) and omega_dot_d (rad/s^2), both in the R_d frame, and a thrust u_T_N (N) along "
           "the current z_b -> ControllerOutput (a copy)")
      .def("set_compensation", &GeometricController::set_compensation, py::arg("f_e_hat_N"),
           py::arg("tau_e_hat_Nm"),
           "Disturbance compensation: F_d gains +f_e_hat_N (world NED, N), tau loses tau_e_hat_Nm (body FRD, "
           "N m). Non-finite values are ignored.")
      .def("set_mass", &GeometricController::set_mass, py::arg("mass_kg"),
           "the mass (kg) used by eqs. (11)-(12) from now on; non-finite or non-positive values are ignored")
      .def("mass_kg", &GeometricController::mass_kg, "the mass eqs. (11)-(12) use, kg")
      .def("achieved_thrust_N", &GeometricController::achieved_thrust_N,
           "the thrust the outer loop's model uses, N")
      .def("output", &GeometricController::output, py::return_value_policy::copy,
           "the last cycle's ControllerOutput (a copy)")
      .def("params", &GeometricController::params, py::return_value_policy::copy,
           "the parameters (a copy), with the 0 thrust/torque limits filled from the rotors");
  struct UpdateTag;
  fastcall::def<UpdateTag, GeometricController>(
      c, "update", std::array<const char*, 2>{"x", "ref"}, 2,
      [](GeometricController& self, const std::array<PyObject*, 2>& arg) {
        const auto& x = fastcall::arg<RigidBodyState>(arg[0], "update", "x", "a RigidBodyState");
        const auto& ref = fastcall::arg<FlatReference>(arg[1], "update", "ref", "a FlatReference");
        return fastcall::recycled(self.update(x, ref));
      },
      "update(self: geoflight._geoflight.GeometricController, x: geoflight._geoflight.RigidBodyState, ref: "
      "geoflight._geoflight.FlatReference) -> geoflight._geoflight.ControllerOutput\n\n"
      "Both loops in one call (a controller run at a single rate): state x (RigidBodyState, NED/FRD), "
      "reference ref (FlatReference, NED) -> ControllerOutput (a copy)");
  struct AchievedThrustTag;
  fastcall::def<AchievedThrustTag, GeometricController>(
      c, "set_achieved_thrust", std::array<const char*, 1>{"u_T_N"}, 1,
      [](GeometricController& self, const std::array<PyObject*, 1>& arg) {
        PyObject* u = arg[0];
        if (PyFloat_Check(u)) {
          self.set_achieved_thrust(PyFloat_AS_DOUBLE(u));
        } else if (const auto* r = fastcall::exact<model::AllocationResult>(u)) {
          self.set_achieved_thrust(r->achieved.u_T_N);
        } else if (py::isinstance<model::AllocationResult>(u)) {
          self.set_achieved_thrust(py::handle(u).cast<const model::AllocationResult&>().achieved.u_T_N);
        } else {
          self.set_achieved_thrust(number(u, "u_T_N: expected a thrust in N or an AllocationResult"));
        }
        Py_RETURN_NONE;
      },
      "set_achieved_thrust(self: geoflight._geoflight.GeometricController, u_T_N: float | AllocationResult) -> "
      "None\n\n"
      "The thrust (N) the actuators actually produce for the last command, or an AllocationResult "
      "(its achieved.u_T_N, in one call): the outer loop's acceleration model uses it. Each inner cycle "
      "resets it to the command; non-finite values are ignored.");
  copyable(c);
}

void bind_sim(py::module_& m) {
  using sim::ExternalWrench;
  using sim::QuadrotorSim;
  using sim::SimParams;
  using state::RigidBodyState;
  using state::Wrench;
  using StepWrench = void (QuadrotorSim::*)(const Wrench&, const ExternalWrench&);

  py::class_<QuadrotorSim> s(
      m, "QuadrotorSim",
      "The plant: rigid body of eq. (5) in NED with first-order motor lag, integrated by fixed-step RK4 "
      "(dt_s of SimParams); the ground is the plane z = 0 (z > 0 is below ground). state() returns a copy.");
  s.def(py::init<const model::QuadrotorParams&, const SimParams&>(), py::arg("plant"),
        py::arg_v("params", SimParams{}, "SimParams()"),
        "`plant` is the vehicle the simulator flies. Raises ValueError (naming the field) when the vehicle "
        "or the simulator parameters fail their checks.")
      .def_static(
          "check",
          [](const model::QuadrotorParams& p, const SimParams& sp) { return check_result(QuadrotorSim::check(p, sp)); },
          py::arg("plant"), py::arg_v("params", SimParams{}, "SimParams()"),
          "None when the plant can be built, else the first offending field")
      .def("reset", &QuadrotorSim::reset, py::arg("x"), py::arg("t_s") = 0.0,
           "restart from state x (RigidBodyState, NED/FRD) at time t_s (s), ground contact cleared")
      .def("step_wrench", static_cast<StepWrench>(&QuadrotorSim::step_wrench), py::arg("w"),
           py::arg_v("ext", ExternalWrench{}, "ExternalWrench()"),
           "One RK4 step with ideal actuators: the Wrench (u_T_N in N along -z_b, tau_Nm in N m body FRD) "
           "applied as commanded and held over the step (non-finite components keep their previous value), "
           "with the constant external wrench ext")
      .def("time_s", &QuadrotorSim::time_s, "simulated time, s")
      .def("in_ground_contact", &QuadrotorSim::in_ground_contact, "the last step ended on the ground (z >= 0)")
      .def("rotor_wrench", &QuadrotorSim::rotor_wrench, py::arg("w"),
           "eq. (4) with the rotor effectiveness: four rotor speeds (rad/s) -> [tau_x, tau_y, tau_z (N m, body "
           "FRD), u_T (N)]")
      .def("set_rotor_effectiveness", &QuadrotorSim::set_rotor_effectiveness, py::arg("effectiveness"),
           "fault injection: rotor i gives effectiveness[i] of its nominal thrust and drag (1 healthy, 0 lost); "
           "clamped to [0, 1], non-finite entries ignored")
      .def(
          "rotor_effectiveness",
          [](const QuadrotorSim& self) -> model::RotorVector { return self.rotor_effectiveness(); },
          "the four rotor effectiveness factors in [0, 1] (a copy)")
      .def("plant", &QuadrotorSim::plant, py::return_value_policy::copy, "the vehicle flown (a copy)")
      .def("params", &QuadrotorSim::params, py::return_value_policy::copy, "the simulator parameters (a copy)");
  struct StepTag;
  fastcall::def<StepTag, QuadrotorSim>(
      s, "step", std::array<const char*, 2>{"speed_cmd_radps", "ext"}, 1,
      [](QuadrotorSim& self, const std::array<PyObject*, 2>& arg) {
        static const ExternalWrench kNone{};
        const ExternalWrench& ext =
            arg[1] ? fastcall::arg<ExternalWrench>(arg[1], "step", "ext", "an ExternalWrench") : kNone;
        if (const auto* r = fastcall::exact<model::AllocationResult>(arg[0])) {
          self.step(r->speed_radps, ext);
        } else if (py::isinstance<model::AllocationResult>(arg[0])) {
          self.step(py::handle(arg[0]).cast<const model::AllocationResult&>().speed_radps, ext);
        } else {
          self.step(rotor_vector(arg[0], "speed_cmd_radps"), ext);
        }
        Py_RETURN_NONE;
      },
      "step(self: geoflight._geoflight.QuadrotorSim, speed_cmd_radps: numpy.ndarray[numpy.float64[4, 1]] | "
      "AllocationResult, ext: geoflight._geoflight.ExternalWrench = ExternalWrench()) -> None\n\n"
      "One RK4 step of dt_s with four rotor speed commands (rad/s: an array or list of 4, or an "
      "AllocationResult, whose speed_radps are used without a NumPy round trip), clamped to the rotor "
      "limits (a non-finite one keeps the current speed), and a constant external wrench ext (f_e_N world "
      "NED, N; tau_e_Nm body FRD, N m)");
  struct StateTag;
  fastcall::def<StateTag, QuadrotorSim>(
      s, "state", std::array<const char*, 0>{}, 0,
      [](QuadrotorSim& self, const std::array<PyObject*, 0>&) { return fastcall::recycled(self.state()); },
      "state(self: geoflight._geoflight.QuadrotorSim) -> geoflight._geoflight.RigidBodyState\n\n"
      "the state (a copy): p, v world NED (m, m/s), R body FRD to world, omega body (rad/s), rotor speeds");
  copyable(s);
}

}  // namespace

void bind_core(py::module_& m) {
  bind_allocation(m);
  bind_controller(m);
  bind_sim(m);
  bind_estimation(m);
  bind_planning(m);
}

}  // namespace geoflight::python
