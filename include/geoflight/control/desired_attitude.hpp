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

/// S is the controller's scalar (double, or float in a single-precision build).
template <class S>
struct DesiredAttitudeT {
  Eigen::Matrix<S, 3, 3> R_d = Eigen::Matrix<S, 3, 3>::Identity();
  Eigen::Matrix<S, 3, 1> omega_d = Eigen::Matrix<S, 3, 1>::Zero();
  Eigen::Matrix<S, 3, 1> omega_dot_d = Eigen::Matrix<S, 3, 1>::Zero();
  bool heading_singular = false;
  bool finite = true;  ///< R_d, omega_d and omega_dot_d are all finite
};
using DesiredAttitude = DesiredAttitudeT<double>;

/// The heading angle psi with its rates, and its cosine and sine (a caller whose psi rarely
/// changes can keep them rather than call the trigonometric functions each cycle).
template <class S>
struct HeadingT {
  S cos_psi = S(1), sin_psi = S(0);
  S rate_radps = S(0), acc_radps2 = S(0);
};
using Heading = HeadingT<double>;

namespace detail {

/// |z_b,d x x_c| below this: heading undefined
template <class S>
constexpr S kSingularHeading = S(1e-6);

/// R_d and its rates from the unnormalised columns F_d, C = F_d x x_c and B = C x F_d
/// (b3 = F_d / |F_d|, b2 = C / |C|, b1 = B / (|C| |F_d|) since C is orthogonal to F_d): every
/// product with them runs while the square roots and divisions are in flight, and the norms
/// scale the results last. x_c and y_c enter only through the given products with them.
/// Always inlined, as desired_attitude() is into the controller: F_d and C then stay in
/// registers. Called out of line, it read them back as 16-byte packets across the scalar
/// stores that had just written them, and waited for the store buffer (ring step -9 ns).
template <class S>
[[gnu::always_inline]] inline DesiredAttitudeT<S> from_unnormalised(
                                      const Eigen::Matrix<S, 3, 1>& F, S F2, const Eigen::Matrix<S, 3, 1>& C, S C2,
                                      S F_xc, S F_yc, S C_yc, const Eigen::Matrix<S, 3, 1>& y_c,
                                      const Eigen::Matrix<S, 3, 1>& dF, const Eigen::Matrix<S, 3, 1>& ddF, S dpsi,
                                      S ddpsi) noexcept {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  DesiredAttitudeT<S> out;
  const Vector3 B = C.cross(F);
  const S F_dF = F.dot(dF), C_dF = C.dot(dF), B_dF = B.dot(dF), C_ddF = C.dot(ddF), B_ddF = B.dot(ddF);
  const S B_yc = B.dot(y_c);
  // 1/|v| = |v| (1/|v|^2): each division runs beside its square root, not after it.
  const S n = std::sqrt(F2), n_C = std::sqrt(C2);
  const S k3 = n * (S(1) / F2), k2 = n_C * (S(1) / C2);  // 1/|F_d|, 1/|C|
  const S k1 = k2 * k3;                                  // 1/|B|
  out.R_d.col(0) = B * k1;
  out.R_d.col(1) = C * k2;
  out.R_d.col(2) = F * k3;
  const S S_ = n_C * k3;  // b1 . x_c = |F_d x x_c| / |F_d|
  const S inv_S = n * k2;
  const S b3_xc = F_xc * k3, b3_yc = F_yc * k3, b2_yc = C_yc * k2, b1_yc = B_yc * k1;
  const S dn = F_dF * k3;
  const S wx = -C_dF * k1;
  const S wy = B_dF * (k1 * k3);
  const S wz = (wx * b3_xc + dpsi * b2_yc) * inv_S;
  out.omega_d = Vector3(wx, wy, wz);
  // w_x' = -b2'.b3' - b2.b3'' with b2'.b3' = -w_z w_y; likewise w_y' = b1'.b3' + b1.b3''.
  const S dwx = wy * wz - (C_ddF * k2 + S(2) * dn * wx) * k3;
  const S dwy = -wx * wz + (B_ddF * k1 - S(2) * dn * wy) * k3;
  // (w_z S)' = w_x' b3.x_c + w_x (b3'.x_c + psi' b3.y_c) + psi' b2'.y_c + psi'' b2.y_c, with
  // b3'.x_c = w_y S, and S' = b1'.x_c + psi' b1.y_c = -w_y b3.x_c + psi' b1.y_c.
  const S dS = -wy * b3_xc + dpsi * b1_yc;
  const S dN = (dwx * b3_xc + wx * wy * S_) + (dpsi * (S(2) * wx * b3_yc - wz * b1_yc) + ddpsi * b2_yc);
  const S dwz = (dN - wz * dS) * inv_S;
  out.omega_dot_d = Vector3(dwx, dwy, dwz);
  // One sum of numbers still in registers: a NaN or an overflow anywhere shows in it. The
  // columns need no term of their own: a non-finite F_d, C or B makes its product with F_d'
  // (Inf * 0 is NaN), and so a rate, non-finite, and finite ones times finite k's are finite.
  out.finite = std::isfinite(((wx + wy) + (wz + dwx)) + ((dwy + dwz) + (k1 + k2 + k3)));
  return out;
}

/// desired_attitude() when x_c is (nearly) parallel to z_b,d: the fallback heading, with the
/// heading rates taken as zero. Out of line, so that the common case is compiled on its own
/// (with both in one function, g++ spilled the common case's registers).
template <class S>
[[gnu::noinline]] DesiredAttitudeT<S> singular_heading(const Eigen::Matrix<S, 3, 1>& F, const Eigen::Matrix<S, 3, 1>& dF,
                                                       const Eigen::Matrix<S, 3, 1>& ddF, S F2,
                                                       const Eigen::Matrix<S, 3, 1>& fallback_heading) noexcept {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  Vector3 xc = fallback_heading;
  // A fallback parallel to z_b,d too: any axis orthogonal to it will do.
  if (F.cross(xc).squaredNorm() < kSingularHeading<S> * kSingularHeading<S> * F2) xc = F.unitOrthogonal();
  const Vector3 C = F.cross(xc);
  // No heading rates, so the y_c terms drop out.
  DesiredAttitudeT<S> out = from_unnormalised<S>(F, F2, C, C.squaredNorm(), F.dot(xc), S(0), S(0), Vector3::Zero(),
                                                 dF, ddF, S(0), S(0));
  out.heading_singular = true;
  return out;
}

}  // namespace detail

template <class S>
[[gnu::always_inline]] inline DesiredAttitudeT<S> desired_attitude(
                                     const Eigen::Matrix<S, 3, 1>& F, const Eigen::Matrix<S, 3, 1>& dF,
                                     const Eigen::Matrix<S, 3, 1>& ddF, const HeadingT<S>& heading,
                                     const Eigen::Matrix<S, 3, 1>& fallback_heading) noexcept {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  const S c = heading.cos_psi, s = heading.sin_psi;
  // With x_c = [c, s, 0] and y_c = [-s, c, 0] horizontal, C = F_d x x_c = [-F_z s, F_z c,
  // F_x s - F_y c], and every product with x_c or y_c has two terms (C . y_c = F_z).
  const S F2 = F.squaredNorm();
  const S Cz = F.x() * s - F.y() * c;
  const S C2 = F.z() * F.z() + Cz * Cz;
  if (C2 < detail::kSingularHeading<S> * detail::kSingularHeading<S> * F2)
    return detail::singular_heading<S>(F, dF, ddF, F2, fallback_heading);
  return detail::from_unnormalised<S>(F, F2, Vector3(-F.z() * s, F.z() * c, Cz), C2, F.x() * c + F.y() * s, -Cz,
                                      F.z(), Vector3(-s, c, S(0)), dF, ddF, heading.rate_radps, heading.acc_radps2);
}

/// Double, for arguments that are Eigen expressions.
inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF, const Eigen::Vector3d& ddF,
                                        const Heading& heading, const Eigen::Vector3d& fallback_heading) noexcept {
  return desired_attitude<double>(F, dF, ddF, heading, fallback_heading);
}

/// The same with psi itself.
inline DesiredAttitude desired_attitude(const Eigen::Vector3d& F, const Eigen::Vector3d& dF,
                                        const Eigen::Vector3d& ddF, double psi, double dpsi, double ddpsi,
                                        const Eigen::Vector3d& fallback_heading) noexcept {
  return desired_attitude<double>(F, dF, ddF, Heading{std::cos(psi), std::sin(psi), dpsi, ddpsi}, fallback_heading);
}

}  // namespace geoflight::control
