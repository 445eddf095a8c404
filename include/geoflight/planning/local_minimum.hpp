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
//
// Scalar: LocalMinimumEscapeCoreT<S> and LocalMinimumEscapeT<S, Source> work in S (float for
// a single-precision flight build, with a source taking RepulsionAccumulatorT<S>); the
// parameters stay double (checked once) and are rounded to S at construction. The double
// names (LocalMinimumEscapeCore, LocalMinimumEscape<Source>) are S = double, op for op.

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
template <class S>
class LocalMinimumEscapeCoreT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  static ParamError check(const LocalMinimumParams& p) noexcept { return p.check(); }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<LocalMinimumEscapeCoreT> create(const LocalMinimumParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return LocalMinimumEscapeCoreT(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit LocalMinimumEscapeCoreT(const LocalMinimumParams& p = LocalMinimumParams{})
      : LocalMinimumEscapeCoreT(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p).
  LocalMinimumEscapeCoreT(Unchecked, const LocalMinimumParams& p) noexcept
      : p_(p),
        monitor_(p.detect),
        vortex_gain_(static_cast<S>(p.vortex_gain)),
        fade_fraction_(static_cast<S>(p.fade_fraction)),
        release_distance_m_(static_cast<S>(p.release_distance_m)),
        escape_timeout_s_(static_cast<S>(p.escape_timeout_s)),
        side_deadband_(static_cast<S>(p.side_deadband)),
        probe_distance_m_(static_cast<S>(p.probe_distance_m)),
        active_beyond_m_(static_cast<S>(p.detect.active_beyond_m)) {}

  /// Restarts detection for a (new) goal; keeps the counters.
  void reset(S t_s, const Vector3& q, const Vector3& goal) noexcept {
    goal_ = goal;
    state_ = EscapeState::kIdle;
    monitor_.reset(t_s, (goal - q).norm());
    flips_ = 0;
    has_goal_ = true;
  }

  /// One cycle at time t_s with the raw (vortex-free) attraction and repulsion at q.
  /// started_this_cycle() tells whether a minimum was detected in this call.
  void update(S t_s, const Vector3& q, const Vector3& goal, const Vector3& f_att, const Vector3& f_rep) noexcept {
    started_ = false;
    if (!has_goal_ || (goal - goal_).squaredNorm() > S(0)) reset(t_s, q, goal);
    const S dist = (goal - q).norm();
    switch (state_) {
      case EscapeState::kIdle:
        if (monitor_.update(t_s, dist, (f_att + f_rep).norm())) start(t_s, q, f_rep, dist);
        break;
      case EscapeState::kEscaping:
        if (dist < trigger_distance_m_ - release_distance_m_ || dist <= active_beyond_m_) {
          ++escaped_;
          state_ = EscapeState::kIdle;
          monitor_.reset(t_s, dist);
        } else if (t_s - since_s_ >= escape_timeout_s_) {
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
  Vector3 vortex(const Vector3& f_att, const Vector3& f_rep, S min_eta_m, S eta0_m) const noexcept {
    if (state_ != EscapeState::kEscaping || !(min_eta_m < eta0_m)) return Vector3::Zero();
    const Vector3 t = tangent(f_rep);
    if (t.isZero()) return t;
    const S w = std::clamp((eta0_m - min_eta_m) / (fade_fraction_ * eta0_m), S(0), S(1));
    return (static_cast<S>(side_) * w * vortex_gain_ * f_att.norm()) * t;
  }

  /// The circulation sense chosen at detection from |f_rep| probed at q + t and q - t (the
  /// weaker side wins unless the two are within 10 %). Call right after a detecting update().
  void choose_side_by_probes(S rep_plus, S rep_minus) noexcept {
    if (!started_) return;
    const S hi = std::max(rep_plus, rep_minus);
    if (hi > S(0) && std::abs(rep_plus - rep_minus) > S(0.1) * hi) side_ = rep_plus < rep_minus ? 1 : -1;
  }

  /// update(), and at a detection the side chosen by probing the repulsion of `source` at
  /// q +- probe_distance_m t (choose_side_by_probes); both planners' cycle of the escape.
  template <class Source>
  void update_probing(S t_s, const Vector3& q, const Vector3& goal, const Vector3& f_att, const Vector3& f_rep,
                      Source&& source, S eta_min_m) noexcept {
    update(t_s, q, goal, f_att, f_rep);
    const S L = probe_distance_m_;
    if (!started_ || !(L > S(0))) return;
    auto repulsion_at = [&](const Vector3& x) {
      RepulsionAccumulatorT<S> acc(x, eta_min_m);
      source(x, acc);
      return acc.force().norm();
    };
    const Vector3 t = tangent(f_rep);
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
  static Vector3 tangent(const Vector3& f_rep) noexcept {
    const Vector3 t(-f_rep.y(), f_rep.x(), S(0));  // z x f_rep with z = (0, 0, 1)
    const S n = t.norm();
    if (!(n > S(1e-9))) return Vector3::Zero();
    return t / n;
  }

 private:
  void start(S t_s, const Vector3& q, const Vector3& f_rep, S dist) noexcept {
    ++detected_;
    started_ = true;
    state_ = EscapeState::kEscaping;
    since_s_ = t_s;
    trigger_distance_m_ = dist;
    flips_ = 0;
    const Vector3 t = tangent(f_rep);
    const Vector3 e = dist > S(0) ? Vector3((goal_ - q) / dist) : Vector3::Zero();
    const S c = t.dot(e);
    side_ = std::abs(c) < side_deadband_ ? p_.default_side : (c > S(0) ? 1 : -1);
  }

  LocalMinimumParams p_;
  StuckMonitorT<S> monitor_;
  S vortex_gain_;
  S fade_fraction_;
  S release_distance_m_;
  S escape_timeout_s_;
  S side_deadband_;
  S probe_distance_m_;
  S active_beyond_m_;
  Vector3 goal_ = Vector3::Zero();
  bool has_goal_ = false;
  EscapeState state_ = EscapeState::kIdle;
  S since_s_ = S(0);
  S trigger_distance_m_ = S(0);
  int side_ = 1;
  bool started_ = false;
  int flips_ = 0;
  int detected_ = 0;
  int escaped_ = 0;
};
using LocalMinimumEscapeCore = LocalMinimumEscapeCoreT<double>;
using LocalMinimumEscapeCoreF = LocalMinimumEscapeCoreT<float>;

/// A source wrapping another source: forwards its influences and adds the vortex while
/// escaping. Holds a reference to the inner source (which must outlive it) and its own clock.
/// The inner source takes (const Eigen::Matrix<S, 3, 1>&, RepulsionAccumulatorT<S>&).
template <class S, class Source>
class LocalMinimumEscapeT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  static ParamError check(const ApfParams& apf, const LocalMinimumParams& p) noexcept {
    if (const ParamError e = p.check()) return e;
    return apf.check();
  }
  /// No-throw construction: empty, with `error` set, when check(apf, p) fails.
  static std::optional<LocalMinimumEscapeT> create(Source& inner, const ApfParams& apf, const LocalMinimumParams& p,
                                                   ParamError& error) noexcept {
    error = check(apf, p);
    if (error) return std::nullopt;
    return LocalMinimumEscapeT(unchecked, inner, apf, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(apf, p) fails.
  LocalMinimumEscapeT(Source& inner, const ApfParams& apf, const LocalMinimumParams& p = LocalMinimumParams{})
      : LocalMinimumEscapeT(throw_if_error(check(apf, p)), inner, apf, p) {}
#endif
  /// The arguments must pass check(apf, p).
  LocalMinimumEscapeT(Unchecked, Source& inner, const ApfParams& apf, const LocalMinimumParams& p) noexcept
      : inner_(&inner), law_(apf), core_(unchecked, p) {}

  /// Once per planner cycle, before DynamicApf::step at the same q: evaluates the raw eq. (22)
  /// terms through the inner source, advances detection and the escape state by dt_s.
  void update(const Vector3& q, const Vector3& goal, S dt_s) noexcept {
    if (dt_s > S(0)) t_s_ += dt_s;
    goal_ = goal;
    const ApfForceT<S> F = total_force<S>(q, goal, law_, *inner_);
    core_.update_probing(t_s_, q, goal, F.attractive, F.repulsive, *inner_, law_.eta_min_m);
  }

  /// The source interface: the inner source's influences, then the vortex at q.
  void operator()(const Vector3& q, RepulsionAccumulatorT<S>& acc) const noexcept {
    (*inner_)(q, acc);
    if (!core_.escaping()) return;
    const Vector3 f_att = attractive_force<S>(q, goal_, law_.attractive);
    acc.add_force(core_.vortex(f_att, acc.force(), acc.min_eta_m(), law_.repulsive.eta0_m));
  }

  const LocalMinimumEscapeCoreT<S>& core() const noexcept { return core_; }
  int local_minima_escaped() const noexcept { return core_.local_minima_escaped(); }
  int local_minima_detected() const noexcept { return core_.local_minima_detected(); }
  bool escaping() const noexcept { return core_.escaping(); }

 private:
  Source* inner_;
  ApfLawT<S> law_;  ///< the ApfParams rounded once to S
  LocalMinimumEscapeCoreT<S> core_;
  Vector3 goal_ = Vector3::Zero();
  S t_s_ = S(0);
};
template <class Source>
using LocalMinimumEscape = LocalMinimumEscapeT<double, Source>;
template <class Source>
using LocalMinimumEscapeF = LocalMinimumEscapeT<float, Source>;

}  // namespace geoflight::planning
