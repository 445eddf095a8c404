#pragma once
// Butterworth tuning of the r-order momentum estimator (paper eqs. 25-26).
//
// The estimator's transfer function from the true wrench w_e to the estimate w_hat is
//   G(s) = c_0 / (s^r + c_{r-1} s^{r-1} + ... + c_1 s + c_0)              (eq. 26)
// with c_j = prod_{i=j+1..r} K_i                                          (eq. 25).
// Choosing the c_j of an order-r Butterworth low-pass of cut-off omega_c gives a maximally
// flat response and unit DC gain. Everything here runs once, at construction, and in double
// whatever the estimator's scalar (WrenchEstimatorT<float> rounds the resulting chain once).

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <optional>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"

namespace geoflight::estimation {

/// Largest estimator order supported; storage is fixed to this size so nothing allocates.
inline constexpr int kMaxEstimatorOrder = 8;

/// Coefficients c_0..c_{r-1} of a monic order-r polynomial (c_r = 1 is implied).
using PolyCoefficients = std::array<double, kMaxEstimatorOrder>;
/// Gains K_1..K_r of eq. (23)-(24), stored at index i-1 (unit 1/s).
using EstimatorGains = std::array<double, kMaxEstimatorOrder>;

namespace detail {
static_assert(kMaxEstimatorOrder == 8, "the order message below spells out kMaxEstimatorOrder");
inline ParamError check_order(int order) noexcept {
  if (order < 1 || order > kMaxEstimatorOrder) return {"estimator", "order", "must be in [1, 8]"};
  return {};
}
// The clamp is a no-op on a checked order that lets the optimiser see the bound (GCC
// otherwise warns about the unreachable out-of-range iterations).
inline int clamped_order(int order) noexcept { return std::clamp(order, 1, kMaxEstimatorOrder); }

inline PolyCoefficients butterworth_coefficients(int r, double cutoff_radps) noexcept {
  const int order = clamped_order(r);
  // Multiply out prod_k (s - p_k) on the normalised poles (|p_k| = 1), then scale:
  // working at omega_c = 1 keeps every intermediate O(1).
  std::array<std::complex<double>, kMaxEstimatorOrder + 1> a{};  // a[j]: coefficient of s^j
  a[0] = 1.0;
  for (int k = 1; k <= order; ++k) {
    const double angle = math::kPi * (2.0 * k + order - 1.0) / (2.0 * order);
    const std::complex<double> p(std::cos(angle), std::sin(angle));
    // (a_{k-1}(s)) * (s - p): shift up, subtract p times.
    for (int j = k; j >= 1; --j) a[j] = a[j - 1] - p * a[j];
    a[0] = -p * a[0];
  }
  // Conjugate pairs make the product real; the imaginary parts are round-off.
  PolyCoefficients c{};
  for (int j = 0; j < order; ++j) c[j] = a[j].real() * std::pow(cutoff_radps, order - j);
  return c;
}

inline PolyCoefficients coefficients_from_gains(int r, const EstimatorGains& K) noexcept {
  const int order = clamped_order(r);
  PolyCoefficients c{};
  double prod = 1.0;
  for (int j = order - 1; j >= 0; --j) {
    prod *= K[j];  // K[j] is K_{j+1}
    c[j] = prod;
  }
  return c;
}

inline EstimatorGains gains_from_coefficients(int r, const PolyCoefficients& c) noexcept {
  const int order = clamped_order(r);
  EstimatorGains K{};
  K[order - 1] = c[order - 1];
  for (int j = 1; j < order; ++j) K[j - 1] = c[j - 1] / c[j];
  return K;
}

inline ParamError check_cutoff(double cutoff_radps) noexcept {
  if (!(std::isfinite(cutoff_radps) && cutoff_radps > 0.0)) return {"Butterworth", "cutoff_radps", "must be finite and > 0 rad/s"};
  return {};
}
inline ParamError check_coefficients(int order, const PolyCoefficients& c) noexcept {
  for (int j = 0; j < clamped_order(order); ++j)
    if (!(std::isfinite(c[j]) && c[j] > 0.0)) return {"estimator", "coefficients", "must be finite and > 0"};
  return {};
}
}  // namespace detail

/// Denominator coefficients c_0..c_{r-1} of the order-r Butterworth low-pass with cut-off
/// omega_c (rad/s): the monic polynomial whose roots are the left-half-plane poles
/// p_k = omega_c exp(i pi (2k + r - 1) / (2r)), k = 1..r. So c_0 = omega_c^r.
/// Empty, with `error` set, for an order outside [1, kMaxEstimatorOrder] or a bad cut-off.
inline std::optional<PolyCoefficients> butterworth_coefficients(int r, double cutoff_radps, ParamError& error) noexcept {
  error = detail::check_order(r);
  if (!error) error = detail::check_cutoff(cutoff_radps);
  if (error) return std::nullopt;
  return detail::butterworth_coefficients(r, cutoff_radps);
}

/// c_j = prod_{i=j+1..r} K_i (eq. 25).
inline std::optional<PolyCoefficients> coefficients_from_gains(int r, const EstimatorGains& K, ParamError& error) noexcept {
  error = detail::check_order(r);
  if (error) return std::nullopt;
  return detail::coefficients_from_gains(r, K);
}

/// Inverse of eq. (25): K_r = c_{r-1}, K_j = c_{j-1} / c_j for j = 1..r-1.
inline std::optional<EstimatorGains> gains_from_coefficients(int r, const PolyCoefficients& c, ParamError& error) noexcept {
  error = detail::check_order(r);
  if (!error) error = detail::check_coefficients(r, c);
  if (error) return std::nullopt;
  return detail::gains_from_coefficients(r, c);
}

/// Gains K_1..K_r for an order-r Butterworth estimator of cut-off omega_c (eqs. 25-26).
inline std::optional<EstimatorGains> butterworth_gains(int order, double cutoff_radps, ParamError& error) noexcept {
  const std::optional<PolyCoefficients> c = butterworth_coefficients(order, cutoff_radps, error);
  if (!c) return std::nullopt;
  return gains_from_coefficients(order, *c, error);
}

#if GEOFLIGHT_HAS_EXCEPTIONS
// The same, throwing std::invalid_argument.
inline PolyCoefficients butterworth_coefficients(int r, double cutoff_radps) {
  ParamError error;
  const std::optional<PolyCoefficients> c = butterworth_coefficients(r, cutoff_radps, error);
  throw_if_error(error);
  return *c;
}
inline PolyCoefficients coefficients_from_gains(int r, const EstimatorGains& K) {
  ParamError error;
  const std::optional<PolyCoefficients> c = coefficients_from_gains(r, K, error);
  throw_if_error(error);
  return *c;
}
inline EstimatorGains gains_from_coefficients(int r, const PolyCoefficients& c) {
  ParamError error;
  const std::optional<EstimatorGains> K = gains_from_coefficients(r, c, error);
  throw_if_error(error);
  return *K;
}
inline EstimatorGains butterworth_gains(int order, double cutoff_radps) {
  ParamError error;
  const std::optional<EstimatorGains> K = butterworth_gains(order, cutoff_radps, error);
  throw_if_error(error);
  return *K;
}
#endif

/// Routh-Hurwitz test of s^r + c_{r-1} s^{r-1} + ... + c_0: true iff every root has a
/// negative real part. Positive gains alone do not guarantee this for r >= 3 (r = 3 needs
/// K_3 > K_1), so explicitly given gains are checked with it. False for an order outside
/// [1, kMaxEstimatorOrder].
inline bool is_hurwitz(int r, const PolyCoefficients& c) noexcept {
  if (detail::check_order(r)) return false;
  const int order = detail::clamped_order(r);
  // Routh array rows, coefficients in descending powers; row 0 = s^r, s^{r-2}, ...
  constexpr int N = kMaxEstimatorOrder + 1;
  std::array<double, N> desc{};  // desc[i] = coefficient of s^{r-i}
  desc[0] = 1.0;
  for (int i = 1; i <= order; ++i) desc[i] = c[order - i];
  std::array<std::array<double, N>, N + 1> row{};
  for (int i = 0; i <= order; ++i) row[i % 2][i / 2] = desc[i];
  for (int k = 2; k <= order; ++k) {
    const double pivot = row[k - 1][0];
    if (!(pivot > 0.0)) return false;
    for (int i = 0; i + 1 < N; ++i) {
      row[k][i] = (pivot * row[k - 2][i + 1] - row[k - 2][0] * row[k - 1][i + 1]) / pivot;
    }
  }
  for (int k = 0; k <= order; ++k) {
    if (!(row[k][0] > 0.0)) return false;
  }
  return true;
}

}  // namespace geoflight::estimation
