// Mission set-up: the planners, the trajectory and, for apf_online, the sensors and the map.
// Runs once before the loop; everything that allocates is here.

#include <algorithm>
#include <cmath>
#include <vector>

#include "mission.hpp"

namespace geoflight::sim::detail {

using scenario::MissionKind;

planning::DynamicApfParams dynamic_apf_params(const scenario::Scenario& sc,
                                              const std::optional<model::FlightEnvelope>& envelope) {
  planning::DynamicApfParams dp = sc.mission.dynamic;
  if (envelope) {  // v_d within the vehicle's acceleration, jerk and snap bounds
    dp.shaper.max_acceleration_mps2 = envelope->max_acceleration_mps2;
    dp.shaper.max_jerk_mps3 = envelope->max_jerk_mps3;
    dp.shaper.max_snap_mps4 = envelope->max_snap_mps4;
    // The command's largest step: the speed limit, or the attraction's cruise speed k_a d.
    // Unbounded, the repulsion near contact asks thousands of m/s, which a bounded
    // acceleration turns into a run-away: the command is held to that speed too.
    const planning::AttractiveParams& att = dp.apf.attractive;
    if (!std::isfinite(dp.max_speed_mps)) dp.max_speed_mps = att.k_a * att.switch_distance_m;
    dp.shaper.design_step_mps = dp.max_speed_mps;
  }
  // The planner's own stuck flag would fire during a long escape: the escape's detector decides.
  if (sc.mission.kind == MissionKind::kApfOnline && sc.mission.online.escape) dp.stuck.window_s = 1e4;
  return dp;
}

Mission::Mission(const scenario::Scenario& sc, const world::ObstacleWorld& world,
                 const std::optional<model::FlightEnvelope>& envelope, double dt_s)
    : sc_(sc), dt_s_(dt_s), planner_every_(steps_per(sc.mission.planner_rate_hz, dt_s)) {
  const MissionKind kind = sc.mission.kind;
  if (kind == MissionKind::kWaypoints) {
    plan_waypoints();
    return;
  }
  source_ = std::make_unique<world::WorldApfSource>(world, sc.mission.offline.apf.repulsive, sc.vehicle_radius_m);
  known_.nearest = source_.get();
  if (sc.mission.all_points) {
    all_points_ = std::make_unique<world::AllPointsApfSource>(world, sc.mission.offline.apf.repulsive,
                                                              sc.vehicle_radius_m, sc.mission.all_points_spacing_m);
    known_.all_points = all_points_.get();
  }
  if (kind == MissionKind::kApfOffline) {
    plan_chart(envelope);
    return;
  }
  dynamic_ = std::make_unique<planning::DynamicApf>(dynamic_apf_params(sc, envelope));
  dynamic_->reset(sc.start.p, sc.mission.goals.front(), sc.mission.yaw_rad);
  if (kind == MissionKind::kApfOnline) build_online(world);
}

void Mission::plan_waypoints() {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<double> yaw;
  for (const auto& w : sc_.mission.waypoints) {
    t.push_back(w.t_s);
    p.push_back(w.position_m);
    yaw.push_back(w.yaw_rad);
  }
  trajectory_ = std::make_unique<trajectory::MinJerkTrajectory>(t, p, yaw);
}

// The paper's chart, goal after goal; the waypoints of all legs form one trajectory.
void Mission::plan_chart(const std::optional<model::FlightEnvelope>& envelope) {
  const scenario::Mission& mi = sc_.mission;
  const planning::OfflineApfPlanner planner(mi.offline);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  Eigen::Vector3d from = sc_.start.p;
  double t0 = 0.0;
  const std::size_t stride =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(mi.waypoint_spacing_s / mi.offline.dt_s)));
  for (const Eigen::Vector3d& goal : mi.goals) {
    const planning::OfflinePlan leg = planner.plan(from, goal, known_);
    max_repulsive = std::max(max_repulsive, leg.max_repulsive_force);
    chart_minima_escaped += leg.local_minima_escaped;
    path_length += leg.path_length_m;
    // A chart that came to rest within the mission's tolerance (a goal inside an obstacle's
    // eta_0 is an equilibrium a little short of it) has reached that goal: fly on.
    if (leg.status != planning::ApfStatus::reached && !(leg.final_distance_m < mi.goal_tolerance_m)) {
      planner_stuck = true;
      chart_stuck_at = leg.waypoints.back().q_m;
    }
    const std::size_t n = leg.waypoints.size();
    for (std::size_t k = t.empty() ? 0 : stride; k < n; k += stride) {
      if (k + stride / 2 >= n - 1 && k != n - 1) continue;  // too close to the last one
      t.push_back(t0 + leg.waypoints[k].t_s);
      p.push_back(leg.waypoints[k].q_m);
    }
    if (t.empty() || t.back() < t0 + leg.waypoints.back().t_s) {
      t.push_back(t0 + leg.waypoints.back().t_s);
      p.push_back(leg.waypoints.back().q_m);
    }
    t0 = t.back();
    from = p.back();
    if (planner_stuck) break;
  }
  if (t.size() < 2) {  // already at the goal: hold
    t = {0.0, 1.0};
    p = {sc_.start.p, sc_.start.p};
  }
  const std::vector<double> yaw(t.size(), mi.yaw_rad);
  // Re-timed where the fit through the APF's timing would ask more than the vehicle gives.
  trajectory_ = envelope ? std::make_unique<trajectory::MinJerkTrajectory>(
                               trajectory::fit_within_envelope(t, p, yaw, sc_.vehicle, *envelope, &timing))
                         : std::make_unique<trajectory::MinJerkTrajectory>(t, p, yaw);
}

void Mission::build_online(const world::ObstacleWorld& world) {
  const scenario::OnlineSettings& on = sc_.mission.online;
  sensing_ = std::make_unique<OnlineSensing>(sc_, world);
  online_ = std::make_unique<mapping::OnlineApfSource>(sensing_->map(), on.apf);
  escape_ = std::make_unique<planning::LocalMinimumEscape<mapping::OnlineApfSource>>(*online_, sc_.mission.dynamic.apf,
                                                                                     on.escape_params);
}

}  // namespace geoflight::sim::detail
