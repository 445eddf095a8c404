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
#include <utility>
#include <vector>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::trajectory {

using state::FlatReference;

class MinJerkTrajectory {
 public:
  /// times_s: strictly increasing t_k (s); positions_m: p_k (world NED, m); yaw_rad: psi_k
  /// (rad), either empty (yaw 0 throughout) or one per waypoint. Yaw waypoints are unwrapped
  /// so that each leg turns the short way; the reported yaw is continuous, not wrapped.
  /// Empty when the waypoints are consistent (where "MinJerkTrajectory").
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
    }
    return {};
  }
  /// No-throw construction (it allocates): empty, with `error` set, when check() fails.
  static std::optional<MinJerkTrajectory> create(std::vector<double> times_s,
                                                 const std::vector<Eigen::Vector3d>& positions_m,
                                                 const std::vector<double>& yaw_rad, ParamError& error) {
    error = check(times_s, positions_m, yaw_rad);
    if (error) return std::nullopt;
    return MinJerkTrajectory(unchecked, std::move(times_s), positions_m, yaw_rad);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument on inconsistent input.
  MinJerkTrajectory(std::vector<double> times_s, const std::vector<Eigen::Vector3d>& positions_m,
                    const std::vector<double>& yaw_rad = {})
      : MinJerkTrajectory(throw_if_error(check(times_s, positions_m, yaw_rad)), std::move(times_s), positions_m,
                          yaw_rad) {}
#endif
  /// The waypoints must pass check().
  MinJerkTrajectory(Unchecked, std::vector<double>&& times_s, const std::vector<Eigen::Vector3d>& positions_m,
                    const std::vector<double>& yaw_rad)
      : t_(std::move(times_s)) {
    const std::size_t n = t_.size();
    Knots knots(n);
    for (std::size_t k = 0; k < n; ++k) knots.p[k].head<3>() = positions_m[k];
    unwrap_yaw(yaw_rad, knots);
    solve_knot_derivatives(knots);
    build_segments(knots);
  }

  /// Reference at time t (s). On [t_0, t_end] the spline (at the ends v = a = 0, while jerk
  /// and snap are the one-sided values); before t_0 and after t_end (and for a NaN t: the
  /// start) it holds the end point with zero derivatives. O(log n), allocation-free.
  FlatReference evaluate(double t) const noexcept {
    if (!(t >= t_.front())) return hold(0);
    if (t > t_.back()) return hold(t_.size() - 1);
    // Segment i with t_i <= t < t_{i+1}; t_end itself closes the last segment.
    const std::size_t i = std::min(
        static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1,
        t_.size() - 2);
    // Each derivative is a polynomial in s = t - t_i with precomputed coefficients: no
    // division and no multiplications by the zeros of the differentiated basis.
    const Segment& g = segments_[i];
    const double s1 = t - t_[i], s2 = s1 * s1, s3 = s2 * s1;
    const Eigen::Matrix<double, 6, 1> pw(1.0, s1, s2, s3, s2 * s2, s2 * s3);
    const Eigen::Vector4d d0 = g.d0 * pw, d1 = g.d1 * pw.head<5>(), d2 = g.d2 * pw.head<4>();
    const Eigen::Vector4d d3 = g.d3 * pw.head<3>(), d4 = g.d4 * pw.head<2>();
    FlatReference r;
    r.p = d0.head<3>();
    r.v = d1.head<3>();
    r.a = d2.head<3>();
    r.j = d3.head<3>();
    r.s = d4.head<3>();
    r.yaw = d0(3);
    r.yaw_rate = d1(3);
    r.yaw_acc = d2(3);
    return r;
  }

  double start_time() const noexcept { return t_.front(); }
  double end_time() const noexcept { return t_.back(); }
  std::size_t num_waypoints() const noexcept { return t_.size(); }
  const std::vector<double>& times() const noexcept { return t_; }

 private:
  // Per segment: rows x, y, z, yaw; column i multiplies tau^i, with tau = (t - t_k) / h_k.
  using Coefficients = Eigen::Matrix<double, 4, 6>;
  // The same polynomial and its derivatives up to snap in s = t - t_k: column i of d_m
  // multiplies s^i in the m-th derivative.
  struct Segment {
    Eigen::Matrix<double, 4, 6> d0;
    Eigen::Matrix<double, 4, 5> d1;
    Eigen::Matrix<double, 4, 4> d2;
    Eigen::Matrix<double, 4, 3> d3;
    Eigen::Matrix<double, 4, 2> d4;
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

  void solve_knot_derivatives(Knots& knots) const {
    const std::size_t n = t_.size();
    if (n < 3) return;  // no interior knot: both ends are at rest
    const std::size_t m = n - 2;  // interior knots 1..n-2, unknown index k-1
    auto h = [&](std::size_t i) { return t_[i + 1] - t_[i]; };
    // Symmetric diagonal scaling by a local time T_k (unknowns v T, a T^2) equalises the
    // magnitudes of the blocks, which otherwise span 1/h^3 to 1/h.
    std::vector<Block> S(m);
    for (std::size_t k = 1; k <= n - 2; ++k) {
      const double T = 0.5 * (h(k - 1) + h(k));
      S[k - 1] = Eigen::Vector2d(T, T * T).asDiagonal();
      S[k - 1] = S[k - 1].inverse().eval();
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
      Block D = S[idx] * (DR(hl) + DL(hr)) * S[idx];
      rhs = S[idx] * rhs;
      if (idx + 1 < m) Uk[idx] = S[idx] * U(hr) * S[idx + 1];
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
      const Rhs x = S[idx] * y;  // back to (v, a)
      knots.v[idx + 1] = x.row(0).transpose();
      knots.a[idx + 1] = x.row(1).transpose();
    }
  }

  void build_segments(const Knots& k) {
    const std::size_t n = t_.size();
    segments_.resize(n - 1);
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
      // tau^j = s^j / h^j, and d^m/ds^m s^j = j!/(j-m)! s^(j-m).
      Segment& g = segments_[i];
      Coefficients a;
      double hj = 1.0;
      for (int j = 0; j < 6; ++j, hj *= h) a.col(j) = c.col(j) / hj;
      for (int j = 0; j < 6; ++j) g.d0.col(j) = a.col(j);
      for (int j = 0; j < 5; ++j) g.d1.col(j) = (j + 1.0) * a.col(j + 1);
      for (int j = 0; j < 4; ++j) g.d2.col(j) = (j + 1.0) * (j + 2.0) * a.col(j + 2);
      for (int j = 0; j < 3; ++j) g.d3.col(j) = (j + 1.0) * (j + 2.0) * (j + 3.0) * a.col(j + 3);
      for (int j = 0; j < 2; ++j) g.d4.col(j) = (j + 1.0) * (j + 2.0) * (j + 3.0) * (j + 4.0) * a.col(j + 4);
    }
    start_ = k.p.front();
    end_ = k.p.back();
  }

  FlatReference hold(std::size_t knot) const noexcept {
    FlatReference r;
    const Eigen::Vector4d& p = knot == 0 ? start_ : end_;
    r.p = p.head<3>();
    r.yaw = p(3);
    return r;
  }

  std::vector<double> t_;
  std::vector<Segment> segments_;
  Eigen::Vector4d start_ = Eigen::Vector4d::Zero(), end_ = Eigen::Vector4d::Zero();
};

}  // namespace geoflight::trajectory
