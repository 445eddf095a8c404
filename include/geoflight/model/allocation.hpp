#pragma once
// Inverse of eq. (4): wrench (u_T, tau) -> rotor speeds, within the rotor speed limits.
//
// When the demand cannot be met exactly, priorities follow PX4's spirit: total thrust is kept
// first (clamped to what the rotors can give), then roll/pitch torque (scaled down along its
// own direction), and yaw torque is given up first. What could not be allocated is reported.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "geoflight/model/quadrotor.hpp"
#include "geoflight/model/wrench.hpp"

namespace geoflight::model {

struct AllocationResult {
  RotorVector speed_radps = RotorVector::Zero();  ///< commanded rotor speeds, within limits
  Wrench achieved;                                ///< the wrench those speeds produce
  Wrench unallocated;                             ///< demanded minus achieved
  std::uint8_t saturated_rotors = 0;  ///< bit i set: rotor i sits at its min or max speed
  bool thrust_limited = false;
  bool roll_pitch_limited = false;
  bool yaw_limited = false;
  bool demand_nonfinite = false;  ///< a non-finite demand component was replaced by zero
  bool saturated() const noexcept { return thrust_limited || roll_pitch_limited || yaw_limited; }
};

class Allocator {
 public:
  explicit Allocator(const QuadrotorParams& p) {
    p.validate();
    A_ = allocation_matrix(p);
    A_inv_ = A_.inverse();
    for (int i = 0; i < kRotors; ++i) {
      w2_min_(i) = p.rotors[i].speed_min_radps * p.rotors[i].speed_min_radps;
      w2_max_(i) = p.rotors[i].speed_max_radps * p.rotors[i].speed_max_radps;
    }
    per_newton_ = A_inv_.col(3);
    // Thrust range reachable with zero torque: every rotor's w^2 = u_T * per_newton_ in range.
    thrust_min_N_ = 0.0;
    thrust_max_N_ = INFINITY;
    for (int i = 0; i < kRotors; ++i) {
      if (per_newton_(i) > 0.0) {
        thrust_min_N_ = std::max(thrust_min_N_, w2_min_(i) / per_newton_(i));
        thrust_max_N_ = std::min(thrust_max_N_, w2_max_(i) / per_newton_(i));
      }
    }
  }

  /// Wrench -> rotor speeds. Exact when feasible; otherwise thrust, then roll/pitch, then yaw.
  AllocationResult allocate(const Wrench& demand) const noexcept {
    AllocationResult out;
    Wrench d = demand;
    if (!std::isfinite(d.u_T_N)) {
      d.u_T_N = 0.0;
      out.demand_nonfinite = true;
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(d.tau_Nm(k))) {
        d.tau_Nm(k) = 0.0;
        out.demand_nonfinite = true;
      }
    }
    RotorVector w2 = A_inv_ * Eigen::Vector4d(d.tau_Nm.x(), d.tau_Nm.y(), d.tau_Nm.z(), d.u_T_N);
    if (!((w2.array() >= w2_min_.array()).all() && (w2.array() <= w2_max_.array()).all())) {
      // Stage 1: thrust alone, clamped to the zero-torque thrust range.
      const double u = std::clamp(d.u_T_N, thrust_min_N_, thrust_max_N_);
      out.thrust_limited = (u != d.u_T_N);
      // Stages 2 and 3: the largest roll/pitch fraction s for which some yaw fraction y keeps
      // every rotor in range, then the largest such y.
      const RotorVector x0 = u * per_newton_;
      const RotorVector d_rp = A_inv_.col(0) * d.tau_Nm.x() + A_inv_.col(1) * d.tau_Nm.y();
      const RotorVector d_y = A_inv_.col(2) * d.tau_Nm.z();
      double s = 0.0, y = 0.0;
      fractions(x0, d_rp, d_y, s, y);
      out.roll_pitch_limited = s < 1.0 && (d.tau_Nm.x() != 0.0 || d.tau_Nm.y() != 0.0);
      out.yaw_limited = y < 1.0 && d.tau_Nm.z() != 0.0;
      w2 = x0 + s * d_rp + y * d_y;
    }
    for (int i = 0; i < kRotors; ++i) {
      const double c = std::clamp(w2(i), w2_min_(i), w2_max_(i));  // round-off only
      out.speed_radps(i) = std::sqrt(c);
      if (c <= w2_min_(i) * (1.0 + 1e-12) || c >= w2_max_(i) * (1.0 - 1e-12))
        out.saturated_rotors |= static_cast<std::uint8_t>(1u << i);
    }
    out.achieved = wrench_from_speeds(out.speed_radps);
    out.unallocated.u_T_N = d.u_T_N - out.achieved.u_T_N;
    out.unallocated.tau_Nm = d.tau_Nm - out.achieved.tau_Nm;
    return out;
  }

  /// Eq. (4) forward: rotor speeds -> wrench.
  Wrench wrench_from_speeds(const RotorVector& w) const noexcept {
    const Eigen::Vector4d y = A_ * w.cwiseAbs2();
    return Wrench{y(3), y.head<3>()};
  }

  const Eigen::Matrix4d& matrix() const noexcept { return A_; }
  double thrust_min_N() const noexcept { return thrust_min_N_; }
  double thrust_max_N() const noexcept { return thrust_max_N_; }

 private:
  /// Lexicographic maximum of (s, y) in [0, 1]^2 subject to w2_min <= x0 + s d_s + y d_y <=
  /// w2_max, where x0 is feasible. Exact, by Fourier-Motzkin elimination of y: every pair of
  /// an upper and a lower bound on y gives one linear bound on s.
  void fractions(const RotorVector& x0, const RotorVector& d_s, const RotorVector& d_y, double& s_out,
                 double& y_out) const noexcept {
    // Rows a s + b y <= r: rotor upper and lower limits, then y <= 1 and -y <= 0.
    constexpr int n = 2 * kRotors + 2;
    double a[n], b[n], r[n];
    for (int i = 0; i < kRotors; ++i) {
      a[i] = d_s(i), b[i] = d_y(i), r[i] = w2_max_(i) - x0(i);
      a[kRotors + i] = -d_s(i), b[kRotors + i] = -d_y(i), r[kRotors + i] = x0(i) - w2_min_(i);
    }
    a[n - 2] = 0.0, b[n - 2] = 1.0, r[n - 2] = 1.0;
    a[n - 1] = 0.0, b[n - 1] = -1.0, r[n - 1] = 0.0;
    double s = 1.0;
    for (int i = 0; i < n; ++i) {
      if (b[i] == 0.0) {
        if (a[i] > 0.0) s = std::min(s, r[i] / a[i]);
        continue;
      }
      if (b[i] < 0.0) continue;
      for (int j = 0; j < n; ++j) {  // i bounds y from above, j from below
        if (!(b[j] < 0.0)) continue;
        const double alpha = a[i] / b[i] - a[j] / b[j];
        const double beta = r[i] / b[i] - r[j] / b[j];
        if (alpha > 0.0) s = std::min(s, beta / alpha);
      }
    }
    s = std::max(s, 0.0);
    double y_hi = 1.0, y_lo = 0.0;
    for (int i = 0; i < n; ++i) {
      if (b[i] > 0.0) y_hi = std::min(y_hi, (r[i] - a[i] * s) / b[i]);
      else if (b[i] < 0.0) y_lo = std::max(y_lo, (r[i] - a[i] * s) / b[i]);
    }
    s_out = s;
    y_out = std::clamp(y_hi, 0.0, 1.0);
    (void)y_lo;  // equals y_hi at the optimum up to round-off when s is limited
  }

  Eigen::Matrix4d A_, A_inv_;
  RotorVector w2_min_, w2_max_, per_newton_;
  double thrust_min_N_ = 0.0, thrust_max_N_ = 0.0;
};

}  // namespace geoflight::model
