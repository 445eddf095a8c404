#pragma once
// One finiteness test for many numbers in the per-step code: a NaN or an Inf anywhere makes
// their sum NaN or Inf. Eigen's allFinite() tests and branches on every coefficient.
// A sum that overflows from huge finite values also fails, which is what the callers want:
// such numbers are as unusable in a control step as an Inf.

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace geoflight::math {

namespace detail {
// In the argument's own scalar: a float probe widened to double would put double
// conversions into a float controller's cycle.
template <typename T, typename = std::enable_if_t<std::is_arithmetic_v<T>>>
T finite_probe(T x) noexcept {
  return x;
}
template <typename Derived>
typename Derived::Scalar finite_probe(const Eigen::DenseBase<Derived>& x) noexcept {
  return x.sum();
}
}  // namespace detail

/// True when every coefficient of every argument (Eigen objects or doubles) is finite and
/// their sum does not overflow. The arguments are summed in order; for many vectors of one
/// size, pass their vertical sum as one expression, e.g. all_finite((a + b) + (c + d)): a
/// chain of 18 scalar additions alone holds up the out-of-order window for ~50 cycles.
template <typename... T>
bool all_finite(const T&... x) noexcept {
  return std::isfinite((detail::finite_probe(x) + ...));
}

}  // namespace geoflight::math
