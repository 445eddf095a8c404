// The single-precision APF force laws and minimum-jerk evaluation against double, over many
// random inputs, within error bounds counted from the operations of each law.
//
// Notation: u = 2^-24, the unit round-off of float (each float operation returns the exact
// result times (1 + d), |d| <= u). A quantity reached through k such roundings (counting a
// quantity entering with relative error r as r/u roundings) has a relative error of at most
// gamma_k = k u / (1 - k u) (Higham, Accuracy and Stability, lemma 3.1), which absorbs the
// second-order terms of the first-order counts below. The double reference carries 2^-29
// times less, which the same slack covers.
//
// What is compared: the float build's per-call round-off. The inputs are float numbers (the
// double law reads them exactly), and the double law runs with the constants the float law
// holds (the parameters rounded once, *LawT<float>): rounding a parameter is a once-only
// change of the law itself, not an error of its evaluation.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "geoflight/core/param_error.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace gp = geoflight::planning;
namespace gt = geoflight::trajectory;

namespace {

constexpr double kU = 0x1p-24;

double gamma_k(double k) { return k * kU / (1.0 - k * kU); }

// Widening through a volatile float: GCC 12.2's SLP vectoriser (-O2 and -O3) was seen to fold
// a narrowing to float followed by a widening back into the identity, so that the double law read
// the inputs' unrounded double values instead of the float numbers the float law reads.
double widen(float x) {
  volatile float stored = x;
  return stored;
}
Eigen::Vector3d widen(const Eigen::Vector3f& v) { return {widen(v.x()), widen(v.y()), widen(v.z())}; }
Eigen::Vector3f to_float(const Eigen::Vector3d& v) { return v.cast<float>(); }

/// The double parameters whose constants are exactly the float law's.
gp::AttractiveParams widened(const gp::AttractiveLawT<float>& l) {
  return {widen(l.k_a), widen(l.switch_distance_m)};
}
gp::RepulsiveParams widened(const gp::RepulsiveLawT<float>& l) {
  return {widen(l.k_r), widen(l.eta0_m), l.gamma};
}

// Attractive force, eq. (18), componentwise (e_i = g_i - q_i, one rounding each):
//   near branch f_i = k_a e_i: e_i, the product                                  2 roundings
//   far branch f_i = (k_a d / n) e_i:
//     n^2 = (e_1^2 + e_2^2) + e_3^2: e_i (2 for its square) + the square + 2 sums     5
//     n = sqrt(n^2): half of that + the root                                        3.5
//     k_a d: 1; / n: 3.5 + 1; * e_i: 1 + 1                                          7.5
//   a branch flip (float and double on either side of |e| = d, the same float d): |n - d| is
//   within n's 3.5 roundings, and the branches differ there by |f| |1 - d/n| <= 3.5 u |f|; the
//   far branch on the float side then adds its 7.5:                                 11
constexpr double kAttractiveRoundings = 11.0;

// Repulsive magnitude, eq. (20), for eta (clamped) and the law's eta0: s = 1/eta - 1/eta0 has
// the two quotients' roundings amplified by kappa = (1/eta + 1/eta0) / s = (eta0 + eta) /
// (eta0 - eta), plus the difference's own: (kappa + 1). Then k_r / (eta eta): 2; s^(gamma-1):
// (gamma - 1)(kappa + 1) + (gamma - 2) products; the final product: 1. In all
//   (gamma - 1)(kappa + 1) + gamma + 1.
double repulsive_magnitude_roundings(double eta_clamped, const gp::RepulsiveParams& p) {
  const double kappa = (p.eta0_m + eta_clamped) / (p.eta0_m - eta_clamped);
  return (p.gamma - 1) * (kappa + 1.0) + p.gamma + 1.0;
}
// Repulsive force f_i = (|f| / n) d_i with d_i = q_i - q_obs,i: d_i 1, n 3.5 (as above), the
// quotient 1, the product 1: 6.5 beyond the magnitude's.
constexpr double kRepulsiveDirectionRoundings = 6.5;

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

double log_uniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

/// A random obstacle as both builds see it: the same float numbers, and constants rounded once.
struct InfluencePair {
  gp::ObstacleInfluenceF f;
  gp::ObstacleInfluence d;
};

InfluencePair random_influence(std::mt19937& rng, const Eigen::Vector3f& q) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  gp::RepulsiveParams p;
  p.k_r = log_uniform(rng, 0.1, 10.0);
  p.eta0_m = log_uniform(rng, 0.5, 5.0);
  p.gamma = unit(rng) < 0.5 ? 2 : 3;
  InfluencePair o;
  o.f.params = gp::RepulsiveLawT<float>(p);
  // Up to a relative 1e-3 inside eta0 (kappa <= 2000), from below the clamp at 0.05 m; a
  // tenth of them beyond eta0, where both builds must give exactly zero.
  const double eta0 = o.f.params.eta0_m;
  o.f.eta_m = static_cast<float>(unit(rng) < 0.1 ? eta0 * (1.01 + unit(rng))
                                                 : log_uniform(rng, 0.01, eta0 * (1.0 - 1e-3)));
  o.f.nearest_m = q + to_float(log_uniform(rng, 0.05, 5.0) * random_unit(rng));
  o.f.inside = unit(rng) < 0.2;
  o.d.eta_m = widen(o.f.eta_m);
  o.d.nearest_m = widen(o.f.nearest_m);
  o.d.inside = o.f.inside;
  o.d.params = widened(o.f.params);
  return o;
}

/// Roundings of one obstacle's force in float, componentwise relative (0 beyond eta0).
double repulsive_force_roundings(const gp::ObstacleInfluence& o, double eta_min_m) {
  const double eta = std::max(o.eta_m, eta_min_m);
  return repulsive_magnitude_roundings(eta, o.params) + kRepulsiveDirectionRoundings;
}

}  // namespace

TEST(PlanningFloat, AttractiveForceWithinItsRoundingCount) {
  std::mt19937 rng(20260116);
  std::uniform_real_distribution<double> box(-60.0, 60.0), unit(0.0, 1.0);
  const double bound = gamma_k(kAttractiveRoundings);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const gp::AttractiveLawT<float> law({log_uniform(rng, 0.1, 5.0), log_uniform(rng, 0.2, 3.0)});
    const gp::AttractiveParams ref = widened(law);
    const Eigen::Vector3f q = to_float(Eigen::Vector3d(box(rng), box(rng), box(rng)));
    // Both branches, and a quarter of the samples within 1e-6 of the switch.
    const double len = unit(rng) < 0.25 ? ref.switch_distance_m * (1.0 + 1e-6 * (2.0 * unit(rng) - 1.0))
                                        : log_uniform(rng, 1e-3, 100.0);
    const Eigen::Vector3f goal = q + to_float(len * random_unit(rng));
    const Eigen::Vector3f f = gp::attractive_force(q, goal, law);
    const Eigen::Vector3d fd = gp::attractive_force(widen(q), widen(goal), ref);
    for (int i = 0; i < 3; ++i) {
      const double err = std::abs(static_cast<double>(f(i)) - fd(i));
      ASSERT_LE(err, bound * std::abs(fd(i))) << "sample " << n << " component " << i;
      if (fd(i) != 0.0) worst = std::max(worst, err / std::abs(fd(i)) / kU);
    }
  }
  std::printf("attractive: largest error %.2f u, bound %.0f u\n", worst, kAttractiveRoundings);
}

TEST(PlanningFloat, RepulsiveForceWithinItsRoundingCount) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> box(-60.0, 60.0);
  const float eta_min = static_cast<float>(gp::kDefaultEtaMin_m);
  double worst = 0.0;
  int beyond = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3f q = to_float(Eigen::Vector3d(box(rng), box(rng), box(rng)));
    const InfluencePair o = random_influence(rng, q);
    const float mag = gp::repulsive_magnitude(o.f.eta_m, o.f.params, eta_min);
    const double mag_d = gp::repulsive_magnitude(o.d.eta_m, o.d.params, widen(eta_min));
    const Eigen::Vector3f f = gp::repulsive_force(q, o.f, eta_min);
    const Eigen::Vector3d fd = gp::repulsive_force(widen(q), o.d, widen(eta_min));
    if (o.d.eta_m > o.d.params.eta0_m) {
      ++beyond;
      ASSERT_EQ(mag, 0.0f);
      ASSERT_EQ(f, Eigen::Vector3f::Zero());
      continue;
    }
    const double k_mag = repulsive_magnitude_roundings(std::max(o.d.eta_m, widen(eta_min)), o.d.params);
    ASSERT_LE(std::abs(static_cast<double>(mag) - mag_d), gamma_k(k_mag) * mag_d) << "sample " << n;
    const double k = repulsive_force_roundings(o.d, eta_min);
    for (int i = 0; i < 3; ++i) {
      const double err = std::abs(static_cast<double>(f(i)) - fd(i));
      ASSERT_LE(err, gamma_k(k) * std::abs(fd(i))) << "sample " << n << " component " << i;
      if (fd(i) != 0.0) worst = std::max(worst, err / (std::abs(fd(i)) * gamma_k(k)));
    }
  }
  EXPECT_GT(beyond, 1000);
  std::printf("repulsive: largest error %.3f of its bound\n", worst);
}

// Total force, eq. (22): F = f_a + sum_k f_r,k, summed in order (the accumulator starts at
// zero, so N obstacles and the attraction take N roundings of addition). A sum's rounding
// reaches each term through at most N additions, so componentwise
//   |F_i - F_d,i| <= sum_k gamma(b_k + N) |f_k,i|,
// b_k the term's own count (above).
TEST(PlanningFloat, TotalForceWithinItsRoundingCount) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> box(-60.0, 60.0), unit(0.0, 1.0);
  std::uniform_int_distribution<int> count(0, 12);
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    gp::ApfParams params;
    params.attractive = {log_uniform(rng, 0.1, 5.0), log_uniform(rng, 0.2, 3.0)};
    params.eta_min_m = log_uniform(rng, 0.02, 0.2);
    const gp::ApfLawF law(params);
    gp::ApfParams ref = params;
    ref.attractive = widened(law.attractive);
    ref.eta_min_m = widen(law.eta_min_m);
    const Eigen::Vector3f q = to_float(Eigen::Vector3d(box(rng), box(rng), box(rng)));
    const Eigen::Vector3f goal = q + to_float(log_uniform(rng, 1e-2, 100.0) * random_unit(rng));
    std::vector<InfluencePair> obstacles(static_cast<std::size_t>(count(rng)));
    for (InfluencePair& o : obstacles) o = random_influence(rng, q);

    const gp::ApfForceF F = gp::total_force(q, goal, law, [&](const Eigen::Vector3f&, gp::RepulsionAccumulatorF& acc) {
      for (const InfluencePair& o : obstacles) acc.add(o.f);
    });
    const gp::ApfForce D = gp::total_force(widen(q), widen(goal), ref, [&](const Eigen::Vector3d&, gp::RepulsionAccumulator& acc) {
      for (const InfluencePair& o : obstacles) acc.add(o.d);
    });
    ASSERT_EQ(F.obstacles_in_range, D.obstacles_in_range);
    ASSERT_EQ(F.inside, D.inside);
    ASSERT_EQ(widen(F.min_eta_m), D.min_eta_m);

    const double N = static_cast<double>(obstacles.size());
    const Eigen::Vector3d fa = gp::attractive_force(widen(q), widen(goal), ref.attractive);
    Eigen::Vector3d B = gamma_k(kAttractiveRoundings + N) * fa.cwiseAbs();
    for (const InfluencePair& o : obstacles) {
      const Eigen::Vector3d fr = gp::repulsive_force(widen(q), o.d, ref.eta_min_m);
      B += gamma_k(repulsive_force_roundings(o.d, ref.eta_min_m) + N) * fr.cwiseAbs();
    }
    for (int i = 0; i < 3; ++i) {
      const double err = std::abs(static_cast<double>(F.total(i)) - D.total(i));
      ASSERT_LE(err, B(i)) << "sample " << n << " component " << i;
      if (B(i) > 0.0) worst = std::max(worst, err / B(i));
    }
  }
  std::printf("total: largest error %.3f of its bound\n", worst);
}

// Minimum-jerk evaluation, over a 40-segment trajectory of about 150 s whose knot times are
// not float numbers. Derivative m of a segment is sum_{j < J} D_j s^j, J = 6 - m, with
// s = t - t_i formed from two floats (1 rounding; exact when t_i >= t/2):
//   the coefficient D_j: rounded once (from its double value about the float knot)       1
//   s^j: s 1, s^2 = s s: 3, s^3 = s^2 s: 5, s^4 = s^2 s^2: 7, s^5 = s^2 s^3: 9 = 2j - 1
//   the product D_j s^j: 1; the sum of J terms: J - 1 (in any order)
// so with the largest j = 5 - m: k_m = 1 + (9 - 2m) + 1 + (5 - m) = 16 - 3m roundings of
// M_m = sum_j |D_j| |s|^j, the magnitude sum, not of the result (cancellation between the
// terms is what float cannot resolve). The test's M_m is that of the double segment about the
// double knot, evaluated at |s| + 2 delta with delta >= |t_i - float(t_i)|, which bounds the
// magnitude sum of the same polynomial about the float knot. Within two float steps of a knot
// the builds may read neighbouring segments, which agree only to the snap (C^4): not sampled.
TEST(PlanningFloat, MinJerkEvaluationWithinItsRoundingCount) {
  std::mt19937 rng(150);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> step(0.0, 6.0);
  const int n = 41;
  std::vector<double> t(n), yaw(n);
  std::vector<Eigen::Vector3d> p(n);
  t[0] = 2.345678901;
  p[0] = Eigen::Vector3d(10.0, -20.0, -5.0);
  yaw[0] = 0.3;
  for (int k = 1; k < n; ++k) {
    t[k] = t[k - 1] + 1.5 + 4.5 * unit(rng);
    p[k] = p[k - 1] + Eigen::Vector3d(step(rng), step(rng), 0.3 * step(rng));
    yaw[k] = yaw[k - 1] + 0.3 * step(rng);
  }
  ASSERT_GT(t.back() - t.front(), 120.0);
  ASSERT_LT(t.back(), 256.0);  // the float step of t below is then at most 2^-16 s
  const double delta_max = 0x1p-17;
  geoflight::ParamError error;
  const auto D = gt::MinJerkTrajectory::create(t, p, yaw, error);
  ASSERT_TRUE(D.has_value()) << error.message;
  const auto F = gt::MinJerkTrajectoryF::create(t, p, yaw, error);
  ASSERT_TRUE(F.has_value()) << error.message;

  // The polynomial of each double segment in s, rows x, y, z, yaw: c_0..c_2 from its start,
  // c_3..c_5 from the acceleration (a cubic) at s = h/4, h/2, 3h/4.
  std::vector<Eigen::Matrix<double, 4, 6>> c(n - 1);
  for (int i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    const auto r0 = D->evaluate(t[i]);
    const Eigen::Vector4d a0(r0.a.x(), r0.a.y(), r0.a.z(), r0.yaw_acc);
    c[i].col(0) << r0.p, r0.yaw;
    c[i].col(1) << r0.v, r0.yaw_rate;
    c[i].col(2) = 0.5 * a0;
    Eigen::Matrix3d A;
    Eigen::Matrix<double, 3, 4> b;
    for (int r = 0; r < 3; ++r) {
      const double s = h * (r + 1) / 4.0;
      const auto ref = D->evaluate(t[i] + s);
      A.row(r) << 6.0 * s, 12.0 * s * s, 20.0 * s * s * s;
      b.row(r) = (Eigen::Vector4d(ref.a.x(), ref.a.y(), ref.a.z(), ref.yaw_acc) - a0).transpose();
    }
    c[i].rightCols<3>() = A.fullPivLu().solve(b).transpose();
  }
  // M_m(s), row by row: sum_j j!/(j-m)! |c_j| s^(j-m).
  auto magnitude = [&](int i, int m, double s) {
    Eigen::Vector4d M = Eigen::Vector4d::Zero();
    for (int j = m; j < 6; ++j) {
      double f = 1.0;
      for (int l = j - m + 1; l <= j; ++l) f *= l;
      M += f * std::pow(s, j - m) * c[i].col(j).cwiseAbs();
    }
    return M;
  };

  double worst = 0.0;
  int inside = 0, held = 0;
  for (int sample = 0; sample < 40000; ++sample) {
    const float tf = static_cast<float>(t.front() - 1.0 + (t.back() - t.front() + 2.0) * unit(rng));
    const double td = widen(tf);
    const double ulp = widen(std::nextafter(tf, std::numeric_limits<float>::infinity())) - td;
    bool near_knot = false;
    for (double tk : t) near_knot = near_knot || std::abs(td - tk) <= 2.0 * ulp;
    if (near_knot) continue;
    const geoflight::state::FlatReferenceF rf = F->evaluate(tf);
    const geoflight::state::FlatReference rd = D->evaluate(td);
    if (td < t.front() || td > t.back()) {  // held end point: rounded once, no derivatives
      ++held;
      for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(static_cast<double>(rf.p(k)) - rd.p(k)), kU * std::abs(rd.p(k)));
      ASSERT_LE(std::abs(static_cast<double>(rf.yaw) - rd.yaw), kU * std::abs(rd.yaw));
      ASSERT_EQ(rf.v, Eigen::Vector3f::Zero());
      ASSERT_EQ(rf.s, Eigen::Vector3f::Zero());
      continue;
    }
    ++inside;
    const int i = std::min(static_cast<int>(std::upper_bound(t.begin(), t.end(), td) - t.begin()) - 1, n - 2);
    const double s_bar = (td - t[i]) + 2.0 * delta_max;
    const Eigen::Vector3f got[5] = {rf.p, rf.v, rf.a, rf.j, rf.s};
    const Eigen::Vector3d want[5] = {rd.p, rd.v, rd.a, rd.j, rd.s};
    const float got_yaw[3] = {rf.yaw, rf.yaw_rate, rf.yaw_acc};
    const double want_yaw[3] = {rd.yaw, rd.yaw_rate, rd.yaw_acc};
    for (int m = 0; m < 5; ++m) {
      const Eigen::Vector4d bound = gamma_k(16.0 - 3.0 * m) * magnitude(i, m, s_bar);
      for (int k = 0; k < 3; ++k) {
        const double err = std::abs(static_cast<double>(got[m](k)) - want[m](k));
        ASSERT_LE(err, bound(k)) << "t " << td << " derivative " << m << " axis " << k;
        worst = std::max(worst, err / bound(k));
      }
      if (m < 3) {
        const double err = std::abs(static_cast<double>(got_yaw[m]) - want_yaw[m]);
        ASSERT_LE(err, bound(3)) << "t " << td << " yaw derivative " << m;
        worst = std::max(worst, err / bound(3));
      }
    }
  }
  EXPECT_GT(inside, 35000);
  EXPECT_GT(held, 100);
  std::printf("min-jerk: largest error %.3f of its bound\n", worst);
}

// The float scalar refuses knot times that collapse when rounded (a segment of no length).
TEST(PlanningFloat, MinJerkFloatRefusesKnotsThatRoundTogether) {
  const std::vector<double> t{100.0, 100.0 + 1e-6, 101.0};
  const std::vector<Eigen::Vector3d> p(3, Eigen::Vector3d::Zero());
  geoflight::ParamError error;
  EXPECT_TRUE(gt::MinJerkTrajectory::create(t, p, {}, error).has_value());
  EXPECT_FALSE(gt::MinJerkTrajectoryF::create(t, p, {}, error).has_value());
  EXPECT_STREQ(error.field, "times_s");
}
