#include "flight_summary.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace geoflight::sim::detail {
namespace {

using scenario::MissionKind;

/// What the planners and the map report: the APF keys, the escape's count, the online timings.
void summarize_mission(const scenario::Scenario& sc, const Mission& mission, bool envelope, Summary& s) {
  const MissionKind kind = sc.mission.kind;
  if (mission.dynamic()) s.reference_guard_cycles = mission.dynamic()->guard_cycles();
  if (kind == MissionKind::kApfOffline && envelope) {
    const trajectory::TimingReport& t = mission.timing;
    s.retimed_duration_factor = t.duration_before_s > 0.0 ? t.duration_after_s / t.duration_before_s : 1.0;
  }
  if (kind != MissionKind::kWaypoints) {
    s.max_repulsive_force = mission.max_repulsive;
    s.path_length_m = mission.path_length;
    if (kind == MissionKind::kApfOffline && sc.mission.offline.escape)
      s.local_minima_escaped = mission.chart_minima_escaped;
  }
  if (const OnlineSensing* sensing = mission.sensing()) {
    s.occupied_voxels = static_cast<long long>(sensing->map().occupied_voxels());
    s.local_minima_escaped = mission.escape()->local_minima_escaped();
    s.lidar_scan_us = sensing->lidar_scan_us();
    s.map_update_us = sensing->map_update_us();
    s.apf_query_us = mission.apf_query_us();
  }
}

/// The stuck sentence: where and when the planner stalled, and what the escape did.
void explain_stuck(const scenario::Scenario& sc, const Summary& s, const Mission& mission, std::ostream& why) {
  why << "the APF planner stalled in a local minimum before goal " << s.goals_reached + 1;
  if (mission.stuck_at_s >= 0.0) {
    const Eigen::Vector3d& w = mission.stuck_where;
    why << " at t = " << mission.stuck_at_s << " s";
    if (sc.mission.dynamic.hold_when_stuck) why << " and held the reference at (" << w.x() << ", " << w.y() << ", " << w.z() << ")";
    const auto* escape = mission.escape();
    if (escape && escape->core().state() == planning::EscapeState::kGaveUp) why << "; the escape gave up";
    else if (escape && !sc.mission.online.escape) why << "; the escape is disabled";
  } else if (sc.mission.kind == MissionKind::kApfOffline) {
    const Eigen::Vector3d& c = mission.chart_stuck_at;
    why << ": the chart came to rest at (" << c.x() << ", " << c.y() << ", " << c.z() << ") and the reference holds there"
        << (sc.mission.offline.escape ? "; the escape did not get it out" : "; the escape is disabled");
  }
}

}  // namespace

Summary summarize(const scenario::Scenario& sc, const FlightEnd& end, const FlightStatistics& stats,
                  const FlightMonitor& monitor, const Mission& mission, const EstimatorReadout* estimation,
                  bool envelope) {
  Summary s;
  s.scenario = sc.name;
  if (sc.world_seed) s.world_seed = static_cast<long long>(*sc.world_seed);
  s.status = status_text(end.status);
  s.goals_reached = monitor.goals_reached();
  s.goals_total = static_cast<int>(sc.mission.goals.size());
  s.collisions = end.status == ExitStatus::kCollision ? 1 : 0;
  if (monitor.has_obstacles()) {
    s.min_clearance_m = std::isfinite(monitor.min_clearance_m()) ? monitor.min_clearance_m() : 0.0;
  }
  s.final_position_error_m = (end.final_position_m - sc.mission.goals.back()).norm();
  s.rms_position_error_m = stats.rms_position_error_m();
  s.max_position_error_m = stats.max_position_error_m();
  s.steady_state_position_error_m = stats.steady_state_position_error_m();
  s.max_attitude_error_rad = stats.max_attitude_error_rad();
  s.max_thrust_N = stats.max_thrust_N();
  s.saturated_fraction = stats.saturated_fraction();
  s.sim_time_s = end.sim_time_s;
  s.duration_s = end.duration_s;
  if (monitor.mission_done_s() >= 0.0) s.mission_done_s = monitor.mission_done_s();
  s.steps = end.steps;
  if (estimation) {
    s.estimated_mass_kg = estimation->has_estimate ? estimation->mass_kg : estimation->raw_mass_kg;
  }
  s.true_mass_kg = sc.plant.mass_kg;
  if (monitor.time_to_goal_s() >= 0.0) s.time_to_goal_s = monitor.time_to_goal_s();
  s.max_desired_acceleration_mps2 = stats.max_desired_acceleration_mps2();
  s.max_desired_jerk_mps3 = stats.max_desired_jerk_mps3();
  s.thrust_saturated_fraction = stats.thrust_saturated_fraction();
  s.torque_saturated_fraction = stats.torque_saturated_fraction();
  s.ground_touches = monitor.ground_touches();
  s.actuators = sc.ideal_actuators ? "ideal" : "rotors";
  s.onboard_precision = sc.onboard_precision == scenario::Scenario::Precision::kFloat ? "float" : "double";
  s.control_step_us = stats.control_step_us();
  summarize_mission(sc, mission, envelope, s);
  s.status_detail = status_detail(sc, s, monitor, mission);
  return s;
}

std::string status_detail(const scenario::Scenario& sc, const Summary& s, const FlightMonitor& monitor,
                          const Mission& mission) {
  std::ostringstream why;
  why.precision(4);
  if (s.status == "success") {
    if (s.goals_total == 1) why << "the goal reached";
    else why << "all " << s.goals_total << " goals reached";
  } else if (s.status == "collision") {
    why << "collision at t = " << s.sim_time_s << " s";
  } else if (s.status == "diverged") {
    why << "the state left the finite range at t = " << s.sim_time_s << " s";
  } else if (s.status == "stuck") {
    explain_stuck(sc, s, mission, why);
  } else {
    why << "goal " << std::min(s.goals_reached + 1, s.goals_total) << " of " << s.goals_total << " not held within "
        << sc.mission.goal_tolerance_m << " m by the end (final error " << s.final_position_error_m << " m)";
  }
  if (s.saturated_fraction > 0.01) why << "; rotor limits hit in " << 100.0 * s.saturated_fraction << " % of control cycles";
  const int touches = monitor.ground_touches();
  if (touches > 0)
    why << "; touched the ground " << touches << (touches == 1 ? " time" : " times") << " after take-off (first at t = "
        << monitor.first_touch_s() << " s)";
  for (const auto& f : sc.faults.rotors)
    why << "; rotor " << f.rotor + 1 << " at " << 100.0 * f.effectiveness << " % from " << f.start_s << " s";
  if (sc.faults.state_noise.any()) why << "; state noise on the controller's inputs";
  return why.str();
}

}  // namespace geoflight::sim::detail
