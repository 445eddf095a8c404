#pragma once
// Inverse of eq. (4): wrench (u_T, tau) -> rotor speeds, within the rotor speed limits.
//
// When the demand cannot be met exactly, priorities follow PX4's mixer: roll/pitch torque is
// kept first (scaled down along its own direction only when no total thrust could carry it),
// then the total thrust (the feasible value nearest the demand), and yaw torque is given up
// first. A vehicle that keeps its attitude can recover its altitude; one that keeps thrust at
// the rotor limit with no roll/pitch authority left flips. What could not be allocated is
// reported.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "geoflight/math/finite.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/state/wrench.hpp"

namespace geoflight::model {

using state::Wrench;

/// In the scalar S of the allocator that computed it.
template <class S>
struct AllocationResultT {
  RotorVectorT<S> speed_radps = RotorVectorT<S>::Zero();  ///< commanded rotor speeds, within limits
  state::WrenchT<S> achieved;                             ///< the wrench those speeds produce
  state::WrenchT<S> unallocated;                          ///< demanded minus achieved
  std::uint8_t saturated_rotors = 0;  ///< bit i set: rotor i sits at its min or max speed
  bool thrust_limited = false;
  bool roll_pitch_limited = false;
  bool yaw_limited = false;
  bool demand_nonfinite = false;  ///< a non-finite demand component was replaced by zero
  bool saturated() const noexcept { return thrust_limited || roll_pitch_limited || yaw_limited; }
};
using AllocationResult = AllocationResultT<double>;
using AllocationResultF = AllocationResultT<float>;

/// The allocation in the scalar S of its per-cycle arithmetic (double: Allocator, float:
/// AllocatorF). The matrices are worked out in double from QuadrotorParams and rounded to S.
template <class S>
class AllocatorT {
 public:
  using RotorVector = RotorVectorT<S>;
  using Vector4 = Eigen::Matrix<S, 4, 1>;
  using Matrix4 = Eigen::Matrix<S, 4, 4>;
  using Wrench = state::WrenchT<S>;
  using Result = AllocationResultT<S>;

  /// Empty when `p` can be allocated for: p.check(), and every rotor carries a share of a
  /// pure thrust demand.
  static ParamError check(const QuadrotorParams& p) noexcept {
    if (const ParamError e = p.check()) return e;
    if (!(allocation_matrix(p).inverse().col(3).array() > 0.0).all())
      return {"vehicle", "rotors", "must each carry a share of a pure thrust demand"};
    return {};
  }
  /// No-throw construction: empty, with `error` set, when check(p) fails.
  static std::optional<AllocatorT> create(const QuadrotorParams& p, ParamError& error) noexcept {
    error = check(p);
    if (error) return std::nullopt;
    return AllocatorT(unchecked, p);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(p) fails.
  explicit AllocatorT(const QuadrotorParams& p) : AllocatorT(throw_if_error(check(p)), p) {}
#endif
  /// `p` must pass check(p).
  AllocatorT(Unchecked, const QuadrotorParams& p) noexcept {
    const Eigen::Matrix4d A = allocation_matrix(p);
    A_ = A.cast<S>();
    const Eigen::Matrix4d A_inv = A.inverse();  // columns tau_x, tau_y, tau_z, u_T
    Eigen::Matrix4d inverse;
    inverse << A_inv.col(3), A_inv.leftCols<3>();
    inverse_ = inverse.cast<S>();
    for (int i = 0; i < kRotors; ++i) {
      w2_min_(i) = static_cast<S>(p.rotors[i].speed_min_radps * p.rotors[i].speed_min_radps);
      w2_max_(i) = static_cast<S>(p.rotors[i].speed_max_radps * p.rotors[i].speed_max_radps);
    }
    // The inverse map's round-off scales with w2_max (a tolerance relative to w2_min would be
    // none at all for rotors that may stop). A demand within it of a limit is feasible (the
    // wrench of speeds at their limits must map back to them), and such a rotor is "at the limit".
    // 1e-9 in double; in float, 64 ulp (w2 ~ 4e5 there carries about 0.03 of round-off).
    const S tol_rel = std::max(S(1e-9), S(64) * std::numeric_limits<S>::epsilon());
    const RotorVector tol = tol_rel * w2_max_;
    w2_ok_lo_ = w2_min_ - tol;
    w2_ok_hi_ = w2_max_ + tol;
    at_limit_ = S(2) * tol;  // headroom within [w2_min + tol, w2_max - tol]
    per_newton_ = inverse_.col(0);  // all > 0 (check)
    // The limited path's per-rotor quotients, once: it then multiplies where it divided (up to
    // 48 divisions a call, most of its time, in a saturating flight).
    for (int i = 0; i < kRotors; ++i) {
      const double c = A_inv(i, 3);
      inv_per_newton_(i) = static_cast<S>(1.0 / c);
      u_lo_rotor_(i) = static_cast<S>(double(w2_min_(i)) / c);
      u_hi_rotor_(i) = static_cast<S>(double(w2_max_(i)) / c);
    }
    uniform_ = (u_lo_rotor_.array() == u_lo_rotor_(0)).all() && (u_hi_rotor_.array() == u_hi_rotor_(0)).all();
    // Thrust range reachable with zero torque: every rotor's w^2 = u_T * per_newton_ in range.
    thrust_min_N_ = S(0);
    thrust_max_N_ = std::numeric_limits<S>::infinity();
    for (int i = 0; i < kRotors; ++i) {
      if (per_newton_(i) > S(0)) {
        thrust_min_N_ = std::max(thrust_min_N_, w2_min_(i) / per_newton_(i));
        thrust_max_N_ = std::min(thrust_max_N_, w2_max_(i) / per_newton_(i));
      }
    }
  }

  /// Wrench -> rotor speeds. Exact when feasible; otherwise thrust, then roll/pitch, then yaw.
  Result allocate(const Wrench& demand) const noexcept {
    Result out;
    allocate(demand, out);
    return out;
  }
  /// The same into `out` (every field), which `demand` must not be part of. A loop that keeps
  /// its command in a member fills it this way: assigning the returned Result copied it with
  /// packet loads across the scalar stores that had just written it, each waiting for the
  /// store buffer (a third of the runner's own time a step).
  void allocate(const Wrench& demand, Result& out) const noexcept {
    // The demand in the Wrench's own order [u_T; tau], so that it is read as the four numbers
    // the controller has just stored (a packet load across them cannot be store-forwarded).
    const Vector4 u_tau(demand.u_T_N, demand.tau_Nm.x(), demand.tau_Nm.y(), demand.tau_Nm.z());
    const RotorVector w2 = inverse_ * u_tau;
    // Feasible when every rotor is in range. A comparison with a NaN is false, and a NaN or an
    // Inf in the demand makes every w2 NaN or infinite (Inf * 0 is NaN): such demands fail here.
    const RotorVector room = headroom(w2, w2_ok_lo_, w2_ok_hi_);
    if (all_nonnegative(room)) {
      out.demand_nonfinite = false;
      set_exact(w2, room, demand, out);  // the common case, with no forward map
      return;
    }
    allocate_limited(demand, out);
  }

  /// Eq. (4) forward: rotor speeds -> wrench.
  Wrench wrench_from_speeds(const RotorVector& w) const noexcept {
    const Vector4 y = A_ * w.cwiseAbs2();
    return Wrench{y(3), y.template head<3>()};
  }

  const Matrix4& matrix() const noexcept { return A_; }
  S thrust_min_N() const noexcept { return thrust_min_N_; }
  S thrust_max_N() const noexcept { return thrust_max_N_; }

 private:
  /// The rest of allocate(): a non-finite or an infeasible demand. Out of line, so that the
  /// common path above is not compiled around this one's registers and spills (-11 ns a step).
  /// allocate() found the demand out of range; a finite one is not mapped again.
  [[gnu::noinline]] void allocate_limited(const Wrench& demand, Result& out) const noexcept {
    // The demand as four scalars in registers: a vector of them on the stack, read back as
    // packets, stalls on the store buffer (a tenth of this function's time).
    S u_T = demand.u_T_N, tau_x = demand.tau_Nm.x(), tau_y = demand.tau_Nm.y(), tau_z = demand.tau_Nm.z();
    out.demand_nonfinite = false;
    if (!std::isfinite(((u_T + tau_x) + (tau_y + tau_z)))) {  // (or an overflowing sum)
      Vector4 u_tau(u_T, tau_x, tau_y, tau_z);
      out.demand_nonfinite = replace_nonfinite(u_tau);
      u_T = u_tau(0), tau_x = u_tau(1), tau_y = u_tau(2), tau_z = u_tau(3);
      const RotorVector w2 = inverse_ * u_tau;
      const RotorVector room = headroom(w2, w2_ok_lo_, w2_ok_hi_);
      if (all_nonnegative(room)) {  // feasible once the non-finite part is dropped
        set_exact(w2, room, Wrench{u_T, Eigen::Matrix<S, 3, 1>(tau_x, tau_y, tau_z)}, out);
        return;
      }
    }
    const RotorVector d_rp = inverse_.col(1) * tau_x + inverse_.col(2) * tau_y;
    const RotorVector d_y = inverse_.col(3) * tau_z;
    // 1. Roll/pitch: the largest fraction s for which some total thrust keeps every rotor in range.
    S u_lo = S(0), u_hi = S(0);
    const S s = roll_pitch_fraction(d_rp, u_lo, u_hi);
    // 2. Thrust: the feasible value nearest the demand.
    const S u = std::clamp(u_T, u_lo, u_hi);
    // 3. Yaw: what authority is left.
    const RotorVector x = u * per_newton_ + s * d_rp;
    const S y = feasible_fraction(x, d_y);
    out.roll_pitch_limited = s < S(1) && (tau_x != S(0) || tau_y != S(0));
    out.thrust_limited = u != u_T;
    out.yaw_limited = y < S(1) && tau_z != S(0);
    RotorVector w2 = x + y * d_y;
    if (!w2.allFinite()) {  // overflow from an absurd demand: thrust alone
      w2 = std::clamp(u_T, thrust_min_N_, thrust_max_N_) * per_newton_;
      out.roll_pitch_limited = out.yaw_limited = true;
    }
    w2 = w2.cwiseMax(w2_min_).cwiseMin(w2_max_);  // round-off only
    out.speed_radps = w2.cwiseSqrt();
    mark_saturated(headroom(w2, w2_ok_lo_, w2_ok_hi_), out);
    out.achieved = wrench_from_speeds(out.speed_radps);
    out.unallocated.u_T_N = u_T - out.achieved.u_T_N;
    out.unallocated.tau_Nm = Eigen::Matrix<S, 3, 1>(tau_x, tau_y, tau_z) - out.achieved.tau_Nm;
  }

  /// A feasible demand d with inverse map w2 (headroom `room`): met exactly, nothing lost.
  void set_exact(const RotorVector& w2, const RotorVector& room, const Wrench& d, Result& out) const noexcept {
    out.speed_radps = w2.cwiseMax(w2_min_).cwiseMin(w2_max_).cwiseSqrt();
    out.achieved = d;
    out.unallocated = Wrench{};
    out.saturated_rotors = 0;
    out.thrust_limited = out.roll_pitch_limited = out.yaw_limited = false;
    if (!all_above(room, at_limit_)) mark_saturated(room, out);
  }

  /// Rotor i is at a limit when its headroom inside the feasible range is at most at_limit_.
  void mark_saturated(const RotorVector& room, Result& out) const noexcept {
    unsigned bits = 0;
    for (int i = 0; i < kRotors; ++i) bits |= static_cast<unsigned>(room(i) <= at_limit_(i)) << i;
    out.saturated_rotors = static_cast<std::uint8_t>(bits);
  }

  static bool all_nonnegative(const RotorVector& v) noexcept {
    return (v(0) >= S(0)) & (v(1) >= S(0)) & (v(2) >= S(0)) & (v(3) >= S(0));  // no early exits
  }
  static bool all_above(const RotorVector& v, const RotorVector& t) noexcept {
    return (v(0) > t(0)) & (v(1) > t(1)) & (v(2) > t(2)) & (v(3) > t(3));
  }

  /// Distance of each w2 inside [lo, hi]: negative outside, NaN for a NaN w2.
  static RotorVector headroom(const RotorVector& w2, const RotorVector& lo, const RotorVector& hi) noexcept {
    return (w2 - lo).cwiseMin(hi - w2);
  }

  /// Replaces each non-finite component by zero; true when there was one (false when only
  /// their sum overflowed).
  static bool replace_nonfinite(Vector4& v) noexcept {
    bool any = false;
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(v(k))) {
        v(k) = S(0);
        any = true;
      }
    }
    return any;
  }

  /// Largest s in [0, 1] such that some thrust u puts w2_min <= u c + s d <= w2_max (c =
  /// per_newton_ > 0), with the interval [u_lo, u_hi] of such thrusts at that s. Exact: each
  /// rotor bounds u from both sides, (lo_i - s q_i) <= u <= (hi_j - s q_j) with lo, hi the
  /// rotor's thrust bounds u_lo_rotor_, u_hi_rotor_ and q = d / c, so every (i, j) pair bounds
  /// s by (hi_j - lo_i) / (q_j - q_i) when q_j > q_i.
  S roll_pitch_fraction(const RotorVector& d, S& u_lo, S& u_hi) const noexcept {
    const RotorVector q = d.cwiseProduct(inv_per_newton_);
    if (uniform_) {
      // Every rotor has the same thrust bounds L, H: the pair bound (H - L) / (q_j - q_i) is
      // least for the widest pair, and the sums below are extreme at q's extremes.
      const S q_min = q.minCoeff(), q_max = q.maxCoeff();
      const S b = u_hi_rotor_(0) - u_lo_rotor_(0), a = q_max - q_min;
      const S s_ = b < a ? b / a : S(1);  // b < a: the bound of Fraction, whose first is 1 / 1
      u_lo = u_lo_rotor_(0) - s_ * q_min;
      u_hi = u_hi_rotor_(0) - s_ * q_max;
      if (u_lo > u_hi) u_lo = u_hi = S(0.5) * (u_lo + u_hi);
      return s_;
    }
    Fraction s;
    for (int i = 0; i < kRotors; ++i) {
      for (int j = 0; j < kRotors; ++j) s.bound(u_hi_rotor_(j) - u_lo_rotor_(i), q(j) - q(i));
    }
    const S s_ = std::max(s.value(), S(0));
    u_lo = -std::numeric_limits<S>::infinity();
    u_hi = std::numeric_limits<S>::infinity();
    for (int i = 0; i < kRotors; ++i) {
      u_lo = std::max(u_lo, u_lo_rotor_(i) - s_ * q(i));
      u_hi = std::min(u_hi, u_hi_rotor_(i) - s_ * q(i));
    }
    if (u_lo > u_hi) u_lo = u_hi = S(0.5) * (u_lo + u_hi);  // round-off at the optimum
    return s_;
  }

  /// Largest s in [0, 1] with w2_min <= x + s d <= w2_max for every rotor (x is feasible).
  S feasible_fraction(const RotorVector& x, const RotorVector& d) const noexcept {
    // Each rotor's bound as a select, not a branch: the signs of d follow the yaw demand and
    // the rotor, and mispredicted they cost more than the arithmetic.
    const RotorVector b = (d.array() > S(0)).select(w2_max_ - x, x - w2_min_), a = d.cwiseAbs();
    Fraction s;
    for (int i = 0; i < kRotors; ++i) s.bound(b(i), a(i));
    return std::max(s.value(), S(0));
  }

  /// min(1, b_k / a_k) over the bounds with a_k > 0, kept as one fraction num / den (den > 0)
  /// and compared by cross-multiplication: one division at the end instead of one a bound.
  struct Fraction {
    S num = S(1), den = S(1);
    void bound(S b, S a) noexcept {
      // b / a < num / den; false for a NaN, as min() with a NaN quotient was.
      // As selects: which bound binds is data-dependent, so a branch here mispredicts.
      const bool take = (a > S(0)) & (b * den < num * a);
      num = take ? b : num;
      den = take ? a : den;
    }
    S value() const noexcept { return num / den; }
  };

  Matrix4 A_;
  Matrix4 inverse_;  ///< A^-1 with its columns in the Wrench's order u_T, tau_x, tau_y, tau_z
  RotorVector w2_min_, w2_max_, per_newton_;
  RotorVector inv_per_newton_;         ///< 1 / per_newton_
  RotorVector u_lo_rotor_, u_hi_rotor_;  ///< w2_min / per_newton_, w2_max / per_newton_: N of total thrust
  RotorVector w2_ok_lo_, w2_ok_hi_;    ///< feasible within these, allowing for round-off
  RotorVector at_limit_;               ///< headroom at or below this: the rotor is at its limit
  bool uniform_ = false;               ///< every rotor has the same u_lo_rotor_ and u_hi_rotor_
  S thrust_min_N_ = S(0), thrust_max_N_ = S(0);
};

using Allocator = AllocatorT<double>;
using AllocatorF = AllocatorT<float>;

}  // namespace geoflight::model
