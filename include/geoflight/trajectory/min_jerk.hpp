#pragma once
// Minimum-jerk trajectory through timed waypoints: the role MATLAB's minjerkpolytraj plays
// in the paper (section VI-A), turning the APF's waypoints (one every T_s = 10 ms) into a
// reference with the jerk and snap the geometric controller needs.
//
// Among all C^2 curves through p_k at t_k with v = a = 0 at both ends, the one minimising
// J = int |p'''|^2 dt is piecewise quintic (Euler-Lagrange: p^(6) = 0 between knots) with
// jerk and snap continuous at the interior knots (the natural conditions at a knot where
// v and a are free). Each segment is the quintic Hermite interpolant of (p, v, a) at its two
// ends; the interior knot velocities and accelerations follow from dJ/d(v_k, a_k) = 0, a
// symmetric positive definite block-tridiagonal system with 2x2 blocks. One O(n) block
// elimination serves x, y, z and yaw, since the matrix depends only on the knot times.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::trajectory {

using state::FlatReference;

/// Scalar S: the fit (construction: the block solve, the heap) is always worked out in
/// double; S is the scalar of what is stored and of evaluate(), so that MinJerkTrajectoryF
/// evaluates in float alone (noexcept, allocation-free, no double) on a single-precision
/// flight computer. MinJerkTrajectory (S = double) is the fit as it always was.
///
/// Time in S: each segment is a polynomial in segment-local time s = t - t_i, never in t, so
/// only t itself carries the magnitude of the mission clock. Its coefficients in S are those
/// of the same polynomial about the knot time rounded to S (re-expanded in double before they
/// are rounded), so that for a t representable in S the reference is the double spline at that
/// very t, up to the rounding of the coefficients and of s (one subtraction, exact for
/// t <= 2 t_i): the knot's own rounding (up to 7.6 us at 150 s) shifts nothing. What
/// float cannot avoid is the rounding of the clock: at t = 150 s a float resolves 2^-16 s
/// (15 us), so a t rounded to float reads the spline up to 7.6 us early or late, the same
/// shift in p, v, a, j and s (at 5 m/s, 38 um of position); it doubles with each doubling of
/// t (up to 31 us at 1000 s): knot times counted from the mission's start keep it small.
template <class S>
class MinJerkTrajectoryT {
 public:
  using Vector4 = Eigen::Matrix<S, 4, 1>;
  using Reference = state::FlatReferenceT<S>;

  /// times_s: strictly increasing t_k (s); positions_m: p_k (world NED, m); yaw_rad: psi_k
  /// (rad), either empty (yaw 0 throughout) or one per waypoint. Yaw waypoints are unwrapped
  /// so that each leg turns the short way; the reported yaw is continuous, not wrapped.
  /// Empty when the waypoints are consistent (where "MinJerkTrajectory"). In a scalar other
  /// than double the times must also stay strictly increasing once rounded to S (every
  /// segment keeps a length, and evaluate() can find it).
  static ParamError check(const std::vector<double>& times_s, const std::vector<Eigen::Vector3d>& positions_m,
                          const std::vector<double>& yaw_rad = {}) noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"MinJerkTrajectory", field, message}; };
    const std::size_t n = times_s.size();
    if (n < 2) return fail("times_s", "must hold at least 2 waypoints");
    if (positions_m.size() != n) return fail("positions_m", "must hold one position per time");
    if (!yaw_rad.empty() && yaw_rad.size() != n) return fail("yaw_rad", "must be empty or one per waypoint");
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(times_s[k])) return fail("times_s", "must be finite");
      if (!positions_m[k].allFinite()) return fail("positions_m", "must be finite");
      if (!yaw_rad.empty() && !std::isfinite(yaw_rad[k])) return fail("yaw_rad", "must be finite");
      if (k > 0 && !(times_s[k] > times_s[k - 1])) return fail("times_s", "must be strictly increasing");
      if (k > 0 && !(static_cast<S>(times_s[k]) > static_cast<S>(times_s[k - 1])))
        return fail("times_s", "must stay strictly increasing when rounded to the trajectory's scalar");
    }
    return {};
  }
  /// No-throw construction (it allocates): empty, with `error` set, when check() fails.
  static std::optional<MinJerkTrajectoryT> create(std::vector<double> times_s,
                                                  const std::vector<Eigen::Vector3d>& positions_m,
                                                  const std::vector<double>& yaw_rad, ParamError& error) {
    error = check(times_s, positions_m, yaw_rad);
    if (error) return std::nullopt;
    return MinJerkTrajectoryT(unchecked, std::move(times_s), positions_m, yaw_rad);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument on inconsistent input.
  MinJerkTrajectoryT(std::vector<double> times_s, const std::vector<Eigen::Vector3d>& positions_m,
                     const std::vector<double>& yaw_rad = {})
      : MinJerkTrajectoryT(throw_if_error(check(times_s, positions_m, yaw_rad)), std::move(times_s), positions_m,
                           yaw_rad) {}
#endif
  /// The waypoints must pass check().
  MinJerkTrajectoryT(Unchecked, std::vector<double>&& times_s, const std::vector<Eigen::Vector3d>& positions_m,
                     const std::vector<double>& yaw_rad) {
    const std::size_t n = times_s.size();
    Knots knots(n);
    for (std::size_t k = 0; k < n; ++k) knots.p[k].template head<3>() = positions_m[k];
    unwrap_yaw(yaw_rad, knots);
    solve_knot_derivatives(times_s, knots);
    std::vector<Segment<double>> fit = build_segments(times_s, knots);
    start_ = knots.p.front().template cast<S>();
    end_ = knots.p.back().template cast<S>();
    if constexpr (std::is_same_v<S, double>) {
      t_ = std::move(times_s);
      segments_ = std::move(fit);
    } else {
      t_.resize(n);
      segments_.resize(n - 1);
      for (std::size_t k = 0; k < n; ++k) t_[k] = static_cast<S>(times_s[k]);
      for (std::size_t i = 0; i + 1 < n; ++i) segments_[i] = rounded(fit[i], static_cast<double>(t_[i]) - times_s[i]);
    }
  }

  /// Reference at time t (s). On [t_0, t_end] the spline (at the ends v = a = 0, while jerk
  /// and snap are the one-sided values); before t_0 and after t_end (and for a NaN t: the
  /// start) it holds the end point with zero derivatives. O(log n), allocation-free.
  Reference evaluate(S t) const noexcept {
    if (!(t >= t_.front())) return hold(0);
    if (t > t_.back()) return hold(t_.size() - 1);
    // Segment i with t_i <= t < t_{i+1}; t_end itself closes the last segment.
    const std::size_t i = std::min(
        static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1,
        t_.size() - 2);
    // Each derivative is a polynomial in s = t - t_i with precomputed coefficients: no
    // division and no multiplications by the zeros of the differentiated basis.
    const Segment<S>& g = segments_[i];
    const S s1 = t - t_[i], s2 = s1 * s1, s3 = s2 * s1;
    const Eigen::Matrix<S, 6, 1> pw(S(1), s1, s2, s3, s2 * s2, s2 * s3);
    const Vector4 d0 = g.d0 * pw, d1 = g.d1 * pw.template head<5>(), d2 = g.d2 * pw.template head<4>();
    const Vector4 d3 = g.d3 * pw.template head<3>(), d4 = g.d4 * pw.template head<2>();
    Reference r;
    r.p = d0.template head<3>();
    r.v = d1.template head<3>();
    r.a = d2.template head<3>();
    r.j = d3.template head<3>();
    r.s = d4.template head<3>();
    r.yaw = d0(3);
    r.yaw_rate = d1(3);
    r.yaw_acc = d2(3);
    return r;
  }

  S start_time() const noexcept { return t_.front(); }
  S end_time() const noexcept { return t_.back(); }
  std::size_t num_waypoints() const noexcept { return t_.size(); }
  /// The knot times in S (for S other than double, rounded).
  const std::vector<S>& times() const noexcept { return t_; }

 private:
  // Per segment: rows x, y, z, yaw; column i multiplies tau^i, with tau = (t - t_k) / h_k.
  using Coefficients = Eigen::Matrix<double, 4, 6>;
  // The same polynomial and its derivatives up to snap in s = t - t_k: column i of d_m
  // multiplies s^i in the m-th derivative.
  template <class T>
  struct Segment {
    Eigen::Matrix<T, 4, 6> d0;
    Eigen::Matrix<T, 4, 5> d1;
    Eigen::Matrix<T, 4, 4> d2;
    Eigen::Matrix<T, 4, 3> d3;
    Eigen::Matrix<T, 4, 2> d4;
  };
  using Block = Eigen::Matrix2d;             // rows/cols: (v, a) of one knot
  using Rhs = Eigen::Matrix<double, 2, 4>;   // (v, a) x (x, y, z, yaw)

  struct Knots {
    explicit Knots(std::size_t n) : p(n, Eigen::Vector4d::Zero()), v(n, Eigen::Vector4d::Zero()),
                                    a(n, Eigen::Vector4d::Zero()) {}
    std::vector<Eigen::Vector4d> p, v, a;  // (x, y, z, yaw) at each knot
  };

  static void unwrap_yaw(const std::vector<double>& yaw, Knots& knots) {
    if (yaw.empty()) return;
    knots.p[0](3) = yaw[0];
    for (std::size_t k = 1; k < yaw.size(); ++k) {
      // Step to the nearest equivalent angle: remainder gives a result in [-pi, pi].
      knots.p[k](3) = knots.p[k - 1](3) + std::remainder(yaw[k] - yaw[k - 1], math::kTwoPi);
    }
  }

  // Gradient of (1/2) J with respect to (v_k, a_k), from integrating by parts on each
  // quintic: dJ/2 = sum over segments of [p''' d(p'') - p'''' d(p')] at its ends, so the rows
  // are (snap(t_k+) - snap(t_k-), jerk(t_k-) - jerk(t_k+)): zero is C^4 continuity. With
  // the segment's end values, jerk and snap at its ends are (h the duration, dP = p1 - p0)
  //   j0 h^3 = 60 dP - 36 h v0 - 24 h v1 - 9 h^2 a0 + 3 h^2 a1
  //   j1 h^3 = 60 dP - 24 h v0 - 36 h v1 - 3 h^2 a0 + 9 h^2 a1
  //   s0 h^4 = -360 dP + 192 h v0 + 168 h v1 + 36 h^2 a0 - 24 h^2 a1
  //   s1 h^4 = 360 dP - 168 h v0 - 192 h v1 - 24 h^2 a0 + 36 h^2 a1
  // A segment h contributes to its left knot's diagonal block DL, to its right knot's DR and
  // couples them by U (left rows, right columns) and U^T.
  static Block DL(double h) {
    Block B;
    B << 192.0 / (h * h * h), 36.0 / (h * h), 36.0 / (h * h), 9.0 / h;
    return B;
  }
  static Block DR(double h) {
    Block B;
    B << 192.0 / (h * h * h), -36.0 / (h * h), -36.0 / (h * h), 9.0 / h;
    return B;
  }
  static Block U(double h) {
    Block B;
    B << 168.0 / (h * h * h), -24.0 / (h * h), 24.0 / (h * h), -3.0 / h;
    return B;
  }

  static void solve_knot_derivatives(const std::vector<double>& t_, Knots& knots) {
    const std::size_t n = t_.size();
    if (n < 3) return;  // no interior knot: both ends are at rest
    const std::size_t m = n - 2;  // interior knots 1..n-2, unknown index k-1
    auto h = [&](std::size_t i) { return t_[i + 1] - t_[i]; };
    // Symmetric diagonal scaling by a local time T_k (unknowns v T, a T^2) equalises the
    // magnitudes of the blocks, which otherwise span 1/h^3 to 1/h.
    std::vector<Block> W(m);
    for (std::size_t k = 1; k <= n - 2; ++k) {
      const double T = 0.5 * (h(k - 1) + h(k));
      W[k - 1] = Eigen::Vector2d(T, T * T).asDiagonal();
      W[k - 1] = W[k - 1].inverse().eval();
    }
    // Block elimination (block LDL^T of an SPD matrix: stable without pivoting).
    std::vector<Block> Dinv(m), Uk(m);
    std::vector<Rhs> b(m);
    for (std::size_t k = 1; k <= n - 2; ++k) {
      const std::size_t idx = k - 1;
      const double hl = h(k - 1), hr = h(k);
      const Eigen::Vector4d dPl = knots.p[k] - knots.p[k - 1], dPr = knots.p[k + 1] - knots.p[k];
      Rhs rhs;
      rhs.row(0) = (360.0 / (hr * hr * hr * hr)) * dPr.transpose() +
                   (360.0 / (hl * hl * hl * hl)) * dPl.transpose();
      rhs.row(1) = (60.0 / (hr * hr * hr)) * dPr.transpose() - (60.0 / (hl * hl * hl)) * dPl.transpose();
      Block D = W[idx] * (DR(hl) + DL(hr)) * W[idx];
      rhs = W[idx] * rhs;
      if (idx + 1 < m) Uk[idx] = W[idx] * U(hr) * W[idx + 1];
      if (idx > 0) {
        const Block L = Uk[idx - 1].transpose();
        D -= L * Dinv[idx - 1] * Uk[idx - 1];
        rhs -= L * Dinv[idx - 1] * b[idx - 1];
      }
      Dinv[idx] = D.inverse();
      b[idx] = rhs;
    }
    Rhs y_next = Rhs::Zero();
    for (std::size_t idx = m; idx-- > 0;) {
      Rhs y = b[idx];
      if (idx + 1 < m) y -= Uk[idx] * y_next;
      y = (Dinv[idx] * y).eval();
      y_next = y;
      const Rhs x = W[idx] * y;  // back to (v, a)
      knots.v[idx + 1] = x.row(0).transpose();
      knots.a[idx + 1] = x.row(1).transpose();
    }
  }

  static std::vector<Segment<double>> build_segments(const std::vector<double>& t_, const Knots& k) {
    const std::size_t n = t_.size();
    std::vector<Segment<double>> segments(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double h = t_[i + 1] - t_[i];
      // Quintic Hermite in tau with scaled end derivatives V = v h, A = a h^2.
      const Eigen::Vector4d dP = k.p[i + 1] - k.p[i];
      const Eigen::Vector4d V0 = k.v[i] * h, V1 = k.v[i + 1] * h;
      const Eigen::Vector4d A0 = k.a[i] * (h * h), A1 = k.a[i + 1] * (h * h);
      Coefficients c;
      c.col(0) = k.p[i];
      c.col(1) = V0;
      c.col(2) = 0.5 * A0;
      c.col(3) = 10.0 * dP - 6.0 * V0 - 4.0 * V1 - 1.5 * A0 + 0.5 * A1;
      c.col(4) = -15.0 * dP + 8.0 * V0 + 7.0 * V1 + 1.5 * A0 - A1;
      c.col(5) = 6.0 * dP - 3.0 * V0 - 3.0 * V1 - 0.5 * A0 + 0.5 * A1;
      // tau^j = s^j / h^j.
      Coefficients a;
      double hj = 1.0;
      for (int j = 0; j < 6; ++j, hj *= h) a.col(j) = c.col(j) / hj;
      segments[i] = derivatives(a);
    }
    return segments;
  }

  /// The coefficients of p and its derivatives up to snap, from those of p in s (column j
  /// multiplies s^j): d^m/ds^m s^j = j!/(j-m)! s^(j-m).
  static Segment<double> derivatives(const Coefficients& a) {
    Segment<double> g;
    for (int j = 0; j < 6; ++j) g.d0.col(j) = a.col(j);
    for (int j = 0; j < 5; ++j) g.d1.col(j) = (j + 1.0) * a.col(j + 1);
    for (int j = 0; j < 4; ++j) g.d2.col(j) = (j + 1.0) * (j + 2.0) * a.col(j + 2);
    for (int j = 0; j < 3; ++j) g.d3.col(j) = (j + 1.0) * (j + 2.0) * (j + 3.0) * a.col(j + 3);
    for (int j = 0; j < 2; ++j) g.d4.col(j) = (j + 1.0) * (j + 2.0) * (j + 3.0) * (j + 4.0) * a.col(j + 4);
    return g;
  }

  /// Segment g, whose polynomial is in s = t - t_i, about t_i + delta instead (t_i rounded to
  /// S: evaluate() forms s from the rounded knot), rounded to S once that is done in double.
  static Segment<S> rounded(const Segment<double>& g, double delta) {
    Coefficients a = g.d0;
    // Taylor shift: the coefficients of p(s' + delta), by repeated synthetic division.
    if (delta != 0.0) {
      for (int i = 0; i < 5; ++i)
        for (int j = 4; j >= i; --j) a.col(j) += delta * a.col(j + 1);
    }
    const Segment<double> d = derivatives(a);
    return {d.d0.template cast<S>(), d.d1.template cast<S>(), d.d2.template cast<S>(), d.d3.template cast<S>(),
            d.d4.template cast<S>()};
  }

  Reference hold(std::size_t knot) const noexcept {
    Reference r;
    const Vector4& p = knot == 0 ? start_ : end_;
    r.p = p.template head<3>();
    r.yaw = p(3);
    return r;
  }

  std::vector<S> t_;
  std::vector<Segment<S>> segments_;
  Vector4 start_ = Vector4::Zero(), end_ = Vector4::Zero();
};

using MinJerkTrajectory = MinJerkTrajectoryT<double>;
using MinJerkTrajectoryF = MinJerkTrajectoryT<float>;

}  // namespace geoflight::trajectory
