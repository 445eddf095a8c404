// sim::run: the closed loop. It owns time (step k, t = k dt at the plant's fixed step) and the
// rates, and wires one step in one direction, each part in its own file:
//   mission set-up and reference    mission.hpp (mission_setup.cpp, mission_reference.cpp),
//                                   online_sensing.hpp (apf_online's lidar, altimeter, map)
//   fault injection                 fault_injection.hpp
//   controller and allocation       here (control_cycle), in the on-board scalar S
//                                   (controller.precision; the plant is double)
//   on-board estimators             onboard_estimation.hpp
//   flight monitor (exit status)    flight_monitor.hpp
//   statistics                      flight_statistics.hpp
//   log.csv                         flight_log.hpp
//   summary and summary.json        flight_summary.hpp, summary_json.cpp

#include "geoflight/runner/runner.hpp"

#include <chrono>
#include <stdexcept>
#include <optional>
#include <type_traits>

#include "fault_injection.hpp"
#include "flight_log.hpp"
#include "flight_monitor.hpp"
#include "flight_statistics.hpp"
#include "flight_summary.hpp"
#include "loop_rates.hpp"
#include "mission.hpp"
#include "onboard_estimation.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace geoflight::sim {
namespace {

using Clock = std::chrono::steady_clock;
using namespace detail;

world::ObstacleWorld build_world(const scenario::Scenario& sc) {
  world::ObstacleWorld world;
  for (const world::Obstacle& o : sc.obstacles) world.add(o);
  return world;
}

std::optional<model::FlightEnvelope> mission_envelope(const scenario::Scenario& sc) {
  if (!sc.mission.limits_enabled) return std::nullopt;
  return model::flight_envelope(sc.vehicle, sc.mission.limits);
}

/// The loop and its parts, built before the first step (everything that allocates). S is the
/// scalar of the on-board software (controller, allocation, estimators); with S = float each
/// control cycle reads a float copy of the measurement and the reference, and the plant gets
/// the float command back in double.
template <class S>
class ClosedLoop {
 public:
  ClosedLoop(const scenario::Scenario& sc, const RunOptions& options, RunResult& result);

  /// Flies to the end or to the first exit condition; how it ended.
  FlightEnd fly();
  Summary summarize(const FlightEnd& end) const {
    const std::optional<EstimatorReadout> est = estimation_ ? std::make_optional(estimation_->readout()) : std::nullopt;
    return detail::summarize(sc_, end, stats_, monitor_, mission_, est ? &*est : nullptr, envelope_.has_value());
  }
  /// apf_online: the map's occupied voxel centres at the end.
  void map_voxels(std::vector<Eigen::Vector3d>& out) const {
    if (mission_.sensing()) mission_.sensing()->map().occupied_voxel_centers(out);
  }

 private:
  ExitStatus step(long long k);
  void control_cycle(const state::RigidBodyState& x, const state::FlatReference& ref);
  const control::ControllerOutputT<S>& controller_update(const state::RigidBodyState& x_measured,
                                                         const state::FlatReference& ref);
  void log_row(double t_next, const state::FlatReference& ref);

  static constexpr bool kDouble = std::is_same_v<S, double>;
  /// v in double: itself for the double loop (no copy), else a cast.
  template <class T>
  static decltype(auto) in_double(const T& v) {
    if constexpr (kDouble) return (v);
    else return v.template cast<double>();
  }

  const scenario::Scenario& sc_;
  const RunOptions& options_;
  RunResult& result_;
  const double dt_;
  const long long n_steps_;
  const world::ObstacleWorld world_;
  const std::optional<model::FlightEnvelope> envelope_;
  Mission mission_;
  // The controller keeps its own command limits (from the rotors) with ideal actuators too: an
  // unbounded torque from the snap of a raw APF fit (filter off, every waypoint: 1e5 N m)
  // spins the body faster than any fixed-step integrator follows.
  control::GeometricControllerT<S> ctrl_;
  const model::AllocatorT<S> alloc_;
  QuadrotorSim plant_;
  const int inner_every_, outer_every_;
  std::optional<OnboardEstimation<S>> estimation_;
  FlightLog log_;
  FlightStatistics stats_;
  FlightMonitor monitor_;
  FaultInjection faults_;
  StepPhase planner_phase_, inner_phase_, outer_phase_, log_phase_, progress_phase_;
  Eigen::Vector3d a_prev_ = Eigen::Vector3d::Zero();  ///< the last step's reference acceleration
  model::AllocationResultT<S> cmd_;
  // The float loop's copies (unused by the double loop).
  state::RigidBodyStateT<S> x_onboard_;
  state::FlatReferenceT<S> ref_onboard_;
};

template <class S>
ClosedLoop<S>::ClosedLoop(const scenario::Scenario& sc, const RunOptions& options, RunResult& result)
    : sc_(sc),
      options_(options),
      result_(result),
      dt_(sc.sim.dt_s),
      n_steps_(std::llround((options.duration_s > 0.0 ? options.duration_s : sc.duration_s) / dt_)),
      world_(build_world(sc)),
      envelope_(mission_envelope(sc)),
      mission_(sc, world_, envelope_, dt_),
      ctrl_(sc.vehicle, sc.controller),
      alloc_(sc.vehicle),
      plant_(sc.plant, sc.sim),
      inner_every_(steps_per(sc.controller.inner_rate_hz, dt_)),
      outer_every_(steps_per(sc.controller.outer_rate_hz, dt_)),
      estimation_(sc.estimator.enabled ? std::make_optional<OnboardEstimation<S>>(sc, dt_ * inner_every_) : std::nullopt),
      log_(result.log, sc.estimator.enabled, sc.mission.kind != scenario::MissionKind::kWaypoints,
           sc.wind.enabled() || sc.aerodynamics.enabled(),
           static_cast<std::size_t>(n_steps_ / steps_per(sc.log_rate_hz, dt_) + 2), options.log_thread),
      stats_(n_steps_, dt_, mission_.dynamic() && !envelope_ ? mission_.planner_every() * dt_ : dt_),
      monitor_(sc, world_),
      faults_(sc),
      planner_phase_(mission_.planner_every()),
      inner_phase_(inner_every_),
      outer_phase_(outer_every_),
      log_phase_(steps_per(sc.log_rate_hz, dt_)),
      progress_phase_(std::max<long long>(1, n_steps_ / 100)),
      cmd_(alloc_.allocate(state::WrenchT<S>{S(0), Eigen::Matrix<S, 3, 1>::Zero()})) {
  plant_.reset(sc.start);
  // Checked by the scenario reader; a refusal here would be a loader bug, not bad input.
  if (const ParamError e = plant_.set_aerodynamics(sc.aerodynamics, sc.wind)) throw std::invalid_argument(describe(e));
}

template <class S>
FlightEnd ClosedLoop<S>::fly() {
  long long k = 0;
  ExitStatus status = ExitStatus::kFlying;
  for (; k < n_steps_; ++k) {
    status = step(k);
    if (status != ExitStatus::kFlying) {
      ++k;  // the step that ended the flight was taken
      break;
    }
    if (options_.progress && progress_phase_.first()) options_.progress(static_cast<double>(k) / n_steps_);
    planner_phase_.advance(), inner_phase_.advance(), outer_phase_.advance(), log_phase_.advance();
    progress_phase_.advance();
  }
  log_.finish();  // the whole log in result.log before the flight counts as flown
  FlightEnd end;
  end.steps = k;
  end.sim_time_s = k * dt_;
  end.duration_s = n_steps_ * dt_;
  end.final_position_m = plant_.state().p;
  end.status = status != ExitStatus::kFlying ? status : monitor_.at_end(end.final_position_m, mission_.planner_stuck);
  return end;
}

// One step k, t = k dt: sensing -> reference -> controller -> allocation -> plant ->
// estimators (for the next cycle) -> monitor -> log.
template <class S>
ExitStatus ClosedLoop<S>::step(long long k) {
  const double t = k * dt_;
  faults_.rotors.apply(t, plant_);
  const state::RigidBodyState& truth = plant_.state();
  const state::RigidBodyState& x = faults_.state_noise.measure(truth);  // what the sensors tell the controller

  // 1. Reference, and the online mission's scans (cast from the true pose).
  // A local, constructed where the mission returns it: assigned to a member, it was copied
  // with packet loads across the stores that had just written it (store-forwarding stalls).
  const state::FlatReference ref = mission_.reference(t, planner_phase_, x.p);
  stats_.add_reference(k, ref, a_prev_);
  a_prev_ = ref.a;
  if (OnlineSensing* sensing = mission_.sensing()) sensing->sense(t, truth, faults_.lidar, result_);

  // 2. Controller and allocation at their rates.
  if (inner_phase_.first()) control_cycle(x, ref);

  // 3. Plant.
  const Eigen::Vector3d p_before = truth.p;
  if (sc_.ideal_actuators) plant_.step_wrench(in_double(cmd_.achieved), sc_.disturbances);
  else plant_.step(in_double(cmd_.speed_radps), sc_.disturbances);
  const state::RigidBodyState& xn = plant_.state();
  monitor_.track_ground_contact(plant_.in_ground_contact(), xn.p, t + dt_);

  // 4. Estimators on the new measurement, with the wrench the rotors actually gave.
  if (estimation_ && plant_.in_ground_contact()) {
    estimation_->on_ground(xn, ctrl_);
  } else if (estimation_ && inner_phase_.last()) {
    estimation::WrenchEstimatorInput in;
    faults_.state_noise.estimator_input(xn, in);
    estimation_->update(in, sc_.ideal_actuators ? cmd_.achieved : alloc_.wrench_from_speeds(xn.rotor_speed_radps.template cast<S>()),
                        ctrl_);
  }

  // 5. Monitor: the exit conditions, goals, tracking.
  const ExitStatus status = monitor_.in_flight(xn);
  if (status != ExitStatus::kFlying) return status;
  if (monitor_.track_goal(xn.p, t + dt_)) mission_.set_goal(monitor_.current_goal());
  stats_.add_tracking((p_before - ref.p).squaredNorm(), in_double(ctrl_.output().R_d), xn.R);

  // 6. Log, then the end of the mission (after the log, so that a flight that stops early
  // logs what the whole-duration flight logs up to there).
  if (log_phase_.last()) log_row(t + dt_, ref);
  const bool estimation_settled = !estimation_ || estimation_->settled();
  return monitor_.mission_over(xn.p, t + dt_, estimation_settled) ? ExitStatus::kSuccess : ExitStatus::kFlying;
}

template <class S>
void ClosedLoop<S>::control_cycle(const state::RigidBodyState& x_measured, const state::FlatReference& ref) {
  // The clock is read on one cycle in 16: enough for the mean, cheap for the loop.
  const bool timed = (stats_.control_cycles() & 15) == 0;
  const auto c0 = timed ? Clock::now() : Clock::time_point{};
  const control::ControllerOutputT<S>& out = controller_update(x_measured, ref);
  if (sc_.ideal_actuators) {
    cmd_.achieved = out.wrench;
  } else {
    alloc_.allocate(out.wrench, cmd_);
    ctrl_.set_achieved_thrust(cmd_.achieved.u_T_N);  // e_p'' with the thrust the rotors give
  }
  if (timed) stats_.add_control_time(std::chrono::duration<double>(Clock::now() - c0).count());
  stats_.add_control_cycle(static_cast<double>(out.wrench.u_T_N), cmd_);
}

template <class S>
const control::ControllerOutputT<S>& ClosedLoop<S>::controller_update(const state::RigidBodyState& x_measured,
                                                                      const state::FlatReference& ref) {
  const bool outer = outer_phase_.first();
  if constexpr (kDouble) {
    return outer ? ctrl_.update(x_measured, ref) : ctrl_.update_inner(x_measured);
  } else {
    x_onboard_ = x_measured.template cast<S>();
    if (!outer) return ctrl_.update_inner(x_onboard_);
    ref_onboard_ = ref.template cast<S>();
    return ctrl_.update(x_onboard_, ref_onboard_);
  }
}

template <class S>
void ClosedLoop<S>::log_row(double t_next, const state::FlatReference& ref) {
  const state::RigidBodyState& x = plant_.state();
  LogSample& s = log_.next();
  s.t_s = t_next;
  s.x = x;
  s.ref = ref;
  if constexpr (kDouble) s.out = ctrl_.output();
  else s.out = ctrl_.output().template cast<double>();
  if (estimation_) s.estimator = estimation_->readout();
  if (sc_.mission.kind != scenario::MissionKind::kWaypoints) {
    s.force = mission_.force_at(x.p, monitor_.current_goal());
    const double clearance_m = monitor_.clearance_m(x.p);
    s.clearance_m = std::isfinite(clearance_m) ? clearance_m : -1.0;
  }
  if (plant_.aerodynamics_enabled()) s.aero = plant_.aerodynamics();
  log_.commit();
}

template <class S>
void fly(const scenario::Scenario& sc, const RunOptions& options, RunResult& result) {
  ClosedLoop<S> loop(sc, options, result);
  const FlightEnd end = loop.fly();
  result.summary = loop.summarize(end);
  loop.map_voxels(result.map_voxels);
}

}  // namespace

RunResult run(const scenario::Scenario& sc, const RunOptions& options) {
  const auto wall_start = Clock::now();
  RunResult result;
  if (sc.onboard_precision == scenario::Scenario::Precision::kFloat) fly<float>(sc, options, result);
  else fly<double>(sc, options, result);
  Summary& s = result.summary;
  s.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  s.real_time_factor = s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0;
  result.scene = scene_json(sc);  // after the clock: not part of the flight's wall time
  if (options.progress) options.progress(1.0);
  return result;
}

}  // namespace geoflight::sim
