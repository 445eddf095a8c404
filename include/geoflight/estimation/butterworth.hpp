#pragma once
// Butterworth tuning of the r-order momentum estimator (paper eqs. 25-26).
//
// The estimator's transfer function from the true wrench w_e to the estimate w_hat is
//   G(s) = c_0 / (s^r + c_{r-1} s^{r-1} + ... + c_1 s + c_0)              (eq. 26)
// with c_j = prod_{i=j+1..r} K_i                                          (eq. 25).
// Choosing the c_j of an order-r Butterworth low-pass of cut-off omega_c gives a maximally
// flat response and unit DC gain. Everything here runs once, at construction.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "geoflight/math/constants.hpp"

namespace geoflight::estimation {

/// Largest estimator order supported; storage is fixed to this size so nothing allocates.
inline constexpr int kMaxEstimatorOrder = 8;

/// Coefficients c_0..c_{r-1} of a monic order-r polynomial (c_r = 1 is implied).
using PolyCoefficients = std::array<double, kMaxEstimatorOrder>;
/// Gains K_1..K_r of eq. (23)-(24), stored at index i-1 (unit 1/s).
using EstimatorGains = std::array<double, kMaxEstimatorOrder>;

namespace detail {
// Returns the order once checked; the clamp is a no-op that lets the optimiser see the
// bound (GCC otherwise warns about the unreachable out-of-range iterations).
inline int checked_order(int order) {
  if (order < 1 || order > kMaxEstimatorOrder) {
    throw std::invalid_argument("estimator order must be in [1, " +
                                std::to_string(kMaxEstimatorOrder) + "], got " +
                                std::to_string(order));
  }
  return std::clamp(order, 1, kMaxEstimatorOrder);
}
}  // namespace detail

/// Denominator coefficients c_0..c_{r-1} of the order-r Butterworth low-pass with cut-off
/// omega_c (rad/s): the monic polynomial whose roots are the left-half-plane poles
/// p_k = omega_c exp(i pi (2k + r - 1) / (2r)), k = 1..r. So c_0 = omega_c^r.
inline PolyCoefficients butterworth_coefficients(int r, double cutoff_radps) {
  const int order = detail::checked_order(r);
  if (!(std::isfinite(cutoff_radps) && cutoff_radps > 0.0)) {
    throw std::invalid_argument("Butterworth cut-off must be finite and > 0 rad/s, got " +
                                std::to_string(cutoff_radps));
  }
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

/// c_j = prod_{i=j+1..r} K_i (eq. 25).
inline PolyCoefficients coefficients_from_gains(int r, const EstimatorGains& K) {
  const int order = detail::checked_order(r);
  PolyCoefficients c{};
  double prod = 1.0;
  for (int j = order - 1; j >= 0; --j) {
    prod *= K[j];  // K[j] is K_{j+1}
    c[j] = prod;
  }
  return c;
}

/// Inverse of eq. (25): K_r = c_{r-1}, K_j = c_{j-1} / c_j for j = 1..r-1.
inline EstimatorGains gains_from_coefficients(int r, const PolyCoefficients& c) {
  const int order = detail::checked_order(r);
  EstimatorGains K{};
  for (int j = 0; j < order; ++j) {
    if (!(std::isfinite(c[j]) && c[j] > 0.0)) {
      throw std::invalid_argument("estimator polynomial coefficients must be finite and > 0");
    }
  }
  K[order - 1] = c[order - 1];
  for (int j = 1; j < order; ++j) K[j - 1] = c[j - 1] / c[j];
  return K;
}

/// Gains K_1..K_r for an order-r Butterworth estimator of cut-off omega_c (eqs. 25-26).
inline EstimatorGains butterworth_gains(int order, double cutoff_radps) {
  return gains_from_coefficients(order, butterworth_coefficients(order, cutoff_radps));
}

/// Routh-Hurwitz test of s^r + c_{r-1} s^{r-1} + ... + c_0: true iff every root has a
/// negative real part. Positive gains alone do not guarantee this for r >= 3 (r = 3 needs
/// K_3 > K_1), so explicitly given gains are checked with it.
inline bool is_hurwitz(int r, const PolyCoefficients& c) {
  const int order = detail::checked_order(r);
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
