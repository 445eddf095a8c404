#pragma once
// The flight monitor: how a flight ends, one small check per way (the way RotorPy's
// simulate.py keeps its exit conditions). In the loop, after each plant step: diverged
// (a non-finite state or |p| > 1e5 m) and collision (clearance <= 0 against the true world)
// stop the run; goals are counted as they are reached and ground touches as they happen. At
// the end: success (every goal reached and the final error within the tolerance), stuck (a
// planner stalled in a local minimum), else timeout. A flight whose mission is over (every
// goal reached, the scripted events past, the last goal held for mission.settle_s) ends
// there, a success, unless mission.stop_when_done is off.

#include <algorithm>
#include <cmath>
#include <vector>

#include "geoflight/math/finite.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace geoflight::sim::detail {

enum class ExitStatus { kFlying, kSuccess, kCollision, kDiverged, kStuck, kTimeout };

/// summary.json's `status`: "success", "collision", "diverged", "stuck", "timeout" ("flying"
/// while the flight goes on).
const char* status_text(ExitStatus status) noexcept;

class FlightMonitor {
 public:
  /// `world` (the true obstacles) must outlive the monitor.
  FlightMonitor(const scenario::Scenario& sc, const world::ObstacleWorld& world);

  /// The checks that end a flight early, on the state x after a step; kFlying if none did.
  ExitStatus in_flight(const state::RigidBodyState& x) noexcept {
    if (diverged(x)) return ExitStatus::kDiverged;
    if (collided(x)) return ExitStatus::kCollision;
    return ExitStatus::kFlying;
  }
  /// The status of a flight that ran to its end with final position p.
  ExitStatus at_end(const Eigen::Vector3d& p, bool planner_stuck) const noexcept;

  /// Counts the current goal reached when p is within the tolerance at time t; true if it
  /// was, and there is a next goal (current_goal()).
  bool track_goal(const Eigen::Vector3d& p, double t_s) noexcept {
    if (goal_index_ >= goals_.size() || (p - goals_[goal_index_]).squaredNorm() >= goal_tolerance_sq_) return false;
    ++goal_index_;
    if (goal_index_ == goals_.size()) time_to_goal_s_ = t_s;
    return goal_index_ < goals_.size();
  }
  /// True when the mission is over at time t with the vehicle at p: every goal reached, t at
  /// or after the last scripted event, the on-board estimation settled (`estimation_settled`:
  /// its mass estimate has converged, or there is no estimator), and p held within the
  /// tolerance of the last goal for settle_s since (the hold restarts whenever one fails).
  bool mission_over(const Eigen::Vector3d& p, double t_s, bool estimation_settled) noexcept {
    if (!stop_when_done_ || !estimation_settled || goal_index_ < goals_.size() || t_s < hold_from_s_ ||
        (p - goals_.back()).squaredNorm() >= goal_tolerance_sq_) {
      held_since_s_ = -1.0;
      return false;
    }
    if (held_since_s_ < 0.0) held_since_s_ = t_s;
    if (t_s - held_since_s_ < settle_s_ - 1e-9) return false;  // 1e-9: t is a multiple of dt
    mission_done_s_ = t_s;
    return true;
  }
  /// When mission_over() first held (< 0: never).
  double mission_done_s() const noexcept { return mission_done_s_; }

  /// Counts a touch-down at time t after lift-off that is not a landing at the current goal.
  void track_ground_contact(bool in_contact, const Eigen::Vector3d& p, double t_s) noexcept {
    if (in_contact && airborne_ && !was_in_contact_) touched_down(p, t_s);
    if (!in_contact) airborne_ = true;
    was_in_contact_ = in_contact;
  }

  /// The goal being flown to (the last one once all are reached).
  const Eigen::Vector3d& current_goal() const noexcept { return goals_[std::min(goal_index_, goals_.size() - 1)]; }
  int goals_reached() const noexcept { return static_cast<int>(goal_index_); }
  double time_to_goal_s() const noexcept { return time_to_goal_s_; }  ///< < 0: never
  /// Signed clearance of the vehicle's sphere at p, the position in_flight() last checked
  /// (+inf without obstacles). Exact: measured now if in_flight() could skip it.
  double clearance_m(const Eigen::Vector3d& p) noexcept {
    if (!clearance_fresh_) measure(p);
    return clearance_m_;
  }
  double min_clearance_m() const noexcept { return min_clearance_m_; }  ///< +inf until checked
  bool has_obstacles() const noexcept { return world_.size() > 0; }
  int ground_touches() const noexcept { return ground_touches_; }
  double first_touch_s() const noexcept { return first_touch_s_; }  ///< < 0: none

 private:
  static bool diverged(const state::RigidBodyState& x) noexcept {
    return !math::all_finite(x.p, x.v, x.R, x.omega, x.rotor_speed_radps) || x.p.squaredNorm() > 1e10;
  }
  bool collided(const state::RigidBodyState& x) noexcept {
    if (!has_obstacles()) return false;
    // The clearance is 1-Lipschitz in the position (the world does not move): since the last
    // measurement it can have fallen by at most the distance flown. While that bound stays
    // above the least clearance so far (> 0, or the flight had ended), this state is neither
    // a collision nor a new minimum, and the distance query is skipped. min_clearance_m()
    // and every collision are what a query every step gives.
    if (std::isfinite(min_clearance_m_) &&
        clearance_m_ - (x.p - measured_p_).norm() > min_clearance_m_ + kLipschitzSlack_m) {
      clearance_fresh_ = false;
      return false;
    }
    measure(x.p);
    return clearance_m_ <= 0.0;  // signed: a centre inside an obstacle is already negative
  }
  void measure(const Eigen::Vector3d& p) noexcept {
    clearance_m_ = world_.min_distance(p, vehicle_radius_m_);
    measured_p_ = p;
    clearance_fresh_ = true;
    min_clearance_m_ = std::min(min_clearance_m_, clearance_m_);
  }
  // Covers the distance query's rounding (its results are exact to ~1e-12 m).
  static constexpr double kLipschitzSlack_m = 1e-9;
  void touched_down(const Eigen::Vector3d& p, double t_s) noexcept;

  const world::ObstacleWorld& world_;
  const std::vector<Eigen::Vector3d>& goals_;
  double goal_tolerance_m_, goal_tolerance_sq_, vehicle_radius_m_;
  std::size_t goal_index_ = 0;
  double time_to_goal_s_ = -1.0;
  bool stop_when_done_;
  double settle_s_, hold_from_s_;  ///< hold_from_s_: the last scripted event (s)
  double held_since_s_ = -1.0, mission_done_s_ = -1.0;
  double clearance_m_ = INFINITY, min_clearance_m_ = INFINITY;  ///< clearance_m_: at measured_p_
  Eigen::Vector3d measured_p_ = Eigen::Vector3d::Zero();
  bool clearance_fresh_ = true;
  bool airborne_ = false, was_in_contact_ = false;
  int ground_touches_ = 0;
  double first_touch_s_ = -1.0;
};

}  // namespace geoflight::sim::detail
