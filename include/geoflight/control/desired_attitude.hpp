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
//
// The rates come from constraints, not from differentiating the cross products. With
// R_d = [b1 b2 b3], n = |F_d| and y_c = [-sin psi, cos psi, 0] (so x_c' = psi' y_c):
//   b3' = w_y b1 - w_x b2 and b3' = (I - b3 b3^T) F_d' / n   ->  w_x = -b2.F_d' / n,  w_y = b1.F_d' / n
//   b2 . x_c = 0, b1 . x_c = |z_b,d x x_c| = S                ->  w_z S = w_x (b3.x_c) + psi' b2.y_c
// and their time derivatives, using b1' = w_z b2 - w_y b3, b2' = w_x b3 - w_z b1 and
// b.b3'' = (b.F_d'' - 2 n' b.b3') / n for b orthogonal to b3, with n' = b3.F_d'.

#include <Eigen/Core>
#include <cmath>

namespace geoflight::control {

struct DesiredAttitude {
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_dot_d = Eigen::Vector3d::Zero();
  bool heading_singular = false;
  bool finite = true;  ///< R_d, omega_d and omega_dot_d are all finite
};

/// The heading angle psi with its rates, and its cosine and sine (a caller whose psi rarely
/// changes can keep them rather than call the trigonometric functions each cycle).
struct Heading {
  double cos_psi = 1.0, sin_psi = 0.0;
  double rate_radps = 0.0, acc_radps2 = 0.0;
};

inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, const Heading& heading,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  constexpr double kSingular = 1e-6;  // |z_b,d x x_c| below this: heading undefined
  DesiredAttitude out;
  const double c = heading.cos_psi, s = heading.sin_psi;
  double dpsi = heading.rate_radps, ddpsi = heading.acc_radps2;
  // y_b,d is the direction of F_d x x_c: normalising that (rather than z_b,d x x_c) lets the
  // two square roots and divisions run side by side instead of one after the other. With
  // x_c = [c, s, 0] and y_c = [-s, c, 0] horizontal, F_d x x_c = [-F_z s, F_z c, F_x s - F_y c]
  // and every product with x_c or y_c has two terms.
  const double F2 = F.squaredNorm();
  const double Cz = F.x() * s - F.y() * c;
  double n = 0.0, inv_n = 0.0, n_C = 0.0, inv_n_C = 0.0;
  Eigen::Vector3d b1, b2, b3;
  // b3 = F_d / |F_d|, b2 = C / |C|, b1 = b2 x b3, for either heading's C = F_d x x_c.
  auto frame = [&](const Eigen::Vector3d& C, double C2) {
    // 1/|v| = |v| (1/|v|^2): the division runs beside the square root, not after it.
    n = std::sqrt(F2);
    n_C = std::sqrt(C2);
    inv_n = n * (1.0 / F2);
    inv_n_C = n_C * (1.0 / C2);
    b3 = F * inv_n;
    b2 = C * inv_n_C;
    b1 = b2.cross(b3);
  };
  double S = 0.0, b3_xc = 0.0, b1_yc = 0.0, b2_yc = 0.0, b3_yc = 0.0;
  const double C2 = F.z() * F.z() + Cz * Cz;
  out.heading_singular = C2 < kSingular * kSingular * F2;
  if (!out.heading_singular) {
    frame(Eigen::Vector3d(-F.z() * s, F.z() * c, Cz), C2);
    S = n_C * inv_n;  // b1 . x_c = |F_d x x_c| / |F_d|
    b3_xc = (F.x() * c + F.y() * s) * inv_n;
    b3_yc = -Cz * inv_n;
    b2_yc = F.z() * inv_n_C;  // C . y_c = F_z
    b1_yc = b1.y() * c - b1.x() * s;
  } else {
    Eigen::Vector3d xc = fallback_heading;
    // A fallback parallel to z_b,d too: any axis orthogonal to it will do.
    if (F.cross(xc).squaredNorm() < kSingular * kSingular * F2) xc = F.unitOrthogonal();
    dpsi = ddpsi = 0.0;  // and the y_c terms drop out with them
    const Eigen::Vector3d C = F.cross(xc);
    frame(C, C.squaredNorm());
    S = b1.dot(xc);
    b3_xc = b3.dot(xc);
  }
  out.R_d.col(0) = b1;
  out.R_d.col(1) = b2;
  out.R_d.col(2) = b3;

  const double inv_S = n * inv_n_C;  // S = |F_d x x_c| / |F_d|
  const double dn = b3.dot(dF);
  const double wx = -b2.dot(dF) * inv_n;
  const double wy = b1.dot(dF) * inv_n;
  const double wz = (wx * b3_xc + dpsi * b2_yc) * inv_S;
  out.omega_d = Eigen::Vector3d(wx, wy, wz);

  // w_x' = -b2'.b3' - b2.b3'' with b2'.b3' = -w_z w_y; likewise w_y' = b1'.b3' + b1.b3''.
  const double dwx = wy * wz - (b2.dot(ddF) + 2.0 * dn * wx) * inv_n;
  const double dwy = -wx * wz + (b1.dot(ddF) - 2.0 * dn * wy) * inv_n;
  // (w_z S)' = w_x' b3.x_c + w_x (b3'.x_c + psi' b3.y_c) + psi' b2'.y_c + psi'' b2.y_c, with
  // b3'.x_c = w_y S, and S' = b1'.x_c + psi' b1.y_c = -w_y b3.x_c + psi' b1.y_c.
  const double dS = -wy * b3_xc + dpsi * b1_yc;
  const double dN = (dwx * b3_xc + wx * wy * S) + (dpsi * (2.0 * wx * b3_yc - wz * b1_yc) + ddpsi * b2_yc);
  const double dwz = (dN - wz * dS) * inv_S;
  out.omega_dot_d = Eigen::Vector3d(dwx, dwy, dwz);
  // One sum of numbers still in registers: a NaN or an overflow anywhere shows in it.
  out.finite = std::isfinite(((wx + wy) + (wz + dwx)) + ((dwy + dwz) + (b1 + b2 + b3).sum()));
  return out;
}

/// The same with psi itself.
inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, double psi, double dpsi, double ddpsi,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  return desired_attitude(F, dF, ddF, Heading{std::cos(psi), std::sin(psi), dpsi, ddpsi}, fallback_heading);
}

}  // namespace geoflight::control
