// The APF force laws of section IV against their own potentials: every force must be the
// negative gradient of the potential it claims to come from (finite differences), vanish
// beyond eta_0, switch continuously at |e| = 1 and stay finite on contact.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/force_filter.hpp"

namespace gp = geoflight::planning;

namespace {

template <class U>
Eigen::Vector3d numeric_gradient(U&& potential, const Eigen::Vector3d& q, double h) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d a = q, b = q;
    a[i] += h;
    b[i] -= h;
    g[i] = (potential(a) - potential(b)) / (2.0 * h);
  }
  return g;
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

}  // namespace

class RepulsiveGradient : public ::testing::TestWithParam<int> {};

TEST_P(RepulsiveGradient, ForceIsNegativeGradientOfEq19ForAPointObstacle) {
  gp::RepulsiveParams p;
  p.k_r = 0.8;
  p.eta0_m = 2.5;
  p.gamma = GetParam();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> eta_dist(0.1, 0.9 * p.eta0_m);
  const Eigen::Vector3d q_obs(1.0, -2.0, -3.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q = q_obs + eta_dist(rng) * random_unit(rng);
    // A point obstacle: eta = |q - q_obs| exactly, so eq. (19) is a function of q alone.
    auto U = [&](const Eigen::Vector3d& x) { return gp::repulsive_potential((x - q_obs).norm(), p); };
    gp::ObstacleInfluence o;
    o.eta_m = (q - q_obs).norm();
    o.nearest_m = q_obs;
    o.params = p;
    const Eigen::Vector3d f = gp::repulsive_force(q, o, 1e-3);
    const Eigen::Vector3d fd = -numeric_gradient(U, q, 1e-6 * o.eta_m);
    ASSERT_LE((f - fd).norm(), 1e-6 * f.norm()) << "gamma " << p.gamma << " eta " << o.eta_m;
    // And it pushes away from the obstacle (the sign fix of eq. 21).
    ASSERT_GT(f.dot(q - q_obs), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Gamma2And3, RepulsiveGradient, ::testing::Values(2, 3));

TEST(Repulsive, VanishesBeyondEta0AndIsContinuousThere) {
  for (int gamma : {2, 3}) {
    gp::RepulsiveParams p{0.8, 2.5, gamma};
    EXPECT_EQ(gp::repulsive_magnitude(2.5 + 1e-12, p), 0.0);
    EXPECT_EQ(gp::repulsive_magnitude(100.0, p), 0.0);
    EXPECT_EQ(gp::repulsive_potential(2.6, p), 0.0);
    // Just inside eta_0 the force tends to zero: (1/eta - 1/eta_0)^(gamma-1) -> 0.
    EXPECT_LT(gp::repulsive_magnitude(2.5 - 1e-9, p), 1e-8);
    EXPECT_LT(gp::repulsive_potential(2.5 - 1e-9, p), 1e-8);
    gp::ObstacleInfluence o;
    o.eta_m = 3.0;
    o.nearest_m = Eigen::Vector3d(3.0, 0.0, 0.0);
    o.params = p;
    EXPECT_EQ(gp::repulsive_force(Eigen::Vector3d::Zero(), o).norm(), 0.0);
  }
}

TEST(Repulsive, ClampKeepsForceFiniteOnContactAndInside) {
  gp::RepulsiveParams p{0.8, 2.5, 3};
  const double eta_min = 0.05;
  const double at_min = gp::repulsive_magnitude(eta_min, p, eta_min);
  const double analytic = p.k_r / (eta_min * eta_min) * std::pow(1.0 / eta_min - 1.0 / p.eta0_m, 2);
  EXPECT_NEAR(at_min, analytic, 1e-12 * analytic);
  for (double eta : {0.049, 1e-6, 0.0, -0.3}) {
    const double m = gp::repulsive_magnitude(eta, p, eta_min);
    EXPECT_TRUE(std::isfinite(m));
    EXPECT_DOUBLE_EQ(m, at_min) << eta;
  }
  // The magnitude is monotone decreasing in eta above the clamp.
  double prev = at_min;
  for (double eta = 0.06; eta < 2.5; eta += 0.01) {
    const double m = gp::repulsive_magnitude(eta, p, eta_min);
    EXPECT_LT(m, prev);
    prev = m;
  }
}

TEST(Repulsive, InsideFlipsDirectionTowardTheNearestSurfacePoint) {
  gp::ObstacleInfluence o;
  o.eta_m = -0.1;
  o.inside = true;
  o.nearest_m = Eigen::Vector3d(1.0, 0.0, 0.0);  // the way out is +x
  const Eigen::Vector3d f = gp::repulsive_force(Eigen::Vector3d(0.9, 0.0, 0.0), o);
  EXPECT_GT(f.x(), 0.0);
  EXPECT_NEAR(f.y(), 0.0, 1e-15);
  EXPECT_NEAR(f.norm(), gp::repulsive_magnitude(0.0, o.params), 1e-9);
}

TEST(Attractive, ForceIsNegativeGradientAwayFromTheSwitch) {
  gp::AttractiveParams p;
  p.k_a = 0.8;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(0.05, 6.0);
  const Eigen::Vector3d goal(10.0, 10.0, -10.0);
  int tested = 0;
  for (int k = 0; k < 500; ++k) {
    const double n = r(rng);
    if (std::abs(n - 1.0) < 1e-3) continue;
    const Eigen::Vector3d q = goal + n * random_unit(rng);
    auto U = [&](const Eigen::Vector3d& x) { return gp::attractive_potential(x, goal, p); };
    const Eigen::Vector3d f = gp::attractive_force(q, goal, p);
    const Eigen::Vector3d fd = -numeric_gradient(U, q, 1e-6);
    ASSERT_LE((f - fd).norm(), 1e-7 * f.norm());
    // The pieces: eq. (15) = -grad eq. (14) inside, eq. (17) = -grad eq. (16) outside.
    auto Ua = [&](const Eigen::Vector3d& x) { return gp::attractive_potential_quadratic(x, goal, p.k_a); };
    auto Ub = [&](const Eigen::Vector3d& x) { return gp::attractive_potential_conic(x, goal, p.k_a); };
    const Eigen::Vector3d piece = n < 1.0 ? Eigen::Vector3d(-numeric_gradient(Ua, q, 1e-6))
                                          : Eigen::Vector3d(-numeric_gradient(Ub, q, 1e-6));
    ASSERT_LE((f - piece).norm(), 1e-7 * f.norm());
    ++tested;
  }
  EXPECT_GT(tested, 400);
}

TEST(Attractive, ContinuousAtTheSwitchAndMagnitudesOfEq18) {
  gp::AttractiveParams p;
  p.k_a = 0.8;
  const Eigen::Vector3d goal(1.0, 2.0, 3.0);
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Eigen::Vector3d below = gp::attractive_force(goal + (1.0 - 1e-10) * u, goal, p);
  const Eigen::Vector3d above = gp::attractive_force(goal + (1.0 + 1e-10) * u, goal, p);
  EXPECT_LT((below - above).norm(), 1e-9);
  EXPECT_NEAR(gp::attractive_force(goal + 7.0 * u, goal, p).norm(), p.k_a, 1e-12);       // f_b
  EXPECT_NEAR(gp::attractive_force(goal + 0.25 * u, goal, p).norm(), 0.25 * p.k_a, 1e-12);  // f_a
  EXPECT_EQ(gp::attractive_force(goal, goal, p).norm(), 0.0);
  // Potential continuous at the switch too.
  EXPECT_NEAR(gp::attractive_potential(goal + (1.0 - 1e-10) * u, goal, p),
              gp::attractive_potential(goal + (1.0 + 1e-10) * u, goal, p), 1e-9);
}

TEST(TotalForce, IsAttractivePlusSumOfRepulsiveEq22) {
  gp::ApfParams p;
  const Eigen::Vector3d q(1.0, 1.0, -1.0), goal(10.0, 10.0, -10.0);
  gp::ObstacleInfluence a, b;
  a.eta_m = 0.7;
  a.nearest_m = q + Eigen::Vector3d(0.7, 0.0, 0.0);
  b.eta_m = 1.2;
  b.nearest_m = q + Eigen::Vector3d(0.0, -1.2, 0.0);
  b.params.gamma = 2;
  auto source = [&](const Eigen::Vector3d&, gp::RepulsionAccumulator& acc) {
    acc.add(a);
    acc.add(b);
  };
  const gp::ApfForce F = gp::total_force(q, goal, p, source);
  const Eigen::Vector3d expect = gp::attractive_force(q, goal, p.attractive) + gp::repulsive_force(q, a) +
                                 gp::repulsive_force(q, b);
  EXPECT_LT((F.total - expect).norm(), 1e-12);
  EXPECT_EQ(F.obstacles_in_range, 2);
  EXPECT_DOUBLE_EQ(F.min_eta_m, 0.7);
  EXPECT_LT(F.repulsive.x(), 0.0);  // pushed away from the obstacle at +x
  EXPECT_GT(F.repulsive.y(), 0.0);  // and from the one at -y
}

TEST(SurfacePoints, SumOverPointsWithinEta0MatchesBruteForce) {
  const auto pts = gp::discretise_cylinder_surface(2.0, 2.0, 0.2, 3.0, 9, 50);
  ASSERT_EQ(pts.size(), 450u);
  for (const auto& p : pts) {
    EXPECT_NEAR(std::hypot(p.x() - 2.0, p.y() - 2.0), 0.2, 1e-12);
    EXPECT_GE(p.z(), -3.0 - 1e-12);
    EXPECT_LE(p.z(), 1e-12);
  }
  gp::RepulsiveParams rp{0.05, 2.5, 3};
  gp::SurfacePointSource src(pts, rp);
  const Eigen::Vector3d q(1.0, 0.5, -4.0);  // 1 m above the top: only part within eta_0
  gp::RepulsionAccumulator acc(q, gp::kDefaultEtaMin_m);
  src(q, acc);
  Eigen::Vector3d brute = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& p : pts) {
    const double eta = (q - p).norm();
    if (eta > rp.eta0_m) continue;
    brute += gp::repulsive_magnitude(eta, rp) * (q - p) / eta;
    ++n;
  }
  EXPECT_GT(n, 0);
  EXPECT_LT(n, 450);
  EXPECT_EQ(acc.count(), n);
  EXPECT_LT((acc.force() - brute).norm(), 1e-12 * brute.norm());
}

TEST(ForceFilter, OffIsIdentityAndScheduleMatchesTheAuthors) {
  gp::ForceFilter off(gp::AlphaSchedule::off());
  const Eigen::Vector3d F(0.3, -0.2, 0.9);
  EXPECT_EQ(off.update(F, 0.0), F);
  const gp::AlphaSchedule s = gp::AlphaSchedule::authors_waypoint();
  EXPECT_DOUBLE_EQ(s.alpha(0.0), 5e-7);                          // clamped to alpha_min
  EXPECT_NEAR(s.alpha(0.5), 5e-7 * 250.0 * 250.0, 1e-15);        // 0.03125
  EXPECT_DOUBLE_EQ(s.alpha(2.0), 0.5);                           // 5e-7 (1000)^2 = 0.5
  EXPECT_DOUBLE_EQ(s.alpha(50.0), 0.5);                          // clamped to alpha_max
  // Eq. (30) by hand for two steps from rest.
  gp::ForceFilter f(s);
  const Eigen::Vector3d y1 = f.update(F, 1.0);
  EXPECT_LT((y1 - s.alpha(1.0) * F).norm(), 1e-15);
  const Eigen::Vector3d y2 = f.update(2.0 * F, 1.01);
  EXPECT_LT((y2 - ((1.0 - s.alpha(1.01)) * y1 + s.alpha(1.01) * 2.0 * F)).norm(), 1e-15);
  // A constant input is reached geometrically.
  for (int k = 0; k < 200; ++k) f.update(F, 3.0);
  EXPECT_LT((f.value() - F).norm(), 1e-12);
  EXPECT_THROW(gp::ForceFilter(gp::AlphaSchedule::constant(1.5)), std::invalid_argument);
}

TEST(Params, ValidationNamesTheOffendingField) {
  gp::RepulsiveParams r{0.8, 2.5, 4};
  try {
    r.validate();
    FAIL() << "gamma 4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos);
  }
  gp::ApfParams p;
  p.eta_min_m = 3.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
