#pragma once
// APF planners (paper, section VI-A), geometry-agnostic: obstacles are seen through a source,
// any callable `void(const Eigen::Vector3d& q, RepulsionAccumulator& acc)` that calls
// acc.add(ObstacleInfluence) for every obstacle (or surface point) within its eta_0. The FCL
// ObstacleWorld, an OctoMap map or a list of surface points can all be sources.
//
//  * OfflineApfPlanner: the paper's chart, q <- q + F T_s with T_s = 0.01 s, F filtered by
//    eq. (30), iterated into timed waypoints (t_k, q_k) until the goal is reached.
//  * DynamicApf: the end of VI-A; F is the desired velocity v_d, p_d is integrated and a_d
//    differenced, one stateful step per planner cycle.
//
// Guards the paper does not have (the authors had none, REFERENCE.md section 2): a goal
// tolerance, a speed limit on |F| used as a velocity, a bound on iterations and time, and
// local-minimum detection.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/force_filter.hpp"

namespace geoflight::planning {

enum class ApfStatus { running, reached, stuck, max_iterations, max_time };

inline const char* to_string(ApfStatus s) noexcept {
  switch (s) {
    case ApfStatus::running: return "running";
    case ApfStatus::reached: return "reached";
    case ApfStatus::stuck: return "stuck";
    case ApfStatus::max_iterations: return "max_iterations";
    case ApfStatus::max_time: return "max_time";
  }
  return "unknown";
}

/// Local-minimum detection. It fires, away from the goal only, when the raw APF force stays
/// below min_force for force_hold_s (an equilibrium of eq. 22), or when the best distance to
/// the goal has improved by less than min_progress_m over window_s (an orbit or oscillation).
struct StuckParams {
  double min_force = 1e-3;         ///< |F_total| treated as zero, m/s
  double force_hold_s = 0.5;
  double window_s = 10.0;
  double min_progress_m = 0.05;
  double active_beyond_m = 1.0;    ///< only judged while |q - q_goal| exceeds this

  void validate() const {
    if (!(min_force >= 0.0) || !(force_hold_s >= 0.0) || !(window_s > 0.0) || !(min_progress_m >= 0.0) ||
        !(active_beyond_m >= 0.0))
      throw std::invalid_argument("StuckParams: thresholds must be >= 0 and window_s > 0");
  }
};

/// The stuck test of StuckParams as a small state machine; no memory beyond a few scalars.
class StuckMonitor {
 public:
  explicit StuckMonitor(const StuckParams& p = StuckParams{}) noexcept : p_(p) {}

  void reset(double t_s, double distance_m) noexcept {
    window_start_s_ = t_s;
    window_best_m_ = distance_m;
    best_m_ = distance_m;
    low_force_since_s_ = -1.0;
  }

  /// Returns true when stuck. distance_m = |q - q_goal|, force = |F_total| (unfiltered).
  bool update(double t_s, double distance_m, double force) noexcept {
    best_m_ = std::min(best_m_, distance_m);
    if (distance_m <= p_.active_beyond_m) {
      reset(t_s, distance_m);
      return false;
    }
    if (force < p_.min_force) {
      if (low_force_since_s_ < 0.0) low_force_since_s_ = t_s;
      if (t_s - low_force_since_s_ >= p_.force_hold_s) return true;
    } else {
      low_force_since_s_ = -1.0;
    }
    if (t_s - window_start_s_ >= p_.window_s) {
      if (window_best_m_ - best_m_ < p_.min_progress_m) return true;
      window_start_s_ = t_s;
      window_best_m_ = best_m_;
    }
    return false;
  }

 private:
  StuckParams p_;
  double window_start_s_ = 0.0;
  double window_best_m_ = 0.0;
  double best_m_ = 0.0;
  double low_force_since_s_ = -1.0;
};

// ---- offline planner ---------------------------------------------------------------------

struct OfflinePlannerParams {
  ApfParams apf{};
  double dt_s = 0.01;                 ///< T_s
  AlphaSchedule alpha = AlphaSchedule::authors_waypoint();
  double goal_tolerance_m = 0.05;
  double max_speed_mps = std::numeric_limits<double>::infinity();  ///< limit on |F_f| as a velocity
  std::size_t max_iterations = 200000;
  double max_time_s = 1000.0;
  StuckParams stuck{};

  void validate() const {
    apf.validate();
    alpha.validate();
    stuck.validate();
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("OfflinePlannerParams: dt_s must be finite and > 0");
    if (!(goal_tolerance_m > 0.0)) throw std::invalid_argument("OfflinePlannerParams: goal_tolerance_m must be > 0");
    if (!(max_speed_mps > 0.0)) throw std::invalid_argument("OfflinePlannerParams: max_speed_mps must be > 0");
    if (max_iterations == 0 || !(max_time_s > 0.0))
      throw std::invalid_argument("OfflinePlannerParams: max_iterations and max_time_s must be > 0");
  }
};

struct Waypoint {
  double t_s = 0.0;
  Eigen::Vector3d q_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();  ///< the filtered, limited force that led here
};

struct OfflinePlan {
  ApfStatus status = ApfStatus::running;
  std::vector<Waypoint> waypoints;  ///< (t_k, q_k), period T_s, starting with (0, start)
  std::size_t iterations = 0;
  double path_length_m = 0.0;
  double max_repulsive_force = 0.0;  ///< max over the path of |sum_i f_r_i|
  double min_eta_m = std::numeric_limits<double>::infinity();  ///< smallest clearance seen
  bool entered_obstacle = false;     ///< some waypoint had eta <= 0 or was inside
  double final_distance_m = 0.0;     ///< |q_end - q_goal|
};

class OfflineApfPlanner {
 public:
  explicit OfflineApfPlanner(const OfflinePlannerParams& p) : p_(p) { p_.validate(); }

  const OfflinePlannerParams& params() const noexcept { return p_; }

  /// Runs the chart of VI-A from start to goal. Allocates the waypoint list (it is offline).
  template <class Source>
  OfflinePlan plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, Source&& source) const {
    OfflinePlan out;
    ForceFilter filter(p_.alpha);
    StuckMonitor stuck(p_.stuck);
    Eigen::Vector3d q = start;
    double t = 0.0;
    out.waypoints.push_back({0.0, q, Eigen::Vector3d::Zero()});
    stuck.reset(0.0, (goal - q).norm());
    if ((goal - q).norm() < p_.goal_tolerance_m) {
      out.status = ApfStatus::reached;
      return out;
    }
    for (std::size_t k = 0; k < p_.max_iterations; ++k) {
      const ApfForce F = total_force(q, goal, p_.apf, source);
      out.max_repulsive_force = std::max(out.max_repulsive_force, F.repulsive.norm());
      Eigen::Vector3d v = filter.update(F.total, t);  // eq. (30)
      const double speed = v.norm();
      if (speed > p_.max_speed_mps) v *= p_.max_speed_mps / speed;
      q += v * p_.dt_s;  // q <- q + F T_s
      t = static_cast<double>(k + 1) * p_.dt_s;  // no accumulated rounding in the time stamps
      out.path_length_m += v.norm() * p_.dt_s;
      out.waypoints.push_back({t, q, v});
      out.iterations = k + 1;
      const double dist = (goal - q).norm();
      if (dist < p_.goal_tolerance_m) {
        out.status = ApfStatus::reached;
        break;
      }
      if (stuck.update(t, dist, F.total.norm())) {
        out.status = ApfStatus::stuck;
        break;
      }
      if (t >= p_.max_time_s) {
        out.status = ApfStatus::max_time;
        break;
      }
    }
    if (out.status == ApfStatus::running) out.status = ApfStatus::max_iterations;
    // Clearance of the waypoints themselves (the force above was taken before each move).
    for (const Waypoint& w : out.waypoints) {
      RepulsionAccumulator acc(w.q_m, p_.apf.eta_min_m);
      source(w.q_m, acc);
      out.min_eta_m = std::min(out.min_eta_m, acc.min_eta_m());
      if (acc.inside() || acc.min_eta_m() <= 0.0) out.entered_obstacle = true;
    }
    out.final_distance_m = (goal - q).norm();
    return out;
  }

 private:
  OfflinePlannerParams p_;
};

// ---- dynamic APF -------------------------------------------------------------------------

struct DynamicApfParams {
  ApfParams apf{};
  AlphaSchedule alpha = AlphaSchedule::off();
  double goal_tolerance_m = 0.05;
  double max_speed_mps = std::numeric_limits<double>::infinity();
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();
  double max_time_s = std::numeric_limits<double>::infinity();
  StuckParams stuck{};

  void validate() const {
    apf.validate();
    alpha.validate();
    stuck.validate();
    if (!(goal_tolerance_m > 0.0)) throw std::invalid_argument("DynamicApfParams: goal_tolerance_m must be > 0");
    if (!(max_speed_mps > 0.0)) throw std::invalid_argument("DynamicApfParams: max_speed_mps must be > 0");
    if (max_iterations == 0 || !(max_time_s > 0.0))
      throw std::invalid_argument("DynamicApfParams: max_iterations and max_time_s must be > 0");
  }
};

/// The planner's reference for the position controller.
struct DesiredState {
  Eigen::Vector3d p_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_d = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;          ///< phi_k
  double yaw_rate_radps = 0.0;   ///< omega_phi
  double yaw_accel_radps2 = 0.0; ///< a_phi
  ApfStatus status = ApfStatus::running;
  ApfForce force{};              ///< the unfiltered eq. (22) terms of this step
  double t_s = 0.0;
};

class DynamicApf {
 public:
  explicit DynamicApf(const DynamicApfParams& p) : p_(p), filter_(p.alpha), stuck_(p.stuck) { p_.validate(); }

  /// Starts at rest at p0 (v = 0, so the first a_d is v_1 / T_s: use the filter to soften it).
  void reset(const Eigen::Vector3d& p0, const Eigen::Vector3d& goal, double yaw0_rad = 0.0) noexcept {
    goal_ = goal;
    out_ = DesiredState{};
    out_.p_d = p0;
    out_.yaw_rad = yaw0_rad;
    filter_.reset();
    stuck_.reset(0.0, (goal - p0).norm());
    iterations_ = 0;
  }

  /// A new goal (a goal sequence) keeps the motion state; it restarts the stuck window only.
  void set_goal(const Eigen::Vector3d& goal) noexcept {
    goal_ = goal;
    out_.status = ApfStatus::running;
    stuck_.reset(out_.t_s, (goal - out_.p_d).norm());
  }

  const Eigen::Vector3d& goal() const noexcept { return goal_; }
  const DesiredState& state() const noexcept { return out_; }

  /// One planner cycle: F(q) from eq. (22) at q (the measured or the planned position, the
  /// caller's choice), then v_d = F (filtered, speed-limited), x_k = x_{k-1} + v T_s,
  /// a = (v - v_{k-1}) / T_s, phi_k = phi_{k-1} + omega_phi T_s and a_phi by differencing.
  /// The status is reported, never acted on: stopping the reference would itself be a
  /// velocity step. `stuck` stays set until reset() or set_goal(). A non-positive dt leaves
  /// the state unchanged. `source` must not throw.
  template <class Source>
  const DesiredState& step(const Eigen::Vector3d& q, double dt_s, Source&& source,
                           double yaw_rate_radps = 0.0) noexcept {
    if (!(dt_s > 0.0)) return out_;
    const Eigen::Vector3d v_prev = out_.v_d;
    const double w_prev = out_.yaw_rate_radps;
    out_.force = total_force(q, goal_, p_.apf, source);
    Eigen::Vector3d v = filter_.update(out_.force.total, out_.t_s);  // eq. (30)
    const double speed = v.norm();
    if (speed > p_.max_speed_mps) v *= p_.max_speed_mps / speed;
    out_.p_d += v * dt_s;
    out_.v_d = v;
    out_.a_d = (v - v_prev) / dt_s;
    out_.yaw_rate_radps = yaw_rate_radps;
    out_.yaw_rad += yaw_rate_radps * dt_s;
    out_.yaw_accel_radps2 = (yaw_rate_radps - w_prev) / dt_s;
    out_.t_s += dt_s;
    ++iterations_;

    const double dist = (goal_ - q).norm();
    const bool stuck_now = stuck_.update(out_.t_s, dist, out_.force.total.norm());
    if (dist < p_.goal_tolerance_m) {
      out_.status = ApfStatus::reached;
    } else if (out_.status == ApfStatus::stuck || stuck_now) {
      out_.status = ApfStatus::stuck;
    } else if (iterations_ >= p_.max_iterations) {
      out_.status = ApfStatus::max_iterations;
    } else if (out_.t_s >= p_.max_time_s) {
      out_.status = ApfStatus::max_time;
    } else {
      out_.status = ApfStatus::running;
    }
    return out_;
  }

 private:
  DynamicApfParams p_;
  ForceFilter filter_;
  StuckMonitor stuck_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  DesiredState out_{};
  std::size_t iterations_ = 0;
};

}  // namespace geoflight::planning
