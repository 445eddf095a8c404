#include "flight_monitor.hpp"

#include <algorithm>

namespace geoflight::sim::detail {

const char* status_text(ExitStatus status) noexcept {
  switch (status) {
    case ExitStatus::kFlying: return "flying";
    case ExitStatus::kSuccess: return "success";
    case ExitStatus::kCollision: return "collision";
    case ExitStatus::kDiverged: return "diverged";
    case ExitStatus::kStuck: return "stuck";
    case ExitStatus::kTimeout: return "timeout";
  }
  return "timeout";
}

namespace {

// The time after which nothing the scenario scripts happens any more: the end of the
// waypoint schedule, and each disturbance's and rotor fault's start and (finite) end. A
// mission is not over before it, so that a flight never stops short of a gust it asks for.
double last_scripted_event_s(const scenario::Scenario& sc) {
  double t = 0.0;
  if (sc.mission.kind == scenario::MissionKind::kWaypoints) t = sc.mission.waypoints.back().t_s;
  t = std::max(t, sc.disturbances.last_change_s());
  for (const scenario::RotorFault& f : sc.faults.rotors) t = std::max(t, f.start_s);
  return t;
}

}  // namespace

FlightMonitor::FlightMonitor(const scenario::Scenario& sc, const world::ObstacleWorld& world)
    : world_(world),
      goals_(sc.mission.goals),
      goal_tolerance_m_(sc.mission.goal_tolerance_m),
      goal_tolerance_sq_(sc.mission.goal_tolerance_m * sc.mission.goal_tolerance_m),
      vehicle_radius_m_(sc.vehicle_radius_m),
      stop_when_done_(sc.mission.stop_when_done),
      settle_s_(sc.mission.settle_s),
      hold_from_s_(last_scripted_event_s(sc)) {}

ExitStatus FlightMonitor::at_end(const Eigen::Vector3d& p, bool planner_stuck) const noexcept {
  const bool all_goals = goal_index_ == goals_.size();
  const bool settled = (p - goals_.back()).norm() < goal_tolerance_m_;
  if (all_goals && settled) return ExitStatus::kSuccess;
  return planner_stuck ? ExitStatus::kStuck : ExitStatus::kTimeout;
}

// A landing is a touch-down at a goal on the ground: within the tolerance of the ground and
// horizontally within max(1 m, the tolerance) of it.
void FlightMonitor::touched_down(const Eigen::Vector3d& p, double t_s) noexcept {
  const Eigen::Vector3d& g = current_goal();
  const bool landing = g.z() > -goal_tolerance_m_ && (p - g).head<2>().norm() < std::max(1.0, goal_tolerance_m_);
  if (landing) return;
  ++ground_touches_;
  if (first_touch_s_ < 0.0) first_touch_s_ = t_s;
}

}  // namespace geoflight::sim::detail
