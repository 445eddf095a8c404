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
#include <Eigen/Geometry>  // cross(), unitOrthogonal()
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

namespace detail {

constexpr double kSingularHeading = 1e-6;  ///< |z_b,d x x_c| below this: heading undefined

/// R_d and its rates from the unnormalised columns F_d, C = F_d x x_c and B = C x F_d
/// (b3 = F_d / |F_d|, b2 = C / |C|, b1 = B / (|C| |F_d|) since C is orthogonal to F_d): every
/// product with them runs while the square roots and divisions are in flight, and the norms
/// scale the results last. x_c and y_c enter only through the given products with them.
inline DesiredAttitude from_unnormalised(const Eigen::Vector3d& F, double F2, const Eigen::Vector3d& C, double C2,
                                         double F_xc, double F_yc, double C_yc, const Eigen::Vector3d& y_c,
                                         const Eigen::Vector3d& dF, const Eigen::Vector3d& ddF, double dpsi,
                                         double ddpsi) noexcept {
  DesiredAttitude out;
  const Eigen::Vector3d B = C.cross(F);
  const double F_dF = F.dot(dF), C_dF = C.dot(dF), B_dF = B.dot(dF), C_ddF = C.dot(ddF), B_ddF = B.dot(ddF);
  const double B_yc = B.dot(y_c);
  // 1/|v| = |v| (1/|v|^2): each division runs beside its square root, not after it.
  const double n = std::sqrt(F2), n_C = std::sqrt(C2);
  const double k3 = n * (1.0 / F2), k2 = n_C * (1.0 / C2);  // 1/|F_d|, 1/|C|
  const double k1 = k2 * k3;                                // 1/|B|
  out.R_d.col(0) = B * k1;
  out.R_d.col(1) = C * k2;
  out.R_d.col(2) = F * k3;
  const double S = n_C * k3;  // b1 . x_c = |F_d x x_c| / |F_d|
  const double inv_S = n * k2;
  const double b3_xc = F_xc * k3, b3_yc = F_yc * k3, b2_yc = C_yc * k2, b1_yc = B_yc * k1;

  const double dn = F_dF * k3;
  const double wx = -C_dF * k1;
  const double wy = B_dF * (k1 * k3);
  const double wz = (wx * b3_xc + dpsi * b2_yc) * inv_S;
  out.omega_d = Eigen::Vector3d(wx, wy, wz);

  // w_x' = -b2'.b3' - b2.b3'' with b2'.b3' = -w_z w_y; likewise w_y' = b1'.b3' + b1.b3''.
  const double dwx = wy * wz - (C_ddF * k2 + 2.0 * dn * wx) * k3;
  const double dwy = -wx * wz + (B_ddF * k1 - 2.0 * dn * wy) * k3;
  // (w_z S)' = w_x' b3.x_c + w_x (b3'.x_c + psi' b3.y_c) + psi' b2'.y_c + psi'' b2.y_c, with
  // b3'.x_c = w_y S, and S' = b1'.x_c + psi' b1.y_c = -w_y b3.x_c + psi' b1.y_c.
  const double dS = -wy * b3_xc + dpsi * b1_yc;
  const double dN = (dwx * b3_xc + wx * wy * S) + (dpsi * (2.0 * wx * b3_yc - wz * b1_yc) + ddpsi * b2_yc);
  const double dwz = (dN - wz * dS) * inv_S;
  out.omega_dot_d = Eigen::Vector3d(dwx, dwy, dwz);
  // One sum of numbers still in registers: a NaN or an overflow anywhere shows in it. The
  // columns need no term of their own: a non-finite F_d, C or B makes its product with F_d'
  // (Inf * 0 is NaN), and so a rate, non-finite, and finite ones times finite k's are finite.
  out.finite = std::isfinite(((wx + wy) + (wz + dwx)) + ((dwy + dwz) + (k1 + k2 + k3)));
  return out;
}

/// desired_attitude() when x_c is (nearly) parallel to z_b,d: the fallback heading, with the
/// heading rates taken as zero. Out of line, so that the common case is compiled on its own
/// (with both in one function, g++ spilled the common case's registers).
[[gnu::noinline]] inline DesiredAttitude singular_heading(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                                          const Eigen::Vector3d& ddF, double F2,
                                                          const Eigen::Vector3d& fallback_heading) noexcept {
  Eigen::Vector3d xc = fallback_heading;
  // A fallback parallel to z_b,d too: any axis orthogonal to it will do.
  if (F.cross(xc).squaredNorm() < kSingularHeading * kSingularHeading * F2) xc = F.unitOrthogonal();
  const Eigen::Vector3d C = F.cross(xc);
  // No heading rates, so the y_c terms drop out.
  DesiredAttitude out = from_unnormalised(F, F2, C, C.squaredNorm(), F.dot(xc), 0.0, 0.0, Eigen::Vector3d::Zero(),
                                          dF, ddF, 0.0, 0.0);
  out.heading_singular = true;
  return out;
}

}  // namespace detail

inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, const Heading& heading,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  const double c = heading.cos_psi, s = heading.sin_psi;
  // With x_c = [c, s, 0] and y_c = [-s, c, 0] horizontal, C = F_d x x_c = [-F_z s, F_z c,
  // F_x s - F_y c], and every product with x_c or y_c has two terms (C . y_c = F_z).
  const double F2 = F.squaredNorm();
  const double Cz = F.x() * s - F.y() * c;
  const double C2 = F.z() * F.z() + Cz * Cz;
  if (C2 < detail::kSingularHeading * detail::kSingularHeading * F2)
    return detail::singular_heading(F, dF, ddF, F2, fallback_heading);
  return detail::from_unnormalised(F, F2, Eigen::Vector3d(-F.z() * s, F.z() * c, Cz), C2, F.x() * c + F.y() * s, -Cz,
                                   F.z(), Eigen::Vector3d(-s, c, 0.0), dF, ddF, heading.rate_radps,
                                   heading.acc_radps2);
}

/// The same with psi itself.
inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, double psi, double dpsi, double ddpsi,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  return desired_attitude(F, dF, ddF, Heading{std::cos(psi), std::sin(psi), dpsi, ddpsi}, fallback_heading);
}

}  // namespace geoflight::control
