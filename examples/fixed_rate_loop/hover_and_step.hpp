#pragma once
// The flight of the fixed-rate loop example, shared by the host program (main.cpp) and the
// Cortex-M7 firmware (examples/firmware_m7): the ArDrone hovers at 2 m of altitude, then
// steps 1 m north, 1 m east and 1 m up. The position loop runs at 100 Hz, the attitude loop
// and the allocation at 1 kHz, the plant (standing in for the real vehicle) at 1 kHz. Time
// is the loop's tick count; nothing here reads a clock, allocates or throws inside the loop.

#include <cmath>
#include <optional>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/core/param_error.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace example {

struct HoverAndStepResult {
  /// Why the set-up refused to fly (a parameter check failed); empty after a flight.
  geoflight::ParamError error;
  long ticks = 0;
  double loop_rate_hz = 0.0, outer_rate_hz = 0.0;
  double final_error_m = 0.0;  ///< |p - target| at the end
  int saturated_cycles = 0;
  unsigned controller_status = 0;
};

/// No timing: the host example does not time its cycles.
struct NoTimer {
  void start() noexcept {}
  void stop() noexcept {}
};

/// Flies 10 s with the controller and allocator in the scalar S (double, or float as on a
/// single-precision flight computer; the plant stays double and the controller reads a copy
/// of its state in S). `timer.start()` and `timer.stop()` bracket each controller-and-
/// allocation cycle (the part a flight controller runs; the plant stands in for the vehicle).
/// The parts are made with create() (docs/linking_core.md, "Errors without exceptions"), so
/// this builds with and without exceptions; a refused configuration returns at once with
/// `error` set.
template <class S = double, class Timer = NoTimer>
HoverAndStepResult fly_hover_and_step(Timer&& timer = Timer{}) {
  namespace gf = geoflight;
  // ---- set-up: everything that allocates or validates happens here ----
  const gf::model::QuadrotorParams vehicle = gf::model::ardrone();  // 1.52 kg, X layout, FRD
  gf::control::ControllerParams params;                              // Table I gains
  params.outer_rate_hz = 100.0;
  params.inner_rate_hz = 1000.0;
  gf::sim::SimParams sim_params;  // RK4 at 1 kHz, ground at z = 0, motor lag on
  sim_params.dt_s = 1e-3;
  HoverAndStepResult r;
  std::optional<gf::control::GeometricControllerT<S>> made_controller =
      gf::control::GeometricControllerT<S>::create(vehicle, params, r.error);
  if (!made_controller) return r;
  const std::optional<gf::model::AllocatorT<S>> made_allocator = gf::model::AllocatorT<S>::create(vehicle, r.error);
  if (!made_allocator) return r;
  std::optional<gf::sim::QuadrotorSim> made_plant = gf::sim::QuadrotorSim::create(vehicle, sim_params, r.error);
  if (!made_plant) return r;
  gf::control::GeometricControllerT<S>& controller = *made_controller;
  const gf::model::AllocatorT<S>& allocator = *made_allocator;
  gf::sim::QuadrotorSim& plant = *made_plant;
  gf::state::RigidBodyState start;
  start.p = {0.0, 0.0, -2.0};  // NED: 2 m of altitude
  const double hover_speed = std::sqrt(vehicle.mass_kg * vehicle.gravity_mps2 / (4.0 * vehicle.rotors[0].c_T));
  start.rotor_speed_radps.setConstant(hover_speed);
  plant.reset(start);

  r.loop_rate_hz = 1000.0;  // one tick = one inner-loop cycle = one plant step
  r.outer_rate_hz = params.outer_rate_hz;
  const int outer_every = static_cast<int>(r.loop_rate_hz / params.outer_rate_hz);
  const double duration_s = 10.0, step_at_s = 1.0;
  r.ticks = static_cast<long>(duration_s * r.loop_rate_hz);

  gf::state::FlatReferenceT<S> ref;  // a set-point: v, a, jerk, snap and yaw rates zero
  ref.p = start.p.cast<S>();
  const Eigen::Vector3d target(1.0, 1.0, -3.0);

  // ---- the loop ----
  gf::model::AllocationResultT<S> cmd = allocator.allocate(gf::state::WrenchT<S>{});
  for (long k = 0; k < r.ticks; ++k) {
    const double t = static_cast<double>(k) / r.loop_rate_hz;
    if (t >= step_at_s) ref.p = target.cast<S>();

    const gf::state::RigidBodyStateT<S> x = plant.state().template cast<S>();  // on a vehicle: the state estimate
    timer.start();
    if (k % outer_every == 0) controller.update_outer(x, ref);                 // F_d, R_d, omega_d (eqs. 8-12)
    const gf::control::ControllerOutputT<S>& out = controller.update_inner(x);  // u_T, tau (eqs. 10-13)
    cmd = allocator.allocate(out.wrench);                                        // rotor speeds (eq. 4 inverted)
    timer.stop();
    r.saturated_cycles += cmd.saturated() ? 1 : 0;

    plant.step(cmd.speed_radps.template cast<double>());  // on a vehicle: send the speeds to the motors
  }

  r.final_error_m = (plant.state().p - target).norm();
  r.controller_status = static_cast<unsigned>(controller.output().status);
  return r;
}

}  // namespace example
