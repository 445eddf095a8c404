#pragma once
// One finiteness test for many numbers in the per-step code: a NaN or an Inf anywhere makes
// their sum NaN or Inf. Eigen's allFinite() tests and branches on every coefficient.
// A sum that overflows from huge finite values also fails, which is what the callers want:
// such numbers are as unusable in a control step as an Inf.

#include <Eigen/Core>
#include <cmath>

namespace geoflight::math {

namespace detail {
inline double finite_probe(double x) noexcept { return x; }
template <typename Derived>
double finite_probe(const Eigen::DenseBase<Derived>& x) noexcept {
  return x.sum();
}
}  // namespace detail

/// True when every coefficient of every argument (Eigen objects or doubles) is finite and
/// their sum does not overflow.
template <typename... T>
bool all_finite(const T&... x) noexcept {
  return std::isfinite((detail::finite_probe(x) + ...));
}

/// The same for 3-vectors, summed as a tree: a serial chain of 18 additions would hold up
/// the out-of-order window for about 50 cycles on its own.
inline bool all_finite3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& d, const Eigen::Vector3d& e, const Eigen::Vector3d& f) noexcept {
  const Eigen::Vector3d s = ((a + b) + (c + d)) + (e + f);
  return std::isfinite((s.x() + s.y()) + s.z());
}

}  // namespace geoflight::math
