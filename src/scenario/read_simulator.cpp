// simulator: plant integration and run length; start: the plant's initial state.

#include "geoflight/math/so3.hpp"
#include "section_readers.hpp"

namespace geoflight::scenario::detail {

void read_simulator(const Section& s, Scenario& sc) {
  sc.sim.dt_s = s.number_or("dt_s", sc.sim.dt_s, 1e-5, 0.1);
  sc.duration_s = s.number_or("duration_s", sc.duration_s, 1e-3, 1e6);
  sc.sim.ground_enabled = s.boolean_or("ground", sc.sim.ground_enabled);
  sc.sim.motor_dynamics = s.boolean_or("motor_dynamics", sc.sim.motor_dynamics);
  sc.vehicle_radius_m = s.number_or("collision_radius_m", sc.vehicle_radius_m, 0, 100);
  sc.seed = static_cast<std::uint64_t>(s.number_or("seed", 1, 0, 9.007199254740992e15));
}

state::RigidBodyState read_start(const Section& s) {
  state::RigidBodyState x;
  x.p = s.vec3_or("position_m", Eigen::Vector3d::Zero(), -kBig, kBig);
  x.v = s.vec3_or("velocity_mps", Eigen::Vector3d::Zero(), -1e3, 1e3);
  const Eigen::Vector3d rpy = s.vec3_or("roll_pitch_yaw_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
  x.R = math::rotation_from_euler(rpy(0), rpy(1), rpy(2));
  x.omega = s.vec3_or("omega_radps", Eigen::Vector3d::Zero(), -1e3, 1e3);
  return x;
}

void check_start_above_ground(const Section& top, const Scenario& sc) {
  if (sc.sim.ground_enabled && sc.start.p.z() > 0.0)
    top.child("start").fail("position_m", "a start on or above the ground (z <= 0 in NED)");
}

}  // namespace geoflight::scenario::detail
