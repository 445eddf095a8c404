#pragma once
// R_d of eq. (8) from the desired thrust vector F_d (world, N) and the heading angle psi,
// with its angular velocity omega_d and acceleration omega_dot_d (both in the R_d frame),
// from the first two time derivatives of F_d and psi.
//
//   z_b,d = F_d / |F_d|,  y_b,d = z_b,d x x_c / |z_b,d x x_c|,  x_b,d = y_b,d x z_b,d,
//   x_c = [cos psi, sin psi, 0];  R_d' = R_d S(omega_d),  R_d'' = R_d (S(omega_d)^2 + S(omega_dot_d)).
//
// The paper's eq. (8) writes the first column as S(y_b,d) y_b,d, which is zero; the intended
// column is S(y_b,d) z_b,d. When x_c is (nearly) parallel to z_b,d the heading is undefined:
// the caller's fallback heading is used instead, with its derivatives taken as zero.

#include <Eigen/Core>
#include <cmath>

#include "geoflight/math/so3.hpp"
#include "geoflight/math/unit_vector.hpp"

namespace geoflight::control {

struct DesiredAttitude {
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_d = Eigen::Vector3d::Zero();
  bool heading_singular = false;
};

inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, double psi, double dpsi, double ddpsi,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  constexpr double kSingular = 1e-6;  // |z_b,d x x_c| below this: heading undefined
  DesiredAttitude out;
  const math::UnitVectorDerivatives b3 = math::normalize_with_derivatives(F, dF, ddF);
  const double c = std::cos(psi), s = std::sin(psi);
  Eigen::Vector3d xc(c, s, 0.0);
  Eigen::Vector3d dxc = dpsi * Eigen::Vector3d(-s, c, 0.0);
  Eigen::Vector3d ddxc = ddpsi * Eigen::Vector3d(-s, c, 0.0) - dpsi * dpsi * xc;
  Eigen::Vector3d C = b3.u.cross(xc);
  if (C.squaredNorm() < kSingular * kSingular) {
    out.heading_singular = true;
    xc = fallback_heading;
    // A fallback parallel to z_b,d too: any axis orthogonal to it will do.
    if (b3.u.cross(xc).squaredNorm() < kSingular * kSingular) xc = b3.u.unitOrthogonal();
    dxc.setZero();
    ddxc.setZero();
    C = b3.u.cross(xc);
  }
  const Eigen::Vector3d dC = b3.du.cross(xc) + b3.u.cross(dxc);
  const Eigen::Vector3d ddC = b3.ddu.cross(xc) + 2.0 * b3.du.cross(dxc) + b3.u.cross(ddxc);
  const math::UnitVectorDerivatives b2 = math::normalize_with_derivatives(C, dC, ddC);
  const Eigen::Vector3d b1 = b2.u.cross(b3.u);
  out.R_d.col(0) = b1;
  out.R_d.col(1) = b2.u;
  out.R_d.col(2) = b3.u;
  // omega_d = vee(R_d^T R_d'): R_d^T R_d' is skew, so each component is one dot product
  // (b1 . b2' = -b2 . b1' since b1 . b2 = 0).
  out.omega_d = Eigen::Vector3d(b3.u.dot(b2.du), b1.dot(b3.du), -b1.dot(b2.du));
  // R_d' = R_d S(omega_d) gives b1' without differentiating the cross product.
  const Eigen::Vector3d db1 = out.omega_d.z() * b2.u - out.omega_d.y() * b3.u;
  // omega_dot_d = vee(R_d^T R_d''), its skew part; the second derivatives of b_i . b_j = 0
  // turn each component into one second-derivative dot product plus one first-derivative one.
  out.omega_dot_d = Eigen::Vector3d(b3.u.dot(b2.ddu) + b2.du.dot(b3.du), b1.dot(b3.ddu) + db1.dot(b3.du),
                                    -b1.dot(b2.ddu) - db1.dot(b2.du));
  return out;
}

}  // namespace geoflight::control
