#pragma once
// Shapes the velocity command of the dynamic and online APF (the force F used as v_d) into a
// reference the vehicle can fly: v_d follows the command through three integrators with
// bounded acceleration, jerk and snap, so that every change of the command (the start, goal
// switches, the escape's vortex, a map update) reaches the controller as a smooth manoeuvre
// rather than a velocity step (a 0.75 m/s step over one 10 ms planner cycle is 75 m/s^2).
//
// A cascade of three proportional loops with saturated set-points:
//   a_c = sat(k1 (v_cmd - v), a_max),  j_c = sat(k2 (a_c - a), j_max),  s = sat(k3 (j_c - j), s_max),
// sat() limiting the Euclidean norm (so the direction of each set-point is kept). Unsaturated
// it is the linear filter v''' + k3 v'' + k2 k3 v' + k1 k2 k3 v = k1 k2 k3 v_cmd; with
// k3 = 3/tau, k2 = 1/tau, k1 = 1/(3 tau) its poles are a triple one at -1/tau (critically
// damped: no overshoot of a step). A step dv of the command then peaks at
// |a| = 0.271 dv/tau (at t = 2 tau), |j| = 0.230 dv/tau^2 (t = 0.59 tau), |s| = dv/tau^3 (t = 0),
// so tau is the smallest that keeps a step of design_step_mps within all three bounds: the
// saturations only act on larger steps. Within a cycle the snap is held and the state
// integrated exactly (p, v, a, j are the polynomial of a constant snap), so a_d and j_d are
// the true derivatives of v_d and p_d, not differences.
//
// track() follows a moving point instead (the APF's own kinematic point, see DynamicApf):
// the command is v_target + k_p (p_target - p) with k_p = 1/(4 tau), which keeps the chain
// stable (the quartic s^4 + 3 s^3/tau + 3 s^2/tau^2 + s/tau^3 + k_p/tau^3 is Hurwitz for
// k_p tau < 8/9) and the reference within a lag of the point, with no error on a ramp.
//
// Header-only, Eigen only; every per-cycle call is noexcept and allocation-free.
//
// Scalar: ReferenceShaperT<S> runs the chain in S (float for a single-precision flight build).
// Its parameters stay double: tau and the gains are worked out once in double and rounded to
// S at construction. ReferenceShaper is ReferenceShaperT<double>, operation for operation.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "geoflight/core/param_error.hpp"

namespace geoflight::planning {

struct ReferenceShaperParams {
  double max_acceleration_mps2 = INFINITY;  ///< |a_d| bound
  double max_jerk_mps3 = INFINITY;          ///< |j_d| bound
  double max_snap_mps4 = INFINITY;          ///< |s_d| bound
  /// The command change the linear part is sized for, m/s (e.g. the planner's speed limit).
  double design_step_mps = 1.0;

  /// All three bounds infinite: no shaping (v_d is the command, a_d its difference).
  bool enabled() const noexcept {
    return std::isfinite(max_acceleration_mps2) || std::isfinite(max_jerk_mps3) || std::isfinite(max_snap_mps4);
  }

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"reference shaper", field, message}; };
    if (!(max_acceleration_mps2 > 0.0)) return fail("max_acceleration_mps2", "must be > 0");
    if (!(max_jerk_mps3 > 0.0)) return fail("max_jerk_mps3", "must be > 0");
    if (!(max_snap_mps4 > 0.0)) return fail("max_snap_mps4", "must be > 0");
    if (!(design_step_mps > 0.0) || !std::isfinite(design_step_mps)) return fail("design_step_mps", "must be finite and > 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif

  /// tau of the triple pole: the smallest for which a step of design_step_mps stays in bounds.
  double time_constant_s() const noexcept {
    const double dv = design_step_mps;
    double tau = 0.0;
    if (std::isfinite(max_acceleration_mps2)) tau = std::max(tau, kPeakAcceleration * dv / max_acceleration_mps2);
    if (std::isfinite(max_jerk_mps3)) tau = std::max(tau, std::sqrt(kPeakJerk * dv / max_jerk_mps3));
    if (std::isfinite(max_snap_mps4)) tau = std::max(tau, std::cbrt(dv / max_snap_mps4));
    return tau;
  }

  static constexpr double kPeakAcceleration = 0.2706705664732254;  ///< 2 e^-2
  static constexpr double kPeakJerk = 0.2306623725938009;          ///< (2 - sqrt 2)(sqrt 2 - 1) e^(sqrt 2 - 2)
};

/// The shaped reference of one cycle: world NED, SI units.
template <class S>
struct ShapedReferenceT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  Vector3 p = Vector3::Zero();
  Vector3 v = Vector3::Zero();
  Vector3 a = Vector3::Zero();
  Vector3 j = Vector3::Zero();
  Vector3 s = Vector3::Zero();
};
using ShapedReference = ShapedReferenceT<double>;
using ShapedReferenceF = ShapedReferenceT<float>;

template <class S>
class ReferenceShaperT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using State = ShapedReferenceT<S>;

  /// A disabled shaper (all bounds infinite) is not checked.
  static ParamError check(const ReferenceShaperParams& p) noexcept { return p.enabled() ? p.check() : ParamError{}; }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<ReferenceShaperT> create(const ReferenceShaperParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return ReferenceShaperT(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit ReferenceShaperT(const ReferenceShaperParams& p = ReferenceShaperParams{})
      : ReferenceShaperT(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p). The gains are formed in double, then rounded to S.
  ReferenceShaperT(Unchecked, const ReferenceShaperParams& p) noexcept
      : p_(p),
        enabled_(p.enabled()),
        max_acceleration_(static_cast<S>(p.max_acceleration_mps2)),
        max_jerk_(static_cast<S>(p.max_jerk_mps3)),
        max_snap_(static_cast<S>(p.max_snap_mps4)) {
    if (enabled_) {
      const double tau = std::max(p_.time_constant_s(), 1e-6);
      k3_ = static_cast<S>(3.0 / tau);
      k2_ = static_cast<S>(1.0 / tau);
      k1_ = static_cast<S>(1.0 / (3.0 * tau));
      kp_ = static_cast<S>(0.25 / tau);
      tau_ = static_cast<S>(tau);
    }
  }

  /// At rest at p0.
  void reset(const Vector3& p0) noexcept {
    x_ = State{};
    x_.p = p0;
  }

  /// One cycle of dt_s toward the velocity command (m/s). Non-finite commands are ignored
  /// (held at zero); a non-positive dt leaves the state unchanged.
  const State& step(const Vector3& v_cmd_in, S dt_s) noexcept {
    if (!(dt_s > S(0))) return x_;
    const Vector3 v_cmd = v_cmd_in.allFinite() ? v_cmd_in : Vector3::Zero();
    if (!enabled_) {  // pass-through: the command is v_d, a_d its difference
      x_.a = (v_cmd - x_.v) / dt_s;
      x_.v = v_cmd;
      x_.p += v_cmd * dt_s;
      return x_;
    }
    // The snap of this cycle, held constant over it.
    const Vector3 a_c = saturate(k1_ * (v_cmd - x_.v), max_acceleration_);
    const Vector3 j_c = saturate(k2_ * (a_c - x_.a), max_jerk_);
    // A proportional snap that would overshoot j_c within the cycle is cut to reach it.
    const S k3 = std::min(k3_, S(1) / dt_s);
    const Vector3 s = saturate(k3 * (j_c - x_.j), max_snap_);
    const S h = dt_s, h2 = h * h / S(2), h3 = h2 * h / S(3), h4 = h3 * h / S(4);
    x_.p += x_.v * h + x_.a * h2 + x_.j * h3 + s * h4;
    x_.v += x_.a * h + x_.j * h2 + s * h3;
    x_.a += x_.j * h + s * h2;
    x_.j += s * h;
    x_.s = s;
    return x_;
  }

  /// The velocity command that follows a point moving at v_target (m, m/s); step() it.
  Vector3 tracking_command(const Vector3& p_target, const Vector3& v_target) const noexcept {
    if (!enabled_ || !p_target.allFinite()) return v_target;
    return v_target + kp_ * (p_target - x_.p);
  }

  /// One cycle of dt_s following a point that moves at v_target (m, m/s).
  const State& track(const Vector3& p_target, const Vector3& v_target, S dt_s) noexcept {
    return step(tracking_command(p_target, v_target), dt_s);
  }

  /// The fastest approach (m/s) toward a wall d_m away that the shaper can still stop from
  /// within d_m once its command stops: the linear chain covers 3 tau v after a command step
  /// to zero (its mean delay), so v <= d / (4 tau) with a margin; and no faster than braking
  /// at half the acceleration bound allows, v <= sqrt(a_max d). Infinite when unshaped.
  S stopping_speed(S d_m) const noexcept {
    if (!enabled_) return std::numeric_limits<S>::infinity();
    if (!(d_m > S(0))) return S(0);
    return std::min(d_m / (S(4) * tau_), std::sqrt(max_acceleration_ * d_m));
  }

  /// Removes the part of the motion along the unit vector n that has a positive component
  /// (v, a and j along n become at most zero): a reference that must not move further that
  /// way, e.g. into an obstacle or the ground. Leaves the rest of the motion as it is.
  void stop_along(const Vector3& n) noexcept {
    if (!n.allFinite()) return;
    for (Vector3* d : {&x_.v, &x_.a, &x_.j, &x_.s}) {
      const S c = d->dot(n);
      if (c > S(0)) *d -= c * n;
    }
  }

  /// Moves the reference position (a projection out of a forbidden region), keeping its rates.
  void set_position(const Vector3& p) noexcept {
    if (p.allFinite()) x_.p = p;
  }

  const State& state() const noexcept { return x_; }
  const ReferenceShaperParams& params() const noexcept { return p_; }
  /// p.enabled() of the parameters, kept for the per-cycle branch.
  bool enabled() const noexcept { return enabled_; }

 private:
  static Vector3 saturate(const Vector3& x, S max_norm) noexcept {
    const S n2 = x.squaredNorm();
    if (!(n2 > max_norm * max_norm)) return x;
    return x * (max_norm / std::sqrt(n2));
  }

  ReferenceShaperParams p_;
  bool enabled_;
  S max_acceleration_, max_jerk_, max_snap_;
  S k1_ = S(0), k2_ = S(0), k3_ = S(0), kp_ = S(0), tau_ = S(0);
  State x_{};
};
using ReferenceShaper = ReferenceShaperT<double>;
using ReferenceShaperF = ReferenceShaperT<float>;

}  // namespace geoflight::planning
