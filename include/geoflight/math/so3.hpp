#pragma once
// SO(3) maths: the paper's S(.) (hat) and (.)^vee, exponential and logarithm maps, and the
// projection of a near-rotation back onto SO(3). Header-only, fixed-size, allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geoflight/math/constants.hpp"

namespace geoflight::math {

/// S(w): the skew-symmetric matrix with S(w) x = w x x (paper, eq. 5).
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) noexcept {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

/// (.)^vee: the inverse of hat. Reads the skew-symmetric part; symmetric parts are ignored.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& S) noexcept {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

/// exp: so(3) -> SO(3) by Rodrigues' formula, with Taylor series near zero so that the
/// result is accurate to machine precision for any angle.
inline Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi) noexcept {
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b;  // sin(t)/t and (1 - cos t)/t^2
  if (t < 1e-4) {
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Eigen::Matrix3d W = hat(phi);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

/// log: SO(3) -> so(3), the rotation vector with angle in [0, pi]. Exact near pi too
/// (where the skew part vanishes) by reading the axis from the symmetric part.
inline Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) noexcept {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double t = std::acos(c);
  const Eigen::Vector3d s = vee(R);  // sin(t) * axis
  if (t < 1e-4) {
    return (1.0 + t * t / 6.0) * s;
  }
  if (t < kPi - 1e-4) {
    return (t / std::sin(t)) * s;
  }
  // Near pi: R = 2 a a^T - I (+ O(pi - t)); take the largest diagonal for stability.
  const Eigen::Matrix3d B = 0.5 * (R + Eigen::Matrix3d::Identity());
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  axis.normalize();
  if (axis.dot(s) < 0.0) axis = -axis;  // keep the sign that the small skew part gives
  return t * axis;
}

/// Closest rotation in the Frobenius norm (polar factor) for a matrix already near SO(3),
/// by Bjorck-Bowie iteration R <- R (3 I - R^T R) / 2. Converges quadratically: two
/// iterations take an orthogonality defect of 1e-6 to round-off. Used after every RK4 step.
/// In the scalar S of R (a float controller projects its own R_d).
template <class S>
Eigen::Matrix<S, 3, 3> project_to_so3(const Eigen::Matrix<S, 3, 3>& R, int iterations = 2) noexcept {
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  Matrix3 Q = R;
  for (int i = 0; i < iterations; ++i) {
    Q = S(0.5) * Q * (S(3) * Matrix3::Identity() - Q.transpose() * Q);
  }
  return Q;
}
/// Double, for any Eigen expression that converts to a 3x3 double matrix.
inline Eigen::Matrix3d project_to_so3(const Eigen::Matrix3d& R, int iterations = 2) noexcept {
  return project_to_so3<double>(R, iterations);
}

/// ||R^T R - I||_F: how far a matrix is from being orthogonal.
inline double orthogonality_error(const Eigen::Matrix3d& R) noexcept {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
}

/// Angle of the rotation R1^T R2, in [0, pi].
inline double rotation_angle_between(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) noexcept {
  const double c = std::clamp(0.5 * ((R1.transpose() * R2).trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

/// Z-Y-X (yaw psi, pitch theta, roll phi) rotation, body to world: the paper's eq. (3).
inline Eigen::Matrix3d rotation_from_euler(double phi, double theta, double psi) noexcept {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Yaw angle psi of a body-to-world rotation (heading of x_b projected on the ground plane).
template <class S>
S yaw_of(const Eigen::Matrix<S, 3, 3>& R) noexcept {
  return std::atan2(R(1, 0), R(0, 0));
}
inline double yaw_of(const Eigen::Matrix3d& R) noexcept { return yaw_of<double>(R); }

}  // namespace geoflight::math
