// A fixed-rate flight loop on geoflight::core alone (Eigen, no FCL/OctoMap/yaml-cpp): the
// ArDrone hovers at 2 m of altitude, then steps 1 m north, 1 m east and 1 m up. The
// position loop runs at 100 Hz, the attitude loop and the allocation at 1 kHz, the plant
// (standing in for the real vehicle) at 1 kHz. Time is the loop's tick count; nothing here
// reads a clock, allocates or throws inside the loop.
//
// Prints the final position error and exits 0 when it is below 1 cm.

#include <cmath>
#include <cstdio>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace gf = geoflight;

int main() {
  // ---- set-up: everything that allocates or validates happens here ----
  const gf::model::QuadrotorParams vehicle = gf::model::ardrone();  // 1.52 kg, X layout, FRD
  gf::control::ControllerParams params;                              // Table I gains
  params.outer_rate_hz = 100.0;
  params.inner_rate_hz = 1000.0;
  gf::control::GeometricController controller(vehicle, params);
  const gf::model::Allocator allocator(vehicle);

  gf::sim::SimParams sim_params;  // RK4 at 1 kHz, ground at z = 0, motor lag on
  sim_params.dt_s = 1e-3;
  gf::sim::QuadrotorSim plant(vehicle, sim_params);
  gf::state::RigidBodyState start;
  start.p = {0.0, 0.0, -2.0};  // NED: 2 m of altitude
  const double hover_speed = std::sqrt(vehicle.mass_kg * vehicle.gravity_mps2 / (4.0 * vehicle.rotors[0].c_T));
  start.rotor_speed_radps.setConstant(hover_speed);
  plant.reset(start);

  const double loop_rate_hz = 1000.0;  // one tick = one inner-loop cycle = one plant step
  const int outer_every = static_cast<int>(loop_rate_hz / params.outer_rate_hz);
  const double duration_s = 10.0, step_at_s = 1.0;
  const long ticks = static_cast<long>(duration_s * loop_rate_hz);

  gf::state::FlatReference ref;  // a set-point: v, a, jerk, snap and yaw rates zero
  ref.p = start.p;
  ref.yaw = 0.0;
  const Eigen::Vector3d target(1.0, 1.0, -3.0);

  // ---- the loop ----
  gf::model::AllocationResult cmd = allocator.allocate(gf::state::Wrench{});
  int saturated_cycles = 0;
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) / loop_rate_hz;
    if (t >= step_at_s) ref.p = target;

    const gf::state::RigidBodyState& x = plant.state();  // on a vehicle: the state estimate
    if (k % outer_every == 0) controller.update_outer(x, ref);       // F_d, R_d, omega_d (eqs. 8-12)
    const gf::control::ControllerOutput& out = controller.update_inner(x);  // u_T, tau (eqs. 10-13)
    cmd = allocator.allocate(out.wrench);                             // rotor speeds (eq. 4 inverted)
    saturated_cycles += cmd.saturated() ? 1 : 0;

    plant.step(cmd.speed_radps);  // on a vehicle: send cmd.speed_radps to the motors
  }

  const double error_m = (plant.state().p - target).norm();
  std::printf("fixed_rate_loop: %ld ticks at %.0f Hz (outer loop %.0f Hz), final position error %.6f m, "
              "saturated cycles %d, controller status 0x%x\n",
              ticks, loop_rate_hz, params.outer_rate_hz, error_m, saturated_cycles,
              static_cast<unsigned>(controller.output().status));
  return error_m < 0.01 ? 0 : 1;
}
