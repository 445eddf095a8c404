// Scenario files -> Scenario. Every key is read in this one place; docs/scenario_reference.md
// lists them all (a test keeps the two in step).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geoflight/math/so3.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/world/mesh_io.hpp"
#include "yaml_reader.hpp"

namespace geoflight::scenario {
namespace {

using detail::Section;
constexpr double kInf = INFINITY;
constexpr double kDeg = math::kPi / 180.0;
constexpr double kBig = 1e6;  // positions and lengths beyond a thousand kilometres are typos

void read_rotor(const Section& s, model::Rotor& r) {
  r.angle_rad = s.number_or("angle_deg", r.angle_rad / kDeg, -360, 360) * kDeg;
  r.arm_length_m = s.number_or("arm_length_m", r.arm_length_m, 1e-3, 10);
  r.spin_direction = s.integer_or("spin_direction", r.spin_direction, -1, 1);
  if (r.spin_direction == 0) s.fail("spin_direction", "+1 or -1");
  r.c_T = s.number_or("c_T", r.c_T, 1e-12, 1);
  r.c_Q_over_c_T_m = s.number_or("c_Q_over_c_T_m", r.c_Q_over_c_T_m, 1e-6, 1);
  r.speed_min_radps = s.number_or("speed_min_radps", r.speed_min_radps, 0, 1e5);
  r.speed_max_radps = s.number_or("speed_max_radps", r.speed_max_radps, 1, 1e5);
  if (r.speed_max_radps <= r.speed_min_radps) s.fail("speed_max_radps", "a speed above speed_min_radps");
  r.spin_up_time_constant_s = s.number_or("spin_up_time_constant_s", r.spin_up_time_constant_s, 0, 10);
  r.spin_down_time_constant_s = s.number_or("spin_down_time_constant_s", r.spin_down_time_constant_s, 0, 10);
}

/// vehicle: and plant: share these keys; `base` supplies what a section leaves out.
model::QuadrotorParams read_vehicle(const Section& s, const model::QuadrotorParams& base) {
  // layout: the rotor angles and spins of the ArDrone's X or of eq. (4)'s "+"; absent, the base's.
  const std::string layout = s.choice("layout", {"x", "plus", "base"}, "base");
  model::QuadrotorParams p = layout == "plus" ? model::plus_layout(base) : base;
  if (layout == "x") {
    const model::QuadrotorParams x = model::ardrone();
    for (int i = 0; i < model::kRotors; ++i) {
      p.rotors[i].angle_rad = x.rotors[i].angle_rad;
      p.rotors[i].spin_direction = x.rotors[i].spin_direction;
    }
  }
  p.mass_kg = s.number_or("mass_kg", p.mass_kg, 1e-3, 1e4);
  const std::vector<double> I = s.numbers_or(
      "inertia_kgm2", 3, 9, {p.inertia_kgm2(0, 0), p.inertia_kgm2(1, 1), p.inertia_kgm2(2, 2)});
  if (I.size() == 3) {
    if (s.has("inertia_kgm2")) p.inertia_kgm2 = Eigen::Vector3d(I[0], I[1], I[2]).asDiagonal();
  } else if (I.size() == 9) {
    p.inertia_kgm2 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(I.data());
  } else {
    s.fail("inertia_kgm2", "3 numbers (the diagonal) or 9 (the matrix, row by row)");
  }
  p.gravity_mps2 = s.number_or("gravity_mps2", p.gravity_mps2, 0.1, 100);
  if (s.has("rotor")) {  // the same settings for every rotor
    const Section r = s.child("rotor");
    for (auto& rotor : p.rotors) read_rotor(r, rotor);
    r.finish();
  } else {
    s.has("rotor");
  }
  const std::vector<Section> rotors = s.list("rotors");
  if (!rotors.empty() && rotors.size() != model::kRotors) s.fail("rotors", "a list of exactly 4 rotors");
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    read_rotor(rotors[i], p.rotors[i]);
    rotors[i].finish();
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    s.fail("mass_kg", std::string("a valid vehicle (") + e.what() + ")");
  }
  return p;
}

planning::RepulsiveParams read_repulsive(const Section& s, const planning::RepulsiveParams& base) {
  planning::RepulsiveParams r = base;
  r.k_r = s.number_or("k_r", r.k_r, 0, kBig);
  r.eta0_m = s.number_or("eta0_m", r.eta0_m, 1e-3, 1e3);
  r.gamma = s.integer_or("gamma", r.gamma, 2, 3);
  return r;
}

planning::ApfParams read_apf(const Section& s) {
  planning::ApfParams a;
  a.attractive.k_a = s.number_or("k_a", a.attractive.k_a, 0, kBig);
  a.attractive.switch_distance_m = s.number_or("switch_distance_m", a.attractive.switch_distance_m, 1e-3, 1e3);
  a.repulsive = read_repulsive(s, a.repulsive);
  a.eta_min_m = s.number_or("eta_min_m", a.eta_min_m, 1e-6, 1e3);
  if (!(a.eta_min_m < a.repulsive.eta0_m)) s.fail("eta_min_m", "a distance below eta0_m");
  return a;
}

planning::AlphaSchedule read_filter(const Section& s) {
  planning::AlphaSchedule a = planning::AlphaSchedule::authors_waypoint();
  const std::string mode = s.choice("mode", {"off", "quadratic", "constant"}, "quadratic");
  if (mode == "off") a = planning::AlphaSchedule::off();
  if (mode == "constant") a.mode = planning::AlphaSchedule::Mode::constant;
  a.alpha0 = s.number_or("alpha0", a.alpha0, 1e-12, 1);
  a.rate_per_s = s.number_or("rate_per_s", a.rate_per_s, 0, 1e6);
  a.alpha_min = s.number_or("alpha_min", a.alpha_min, 1e-12, 1);
  a.alpha_max = s.number_or("alpha_max", a.alpha_max, 1e-12, 1);
  if (mode == "constant") a.alpha_min = a.alpha_max = a.alpha0;
  if (a.mode != planning::AlphaSchedule::Mode::off && a.alpha_min > a.alpha_max)
    s.fail("alpha_min", "alpha_min <= alpha_max");
  return a;
}

planning::StuckParams read_stuck(const Section& s) {
  planning::StuckParams p;
  p.min_force = s.number_or("min_force", p.min_force, 0, kBig);
  p.force_hold_s = s.number_or("force_hold_s", p.force_hold_s, 0, 1e4);
  p.window_s = s.number_or("window_s", p.window_s, 1e-3, 1e4);
  p.min_progress_m = s.number_or("min_progress_m", p.min_progress_m, 0, kBig);
  p.active_beyond_m = s.number_or("active_beyond_m", p.active_beyond_m, 0, kBig);
  return p;
}

void read_mission(const Section& m, Scenario& sc) {
  Mission& mi = sc.mission;
  const std::string type = m.choice("type", {"waypoints", "apf_offline", "apf_dynamic", "apf_online"}, nullptr);
  mi.kind = type == "waypoints"     ? MissionKind::kWaypoints
            : type == "apf_offline" ? MissionKind::kApfOffline
            : type == "apf_dynamic" ? MissionKind::kApfDynamic
                                    : MissionKind::kApfOnline;
  mi.goal_tolerance_m = m.number_or("goal_tolerance_m", mi.goal_tolerance_m, 1e-4, 100);
  mi.yaw_rad = m.number_or("yaw_deg", 0.0, -360, 360) * kDeg;
  if (mi.kind == MissionKind::kWaypoints) {
    const std::vector<Section> wps = m.list("waypoints");
    if (wps.size() < 2) m.fail("waypoints", "a list of at least 2 waypoints {t_s, position_m, yaw_deg}");
    for (const Section& w : wps) {
      TimedWaypoint tw;
      tw.t_s = w.number("t_s", 0, 1e6);
      tw.position_m = w.vec3("position_m", -kBig, kBig);
      tw.yaw_rad = w.number_or("yaw_deg", mi.yaw_rad / kDeg, -360, 360) * kDeg;
      if (!mi.waypoints.empty() && !(tw.t_s > mi.waypoints.back().t_s)) w.fail("t_s", "a time after the previous waypoint's");
      w.finish();
      mi.waypoints.push_back(tw);
    }
    mi.goals = {mi.waypoints.back().position_m};
    return;
  }
  mi.goals = m.vec3_list("goals", -kBig, kBig);
  if (mi.goals.empty()) m.fail("goals", "a list of at least one [x, y, z] goal");
  planning::ApfParams apf;
  if (m.has("apf")) {
    const Section a = m.child("apf");
    apf = read_apf(a);
    const std::string rep = a.choice("repulsion", {"nearest", "all_points"}, "nearest");
    mi.all_points = rep == "all_points";
    mi.all_points_spacing_m = a.number_or("all_points_spacing_m", mi.all_points_spacing_m, 0.01, 10);
    a.finish();
  } else {
    m.has("apf");
  }
  Section planner = m.has("planner") ? m.child("planner") : Section(YAML::Node(YAML::NodeType::Map), m.path() + ".planner", m.file());
  const double dt = planner.number_or("dt_s", 0.01, 1e-4, 1);
  const double vmax = planner.number_or("max_speed_mps", kInf, 1e-3, kInf);
  const double tmax = planner.number_or("max_time_s", 1000, 1e-3, 1e6);
  // The offline planner runs on until this close: its velocity there (k_a |e|) is what the
  // minimum-jerk fit must stop from in one T_s, so it must be small.
  const double plan_tol = planner.number_or("goal_tolerance_m", 1e-3, 1e-6, 100);
  planning::AlphaSchedule alpha =
      mi.kind == MissionKind::kApfOffline ? planning::AlphaSchedule::authors_waypoint() : planning::AlphaSchedule::off();
  if (planner.has("filter")) {
    const Section f = planner.child("filter");
    alpha = read_filter(f);
    f.finish();
  } else {
    planner.has("filter");
  }
  planning::StuckParams stuck;
  if (planner.has("stuck")) {
    const Section st = planner.child("stuck");
    stuck = read_stuck(st);
    st.finish();
  }
  mi.planner_rate_hz = 1.0 / dt;
  mi.waypoint_spacing_s = planner.number_or("waypoint_spacing_s", mi.waypoint_spacing_s, dt, 100);
  // Where the dynamic planners' reference may go (beyond the paper).
  mi.dynamic.reference_clearance_m = planner.number_or("reference_clearance_m", 0.3, -kBig, kBig);
  mi.dynamic.max_lead_m = planner.number_or("max_lead_m", 1.0, 1e-3, kInf);
  mi.dynamic.hold_when_stuck = planner.boolean_or("hold_when_stuck", true);
  mi.dynamic.ground_clearance_m =
      sc.sim.ground_enabled ? planner.number_or("ground_clearance_m", sc.vehicle_radius_m, 0, kBig) : kInf;
  planner.finish();
  mi.limits_enabled = !sc.ideal_actuators;
  mi.limits.max_tilt_rad = sc.controller.max_tilt_rad;
  if (m.has("limits")) {
    const Section l = m.child("limits");
    mi.limits_enabled = l.boolean_or("enabled", mi.limits_enabled);
    mi.limits.thrust_fraction = l.number_or("thrust_fraction", mi.limits.thrust_fraction, 0.05, 1);
    mi.limits.torque_fraction = l.number_or("torque_fraction", mi.limits.torque_fraction, 0.01, 1);
    mi.limits.max_acceleration_mps2 = l.number_or("max_acceleration_mps2", 0, 0, 1e3);
    mi.limits.max_jerk_mps3 = l.number_or("max_jerk_mps3", 0, 0, 1e5);
    mi.limits.max_snap_mps4 = l.number_or("max_snap_mps4", 0, 0, 1e7);
    l.finish();
  } else {
    m.has("limits");
  }
  if (mi.limits_enabled) {
    try {
      (void)model::flight_envelope(sc.vehicle, mi.limits);
    } catch (const std::invalid_argument& e) {
      m.fail("limits", std::string("limits the vehicle can fly (") + e.what() + ")");
    }
  }
  mi.offline.apf = apf;
  mi.offline.dt_s = dt;
  mi.offline.alpha = alpha;
  mi.offline.goal_tolerance_m = plan_tol;
  mi.offline.max_speed_mps = vmax;
  mi.offline.max_time_s = tmax;
  mi.offline.max_iterations = static_cast<std::size_t>(std::ceil(tmax / dt)) + 1;
  mi.offline.stuck = stuck;
  mi.offline.reference_clearance_m = mi.dynamic.reference_clearance_m;
  mi.offline.ground_clearance_m = mi.dynamic.ground_clearance_m;
  mi.dynamic.apf = apf;
  mi.dynamic.alpha = alpha;
  mi.dynamic.goal_tolerance_m = mi.goal_tolerance_m;
  mi.dynamic.max_speed_mps = vmax;
  mi.dynamic.max_time_s = tmax;
  mi.dynamic.stuck = stuck;
  if (mi.kind == MissionKind::kApfOffline || mi.kind == MissionKind::kApfOnline) {
    OnlineSettings& on = mi.online;  // the escape's settings live there; the chart takes a copy
    if (m.has("escape")) {
      const Section e = m.child("escape");
      on.escape = e.boolean_or("enabled", true);
      on.escape_params.vortex_gain = e.number_or("vortex_gain", on.escape_params.vortex_gain, 1.0, 100);
      on.escape_params.release_distance_m = e.number_or("release_distance_m", on.escape_params.release_distance_m, 0, 1e3);
      on.escape_params.escape_timeout_s = e.number_or("escape_timeout_s", on.escape_params.escape_timeout_s, 1e-3, 1e5);
      on.escape_params.probe_distance_m = e.number_or("probe_distance_m", on.escape_params.probe_distance_m, 0, 100);
      e.finish();
    }
    mi.offline.escape = on.escape;
    mi.offline.escape_params = on.escape_params;
  }
  if (mi.kind != MissionKind::kApfOnline) return;

  OnlineSettings& on = mi.online;
  on.apf.repulsive = apf.repulsive;
  on.apf.vehicle_radius_m = sc.vehicle_radius_m;
  on.apf.eta_min_m = apf.eta_min_m;
  if (m.has("online")) {
    const Section o = m.child("online");
    const std::string mode = o.choice("mode", {"normalised_sum", "point_sum", "area_weighted", "nearest"}, "normalised_sum");
    on.apf.mode = mode == "point_sum"       ? mapping::OnlineRepulsionMode::kPointSum
                  : mode == "area_weighted" ? mapping::OnlineRepulsionMode::kAreaWeighted
                  : mode == "nearest"       ? mapping::OnlineRepulsionMode::kNearest
                                            : mapping::OnlineRepulsionMode::kNormalisedSum;
    on.apf.smoothing_time_constant_s = o.number_or("smoothing_time_constant_s", on.apf.smoothing_time_constant_s, 0, 10);
    on.apf.below_start_m = o.number_or("below_start_m", on.apf.below_start_m, 0, 100);
    on.apf.below_end_m = o.number_or("below_end_m", on.apf.below_end_m, 0, kInf);
    if (on.apf.below_end_m < on.apf.below_start_m) o.fail("below_end_m", "a depth >= below_start_m");
    on.apf.max_force = o.number_or("max_force", on.apf.max_force, 0, kInf);
    on.apf.max_rate_per_s = o.number_or("max_rate_per_s", on.apf.max_rate_per_s, 0, kInf);
    o.finish();
  }
  // Our stuck flag would fire during a long escape: the escape's own detector decides.
  if (on.escape) mi.dynamic.stuck.window_s = 1e4;
}

void read_sensing(const Section& top, Scenario& sc) {
  OnlineSettings& on = sc.mission.online;
  if (top.has("lidar")) {
    const Section l = top.child("lidar");
    sensors::LidarParams& p = on.lidar;
    p.rate_hz = l.number_or("rate_hz", p.rate_hz, 0.1, 1000);
    p.beams_per_layer = l.integer_or("beams_per_layer", p.beams_per_layer, 1, 100000);
    const std::vector<double> layers = l.numbers_or("layers_deg", 1, 128, {0.0});
    p.layer_elevations_rad.clear();
    for (double d : layers) {
      if (std::abs(d) >= 90) l.fail("layers_deg", "elevations strictly between -90 and 90 deg");
      p.layer_elevations_rad.push_back(d * kDeg);
    }
    p.range_min_m = l.number_or("range_min_m", p.range_min_m, 0, 1e4);
    p.range_max_m = l.number_or("range_max_m", p.range_max_m, 1e-3, 1e4);
    if (!(p.range_max_m > p.range_min_m)) l.fail("range_max_m", "a range above range_min_m");
    p.resolution_m = l.number_or("resolution_m", p.resolution_m, 0, 10);
    p.noise_sigma_m = l.number_or("noise_sigma_m", p.noise_sigma_m, 0, 10);
    p.mount.translation_body_m = l.vec3_or("mount_position_m", p.mount.translation_body_m, -10, 10);
    if (!l.boolean_or("upside_down", true)) p.mount.R_sensor_to_body = Eigen::Matrix3d::Identity();
    l.finish();
  }
  on.lidar.seed = sc.seed;
  if (top.has("altimeter")) {
    const Section a = top.child("altimeter");
    on.altimeter = a.boolean_or("enabled", on.altimeter);
    const double rate_hz = a.number_or("rate_hz", on.altimeter_params.rate_hz, 0.1, 1000);
    const double half_cone_deg = a.number_or("half_cone_deg", kAltimeterHalfConeDeg, 0.1, 80);
    const double range_max_m = a.number_or("range_max_m", on.altimeter_params.range_max_m, 0.1, 100);
    const double noise_sigma_m = a.number_or("noise_sigma_m", on.altimeter_params.noise_sigma_m, 0, 10);
    on.altimeter_params = sensors::LidarParams::downward_cone(half_cone_deg * kDeg, 2, 8, range_max_m);
    on.altimeter_params.rate_hz = rate_hz;
    on.altimeter_params.noise_sigma_m = noise_sigma_m;
    a.finish();
  }
  on.altimeter_params.seed = sc.seed ^ 0xa17u;  // its own noise stream, not the lidar's
  if (top.has("map")) {
    const Section m = top.child("map");
    mapping::OccupancyMapParams& p = on.map;
    p.resolution_m = m.number_or("resolution_m", p.resolution_m, 0.01, 10);
    p.insert_max_range_m = m.number_or("insert_max_range_m", p.insert_max_range_m, 0.1, 1e4);
    p.clear_range_m = m.number_or("clear_range_m", p.clear_range_m, 0, 1e4);
    p.clear_every_n_scans = m.integer_or("clear_every_n_scans", p.clear_every_n_scans, 0, 100000);
    p.ground_clearance_m = m.number_or("ground_clearance_m", p.ground_clearance_m, 0, 100);
    m.finish();
  }
  on.apf.ground_clearance_m = on.map.ground_clearance_m;
}

void read_obstacles(const Section& top, Scenario& sc) {
  for (const Section& o : top.list("obstacles")) {
    world::Obstacle ob;
    ob.name = o.string_or("name", "");
    const std::string type = o.choice("type", {"cylinder", "box", "mesh"}, nullptr);
    if (type == "cylinder") {
      world::CylinderSpec c;
      const std::vector<double> xy = o.numbers_or("center_m", 2, 2, {});
      if (xy.empty()) o.fail("center_m", "[x, y] of the axis (required)");
      c.x_m = xy[0];
      c.y_m = xy[1];
      c.radius_m = o.number("radius_m", 1e-6, kBig);
      c.height_m = o.number("height_m", 1e-6, kBig);
      c.base_z_m = o.number_or("base_z_m", 0.0, -kBig, kBig);
      ob.shape = c;
    } else if (type == "box") {
      world::BoxSpec b;
      b.center_m = o.vec3("center_m", -kBig, kBig);
      b.size_m = o.vec3("size_m", 1e-6, kBig);
      const Eigen::Vector3d ypr = o.vec3_or("yaw_pitch_roll_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
      b.R = world::rotation_from_yaw_pitch_roll(ypr(0), ypr(1), ypr(2));
      ob.shape = b;
    } else {
      world::MeshFileSpec m;
      m.path = o.string_or("file", "");
      if (m.path.empty()) o.fail("file", "a mesh file name (OBJ or binary STL, under data/meshes/)");
      m.pose.translation_m = o.vec3_or("position_m", Eigen::Vector3d::Zero(), -kBig, kBig);
      const Eigen::Vector3d ypr = o.vec3_or("yaw_pitch_roll_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
      m.pose.R = world::rotation_from_yaw_pitch_roll(ypr(0), ypr(1), ypr(2));
      m.pose.scale = o.number_or("scale", 1.0, 1e-6, 1e6);
      try {
        ob.shape = world::load_mesh(m);
      } catch (const std::exception& e) {
        o.fail("file", std::string("a readable, well-formed mesh (") + e.what() + ")");
      }
    }
    if (o.has("apf")) {
      const Section a = o.child("apf");
      ob.apf = read_repulsive(a, sc.mission.offline.apf.repulsive);
      a.finish();
    } else {
      o.has("apf");
    }
    o.finish();
    sc.obstacles.push_back(std::move(ob));
  }
}

void read_disturbances(const Section& top, Scenario& sc) {
  for (const Section& d : top.list("disturbances")) {
    sim::DisturbanceTerm t;
    const std::string type = d.choice("type", {"constant", "sinusoid", "wind_drag"}, nullptr);
    t.kind = type == "constant" ? sim::DisturbanceTerm::Kind::kConstant
             : type == "sinusoid" ? sim::DisturbanceTerm::Kind::kSinusoid
                                  : sim::DisturbanceTerm::Kind::kWindDrag;
    t.start_s = d.number_or("start_s", 0.0, 0, 1e6);
    t.end_s = d.number_or("end_s", kInf, 0, kInf);
    if (!(t.end_s > t.start_s)) d.fail("end_s", "a time after start_s");
    t.force_N = d.vec3_or("force_N", Eigen::Vector3d::Zero(), -kBig, kBig);
    t.torque_Nm = d.vec3_or("torque_Nm", Eigen::Vector3d::Zero(), -kBig, kBig);
    t.frequency_hz = d.number_or("frequency_hz", 0.0, 0, 1e4);
    t.phase_rad = d.number_or("phase_deg", 0.0, -360, 360) * kDeg;
    t.wind_mps = d.vec3_or("wind_mps", Eigen::Vector3d::Zero(), -1e3, 1e3);
    t.drag_coefficient_Ns2pm2 = d.number_or("drag_coefficient_Ns2pm2", 0.0, 0, 1e3);
    d.finish();
    try {
      sc.disturbances.add(t);
    } catch (const std::invalid_argument& e) {
      d.fail("type", e.what());
    }
  }
}

Scenario read(const YAML::Node& root, const std::string& file) {
  Scenario sc;
  sc.source_file = file;
  const Section top(root, "", file);
  const std::string frame = top.choice("frame", {"NED"}, nullptr);
  (void)frame;
  sc.name = top.string_or("name", std::filesystem::path(file).stem().string());

  const model::QuadrotorParams ardrone = model::ardrone();
  if (top.has("vehicle")) {
    const Section v = top.child("vehicle");
    sc.vehicle = read_vehicle(v, ardrone);
    v.finish();
  } else {
    top.has("vehicle");
    sc.vehicle = ardrone;
  }
  sc.plant = sc.vehicle;
  if (top.has("plant")) {  // the true vehicle: what `vehicle` says unless overridden here
    const Section p = top.child("plant");
    sc.ideal_actuators = p.choice("actuators", {"rotors", "ideal"}, "rotors") == "ideal";
    sc.plant = read_vehicle(p, sc.vehicle);
    p.finish();
  }

  if (top.has("controller")) {
    const Section c = top.child("controller");
    control::ControllerParams& cp = sc.controller;
    cp.gains.K_p = c.vec3_or("K_p", cp.gains.K_p, 1e-9, kBig);
    cp.gains.K_v = c.vec3_or("K_v", cp.gains.K_v, 1e-9, kBig);
    cp.gains.K_R = c.vec3_or("K_R", cp.gains.K_R, 1e-9, kBig);
    cp.gains.K_omega = c.vec3_or("K_omega", cp.gains.K_omega, 1e-9, kBig);
    cp.outer_rate_hz = c.number_or("outer_rate_hz", cp.outer_rate_hz, 1, 1e5);
    cp.inner_rate_hz = c.number_or("inner_rate_hz", cp.inner_rate_hz, 1, 1e5);
    cp.max_approach_speed_mps = c.number_or("max_approach_speed_mps", cp.max_approach_speed_mps, 1e-3, 1e3);
    cp.max_velocity_error_mps = c.number_or("max_velocity_error_mps", cp.max_velocity_error_mps, 1e-3, 1e4);
    cp.max_approach_accel_mps2 = c.number_or("max_approach_accel_mps2", cp.max_approach_accel_mps2, 0, 1e3);
    cp.max_tilt_rad = c.number_or("max_tilt_deg", cp.max_tilt_rad / kDeg, 1, 89) * kDeg;
    c.finish();
  }

  if (top.has("simulator")) {
    const Section s = top.child("simulator");
    sc.sim.dt_s = s.number_or("dt_s", sc.sim.dt_s, 1e-5, 0.1);
    sc.duration_s = s.number_or("duration_s", sc.duration_s, 1e-3, 1e6);
    sc.sim.ground_enabled = s.boolean_or("ground", sc.sim.ground_enabled);
    sc.sim.motor_dynamics = s.boolean_or("motor_dynamics", sc.sim.motor_dynamics);
    sc.vehicle_radius_m = s.number_or("collision_radius_m", sc.vehicle_radius_m, 0, 100);
    sc.seed = static_cast<std::uint64_t>(s.number_or("seed", 1, 0, 9.007199254740992e15));
    s.finish();
  }
  // The loop runs at the plant step; a controller rate it cannot divide evenly is an error.
  for (const char* key : {"outer_rate_hz", "inner_rate_hz"}) {
    const double rate = std::string(key) == "outer_rate_hz" ? sc.controller.outer_rate_hz : sc.controller.inner_rate_hz;
    const double ratio = 1.0 / (rate * sc.sim.dt_s);
    if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1) {
      const Section c = top.child("controller");
      c.fail(key, "a rate that divides the simulator rate 1/dt_s evenly");
    }
  }

  if (top.has("start")) {
    const Section s = top.child("start");
    sc.start.p = s.vec3_or("position_m", Eigen::Vector3d::Zero(), -kBig, kBig);
    sc.start.v = s.vec3_or("velocity_mps", Eigen::Vector3d::Zero(), -1e3, 1e3);
    const Eigen::Vector3d rpy = s.vec3_or("roll_pitch_yaw_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
    sc.start.R = math::rotation_from_euler(rpy(0), rpy(1), rpy(2));
    sc.start.omega = s.vec3_or("omega_radps", Eigen::Vector3d::Zero(), -1e3, 1e3);
    s.finish();
  }
  if (sc.sim.ground_enabled && sc.start.p.z() > 0.0) {
    top.child("start").fail("position_m", "a start on or above the ground (z <= 0 in NED)");
  }

  read_mission(top.child("mission"), sc);
  read_obstacles(top, sc);
  read_sensing(top, sc);
  read_disturbances(top, sc);

  if (top.has("estimator")) {
    const Section e = top.child("estimator");
    sc.estimator.enabled = e.boolean_or("enabled", true);
    sc.estimator.order = e.integer_or("order", sc.estimator.order, 1, 6);
    sc.estimator.cutoff_radps = e.number_or("cutoff_radps", sc.estimator.cutoff_radps, 1e-3, 1e4);
    sc.estimator.compensate = e.boolean_or("compensate", false);
    sc.estimator.adapt_mass = e.boolean_or("adapt_mass", false);
    if (sc.estimator.compensate && sc.estimator.adapt_mass)  // both would correct the weight twice
      e.fail("adapt_mass", "false when compensate is true (the force estimate already carries the mass error)");
    e.finish();
  }
  if (top.has("faults")) {
    const Section fs = top.child("faults");
    for (const Section& r : fs.list("rotors")) {
      RotorFault rf;
      rf.rotor = r.integer_or("rotor", 0, 1, model::kRotors) - 1;
      if (rf.rotor < 0) r.fail("rotor", "a rotor number 1..4 (required)");
      rf.effectiveness = r.number("effectiveness", 0, 1);
      rf.start_s = r.number_or("start_s", 0, 0, 1e6);
      r.finish();
      sc.faults.rotors.push_back(rf);
    }
    if (sc.ideal_actuators && !sc.faults.rotors.empty())
      fs.fail("rotors", "no rotor faults with plant.actuators: ideal (an ideal plant has no rotors to fail)");
    if (fs.has("state_noise")) {
      const Section n = fs.child("state_noise");
      StateNoise& sn = sc.faults.state_noise;
      sn.position_sigma_m = n.number_or("position_sigma_m", 0, 0, 100);
      sn.velocity_sigma_mps = n.number_or("velocity_sigma_mps", 0, 0, 100);
      sn.attitude_sigma_rad = n.number_or("attitude_sigma_rad", 0, 0, 1);
      sn.rate_sigma_radps = n.number_or("rate_sigma_radps", 0, 0, 100);
      sn.position_bias_m = n.vec3_or("position_bias_m", Eigen::Vector3d::Zero(), -100, 100);
      sn.velocity_bias_mps = n.vec3_or("velocity_bias_mps", Eigen::Vector3d::Zero(), -100, 100);
      sn.rate_bias_radps = n.vec3_or("rate_bias_radps", Eigen::Vector3d::Zero(), -100, 100);
      n.finish();
    }
    if (fs.has("lidar")) {
      const Section l = fs.child("lidar");
      sc.faults.lidar.dropout_fraction = l.number_or("dropout_fraction", 0, 0, 1);
      sc.faults.lidar.spurious_fraction = l.number_or("spurious_fraction", 0, 0, 1);
      l.finish();
    }
    fs.finish();
  }
  if (top.has("log")) {
    const Section l = top.child("log");
    sc.log_rate_hz = l.number_or("rate_hz", sc.log_rate_hz, 1e-3, 1e5);
    l.finish();
  }
  top.finish();
  return sc;
}

/// --set a.b.c=value: walk (creating maps as needed) and replace the leaf.
void apply_override(YAML::Node root, const std::string& spec, const std::string& file) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(file + ": --set '" + spec + "': expected key.path=value");
  const std::string path = spec.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(spec.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ": --set '" + spec + "': the value is not valid YAML (" + e.msg + ")");
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    walked += (walked.empty() ? "" : ".") + p;
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (p.empty() || *end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= cur.size())
        throw ScenarioError(file + ": --set '" + spec + "': '" + walked + "' is not an index of that list (0.." +
                            std::to_string(cur.size()) + ")");
      if (last) cur[static_cast<std::size_t>(idx)] = value;
      else cur.reset(cur[static_cast<std::size_t>(idx)]);
      continue;
    }
    if (!cur.IsMap()) throw ScenarioError(file + ": --set '" + spec + "': '" + walked + "' is not inside a mapping");
    if (last) {
      cur[p] = value;
    } else {
      if (!cur[p].IsDefined() || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[p];
      cur.reset(next);
    }
  }
}

Scenario parse(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file;
    if (e.mark.line >= 0) s << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    s << ": not valid YAML: " << e.msg;
    throw ScenarioError(s.str());
  }
  if (!root.IsMap()) throw ScenarioError(file + ":1:1: expected a mapping of keys at the top level");
  for (const std::string& o : overrides) apply_override(root, o, file);
  try {
    return read(root, file);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ": " + e.what());
  }
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& label, const std::vector<std::string>& overrides) {
  return parse(yaml_text, label, overrides);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, overrides);
}

std::vector<std::string> accepted_keys() {
  const auto& k = detail::accepted_keys();
  return {k.begin(), k.end()};
}

std::string data_directory() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("GEOFLIGHT_DATA_DIR"); env && fs::is_directory(env)) return env;
  if (fs::is_directory(GEOFLIGHT_SOURCE_DATA_DIR)) return GEOFLIGHT_SOURCE_DATA_DIR;
  return GEOFLIGHT_INSTALL_DATA_DIR;
}

std::string resolve_scenario_path(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::exists(name) || name.find('/') != std::string::npos) return name;
  const fs::path candidate = fs::path(data_directory()) / name;
  if (fs::exists(candidate)) return candidate.string();
  return name;  // let the open fail with the name the user gave
}

}  // namespace geoflight::scenario
