#pragma once
// u = x / |x| together with its first two time derivatives, given those of x. Used to
// differentiate the desired attitude R_d analytically (omega_d and its derivative).

#include <Eigen/Core>

namespace geoflight::math {

struct UnitVectorDerivatives {
  Eigen::Vector3d u, du, ddu;
};

inline UnitVectorDerivatives normalize_with_derivatives(const Eigen::Vector3d& x,
                                                        const Eigen::Vector3d& dx,
                                                        const Eigen::Vector3d& ddx) noexcept {
  const double inv_n = 1.0 / x.norm();
  const Eigen::Vector3d u = x * inv_n;
  // d/dt (x/|x|) = (I - u u^T) dx / |x|
  const double udx = u.dot(dx);
  const Eigen::Vector3d du = (dx - u * udx) * inv_n;
  // Differentiating again: ddu = (ddx - u (u.ddx) - du (u.dx) - u (du.dx)) / n - du (u.dx) / n
  const Eigen::Vector3d ddu = (ddx - u * u.dot(ddx) - u * du.dot(dx) - 2.0 * udx * du) * inv_n;
  return {u, du, ddu};
}

}  // namespace geoflight::math
