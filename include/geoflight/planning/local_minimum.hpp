#pragma once
// Local minima of the APF (the paper's test_city run, section VII-B: the total force of
// eq. (22) cancels in front of the gas station and the vehicle never reaches the last goal)
// and an escape from them. Header-only, Eigen only, allocation-free.
//
// Detection: StuckMonitor (apf_planner.hpp) on the raw eq. (22) force: |F_total| near zero
// for a while, or no progress toward the goal over a window.
//
// Escape: a vortex (circulatory) field added to the repulsion while escaping, after
//   A. De Luca, G. Oriolo, "Local incremental planning for nonholonomic mobile robots",
//      ICRA 1994 (the vortex field: the repulsive field rotated by 90 deg), and
//   L. Singh, H. Stephanou, J. Wen, "Real-time robot motion control with circulatory fields",
//      ICRA 1996 (and the circular fields of Haddadin et al., 2011).
// With n = f_rep / |f_rep| the direction away from the obstacles, the added field is
//   F_vortex = s * w(eta_min) * g * |f_att| * t,    t = unit(z x n)   (horizontal tangent)
// i.e. tangential to the iso-distance surfaces of the obstacles, so that following it keeps
// the clearance (it is wall following written as a field) while the repulsion still acts as
// the barrier. Design choices, each for a reason:
//  - the magnitude is tied to |f_att|, not to |f_rep| (De Luca-Oriolo's rotated field): with
//    |F_vortex| = |f_rep| the vehicle sliding along a wall stalls again where the attraction's
//    tangential part k_a sin(theta) equals the vortex's k_a cos(theta), i.e. at 45 deg; with
//    g > 1 the tangential net force g k_a - k_a sin(theta) stays positive along the whole wall;
//  - full strength wherever an obstacle is within (1 - fade_fraction) eta_0, fading linearly
//    to zero at eta_0, so it never acts in free space and switches off continuously. Full
//    strength matters: with f_rep perpendicular to F_vortex, f_att + f_rep + F_vortex = 0 needs
//    |f_att|^2 = |f_rep|^2 + |F_vortex|^2 >= g^2 |f_att|^2, impossible for g > 1, so the vortex
//    cannot create a new equilibrium where it is at full strength (a fade tied to |f_rep|, tried
//    first, did: the faded vortex balanced the attraction 1 m off a wall inside a U);
//  - the circulation sense s is chosen once, when the minimum is detected, and kept
//    (hysteresis: that is what prevents chattering between the two sides). At an exact
//    equilibrium f_att = -f_rep, so the tangent is perpendicular to the goal direction and
//    "the goal's side" says nothing; the wrapper therefore probes the repulsion at
//    q +- probe_distance_m t and circulates toward the weaker one (where the obstacle ends
//    sooner). Within 10 % it takes the tangent with a positive component toward the goal (a
//    minimum found by the progress window is not an exact equilibrium), else default_side.
//    If the escape lasts longer than escape_timeout_s the sense is flipped (a dead end);
//  - the escape ends, and counts as escaped, as in Bug2 (Lumelsky & Stepanov 1987): when the
//    distance to the goal has dropped release_distance_m below its value at detection. A U-shaped
//    trap is left that way: distance grows while circulating out of the U and only drops below the
//    trigger value behind it;
//  - circulation is about the vertical axis: buildings are vertical extrusions and the missions
//    fly at fixed altitudes. A repulsion from straight above or below gives no tangent and no vortex.
//
// Usage with DynamicApf, once per planner cycle (the wrapper is itself a source):
//     escape.update(q, apf.goal(), dt);
//     apf.step(q, dt, escape);
// The wrapper forwards every influence of the inner source unchanged and adds the vortex.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/stuck_monitor.hpp"

namespace geoflight::planning {

struct LocalMinimumParams {
  /// Detection on the raw eq. (22) force. Looser than DynamicApf's default: an online,
  /// filtered repulsion settles into a minimum slowly, and 5 % of k_a = 0.5 is "no motion".
  StuckParams detect{0.025, 1.0, 8.0, 0.2, 1.0};
  double vortex_gain = 1.5;         ///< g: |F_vortex| = g |f_att| at full strength (> 1, see above)
  double fade_fraction = 0.2;       ///< the vortex fades out over the outer part of eta_0
  double release_distance_m = 0.5;  ///< escaped once |q - goal| < (distance at detection) - this
  double escape_timeout_s = 60.0;   ///< then the circulation sense is flipped
  int max_side_flips = 1;           ///< after this many flips the escape gives up (reported)
  double side_deadband = 0.05;      ///< |t . e_goal| below this: the symmetric case, default side
  int default_side = +1;            ///< +1: t = z x n (NED z down: clockwise seen from above)
  double probe_distance_m = 1.5;    ///< lateral probes that choose the side (0: no probing)

  /// The first error of `detect` (where "StuckParams"), then of the escape's own fields.
  ParamError check() const noexcept {
    if (const ParamError e = detect.check()) return e;
    auto fail = [](const char* field, const char* message) { return ParamError{"LocalMinimumParams", field, message}; };
    if (!(vortex_gain > 0.0) || !std::isfinite(vortex_gain)) return fail("vortex_gain", "must be > 0");
    if (!(fade_fraction > 0.0 && fade_fraction <= 1.0)) return fail("fade_fraction", "must be in (0, 1]");
    if (!(release_distance_m >= 0.0)) return fail("release_distance_m", "must be >= 0");
    if (!(escape_timeout_s > 0.0)) return fail("escape_timeout_s", "must be > 0");
    if (max_side_flips < 0) return fail("max_side_flips", "must be >= 0");
    if (default_side != 1 && default_side != -1) return fail("default_side", "must be +1 or -1");
    if (!(probe_distance_m >= 0.0)) return fail("probe_distance_m", "must be >= 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

enum class EscapeState { kIdle, kEscaping, kGaveUp };

inline const char* to_string(EscapeState s) noexcept {
  switch (s) {
    case EscapeState::kIdle: return "idle";
    case EscapeState::kEscaping: return "escaping";
    case EscapeState::kGaveUp: return "gave_up";
  }
  return "unknown";
}

/// The detection and the vortex as a small state machine, independent of any source: feed it
/// the raw eq. (22) terms once per cycle (update), ask it for the field at q (vortex).
class LocalMinimumEscapeCore {
 public:
  static ParamError check(const LocalMinimumParams& p) noexcept { return p.check(); }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<LocalMinimumEscapeCore> create(const LocalMinimumParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return LocalMinimumEscapeCore(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit LocalMinimumEscapeCore(const LocalMinimumParams& p = LocalMinimumParams{})
      : LocalMinimumEscapeCore(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p).
  LocalMinimumEscapeCore(Unchecked, const LocalMinimumParams& p) noexcept : p_(p), monitor_(p.detect) {}

  /// Restarts detection for a (new) goal; keeps the counters.
  void reset(double t_s, const Eigen::Vector3d& q, const Eigen::Vector3d& goal) noexcept {
    goal_ = goal;
    state_ = EscapeState::kIdle;
    monitor_.reset(t_s, (goal - q).norm());
    flips_ = 0;
    has_goal_ = true;
  }

  /// One cycle at time t_s with the raw (vortex-free) attraction and repulsion at q.
  /// started_this_cycle() tells whether a minimum was detected in this call.
  void update(double t_s, const Eigen::Vector3d& q, const Eigen::Vector3d& goal, const Eigen::Vector3d& f_att,
              const Eigen::Vector3d& f_rep) noexcept {
    started_ = false;
    if (!has_goal_ || (goal - goal_).squaredNorm() > 0.0) reset(t_s, q, goal);
    const double dist = (goal - q).norm();
    switch (state_) {
      case EscapeState::kIdle:
        if (monitor_.update(t_s, dist, (f_att + f_rep).norm())) start(t_s, q, f_rep, dist);
        break;
      case EscapeState::kEscaping:
        if (dist < trigger_distance_m_ - p_.release_distance_m || dist <= p_.detect.active_beyond_m) {
          ++escaped_;
          state_ = EscapeState::kIdle;
          monitor_.reset(t_s, dist);
        } else if (t_s - since_s_ >= p_.escape_timeout_s) {
          if (flips_ < p_.max_side_flips) {
            ++flips_;
            side_ = -side_;
            since_s_ = t_s;
          } else {
            state_ = EscapeState::kGaveUp;
          }
        }
        break;
      case EscapeState::kGaveUp:
        break;
    }
  }

  /// The vortex field at q (zero unless escaping), given the raw terms there, the clearance
  /// to the nearest obstacle and the range of influence eta_0.
  Eigen::Vector3d vortex(const Eigen::Vector3d& f_att, const Eigen::Vector3d& f_rep, double min_eta_m,
                         double eta0_m) const noexcept {
    if (state_ != EscapeState::kEscaping || !(min_eta_m < eta0_m)) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d t = tangent(f_rep);
    if (t.isZero()) return t;
    const double w = std::clamp((eta0_m - min_eta_m) / (p_.fade_fraction * eta0_m), 0.0, 1.0);
    return (side_ * w * p_.vortex_gain * f_att.norm()) * t;
  }

  /// The circulation sense chosen at detection from |f_rep| probed at q + t and q - t (the
  /// weaker side wins unless the two are within 10 %). Call right after a detecting update().
  void choose_side_by_probes(double rep_plus, double rep_minus) noexcept {
    if (!started_) return;
    const double hi = std::max(rep_plus, rep_minus);
    if (hi > 0.0 && std::abs(rep_plus - rep_minus) > 0.1 * hi) side_ = rep_plus < rep_minus ? 1 : -1;
  }

  /// update(), and at a detection the side chosen by probing the repulsion of `source` at
  /// q +- probe_distance_m t (choose_side_by_probes); both planners' cycle of the escape.
  template <class Source>
  void update_probing(double t_s, const Eigen::Vector3d& q, const Eigen::Vector3d& goal, const Eigen::Vector3d& f_att,
                      const Eigen::Vector3d& f_rep, Source&& source, double eta_min_m) noexcept {
    update(t_s, q, goal, f_att, f_rep);
    const double L = p_.probe_distance_m;
    if (!started_ || !(L > 0.0)) return;
    auto repulsion_at = [&](const Eigen::Vector3d& x) {
      RepulsionAccumulator acc(x, eta_min_m);
      source(x, acc);
      return acc.force().norm();
    };
    const Eigen::Vector3d t = tangent(f_rep);
    choose_side_by_probes(repulsion_at(q + L * t), repulsion_at(q - L * t));
  }

  bool started_this_cycle() const noexcept { return started_; }
  EscapeState state() const noexcept { return state_; }
  bool escaping() const noexcept { return state_ == EscapeState::kEscaping; }
  int side() const noexcept { return side_; }
  int local_minima_detected() const noexcept { return detected_; }
  int local_minima_escaped() const noexcept { return escaped_; }
  const LocalMinimumParams& params() const noexcept { return p_; }

  /// unit(z x n) for n = f_rep / |f_rep|: horizontal, tangent to the obstacle; zero when the
  /// repulsion has no horizontal part.
  static Eigen::Vector3d tangent(const Eigen::Vector3d& f_rep) noexcept {
    const Eigen::Vector3d t(-f_rep.y(), f_rep.x(), 0.0);  // z x f_rep with z = (0, 0, 1)
    const double n = t.norm();
    if (!(n > 1e-9)) return Eigen::Vector3d::Zero();
    return t / n;
  }

 private:
  void start(double t_s, const Eigen::Vector3d& q, const Eigen::Vector3d& f_rep, double dist) noexcept {
    ++detected_;
    started_ = true;
    state_ = EscapeState::kEscaping;
    since_s_ = t_s;
    trigger_distance_m_ = dist;
    flips_ = 0;
    const Eigen::Vector3d t = tangent(f_rep);
    const Eigen::Vector3d e = dist > 0.0 ? Eigen::Vector3d((goal_ - q) / dist) : Eigen::Vector3d::Zero();
    const double c = t.dot(e);
    side_ = std::abs(c) < p_.side_deadband ? p_.default_side : (c > 0.0 ? 1 : -1);
  }

  LocalMinimumParams p_;
  StuckMonitor monitor_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  bool has_goal_ = false;
  EscapeState state_ = EscapeState::kIdle;
  double since_s_ = 0.0;
  double trigger_distance_m_ = 0.0;
  int side_ = 1;
  bool started_ = false;
  int flips_ = 0;
  int detected_ = 0;
  int escaped_ = 0;
};

/// A source wrapping another source: forwards its influences and adds the vortex while
/// escaping. Holds a reference to the inner source (which must outlive it) and its own clock.
template <class Source>
class LocalMinimumEscape {
 public:
  static ParamError check(const ApfParams& apf, const LocalMinimumParams& p) noexcept {
    if (const ParamError e = p.check()) return e;
    return apf.check();
  }
  /// No-throw construction: empty, with `error` set, when check(apf, p) fails.
  static std::optional<LocalMinimumEscape> create(Source& inner, const ApfParams& apf, const LocalMinimumParams& p,
                                                  ParamError& error) noexcept {
    error = check(apf, p);
    if (error) return std::nullopt;
    return LocalMinimumEscape(unchecked, inner, apf, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(apf, p) fails.
  LocalMinimumEscape(Source& inner, const ApfParams& apf, const LocalMinimumParams& p = LocalMinimumParams{})
      : LocalMinimumEscape(throw_if_error(check(apf, p)), inner, apf, p) {}
#endif
  /// The arguments must pass check(apf, p).
  LocalMinimumEscape(Unchecked, Source& inner, const ApfParams& apf, const LocalMinimumParams& p) noexcept
      : inner_(&inner), apf_(apf), core_(unchecked, p) {}

  /// Once per planner cycle, before DynamicApf::step at the same q: evaluates the raw eq. (22)
  /// terms through the inner source, advances detection and the escape state by dt_s.
  void update(const Eigen::Vector3d& q, const Eigen::Vector3d& goal, double dt_s) noexcept {
    if (dt_s > 0.0) t_s_ += dt_s;
    goal_ = goal;
    const ApfForce F = total_force(q, goal, apf_, *inner_);
    core_.update_probing(t_s_, q, goal, F.attractive, F.repulsive, *inner_, apf_.eta_min_m);
  }

  /// The source interface: the inner source's influences, then the vortex at q.
  void operator()(const Eigen::Vector3d& q, RepulsionAccumulator& acc) const noexcept {
    (*inner_)(q, acc);
    if (!core_.escaping()) return;
    const Eigen::Vector3d f_att = attractive_force(q, goal_, apf_.attractive);
    acc.add_force(core_.vortex(f_att, acc.force(), acc.min_eta_m(), apf_.repulsive.eta0_m));
  }

  const LocalMinimumEscapeCore& core() const noexcept { return core_; }
  int local_minima_escaped() const noexcept { return core_.local_minima_escaped(); }
  int local_minima_detected() const noexcept { return core_.local_minima_detected(); }
  bool escaping() const noexcept { return core_.escaping(); }

 private:
  Source* inner_;
  ApfParams apf_;
  LocalMinimumEscapeCore core_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  double t_s_ = 0.0;
};

}  // namespace geoflight::planning
