#include "geoflight/runner/runner.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/math/finite.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/feasible_timing.hpp"
#include "geoflight/trajectory/min_jerk.hpp"
#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/world/obstacle_world.hpp"
#include "geoflight/world/surface_points.hpp"

namespace geoflight::sim {
namespace {

using Clock = std::chrono::steady_clock;
using scenario::MissionKind;

int steps_per(double rate_hz, double dt_s) { return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt_s)))); }

/// Where step k stands in a task run every n steps, i.e. k % n, counted rather than divided
/// (perf put 7 % of the loop's own time on one of its 64-bit divisions).
class StepPhase {
 public:
  explicit StepPhase(long long n) : n_(n) {}
  bool first() const noexcept { return phase_ == 0; }     ///< k % n == 0
  long long index() const noexcept { return phase_; }       ///< k % n
  bool last() const noexcept { return phase_ == n_ - 1; }  ///< (k + 1) % n == 0
  void advance() noexcept { phase_ = phase_ + 1 == n_ ? 0 : phase_ + 1; }

 private:
  long long n_, phase_ = 0;
};

std::vector<std::string> log_columns(bool estimator, bool apf) {
  std::vector<std::string> c = {"t_s",      "p_x_m",     "p_y_m",     "p_z_m",     "v_x_mps",   "v_y_mps",
                                "v_z_mps",  "q_w",       "q_x",       "q_y",       "q_z",       "w_x_radps",
                                "w_y_radps", "w_z_radps", "pd_x_m",   "pd_y_m",    "pd_z_m",    "vd_x_mps",
                                "vd_y_mps", "vd_z_mps",  "ad_x_mps2", "ad_y_mps2", "ad_z_mps2", "e_R_x",
                                "e_R_y",    "e_R_z",     "u_T_N",     "tau_x_Nm",  "tau_y_Nm",  "tau_z_Nm",
                                "rotor_1_radps", "rotor_2_radps", "rotor_3_radps", "rotor_4_radps",
                                "e_p_x_m",  "e_p_y_m",   "e_p_z_m",   "yaw_d_rad", "controller_status"};
  if (estimator) {
    for (const char* n : {"f_e_hat_x_N", "f_e_hat_y_N", "f_e_hat_z_N", "tau_e_hat_x_Nm", "tau_e_hat_y_Nm",
                          "tau_e_hat_z_Nm", "mass_hat_kg"})
      c.push_back(n);
  }
  if (apf) {
    for (const char* n : {"F_att_x", "F_att_y", "F_att_z", "F_rep_x", "F_rep_y", "F_rep_z", "F_tot_x", "F_tot_y",
                          "F_tot_z", "clearance_m"})
      c.push_back(n);
  }
  return c;
}

/// The offline and dynamic planners' view of the known obstacles: the nearest point of each
/// (WorldApfSource) or all their surface points (the paper's "all points" mode).
struct KnownObstacles {
  const world::WorldApfSource* nearest = nullptr;
  const world::AllPointsApfSource* all_points = nullptr;
  void operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept {
    if (all_points) (*all_points)(q, acc);
    else (*nearest)(q, acc);
  }
};

/// The planned reference of a mission: a trajectory (waypoints, offline APF) or the dynamic APF.
struct ReferencePlan {
  std::unique_ptr<trajectory::MinJerkTrajectory> trajectory;
  std::unique_ptr<planning::DynamicApf> dynamic;
  std::unique_ptr<world::WorldApfSource> source;
  std::unique_ptr<world::AllPointsApfSource> all_points;
  KnownObstacles known;
  // Online: lidar over the true world, the map it builds, and the map-based repulsion.
  std::unique_ptr<sensors::LidarScanner> lidar;
  std::unique_ptr<sensors::LidarScanner> altimeter;  ///< the downward range sensor, into the same map
  std::unique_ptr<mapping::OccupancyMap> map;
  std::unique_ptr<mapping::OnlineApfSource> online;
  std::unique_ptr<planning::LocalMinimumEscape<mapping::OnlineApfSource>> escape;
  double max_repulsive = 0.0;
  int chart_minima_escaped = 0;  ///< apf_offline with the escape: over all legs
  Eigen::Vector3d chart_stuck_at = Eigen::Vector3d::Zero();  ///< apf_offline: where a stuck leg ended
  double path_length = 0.0;
  bool planner_stuck = false;
  trajectory::TimingReport timing;  ///< offline: the re-timing into the flight envelope
};

}  // namespace

RunResult run(const scenario::Scenario& sc, const RunOptions& options) {
  const auto wall_start = Clock::now();
  const double dt = sc.sim.dt_s;
  const double duration = options.duration_s > 0.0 ? options.duration_s : sc.duration_s;
  const long long n_steps = static_cast<long long>(std::llround(duration / dt));
  const int outer_every = steps_per(sc.controller.outer_rate_hz, dt);
  const int inner_every = steps_per(sc.controller.inner_rate_hz, dt);
  const int log_every = steps_per(sc.log_rate_hz, dt);
  const bool apf_mission = sc.mission.kind != MissionKind::kWaypoints;

  // ---- set-up (allocates; outside the loop) ----
  world::ObstacleWorld world;
  for (const world::Obstacle& o : sc.obstacles) world.add(o);
  const bool has_obstacles = world.size() > 0;
  const bool ideal = sc.ideal_actuators;
  std::optional<model::FlightEnvelope> envelope;
  if (sc.mission.limits_enabled) envelope = model::flight_envelope(sc.vehicle, sc.mission.limits);

  ReferencePlan plan;
  if (sc.mission.kind == MissionKind::kWaypoints) {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> p;
    std::vector<double> yaw;
    for (const auto& w : sc.mission.waypoints) {
      t.push_back(w.t_s);
      p.push_back(w.position_m);
      yaw.push_back(w.yaw_rad);
    }
    plan.trajectory = std::make_unique<trajectory::MinJerkTrajectory>(t, p, yaw);
  } else {
    plan.source = std::make_unique<world::WorldApfSource>(world, sc.mission.offline.apf.repulsive, sc.vehicle_radius_m);
    plan.known.nearest = plan.source.get();
    if (sc.mission.all_points) {
      plan.all_points = std::make_unique<world::AllPointsApfSource>(world, sc.mission.offline.apf.repulsive,
                                                                    sc.vehicle_radius_m, sc.mission.all_points_spacing_m);
      plan.known.all_points = plan.all_points.get();
    }
  }
  if (sc.mission.kind == MissionKind::kApfOffline) {
    // The paper's chart, goal after goal; the waypoints of all legs form one trajectory.
    const planning::OfflineApfPlanner planner(sc.mission.offline);
    std::vector<double> t;
    std::vector<Eigen::Vector3d> p;
    Eigen::Vector3d from = sc.start.p;
    double t0 = 0.0;
    for (const Eigen::Vector3d& goal : sc.mission.goals) {
      const planning::OfflinePlan leg = planner.plan(from, goal, plan.known);
      plan.max_repulsive = std::max(plan.max_repulsive, leg.max_repulsive_force);
      plan.chart_minima_escaped += leg.local_minima_escaped;
      plan.path_length += leg.path_length_m;
      // A chart that came to rest within the mission's tolerance (a goal inside an obstacle's
      // eta_0 is an equilibrium a little short of it) has reached that goal: fly on.
      if (leg.status != planning::ApfStatus::reached && !(leg.final_distance_m < sc.mission.goal_tolerance_m)) {
        plan.planner_stuck = true;
        plan.chart_stuck_at = leg.waypoints.back().q_m;
      }
      const std::size_t stride = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::lround(sc.mission.waypoint_spacing_s / sc.mission.offline.dt_s)));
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
      if (plan.planner_stuck) break;
    }
    if (t.size() < 2) {  // already at the goal: hold
      t = {0.0, 1.0};
      p = {sc.start.p, sc.start.p};
    }
    const std::vector<double> yaw(t.size(), sc.mission.yaw_rad);
    // Re-timed where the fit through the APF's timing would ask more than the vehicle gives.
    plan.trajectory = envelope ? std::make_unique<trajectory::MinJerkTrajectory>(
                                     trajectory::fit_within_envelope(t, p, yaw, sc.vehicle, *envelope, &plan.timing))
                               : std::make_unique<trajectory::MinJerkTrajectory>(t, p, yaw);
  }
  if (sc.mission.kind == MissionKind::kApfDynamic || sc.mission.kind == MissionKind::kApfOnline) {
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
    plan.dynamic = std::make_unique<planning::DynamicApf>(dp);
    plan.dynamic->reset(sc.start.p, sc.mission.goals.front(), sc.mission.yaw_rad);
  }
  if (sc.mission.kind == MissionKind::kApfOnline) {
    const scenario::OnlineSettings& on = sc.mission.online;
    std::vector<world::TriangleMesh> meshes = world.triangle_meshes(1e-3);
    if (sc.sim.ground_enabled) {  // the lidar sees the ground too; the map must not flee from it
      world::TriangleMesh ground;
      const double s = 1e4;
      ground.vertices = {{-s, -s, 0.0}, {s, -s, 0.0}, {s, s, 0.0}, {-s, s, 0.0}};
      ground.triangles = {{0, 1, 2}, {0, 2, 3}};
      meshes.push_back(ground);
    }
    plan.lidar = std::make_unique<sensors::LidarScanner>(meshes, on.lidar);
    if (on.altimeter) plan.altimeter = std::make_unique<sensors::LidarScanner>(meshes, on.altimeter_params);
    plan.map = std::make_unique<mapping::OccupancyMap>(on.map);
    plan.online = std::make_unique<mapping::OnlineApfSource>(*plan.map, on.apf);
    plan.escape = std::make_unique<planning::LocalMinimumEscape<mapping::OnlineApfSource>>(
        *plan.online, sc.mission.dynamic.apf, on.escape_params);
  }
  const int planner_every = steps_per(sc.mission.planner_rate_hz, dt);

  // The controller keeps its own command limits (from the rotors) with ideal actuators too: an
  // unbounded torque from the snap of a raw APF fit (filter off, every waypoint: 1e5 N m)
  // spins the body faster than any fixed-step integrator follows.
  control::GeometricController ctrl(sc.vehicle, sc.controller);
  const model::Allocator alloc(sc.vehicle);
  QuadrotorSim plant(sc.plant, sc.sim);
  plant.reset(sc.start);

  std::unique_ptr<estimation::WrenchEstimator> estimator;
  std::unique_ptr<estimation::MassEstimator> mass;
  if (sc.estimator.enabled) {
    estimation::WrenchEstimatorParams ep;
    ep.mass_kg = sc.vehicle.mass_kg;
    ep.inertia_kgm2 = sc.vehicle.inertia_kgm2;
    ep.gravity_mps2 = sc.vehicle.gravity_mps2;
    ep.order = sc.estimator.order;
    ep.cutoff_radps = sc.estimator.cutoff_radps;
    ep.nominal_dt_s = dt * inner_every;
    estimator = std::make_unique<estimation::WrenchEstimator>(ep);
    estimator->reset(sc.start.v, sc.start.omega);
    estimation::MassEstimatorParams mp;
    mp.nominal_mass_kg = sc.vehicle.mass_kg;
    mp.gravity_mps2 = sc.vehicle.gravity_mps2;
    mass = std::make_unique<estimation::MassEstimator>(mp);
  }

  RunResult result;
  result.log = io::CsvLog(log_columns(estimator != nullptr, apf_mission));
  result.log.reserve_rows(static_cast<std::size_t>(n_steps / log_every + 2));
  std::vector<double> row(result.log.columns().size());

  Summary& s = result.summary;
  s.scenario = sc.name;
  s.goals_total = static_cast<int>(sc.mission.goals.size());
  s.true_mass_kg = sc.plant.mass_kg;
  double err_sq_sum = 0.0, tail_err_sq = 0.0;
  long long err_samples = 0, tail_samples = 0, control_cycles = 0, saturated_cycles = 0, timed_cycles = 0;
  double min_attitude_cos = 1.0;  // cos of the largest attitude error, read as an angle at the end
  const long long tail_from = n_steps - static_cast<long long>(std::llround(2.0 / dt));
  double min_clearance = INFINITY, max_ad_sq = 0.0, max_err_sq = 0.0;  // squares: no sqrt per step
  double control_time_s = 0.0;
  std::size_t goal_index = 0;
  // The reference's jerk: its own where it has one, else the change of a_d over the period at
  // which the reference changes (a held, differenced a_d steps once a planner cycle).
  const bool stepped_reference = plan.dynamic && !envelope;
  const double dt_ref = stepped_reference ? planner_every * dt : dt;
  double max_jerk_sq = 0.0;
  double stuck_at_s = -1.0;
  Eigen::Vector3d stuck_where = Eigen::Vector3d::Zero();
  long long thrust_saturated_cycles = 0, torque_saturated_cycles = 0;
  // Ground contact after lift-off, away from a goal on the ground (take-off and landing).
  bool airborne = false, was_in_contact = false;
  int ground_touches = 0;
  double first_touch_s = -1.0;
  std::string end_status;

  trajectory::FlatReference ref;
  const auto disturbance = sc.disturbances;
  model::AllocationResult cmd = alloc.allocate(model::Wrench{0.0, Eigen::Vector3d::Zero()});
  planning::ApfForce last_force{};
  double clearance = INFINITY;

  // Fault injection: measurement noise from the scenario's seed, rotor faults by time.
  std::mt19937_64 noise_rng(sc.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const scenario::StateNoise& noise = sc.faults.state_noise;
  const bool noisy = noise.any();
  auto randn3 = [&](double sigma) {
    return sigma > 0.0 ? Eigen::Vector3d(sigma * gauss(noise_rng), sigma * gauss(noise_rng), sigma * gauss(noise_rng))
                       : Eigen::Vector3d::Zero();
  };
  RigidBodyState measured;
  std::size_t rotor_faults_applied = 0;
  std::vector<scenario::RotorFault> rotor_faults = sc.faults.rotors;
  std::sort(rotor_faults.begin(), rotor_faults.end(),
            [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
  model::RotorVector effectiveness = model::RotorVector::Ones();

  // Lidar faults: dropped beams become no-returns, spurious ones return at a random range.
  sensors::Scan scan, altimeter_scan;
  double next_altimeter_s = 0.0;
  double next_scan_s = 0.0, lidar_time_s = 0.0, map_time_s = 0.0, apf_time_s = 0.0;
  long long scans = 0, apf_cycles = 0;
  const scenario::LidarFaults& lf = sc.faults.lidar;
  const bool lidar_faults = lf.dropout_fraction > 0.0 || lf.spurious_fraction > 0.0;
  std::mt19937_64 lidar_rng(sc.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto corrupt_scan = [&](sensors::Scan& sc_) {
    const double r_min = sc.mission.online.lidar.range_min_m, r_max = sc.mission.online.lidar.range_max_m;
    for (std::size_t b = 0; b < sc_.size(); ++b) {
      const double u = unit(lidar_rng);
      if (u < lf.dropout_fraction) {
        if (sc_.is_return[b]) --sc_.return_count;
        sc_.is_return[b] = 0;
        sc_.range_m[b] = INFINITY;
        sc_.point_world_m[b].setConstant(NAN);
      } else if (u < lf.dropout_fraction + lf.spurious_fraction) {
        if (!sc_.is_return[b]) ++sc_.return_count;
        sc_.is_return[b] = 1;
        sc_.range_m[b] = r_min + (r_max - r_min) * unit(lidar_rng);
        sc_.point_world_m[b] = sc_.origin_world_m + sc_.range_m[b] * sc_.direction_world[b];
      }
    }
  };

  const long long progress_every = std::max<long long>(1, n_steps / 100);
  const double goal_tolerance_sq = sc.mission.goal_tolerance_m * sc.mission.goal_tolerance_m;
  StepPhase planner_phase(planner_every), inner_phase(inner_every), outer_phase(outer_every), log_phase(log_every),
      progress_phase(progress_every);
  long long k = 0;
  for (; k < n_steps; ++k, planner_phase.advance(), inner_phase.advance(), outer_phase.advance(), log_phase.advance(),
                      progress_phase.advance()) {
    const double t = k * dt;
    while (rotor_faults_applied < rotor_faults.size() && rotor_faults[rotor_faults_applied].start_s <= t) {
      const scenario::RotorFault& f = rotor_faults[rotor_faults_applied++];
      effectiveness(f.rotor) = f.effectiveness;
      plant.set_rotor_effectiveness(effectiveness);
    }
    const RigidBodyState& truth = plant.state();
    if (noisy) {  // what the sensors tell the controller
      measured = truth;
      measured.p += noise.position_bias_m + randn3(noise.position_sigma_m);
      measured.v += noise.velocity_bias_mps + randn3(noise.velocity_sigma_mps);
      measured.R = truth.R * math::exp_so3(randn3(noise.attitude_sigma_rad));
      measured.omega += noise.rate_bias_radps + randn3(noise.rate_sigma_radps);
    }
    const RigidBodyState& x = noisy ? measured : truth;

    // 1. Reference.
    const Eigen::Vector3d a_prev = ref.a;
    if (plan.trajectory) {
      ref = plan.trajectory->evaluate(t);
    } else {
      if (planner_phase.first()) {
        const double dt_plan = planner_every * dt;
        const Eigen::Vector3d q = plan.dynamic->apf_point();  // the APF's own point (the paper's p_d)
        const auto p0 = Clock::now();
        if (plan.online) plan.online->update(q, dt_plan);
        if (plan.escape && sc.mission.online.escape) {
          plan.escape->update(q, plan.dynamic->goal(), dt_plan);
          if (plan.escape->core().state() == planning::EscapeState::kGaveUp &&
              plan.dynamic->state().status != planning::ApfStatus::stuck)
            plan.dynamic->set_stuck();
        }
        const planning::DesiredState& d =
            !plan.online ? plan.dynamic->step(q, dt_plan, plan.known, 0.0, &x.p)
            : sc.mission.online.escape ? plan.dynamic->step(q, dt_plan, *plan.escape, 0.0, &x.p)
                                       : plan.dynamic->step(q, dt_plan, *plan.online, 0.0, &x.p);
        if (plan.online) {
          apf_time_s += std::chrono::duration<double>(Clock::now() - p0).count();
          ++apf_cycles;
        }
        last_force = d.force;
        plan.max_repulsive = std::max(plan.max_repulsive, d.force.repulsive.norm());
        if (d.status == planning::ApfStatus::stuck && !plan.planner_stuck) {
          plan.planner_stuck = true;
          stuck_at_s = t;
          stuck_where = d.p_d;
        }
      }
      ref = plan.dynamic->reference_at(planner_phase.index() * dt);
    }
    max_ad_sq = std::max(max_ad_sq, ref.a.squaredNorm());
    if (k > 0) max_jerk_sq = std::max({max_jerk_sq, ref.j.squaredNorm(), (ref.a - a_prev).squaredNorm() / (dt_ref * dt_ref)});

    // 1b. Lidar and map (online missions): the scan is cast from the true pose.
    if (plan.lidar && t >= next_scan_s - 1e-12) {
      next_scan_s += 1.0 / sc.mission.online.lidar.rate_hz;
      const auto l0 = Clock::now();
      plan.lidar->scan(truth.p, truth.R, scan);
      const auto l1 = Clock::now();
      if (lidar_faults) corrupt_scan(scan);
      plan.map->insert_scan(scan);
      const auto l2 = Clock::now();
      lidar_time_s += std::chrono::duration<double>(l1 - l0).count();
      map_time_s += std::chrono::duration<double>(l2 - l1).count();
      ++scans;
      if (scans % 40 == 1) {  // one scan a second, thinned, for the plots
        for (std::size_t b = 0; b < scan.size(); b += 4)
          if (scan.is_return[b]) result.lidar_hits.push_back(scan.point_world_m[b]);
      }
    }
    if (plan.altimeter && t >= next_altimeter_s - 1e-12) {
      // 16 beams: not timed (lidar_scan_us and map_update_us stay the lidar's per-scan costs).
      next_altimeter_s += 1.0 / sc.mission.online.altimeter_params.rate_hz;
      plan.altimeter->scan(truth.p, truth.R, altimeter_scan);
      plan.map->insert_returns(altimeter_scan);
    }

    // 2. Controller and allocation at their rates.
    if (inner_phase.first()) {
      // The clock is read on one cycle in 16: enough for the mean, cheap for the loop.
      const bool timed = (control_cycles & 15) == 0;
      const auto c0 = timed ? Clock::now() : Clock::time_point{};
      const control::ControllerOutput& out =
          outer_phase.first() ? ctrl.update(x, ref) : ctrl.update_inner(x);
      if (ideal) {
        cmd.achieved = out.wrench;
      } else {
        cmd = alloc.allocate(out.wrench);
        ctrl.set_achieved_thrust(cmd.achieved.u_T_N);  // e_p'' with the thrust the rotors give
      }
      if (timed) {
        control_time_s += std::chrono::duration<double>(Clock::now() - c0).count();
        ++timed_cycles;
      }
      ++control_cycles;
      saturated_cycles += cmd.saturated();
      thrust_saturated_cycles += cmd.thrust_limited;
      torque_saturated_cycles += cmd.roll_pitch_limited || cmd.yaw_limited;
      s.max_thrust_N = std::max(s.max_thrust_N, out.wrench.u_T_N);
    }

    // 3. Plant.
    const Eigen::Vector3d x_p = truth.p;
    if (ideal) plant.step_wrench(cmd.achieved, disturbance);
    else plant.step(cmd.speed_radps, disturbance);
    const RigidBodyState& xn = plant.state();
    if (plant.in_ground_contact()) {
      if (airborne && !was_in_contact) {
        const Eigen::Vector3d& g = sc.mission.goals[std::min(goal_index, sc.mission.goals.size() - 1)];
        const bool landing = g.z() > -sc.mission.goal_tolerance_m &&
                             (xn.p - g).head<2>().norm() < std::max(1.0, sc.mission.goal_tolerance_m);
        if (!landing) {
          ++ground_touches;
          if (first_touch_s < 0.0) first_touch_s = t + dt;
        }
      }
    } else {
      airborne = true;
    }
    was_in_contact = plant.in_ground_contact();

    // 4. Estimator on the new measurement, with the wrench the rotors actually gave. On the
    // ground the contact force would read as a disturbance: the estimator restarts from each
    // landed state, and compensation waits for lift-off (a landing detector's job on a vehicle).
    if (estimator && plant.in_ground_contact()) {
      estimator->reset(xn.v, xn.omega, xn.R);
      mass->reset();
      ctrl.set_compensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    } else if (estimator && inner_phase.last()) {
      estimation::WrenchEstimatorInput in;
      in.velocity_world_mps = xn.v;
      in.omega_body_radps = xn.omega;
      in.R_body_to_world = xn.R;
      if (noisy) {
        in.velocity_world_mps += noise.velocity_bias_mps + randn3(noise.velocity_sigma_mps);
        in.omega_body_radps += noise.rate_bias_radps + randn3(noise.rate_sigma_radps);
        in.R_body_to_world = xn.R * math::exp_so3(randn3(noise.attitude_sigma_rad));
      }
      const model::Wrench w = ideal ? cmd.achieved : alloc.wrench_from_speeds(xn.rotor_speed_radps);
      in.thrust_N = w.u_T_N;
      in.torque_body_Nm = w.tau_Nm;
      estimator->step(in, dt * inner_every);
      mass->update(estimator->force_world_N(), dt * inner_every);
      if (sc.estimator.compensate) ctrl.set_compensation(estimator->force_world_N(), estimator->torque_body_Nm());
      if (sc.estimator.adapt_mass && mass->converged()) ctrl.set_mass(mass->mass_kg());
    }

    // 5. Monitoring: divergence, collisions, goals, errors.
    if (!math::all_finite(xn.p, xn.v, xn.R, xn.omega, xn.rotor_speed_radps) || xn.p.squaredNorm() > 1e10) {
      end_status = "diverged";
      ++k;
      break;
    }
    if (has_obstacles) {
      clearance = world.min_distance(xn.p, sc.vehicle_radius_m);
      min_clearance = std::min(min_clearance, clearance);
      if (clearance <= 0.0) {  // signed: a centre inside an obstacle is already negative
        ++s.collisions;
        end_status = "collision";
        ++k;
        break;
      }
    }
    if (goal_index < sc.mission.goals.size() &&
        (xn.p - sc.mission.goals[goal_index]).squaredNorm() < goal_tolerance_sq) {
      ++goal_index;
      s.goals_reached = static_cast<int>(goal_index);
      if (goal_index == sc.mission.goals.size()) s.time_to_goal_s = t + dt;
      else if (plan.dynamic) plan.dynamic->set_goal(sc.mission.goals[goal_index]);
    }
    const double e2 = (x_p - ref.p).squaredNorm();  // the state the reference of time t was meant for
    err_sq_sum += e2;
    ++err_samples;
    if (k >= tail_from) {
      tail_err_sq += e2;
      ++tail_samples;
    }
    max_err_sq = std::max(max_err_sq, e2);
    min_attitude_cos = std::min(min_attitude_cos, 0.5 * (ctrl.output().R_d.cwiseProduct(xn.R).sum() - 1.0));  // tr(R_d^T R)

    // 6. Log.
    if (log_phase.last()) {
      const control::ControllerOutput& o = ctrl.output();
      const Eigen::Quaterniond q(xn.R);
      std::size_t i = 0;
      auto put = [&](double v) { row[i++] = v; };
      auto put3 = [&](const Eigen::Vector3d& v) { put(v.x()); put(v.y()); put(v.z()); };
      put(t + dt);
      put3(xn.p);
      put3(xn.v);
      put(q.w()); put(q.x()); put(q.y()); put(q.z());
      put3(xn.omega);
      put3(ref.p);
      put3(ref.v);
      put3(ref.a);
      put3(o.e_R);
      put(o.wrench.u_T_N);
      put3(o.wrench.tau_Nm);
      for (int r = 0; r < 4; ++r) put(xn.rotor_speed_radps(r));
      put3(o.e_p);
      put(ref.yaw);
      put(static_cast<double>(o.status));
      if (estimator) {
        put3(estimator->force_world_N());
        put3(estimator->torque_body_Nm());
        put(mass->raw_mass_kg());
      }
      if (apf_mission) {
        if (plan.trajectory) {  // offline: the force field at the vehicle, for the plots
          last_force = planning::total_force(xn.p, sc.mission.goals[std::min(goal_index, sc.mission.goals.size() - 1)],
                                             sc.mission.offline.apf, plan.known);
        }
        put3(last_force.attractive);
        put3(last_force.repulsive);
        put3(last_force.total);
        put(std::isfinite(clearance) ? clearance : -1.0);
      }
      result.log.row(row.data(), i);
    }
    if (options.progress && progress_phase.first()) options.progress(static_cast<double>(k) / n_steps);
  }

  // ---- summary ----
  const RigidBodyState& xf = plant.state();
  s.steps = k;
  s.sim_time_s = k * dt;
  s.final_position_error_m = (xf.p - sc.mission.goals.back()).norm();
  s.rms_position_error_m = err_samples ? std::sqrt(err_sq_sum / err_samples) : 0.0;
  s.steady_state_position_error_m = tail_samples ? std::sqrt(tail_err_sq / tail_samples) : s.rms_position_error_m;
  s.saturated_fraction = control_cycles ? static_cast<double>(saturated_cycles) / control_cycles : 0.0;
  s.thrust_saturated_fraction = control_cycles ? static_cast<double>(thrust_saturated_cycles) / control_cycles : 0.0;
  s.torque_saturated_fraction = control_cycles ? static_cast<double>(torque_saturated_cycles) / control_cycles : 0.0;
  s.max_desired_jerk_mps3 = std::sqrt(max_jerk_sq);
  s.ground_touches = ground_touches;
  s.actuators = ideal ? "ideal" : "rotors";
  if (plan.dynamic) s.reference_guard_cycles = plan.dynamic->guard_cycles();
  if (sc.mission.kind == MissionKind::kApfOffline && envelope) s.retimed_duration_factor = plan.timing.duration_before_s > 0.0
      ? plan.timing.duration_after_s / plan.timing.duration_before_s : 1.0;
  s.control_step_us = timed_cycles ? 1e6 * control_time_s / timed_cycles : 0.0;
  s.max_attitude_error_rad = std::acos(std::clamp(min_attitude_cos, -1.0, 1.0));
  if (has_obstacles) s.min_clearance_m = std::isfinite(min_clearance) ? min_clearance : 0.0;
  if (mass && mass->has_estimate()) s.estimated_mass_kg = mass->mass_kg();
  else if (mass) s.estimated_mass_kg = mass->raw_mass_kg();
  if (apf_mission) {
    s.max_repulsive_force = plan.max_repulsive;
    s.path_length_m = plan.path_length;
    if (sc.mission.kind == MissionKind::kApfOffline && sc.mission.offline.escape)
      s.local_minima_escaped = plan.chart_minima_escaped;
  }
  s.max_desired_acceleration_mps2 = std::sqrt(max_ad_sq);
  s.max_position_error_m = std::sqrt(max_err_sq);
  if (plan.online) {
    s.occupied_voxels = static_cast<long long>(plan.map->occupied_voxels());
    s.local_minima_escaped = plan.escape->local_minima_escaped();
    s.lidar_scan_us = scans ? 1e6 * lidar_time_s / scans : 0.0;
    s.map_update_us = scans ? 1e6 * map_time_s / scans : 0.0;
    s.apf_query_us = apf_cycles ? 1e6 * apf_time_s / apf_cycles : 0.0;
    plan.map->occupied_voxel_centers(result.map_voxels);
  }
  if (!end_status.empty()) {
    s.status = end_status;
  } else {
    const bool all_goals = s.goals_reached == s.goals_total;
    const bool settled = s.final_position_error_m < sc.mission.goal_tolerance_m;
    s.status = all_goals && settled ? "success" : plan.planner_stuck ? "stuck" : "timeout";
  }
  {
    std::ostringstream why;
    why.precision(4);
    if (s.status == "success") {
      why << "all " << s.goals_total << " goals reached";
    } else if (s.status == "collision") {
      why << "collision at t = " << s.sim_time_s << " s";
    } else if (s.status == "diverged") {
      why << "the state left the finite range at t = " << s.sim_time_s << " s";
    } else if (s.status == "stuck") {
      why << "the APF planner stalled in a local minimum before goal " << s.goals_reached + 1;
      if (stuck_at_s >= 0.0) {
        why << " at t = " << stuck_at_s << " s";
        if (sc.mission.dynamic.hold_when_stuck)
          why << " and held the reference at (" << stuck_where.x() << ", " << stuck_where.y() << ", " << stuck_where.z()
              << ")";
        if (plan.escape && plan.escape->core().state() == planning::EscapeState::kGaveUp) why << "; the escape gave up";
        else if (plan.escape && !sc.mission.online.escape) why << "; the escape is disabled";
      } else if (sc.mission.kind == MissionKind::kApfOffline) {
        const Eigen::Vector3d& c = plan.chart_stuck_at;
        why << ": the chart came to rest at (" << c.x() << ", " << c.y() << ", " << c.z() << ") and the reference holds there"
            << (sc.mission.offline.escape ? "; the escape did not get it out" : "; the escape is disabled");
      }
    } else {
      why << "goal " << std::min(s.goals_reached + 1, s.goals_total) << " of " << s.goals_total
          << " not held within " << sc.mission.goal_tolerance_m << " m by the end (final error "
          << s.final_position_error_m << " m)";
    }
    if (s.saturated_fraction > 0.01) why << "; rotor limits hit in " << 100.0 * s.saturated_fraction << " % of control cycles";
    if (ground_touches > 0)
      why << "; touched the ground " << ground_touches << (ground_touches == 1 ? " time" : " times") << " after take-off (first at t = "
          << first_touch_s << " s)";
    for (const auto& f : sc.faults.rotors)
      why << "; rotor " << f.rotor + 1 << " at " << 100.0 * f.effectiveness << " % from " << f.start_s << " s";
    if (noisy) why << "; state noise on the controller's inputs";
    s.status_detail = why.str();
  }
  s.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  s.real_time_factor = s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0;
  if (options.progress) options.progress(1.0);
  return result;
}

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string opt(const std::optional<double>& v) { return v ? num(*v) : "null"; }
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string Summary::to_json() const {
  std::ostringstream j;
  j << "{\n";
  auto kv = [&](const char* k, const std::string& v, bool last = false) {
    j << "  \"" << k << "\": " << v << (last ? "\n" : ",\n");
  };
  kv("scenario", quoted(scenario));
  kv("status", quoted(status));
  kv("status_detail", quoted(status_detail));
  kv("goals_reached", std::to_string(goals_reached));
  kv("goals_total", std::to_string(goals_total));
  kv("collisions", std::to_string(collisions));
  kv("min_clearance_m", opt(min_clearance_m));
  kv("final_position_error_m", num(final_position_error_m));
  kv("rms_position_error_m", num(rms_position_error_m));
  kv("max_position_error_m", num(max_position_error_m));
  kv("steady_state_position_error_m", num(steady_state_position_error_m));
  kv("max_attitude_error_rad", num(max_attitude_error_rad));
  kv("max_thrust_N", num(max_thrust_N));
  kv("saturated_fraction", num(saturated_fraction));
  kv("sim_time_s", num(sim_time_s));
  kv("wall_time_s", num(wall_time_s));
  kv("real_time_factor", num(real_time_factor));
  kv("steps", std::to_string(steps));
  kv("estimated_mass_kg", opt(estimated_mass_kg));
  kv("true_mass_kg", num(true_mass_kg));
  kv("max_repulsive_force", opt(max_repulsive_force));
  kv("path_length_m", opt(path_length_m));
  kv("time_to_goal_s", opt(time_to_goal_s));
  kv("max_desired_acceleration_mps2", opt(max_desired_acceleration_mps2));
  kv("max_desired_jerk_mps3", num(max_desired_jerk_mps3));
  kv("thrust_saturated_fraction", num(thrust_saturated_fraction));
  kv("torque_saturated_fraction", num(torque_saturated_fraction));
  kv("ground_touches", std::to_string(ground_touches));
  kv("actuators", quoted(actuators));
  kv("retimed_duration_factor", opt(retimed_duration_factor));
  kv("reference_guard_cycles", reference_guard_cycles ? std::to_string(*reference_guard_cycles) : "null");
  kv("occupied_voxels", occupied_voxels ? std::to_string(*occupied_voxels) : "null");
  kv("local_minima_escaped", local_minima_escaped ? std::to_string(*local_minima_escaped) : "null");
  kv("lidar_scan_us", opt(lidar_scan_us));
  kv("map_update_us", opt(map_update_us));
  kv("apf_query_us", opt(apf_query_us));
  kv("control_step_us", num(control_step_us), true);
  j << "}\n";
  return j.str();
}

}  // namespace geoflight::sim
