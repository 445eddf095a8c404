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
#include <optional>
#include <utility>
#include <vector>

#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/force_filter.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::planning {

// ---- where a planned point may not go (shared by both planners) ---------------------------

namespace detail {

/// Removes the part of the step v that heads into the obstacles (against the repulsion).
/// True when it acted.
template <class S>
bool remove_inward(Eigen::Matrix<S, 3, 1>& v, const Eigen::Matrix<S, 3, 1>& repulsion) noexcept {
  const S n = repulsion.norm();
  if (!(n > S(0)) || !std::isfinite(n)) return false;
  const S inward = -v.dot(repulsion) / n;
  if (!(inward > S(0))) return false;
  v += (inward / n) * repulsion;
  return true;
}

/// The ground as an obstacle: once a point has climbed above ground_clearance_m (`armed`), it is
/// kept there (NED: z <= -ground_clearance_m) unless the goal itself is lower (a landing).
/// Infinite clearance: no ground. True when it acted.
template <class S>
bool keep_above_ground(Eigen::Matrix<S, 3, 1>& p, const Eigen::Matrix<S, 3, 1>& goal, S ground_clearance_m,
                       bool& armed) noexcept {
  if (!std::isfinite(ground_clearance_m)) return false;
  const S floor_z = -ground_clearance_m;
  if (p.z() <= floor_z) armed = true;
  if (!armed || goal.z() > floor_z || !(p.z() > floor_z)) return false;
  p.z() = floor_z;
  return true;
}

}  // namespace detail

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
  /// As DynamicApfParams: no step toward an obstacle once the clearance is below this (m),
  /// and no waypoint below the ground's clearance once the path has climbed above it.
  double reference_clearance_m = -std::numeric_limits<double>::infinity();
  double ground_clearance_m = std::numeric_limits<double>::infinity();
  /// The local-minimum escape of local_minimum.hpp, run on the chart (off: the paper's chart,
  /// which stops where the forces cancel). While it is on, its detector replaces `stuck`, and
  /// the chart ends stuck only when the escape gives up.
  bool escape = false;
  LocalMinimumParams escape_params{};

  /// The first error of apf, alpha, stuck, escape_params (their own `where`), then of the
  /// planner's own fields.
  ParamError check() const noexcept {
    if (const ParamError e = apf.check()) return e;
    if (const ParamError e = alpha.check()) return e;
    if (const ParamError e = stuck.check()) return e;
    if (const ParamError e = escape_params.check()) return e;
    auto fail = [](const char* field, const char* message) { return ParamError{"OfflinePlannerParams", field, message}; };
    if (std::isnan(reference_clearance_m)) return fail("reference_clearance_m", "is NaN");
    if (!(ground_clearance_m >= 0.0)) return fail("ground_clearance_m", "must be >= 0");
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return fail("dt_s", "must be finite and > 0");
    if (!(goal_tolerance_m > 0.0)) return fail("goal_tolerance_m", "must be > 0");
    if (!(max_speed_mps > 0.0)) return fail("max_speed_mps", "must be > 0");
    if (max_iterations == 0) return fail("max_iterations", "must be > 0");
    if (!(max_time_s > 0.0)) return fail("max_time_s", "must be > 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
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
  int local_minima_detected = 0;     ///< with the escape on
  int local_minima_escaped = 0;
};

class OfflineApfPlanner {
 public:
  static ParamError check(const OfflinePlannerParams& p) noexcept { return p.check(); }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<OfflineApfPlanner> create(const OfflinePlannerParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return OfflineApfPlanner(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit OfflineApfPlanner(const OfflinePlannerParams& p) : OfflineApfPlanner(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p).
  OfflineApfPlanner(Unchecked, const OfflinePlannerParams& p) noexcept : p_(p) {}

  const OfflinePlannerParams& params() const noexcept { return p_; }

  /// Runs the chart of VI-A from start to goal. Allocates the waypoint list (it is offline).
  template <class Source>
  OfflinePlan plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, Source&& source) const {
    OfflinePlan out;
    ForceFilter filter(unchecked, p_.alpha);  // p_ passed check()
    StuckMonitor stuck(p_.stuck);
    Eigen::Vector3d q = start;
    double t = 0.0;
    bool floor_armed = false;
    long settled_for = 0;  // consecutive steps slower than 0.1 mm/s
    out.waypoints.push_back({0.0, q, Eigen::Vector3d::Zero()});
    stuck.reset(0.0, (goal - q).norm());
    if ((goal - q).norm() < p_.goal_tolerance_m) {
      out.status = ApfStatus::reached;
      return out;
    }
    LocalMinimumEscapeCore escape(unchecked, p_.escape_params);
    for (std::size_t k = 0; k < p_.max_iterations; ++k) {
      ApfForce F = total_force(q, goal, p_.apf, source);
      out.max_repulsive_force = std::max(out.max_repulsive_force, F.repulsive.norm());
      if (p_.escape) {
        if (!step_escape(escape, t, q, goal, F, source)) {
          out.status = ApfStatus::stuck;
          break;
        }
        if (escape.started_this_cycle()) ++out.local_minima_detected;
      }
      Eigen::Vector3d v = filter.update(F.total, t);  // eq. (30)
      const double speed = v.norm();
      if (speed > p_.max_speed_mps) v *= p_.max_speed_mps / speed;
      if (F.min_eta_m < p_.reference_clearance_m) detail::remove_inward(v, F.repulsive);  // no step further in
      q += v * p_.dt_s;  // q <- q + F T_s
      detail::keep_above_ground(q, goal, p_.ground_clearance_m, floor_armed);
      t = static_cast<double>(k + 1) * p_.dt_s;  // no accumulated rounding in the time stamps
      out.path_length_m += v.norm() * p_.dt_s;
      out.waypoints.push_back({t, q, v});
      out.iterations = k + 1;
      const double dist = (goal - q).norm();
      if (dist < p_.goal_tolerance_m) {
        out.status = ApfStatus::reached;
        break;
      }
      if (!p_.escape && stuck.update(t, dist, F.total.norm())) {
        out.status = ApfStatus::stuck;
        break;
      }
      // Near the goal the monitor is off; an equilibrium there (a goal inside some obstacle's
      // eta_0, where the repulsion balances the attraction short of it) is settled, not planned
      // on until max_time: the chart stops and reports how far from the goal it came to rest.
      settled_for = v.norm() < 1e-4 ? settled_for + 1 : 0;
      if (dist <= p_.stuck.active_beyond_m && settled_for * p_.dt_s >= p_.stuck.force_hold_s) {
        // The goal is the user's, the equilibrium the field's: join them by a straight segment
        // when it keeps the clearance (sampled every 2 cm), flown at half the attraction's speed.
        out.status = segment_clear(q, goal, source) ? ApfStatus::reached : ApfStatus::stuck;
        if (out.status == ApfStatus::reached) {
          const double speed = 0.5 * std::min(p_.max_speed_mps, p_.apf.attractive.k_a * p_.apf.attractive.switch_distance_m);
          t += std::max(p_.dt_s, dist / speed);
          out.path_length_m += dist;
          q = goal;
          out.waypoints.push_back({t, q, Eigen::Vector3d::Zero()});
        }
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
    out.local_minima_escaped = escape.local_minima_escaped();
    return out;
  }

 private:
  /// Every point of the segment a -> b (every 2 cm) is outside the obstacles and, when the
  /// clearance guard is on, at least reference_clearance_m from them.
  template <class Source>
  bool segment_clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Source&& source) const {
    const double floor = std::isfinite(p_.reference_clearance_m) ? p_.reference_clearance_m : 0.0;
    const int n = 1 + static_cast<int>(std::ceil((b - a).norm() / 0.02));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d x = a + (b - a) * (static_cast<double>(i) / n);
      RepulsionAccumulator acc(x, p_.apf.eta_min_m);
      source(x, acc);
      if (acc.inside() || acc.min_eta_m() < floor) return false;
    }
    return true;
  }

  /// The escape's cycle at q: detection on the raw eq. (22) terms, the circulation side from
  /// lateral probes at detection, then the vortex added to F.total. False once it gave up.
  template <class Source>
  bool step_escape(LocalMinimumEscapeCore& escape, double t, const Eigen::Vector3d& q, const Eigen::Vector3d& goal,
                   ApfForce& F, Source&& source) const {
    escape.update_probing(t, q, goal, F.attractive, F.repulsive, source, p_.apf.eta_min_m);
    if (escape.state() == EscapeState::kGaveUp) return false;
    F.total += escape.vortex(F.attractive, F.repulsive, F.min_eta_m, p_.apf.repulsive.eta0_m);
    return true;
  }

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
  /// Bounds on a_d, j_d, s_d (all infinite: v_d is the force itself and a_d its difference,
  /// the paper's planner).
  ReferenceShaperParams shaper{};
  /// Where the reference may not go (beyond the paper). The reference is stopped from moving
  /// further toward an obstacle once its clearance (eta at q) is below this, m.
  double reference_clearance_m = -std::numeric_limits<double>::infinity();
  /// The ground z = 0 as an obstacle: once the reference has climbed above this height it is
  /// kept there (NED: z <= -ground_clearance_m), unless the goal itself is lower (a landing).
  /// Infinite: no ground.
  double ground_clearance_m = std::numeric_limits<double>::infinity();
  /// Largest lead of the reference over the vehicle (|p_d - p|, m) before the command stops
  /// pulling it further away; faded in from half of it. Infinite: no bound.
  double max_lead_m = std::numeric_limits<double>::infinity();
  /// When stuck, the command is zero: the reference brakes (within the shaper's bounds) and
  /// holds instead of drifting on.
  bool hold_when_stuck = false;

  /// The first error of apf, alpha, stuck, shaper when enabled (their own `where`), then of
  /// the planner's own fields.
  ParamError check() const noexcept {
    if (const ParamError e = apf.check()) return e;
    if (const ParamError e = alpha.check()) return e;
    if (const ParamError e = stuck.check()) return e;
    if (shaper.enabled()) {
      if (const ParamError e = shaper.check()) return e;
    }
    auto fail = [](const char* field, const char* message) { return ParamError{"DynamicApfParams", field, message}; };
    if (!(goal_tolerance_m > 0.0)) return fail("goal_tolerance_m", "must be > 0");
    if (!(max_speed_mps > 0.0)) return fail("max_speed_mps", "must be > 0");
    if (max_iterations == 0) return fail("max_iterations", "must be > 0");
    if (!(max_time_s > 0.0)) return fail("max_time_s", "must be > 0");
    if (std::isnan(reference_clearance_m)) return fail("reference_clearance_m", "is NaN");
    if (!(ground_clearance_m >= 0.0)) return fail("ground_clearance_m", "must be >= 0");
    if (!(max_lead_m > 0.0)) return fail("max_lead_m", "must be > 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// The planner's reference for the position controller.
template <class S>
struct DesiredStateT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  Vector3 p_d = Vector3::Zero();
  Vector3 v_d = Vector3::Zero();
  Vector3 a_d = Vector3::Zero();
  S yaw_rad = S(0);          ///< phi_k
  S yaw_rate_radps = S(0);   ///< omega_phi
  S yaw_accel_radps2 = S(0); ///< a_phi
  ApfStatus status = ApfStatus::running;
  ApfForceT<S> force{};      ///< the unfiltered eq. (22) terms of this step
  S t_s = S(0);
};
using DesiredState = DesiredStateT<double>;
using DesiredStateF = DesiredStateT<float>;

/// The dynamic APF in S (float for a single-precision flight build, with a source taking
/// RepulsionAccumulatorT<S>). DynamicApfParams stay double (checked once); what a cycle reads
/// is rounded to S at construction. DynamicApf is DynamicApfT<double>, operation for operation.
/// The planner's clock t_s is S too: in float it accumulates dt with a relative error of about
/// k 2^-24 after k cycles, which only moves the alpha schedule and the stuck windows.
template <class S>
class DynamicApfT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using State = DesiredStateT<S>;

  static ParamError check(const DynamicApfParams& p) noexcept { return p.check(); }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<DynamicApfT> create(const DynamicApfParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return DynamicApfT(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit DynamicApfT(const DynamicApfParams& p) : DynamicApfT(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p) (which covers the filter's and the shaper's parameters).
  DynamicApfT(Unchecked, const DynamicApfParams& p) noexcept
      : law_(p.apf),
        filter_(unchecked, p.alpha),
        stuck_(p.stuck),
        shaper_(unchecked, p.shaper),
        goal_tolerance_m_(static_cast<S>(p.goal_tolerance_m)),
        max_speed_mps_(static_cast<S>(p.max_speed_mps)),
        max_time_s_(static_cast<S>(p.max_time_s)),
        reference_clearance_m_(static_cast<S>(p.reference_clearance_m)),
        ground_clearance_m_(static_cast<S>(p.ground_clearance_m)),
        max_lead_m_(static_cast<S>(p.max_lead_m)),
        max_iterations_(p.max_iterations),
        has_ground_(std::isfinite(p.ground_clearance_m)),
        has_lead_bound_(std::isfinite(p.max_lead_m)),
        has_reference_clearance_(std::isfinite(p.reference_clearance_m)),
        hold_when_stuck_(p.hold_when_stuck) {}

  /// Starts at rest at p0 (v = 0; unshaped, the first a_d is v_1 / T_s: use the filter or the
  /// shaper to soften it).
  void reset(const Vector3& p0, const Vector3& goal, S yaw0_rad = S(0)) noexcept {
    goal_ = goal;
    out_ = State{};
    out_.p_d = p0;
    out_.yaw_rad = yaw0_rad;
    filter_.reset();
    stuck_.reset(S(0), (goal - p0).norm());
    shaper_.reset(p0);
    cycle_start_ = shaper_.state();
    apf_p_ = p0;
    apf_v_.setZero();
    cycle_snap_.setZero();
    iterations_ = 0;
    floor_armed_ = false;
    shaped_floor_armed_ = false;
    holding_ = false;
    guard_cycles_ = 0;
  }

  /// A new goal (a goal sequence) keeps the motion state; it restarts the stuck window only.
  void set_goal(const Vector3& goal) noexcept {
    goal_ = goal;
    out_.status = ApfStatus::running;
    holding_ = false;
    stuck_.reset(out_.t_s, (goal - out_.p_d).norm());
  }

  /// Declares the planner stuck from outside (e.g. a local-minimum escape that gave up): it
  /// holds, as on its own detection, until set_goal() or reset().
  void set_stuck() noexcept {
    out_.status = ApfStatus::stuck;
    holding_ = hold_when_stuck_;
  }

  const Vector3& goal() const noexcept { return goal_; }
  const State& state() const noexcept { return out_; }
  /// True while the reference is held because the planner is stuck.
  bool holding() const noexcept { return holding_; }
  /// Planner cycles in which a clearance or ground guard stopped the reference.
  long long guard_cycles() const noexcept { return guard_cycles_; }

  /// One planner cycle: F(q) from eq. (22) at q (the APF's own point apf_point(), or the
  /// measured position: the caller's choice), then v = F (filtered, speed-limited) moves the
  /// APF point, x_k = x_{k-1} + v T_s (the paper's p_d), and phi_k = phi_{k-1} + omega_phi T_s
  /// with a_phi by differencing. Unshaped, the APF point is p_d and a_d = (v_k - v_{k-1}) / T_s.
  /// Shaped, p_d follows the APF point through the shaper (ReferenceShaper::track): the APF
  /// keeps its own first-order dynamics (a stiff repulsion fed back through the shaper's lag
  /// would oscillate), and the reference reaching the controller stays within the bounds.
  /// `vehicle_p` (optional, may be null) is where the vehicle is, for the lead bound. When
  /// stuck the planner holds if hold_when_stuck is set; otherwise the status is only reported.
  /// `stuck` stays set until reset() or set_goal(). A non-positive dt leaves the state
  /// unchanged. `source` must not throw.
  template <class Source>
  const State& step(const Vector3& q, S dt_s, Source&& source, S yaw_rate_radps = S(0),
                    const Vector3* vehicle_p = nullptr) noexcept {
    if (!(dt_s > S(0))) return out_;
    const S w_prev = out_.yaw_rate_radps;
    out_.force = total_force<S>(q, goal_, law_, source);
    Vector3 v = filter_.update(out_.force.total, out_.t_s);  // eq. (30)
    const S speed = v.norm();
    if (speed > max_speed_mps_) v *= max_speed_mps_ / speed;
    if (holding_) v.setZero();
    // Take-off: straight up to the ground's clearance before any horizontal motion (near the
    // ground a planar lidar's returns fall in the map's ground band, so the map is blind there).
    if (has_ground_ && !floor_armed_ && goal_.z() <= -ground_clearance_m_) v = Vector3(S(0), S(0), -v.norm());
    if (vehicle_p != nullptr && has_lead_bound_) limit_lead(v, *vehicle_p);
    guarded_ = false;
    if (out_.force.min_eta_m < reference_clearance_m_) guarded_ |= detail::remove_inward<S>(v, out_.force.repulsive);
    const Vector3 v_prev = apf_v_;
    apf_p_ += v * dt_s;
    apf_v_ = v;
    guarded_ |= detail::keep_above_ground<S>(apf_p_, goal_, ground_clearance_m_, floor_armed_);
    if (!shaper_.enabled()) {
      out_.p_d = apf_p_;
      out_.v_d = v;
      out_.a_d = (v - v_prev) / dt_s;
    } else {
      cycle_start_ = shaper_.state();
      Vector3 v_cmd = shaper_.tracking_command(apf_p_, apf_v_);
      guard_shaped(source, v_cmd);
      cycle_snap_ = shaper_.step(v_cmd, dt_s).s;
      floor_shaped();
      const ShapedReferenceT<S>& y = shaper_.state();
      out_.p_d = y.p;
      out_.v_d = y.v;
      out_.a_d = y.a;
    }
    if (guarded_) ++guard_cycles_;
    out_.yaw_rate_radps = yaw_rate_radps;
    out_.yaw_rad += yaw_rate_radps * dt_s;
    out_.yaw_accel_radps2 = (yaw_rate_radps - w_prev) / dt_s;
    out_.t_s += dt_s;
    ++iterations_;

    const S dist = (goal_ - q).norm();
    const bool stuck_now = stuck_.update(out_.t_s, dist, out_.force.total.norm());
    if (dist < goal_tolerance_m_) {
      out_.status = ApfStatus::reached;
    } else if (out_.status == ApfStatus::stuck || stuck_now) {
      out_.status = ApfStatus::stuck;
      holding_ = hold_when_stuck_;
    } else if (iterations_ >= max_iterations_) {
      out_.status = ApfStatus::max_iterations;
    } else if (out_.t_s >= max_time_s_) {
      out_.status = ApfStatus::max_time;
    } else {
      out_.status = ApfStatus::running;
    }
    return out_;
  }

  /// The APF's own kinematic point (the paper's p_d; the shaped reference follows it).
  const Vector3& apf_point() const noexcept { return apf_p_; }

  /// The shaped reference tau_s after the start of the last cycle (0 <= tau_s <= its dt): the
  /// polynomial of the cycle's constant snap, so that a controller faster than the planner
  /// flies a smooth reference. Unshaped, the end of the cycle (the paper's held reference).
  state::FlatReferenceT<S> reference_at(S tau_s) const noexcept {
    state::FlatReferenceT<S> r;
    r.yaw = out_.yaw_rad;
    r.yaw_rate = out_.yaw_rate_radps;
    if (!shaper_.enabled() || guarded_) {
      r.p = out_.p_d;
      r.v = out_.v_d;
      r.a = out_.a_d;
      if (guarded_) r.j = shaper_.state().j;
      return r;
    }
    const ShapedReferenceT<S>& x = cycle_start_;
    const Vector3& s = cycle_snap_;
    const S t = tau_s, t2 = t * t / S(2), t3 = t2 * t / S(3), t4 = t3 * t / S(4);
    r.p = x.p + x.v * t + x.a * t2 + x.j * t3 + s * t4;
    r.v = x.v + x.a * t + x.j * t2 + s * t3;
    r.a = x.a + x.j * t + s * t2;
    r.j = x.j + s * t;
    r.s = s;
    return r;
  }

 private:
  /// Removes the command's component that pulls the reference further ahead of the vehicle,
  /// faded in between half the bound and the bound.
  void limit_lead(Vector3& v, const Vector3& vehicle_p) const noexcept {
    const Vector3 lead = apf_p_ - vehicle_p;
    const S n = lead.norm();
    if (!(n > S(0.5) * max_lead_m_) || !std::isfinite(n)) return;
    const Vector3 u = lead / n;
    const S along = v.dot(u);
    if (along <= S(0)) return;
    const S w = std::min(S(1), (n - S(0.5) * max_lead_m_) / (S(0.5) * max_lead_m_));
    v -= w * along * u;
  }

  /// The shaped reference trails the APF point and may cut toward an obstacle the point has
  /// already turned from: its command's approach speed is limited to what it can stop from
  /// before reference_clearance_m (ReferenceShaper::stopping_speed), and inside it the motion
  /// toward the obstacle is removed. The clearance is queried where the reference is.
  template <class Source>
  void guard_shaped(Source&& source, Vector3& v_cmd) noexcept {
    if (!has_reference_clearance_) return;
    const Vector3& p = shaper_.state().p;
    RepulsionAccumulatorT<S> acc(p, law_.eta_min_m);
    source(p, acc);
    const S n = acc.force().norm();
    if (!(n > S(0)) || !std::isfinite(n) || !std::isfinite(acc.min_eta_m())) return;
    const Vector3 in = -acc.force() / n;  // toward the obstacles
    const S margin = acc.min_eta_m() - reference_clearance_m_;
    if (margin <= S(0)) {
      shaper_.stop_along(in);
      guarded_ = true;
    }
    const S allowed = shaper_.stopping_speed(margin);
    const S approach = v_cmd.dot(in);
    if (approach > allowed) {
      v_cmd -= (approach - allowed) * in;
      guarded_ = true;
    }
  }

  /// The ground's clearance for the shaped reference, once it has climbed above it.
  void floor_shaped() noexcept {
    Vector3 p = shaper_.state().p;
    if (detail::keep_above_ground<S>(p, goal_, ground_clearance_m_, shaped_floor_armed_)) {
      shaper_.set_position(p);
      shaper_.stop_along(Vector3::UnitZ());  // NED: down
      guarded_ = true;
    }
  }

  ApfLawT<S> law_;  ///< DynamicApfParams::apf rounded once to S
  ForceFilterT<S> filter_;
  StuckMonitorT<S> stuck_;
  ReferenceShaperT<S> shaper_;
  S goal_tolerance_m_;
  S max_speed_mps_;
  S max_time_s_;
  S reference_clearance_m_;
  S ground_clearance_m_;
  S max_lead_m_;
  std::size_t max_iterations_;
  bool has_ground_;
  bool has_lead_bound_;
  bool has_reference_clearance_;
  bool hold_when_stuck_;
  ShapedReferenceT<S> cycle_start_{};
  Vector3 cycle_snap_ = Vector3::Zero();
  Vector3 apf_p_ = Vector3::Zero();  ///< the APF's kinematic point
  Vector3 apf_v_ = Vector3::Zero();
  Vector3 goal_ = Vector3::Zero();
  State out_{};
  std::size_t iterations_ = 0;
  bool floor_armed_ = false;         ///< the APF point has climbed above the ground's clearance
  bool shaped_floor_armed_ = false;  ///< the shaped reference has (it trails the APF point)
  bool holding_ = false;
  bool guarded_ = false;
  long long guard_cycles_ = 0;
};
using DynamicApf = DynamicApfT<double>;
using DynamicApfF = DynamicApfT<float>;

}  // namespace geoflight::planning
