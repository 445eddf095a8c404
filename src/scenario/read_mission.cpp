// mission: what to fly. Timed waypoints, or APF goals with the planner's step, guards and
// limits; the forces' own keys are read in read_mission_apf.cpp.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

MissionKind read_kind(const Section& m) {
  const std::string type = m.choice("type", {"waypoints", "apf_offline", "apf_dynamic", "apf_online"}, nullptr);
  return type == "waypoints"     ? MissionKind::kWaypoints
         : type == "apf_offline" ? MissionKind::kApfOffline
         : type == "apf_dynamic" ? MissionKind::kApfDynamic
                                 : MissionKind::kApfOnline;
}

std::vector<TimedWaypoint> read_waypoints(const Section& m, double yaw_rad) {
  const std::vector<Section> wps = m.list("waypoints");
  if (wps.size() < 2) m.fail("waypoints", "a list of at least 2 waypoints {t_s, position_m, yaw_deg}");
  std::vector<TimedWaypoint> out;
  for (const Section& w : wps) {
    TimedWaypoint tw;
    tw.t_s = w.number("t_s", 0, 1e6);
    tw.position_m = w.vec3("position_m", -kBig, kBig);
    tw.yaw_rad = w.number_or("yaw_deg", yaw_rad / kDeg, -360, 360) * kDeg;
    if (!out.empty() && !(tw.t_s > out.back().t_s)) w.fail("t_s", "a time after the previous waypoint's");
    w.finish();
    out.push_back(tw);
  }
  return out;
}

/// apf: the gains, and whether each obstacle repels from its nearest point or all its points.
planning::ApfParams read_apf_section(const Section& m, Mission& mi) {
  const std::optional<Section> a = m.optional_child("apf");
  if (!a) return {};
  const planning::ApfParams apf = read_apf(*a);
  mi.all_points = a->choice("repulsion", {"nearest", "all_points"}, "nearest") == "all_points";
  mi.all_points_spacing_m = a->number_or("all_points_spacing_m", mi.all_points_spacing_m, 0.01, 10);
  a->finish();
  return apf;
}

/// planner: what the offline chart and the dynamic APF share.
struct PlannerSettings {
  double dt_s = 0.01;
  double max_speed_mps = kInf;
  double max_time_s = 1000;
  double goal_tolerance_m = 1e-3;  ///< the offline chart's own
  planning::AlphaSchedule alpha;
  planning::StuckParams stuck;
};

/// planner: the step, bounds, filter and stuck detector, and the guards on where the dynamic
/// planners' reference may go (beyond the paper), stored in mi.dynamic.
PlannerSettings read_planner(const Section& planner, const Scenario& sc, Mission& mi) {
  PlannerSettings p;
  p.dt_s = planner.number_or("dt_s", p.dt_s, 1e-4, 1);
  p.max_speed_mps = planner.number_or("max_speed_mps", p.max_speed_mps, 1e-3, kInf);
  p.max_time_s = planner.number_or("max_time_s", p.max_time_s, 1e-3, 1e6);
  // The offline planner runs on until this close: its velocity there (k_a |e|) is what the
  // minimum-jerk fit must stop from in one T_s, so it must be small.
  p.goal_tolerance_m = planner.number_or("goal_tolerance_m", p.goal_tolerance_m, 1e-6, 100);
  p.alpha = mi.kind == MissionKind::kApfOffline ? planning::AlphaSchedule::authors_waypoint()
                                                : planning::AlphaSchedule::off();
  if (const std::optional<Section> f = planner.optional_child("filter")) {
    p.alpha = read_filter(*f);
    f->finish();
  }
  if (const std::optional<Section> st = planner.optional_child("stuck")) {
    p.stuck = read_stuck(*st);
    st->finish();
  }
  mi.planner_rate_hz = 1.0 / p.dt_s;
  mi.waypoint_spacing_s = planner.number_or("waypoint_spacing_s", mi.waypoint_spacing_s, p.dt_s, 100);
  mi.dynamic.reference_clearance_m = planner.number_or("reference_clearance_m", 0.3, -kBig, kBig);
  mi.dynamic.max_lead_m = planner.number_or("max_lead_m", 1.0, 1e-3, kInf);
  mi.dynamic.hold_when_stuck = planner.boolean_or("hold_when_stuck", true);
  mi.dynamic.ground_clearance_m =
      sc.sim.ground_enabled ? planner.number_or("ground_clearance_m", sc.vehicle_radius_m, 0, kBig) : kInf;
  planner.finish();
  return p;
}

/// limits: what the references may ask of the vehicle; on for the rotor plant by default.
void read_limits(const Section& m, const Scenario& sc, Mission& mi) {
  mi.limits_enabled = !sc.ideal_actuators;
  mi.limits.max_tilt_rad = sc.controller.max_tilt_rad;
  const std::optional<Section> l = m.optional_child("limits");
  if (l) {
    mi.limits_enabled = l->boolean_or("enabled", mi.limits_enabled);
    mi.limits.thrust_fraction = l->number_or("thrust_fraction", mi.limits.thrust_fraction, 0.05, 1);
    mi.limits.torque_fraction = l->number_or("torque_fraction", mi.limits.torque_fraction, 0.01, 1);
    mi.limits.max_acceleration_mps2 = l->number_or("max_acceleration_mps2", 0, 0, 1e3);
    mi.limits.max_jerk_mps3 = l->number_or("max_jerk_mps3", 0, 0, 1e5);
    mi.limits.max_snap_mps4 = l->number_or("max_snap_mps4", 0, 0, 1e7);
    l->finish();
  }
  if (!mi.limits_enabled) return;
  // The envelope's fields are the keys of limits: report at the one that failed, if given.
  ParamError error;
  if (!model::flight_envelope(sc.vehicle, mi.limits, error)) {
    const std::string what = std::string("limits the vehicle can fly (") + describe(error) + ")";
    if (l && l->has(error.field)) l->fail(error.field, what);
    m.fail("limits", what);
  }
}

/// What the offline chart and the dynamic APF both take from mission.apf and mission.planner.
template <class PlannerParams>
void assign_shared(const planning::ApfParams& apf, const PlannerSettings& s, PlannerParams& p) {
  p.apf = apf;
  p.alpha = s.alpha;
  p.max_speed_mps = s.max_speed_mps;
  p.max_time_s = s.max_time_s;
  p.stuck = s.stuck;
}

/// The planner settings into the parameters of the planner that flies them.
void assign_planners(const planning::ApfParams& apf, const PlannerSettings& s, Mission& mi) {
  assign_shared(apf, s, mi.offline);
  mi.offline.dt_s = s.dt_s;
  mi.offline.goal_tolerance_m = s.goal_tolerance_m;
  mi.offline.max_iterations = static_cast<std::size_t>(std::ceil(s.max_time_s / s.dt_s)) + 1;
  mi.offline.reference_clearance_m = mi.dynamic.reference_clearance_m;
  mi.offline.ground_clearance_m = mi.dynamic.ground_clearance_m;
  assign_shared(apf, s, mi.dynamic);
  mi.dynamic.goal_tolerance_m = mi.goal_tolerance_m;
}

/// escape (apf_offline, apf_online) and online (apf_online).
void read_escape_and_online(const Section& m, const planning::ApfParams& apf, const Scenario& sc, Mission& mi) {
  OnlineSettings& on = mi.online;  // the escape's settings live there; the chart takes a copy
  if (mi.kind == MissionKind::kApfOffline || mi.kind == MissionKind::kApfOnline) {
    if (const std::optional<Section> e = m.optional_child("escape")) {
      on.escape_params = read_escape(*e, on.escape_params, on.escape);
      e->finish();
    }
    mi.offline.escape = on.escape;
    mi.offline.escape_params = on.escape_params;
  }
  if (mi.kind != MissionKind::kApfOnline) return;
  on.apf.repulsive = apf.repulsive;
  on.apf.vehicle_radius_m = sc.vehicle_radius_m;
  on.apf.eta_min_m = apf.eta_min_m;
  if (const std::optional<Section> o = m.optional_child("online")) {
    on.apf = read_online_apf(*o, on.apf);
    o->finish();
  }
}

}  // namespace

void read_mission(const Section& m, Scenario& sc) {
  Mission& mi = sc.mission;
  mi.kind = read_kind(m);
  mi.goal_tolerance_m = m.number_or("goal_tolerance_m", mi.goal_tolerance_m, 1e-4, 100);
  mi.yaw_rad = m.number_or("yaw_deg", 0.0, -360, 360) * kDeg;
  mi.stop_when_done = m.boolean_or("stop_when_done", mi.stop_when_done);
  mi.settle_s = m.number_or("settle_s", mi.settle_s, 0, 1e6);
  if (mi.kind == MissionKind::kWaypoints) {
    mi.waypoints = read_waypoints(m, mi.yaw_rad);
    mi.goals = {mi.waypoints.back().position_m};
    return;
  }
  mi.goals = m.vec3_list("goals", -kBig, kBig);
  if (mi.goals.empty()) m.fail("goals", "a list of at least one [x, y, z] goal");
  const planning::ApfParams apf = read_apf_section(m, mi);
  const PlannerSettings planner = read_planner(m.child_or_empty("planner"), sc, mi);
  read_limits(m, sc, mi);
  assign_planners(apf, planner, mi);
  read_escape_and_online(m, apf, sc, mi);
}

}  // namespace geoflight::scenario::detail
