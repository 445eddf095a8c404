// Butterworth tuning of the momentum estimator (paper eqs. 25-26).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "geoflight/estimation/butterworth.hpp"

namespace ge = geoflight::estimation;

namespace {

// Evaluate s^r + c_{r-1} s^{r-1} + ... + c_0 at a complex s (Horner).
std::complex<double> eval_poly(int r, const ge::PolyCoefficients& c, std::complex<double> s) {
  std::complex<double> y = 1.0;
  for (int j = r - 1; j >= 0; --j) y = y * s + c[j];
  return y;
}

}  // namespace

// Normalised Butterworth polynomials (omega_c = 1), coefficients in closed form.
TEST(EstimationButterworth, MatchesKnownNormalisedPolynomials) {
  const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0), s5 = std::sqrt(5.0), s6 = std::sqrt(6.0);
  const std::vector<std::vector<double>> known = {
      {1.0},
      {1.0, s2},
      {1.0, 2.0, 2.0},
      {1.0, std::sqrt(4.0 + 2.0 * s2), 2.0 + s2, std::sqrt(4.0 + 2.0 * s2)},
      {1.0, 1.0 + s5, 3.0 + s5, 3.0 + s5, 1.0 + s5},
      {1.0, s6 + s2, 4.0 + 2.0 * s3, 2.0 * s6 + 3.0 * s2, 4.0 + 2.0 * s3, s6 + s2},
  };
  for (int r = 1; r <= 6; ++r) {
    const ge::PolyCoefficients c = ge::butterworth_coefficients(r, 1.0);
    for (int j = 0; j < r; ++j) {
      const double expected = known[r - 1][j];
      EXPECT_NEAR(c[j], expected, 1e-12 * expected) << "r = " << r << ", c_" << j;
    }
  }
}

TEST(EstimationButterworth, ScalesWithCutoffAndHasPolesOnTheCircle) {
  const double wc = 8.0;  // the cut-off of the authors' K_1 = 8 estimator
  for (int r = 1; r <= ge::kMaxEstimatorOrder; ++r) {
    const ge::PolyCoefficients c = ge::butterworth_coefficients(r, wc);
    EXPECT_NEAR(c[0], std::pow(wc, r), 1e-12 * std::pow(wc, r));
    for (int k = 1; k <= r; ++k) {
      const double angle = geoflight::math::kPi * (2.0 * k + r - 1.0) / (2.0 * r);
      const std::complex<double> pole = wc * std::exp(std::complex<double>(0.0, angle));
      EXPECT_LT(pole.real(), 0.0);
      // Relative to the size of the terms being summed.
      EXPECT_LT(std::abs(eval_poly(r, c, pole)), 1e-12 * std::pow(2.0 * wc, r)) << r;
    }
  }
}

TEST(EstimationButterworth, MinusThreeDecibelsAtCutoffAndUnitDcGain) {
  for (double wc : {1.0, 8.0, 25.0}) {
    for (int r = 1; r <= ge::kMaxEstimatorOrder; ++r) {
      const ge::PolyCoefficients c = ge::butterworth_coefficients(r, wc);
      auto G = [&](double w) { return c[0] / eval_poly(r, c, std::complex<double>(0.0, w)); };
      EXPECT_NEAR(std::abs(G(wc)), 1.0 / std::sqrt(2.0), 1e-12);
      EXPECT_NEAR(std::abs(G(0.0)), 1.0, 1e-14);
      // Maximally flat: |G(i w)|^2 = 1 / (1 + (w/wc)^(2r)) at any frequency.
      for (double x : {0.1, 0.5, 2.0, 10.0}) {
        EXPECT_NEAR(std::norm(G(x * wc)), 1.0 / (1.0 + std::pow(x, 2 * r)), 1e-12);
      }
    }
  }
}

TEST(EstimationButterworth, GainsSatisfyEquation25) {
  for (double wc : {0.5, 8.0, 40.0}) {
    for (int r = 1; r <= ge::kMaxEstimatorOrder; ++r) {
      const ge::PolyCoefficients c = ge::butterworth_coefficients(r, wc);
      const ge::EstimatorGains K = ge::butterworth_gains(r, wc);
      for (int j = 0; j < r; ++j) {
        double prod = 1.0;
        for (int i = j + 1; i <= r; ++i) prod *= K[i - 1];  // prod_{i=j+1..r} K_i
        EXPECT_NEAR(prod / c[j], 1.0, 1e-12) << "r = " << r << ", j = " << j;
        EXPECT_GT(K[j], 0.0);
      }
      // And the round trip through eq. (25).
      const ge::PolyCoefficients back = ge::coefficients_from_gains(r, K);
      for (int j = 0; j < r; ++j) EXPECT_NEAR(back[j] / c[j], 1.0, 1e-12);
      EXPECT_TRUE(ge::is_hurwitz(r, c));
    }
  }
  // Order 1 is the authors' estimator: K_1 = omega_c.
  EXPECT_DOUBLE_EQ(ge::butterworth_gains(1, 8.0)[0], 8.0);
}

TEST(EstimationButterworth, RouthHurwitzSeparatesStableFromUnstable) {
  // Cubic s^3 + a s^2 + b s + c is stable iff a, b, c > 0 and a b > c.
  ge::PolyCoefficients c{};
  c[0] = 1.0, c[1] = 2.0, c[2] = 2.0;
  EXPECT_TRUE(ge::is_hurwitz(3, c));
  c[0] = 4.1;  // a b = 4 < 4.1
  EXPECT_FALSE(ge::is_hurwitz(3, c));
  // (s - 1)(s + 2) = s^2 + s - 2.
  ge::PolyCoefficients d{};
  d[0] = -2.0, d[1] = 1.0;
  EXPECT_FALSE(ge::is_hurwitz(2, d));
  // Positive gains can still be unstable for r = 3: needs K_3 > K_1.
  ge::EstimatorGains K{};
  K[0] = 10.0, K[1] = 1.0, K[2] = 1.0;
  EXPECT_FALSE(ge::is_hurwitz(3, ge::coefficients_from_gains(3, K)));
  K[0] = 0.5;
  EXPECT_TRUE(ge::is_hurwitz(3, ge::coefficients_from_gains(3, K)));
}

TEST(EstimationButterworth, RejectsBadArguments) {
  EXPECT_THROW(ge::butterworth_coefficients(0, 1.0), std::invalid_argument);
  EXPECT_THROW(ge::butterworth_coefficients(ge::kMaxEstimatorOrder + 1, 1.0),
               std::invalid_argument);
  EXPECT_THROW(ge::butterworth_coefficients(2, 0.0), std::invalid_argument);
  EXPECT_THROW(ge::butterworth_coefficients(2, std::nan("")), std::invalid_argument);
}
