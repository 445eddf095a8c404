// Minimum-jerk trajectories through timed waypoints (the paper's minjerkpolytraj step).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "geoflight/trajectory/min_jerk.hpp"
#include "fixtures.hpp"

namespace gt = geoflight::trajectory;

namespace {
using geoflight::test::Waypoints;
using geoflight::test::random_waypoints;

double scale_of(const gt::MinJerkTrajectory& traj, int derivative) {
  double m = 1e-12;
  const double t0 = traj.start_time(), t1 = traj.end_time();
  for (int i = 0; i <= 2000; ++i) {
    const gt::FlatReference r = traj.evaluate(t0 + (t1 - t0) * i / 2000.0);
    const Eigen::Vector3d* d[] = {&r.p, &r.v, &r.a, &r.j, &r.s};
    m = std::max(m, d[derivative]->lpNorm<Eigen::Infinity>());
  }
  return m;
}

// Quintic Hermite segment from end values (independent of the library's implementation):
// returns int_0^h jerk^2 dt by 3-point Gauss-Legendre (exact: jerk^2 is a quartic).
double segment_jerk_cost(double h, double p0, double v0, double a0, double p1, double v1, double a1) {
  // Solve for the monomial coefficients directly from the six end conditions.
  Eigen::Matrix<double, 6, 6> M;
  M << 1, 0, 0, 0, 0, 0,  //
      0, 1, 0, 0, 0, 0,   //
      0, 0, 2, 0, 0, 0,   //
      1, h, h * h, std::pow(h, 3), std::pow(h, 4), std::pow(h, 5),  //
      0, 1, 2 * h, 3 * h * h, 4 * std::pow(h, 3), 5 * std::pow(h, 4),  //
      0, 0, 2, 6 * h, 12 * h * h, 20 * std::pow(h, 3);
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << p0, v0, a0, p1, v1, a1;
  const Eigen::Matrix<double, 6, 1> c = M.fullPivLu().solve(rhs);
  auto jerk = [&](double t) { return 6 * c(3) + 24 * c(4) * t + 60 * c(5) * t * t; };
  const double g = std::sqrt(3.0 / 5.0);
  const double nodes[3] = {-g, 0.0, g}, weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double J = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double t = 0.5 * h * (nodes[i] + 1.0);
    J += 0.5 * h * weights[i] * jerk(t) * jerk(t);
  }
  return J;
}

// Total jerk cost of one axis given knot values and derivatives.
double jerk_cost(const std::vector<double>& t, const std::vector<double>& p, const std::vector<double>& v,
                 const std::vector<double>& a) {
  double J = 0.0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    J += segment_jerk_cost(t[i + 1] - t[i], p[i], v[i], a[i], p[i + 1], v[i + 1], a[i + 1]);
  }
  return J;
}

}  // namespace

// Two waypoints: the classic rest-to-rest quintic p0 + dP (10 tau^3 - 15 tau^4 + 6 tau^5).
TEST(TrajectoryMinJerk, TwoWaypointsGiveTheClassicQuintic) {
  const double t0 = 2.0, T = 3.0;
  const Eigen::Vector3d p0(1.0, -2.0, -0.5), p1(4.0, 2.0, -10.0);
  const gt::MinJerkTrajectory traj({t0, t0 + T}, {p0, p1}, {0.2, 1.4});
  const Eigen::Vector3d d = p1 - p0;
  for (int i = 0; i <= 100; ++i) {
    const double x = i / 100.0;
    const gt::FlatReference r = traj.evaluate(t0 + x * T);
    const double s = 10 * std::pow(x, 3) - 15 * std::pow(x, 4) + 6 * std::pow(x, 5);
    const double ds = (30 * x * x - 60 * std::pow(x, 3) + 30 * std::pow(x, 4)) / T;
    const double dds = (60 * x - 180 * x * x + 120 * std::pow(x, 3)) / (T * T);
    const double d3s = (60 - 360 * x + 360 * x * x) / std::pow(T, 3);
    const double d4s = (-360 + 720 * x) / std::pow(T, 4);
    EXPECT_LT((r.p - (p0 + s * d)).norm(), 1e-12);
    EXPECT_LT((r.v - ds * d).norm(), 1e-12);
    EXPECT_LT((r.a - dds * d).norm(), 1e-12);
    EXPECT_LT((r.j - d3s * d).norm(), 1e-12);
    EXPECT_LT((r.s - d4s * d).norm(), 1e-12);
    EXPECT_NEAR(r.yaw, 0.2 + 1.2 * s, 1e-12);
    EXPECT_NEAR(r.yaw_rate, 1.2 * ds, 1e-12);
    EXPECT_NEAR(r.yaw_acc, 1.2 * dds, 1e-12);
  }
}

TEST(TrajectoryMinJerk, InterpolatesWaypointsAndRestsAtBothEnds) {
  const Waypoints w = random_waypoints(40, 7);
  const gt::MinJerkTrajectory traj(w.t, w.p, w.yaw);
  for (std::size_t k = 0; k < w.t.size(); ++k) {
    const gt::FlatReference r = traj.evaluate(w.t[k]);
    EXPECT_LT((r.p - w.p[k]).norm(), 1e-10) << k;
    EXPECT_NEAR(r.yaw, w.yaw[k], 1e-10) << k;  // |steps| < pi: unwrapping changes nothing
  }
  for (double t : {w.t.front(), w.t.back()}) {
    const gt::FlatReference r = traj.evaluate(t);
    EXPECT_LT(r.v.norm() + r.a.norm(), 1e-12);
  }
  // Just inside the ends the derivatives vanish continuously (v = a = 0 there).
  const gt::FlatReference in = traj.evaluate(w.t.front() + 1e-7);
  EXPECT_LT(in.v.norm(), 1e-5);
  // Outside: hold the end points with zero derivatives.
  for (double t : {w.t.front() - 5.0, w.t.back() + 5.0, std::nan("")}) {
    const gt::FlatReference r = traj.evaluate(t);
    const std::size_t k = t > w.t.back() ? w.t.size() - 1 : 0;
    EXPECT_EQ(r.p, w.p[k]);
    EXPECT_NEAR(r.yaw, w.yaw[k], 1e-12);  // unwrapped sum of steps: round-off only
    EXPECT_EQ(r.v.norm() + r.a.norm() + r.j.norm() + r.s.norm() + std::abs(r.yaw_rate) +
                  std::abs(r.yaw_acc),
              0.0);
  }
}

// C^4 at interior knots: v, a, jerk and snap agree from both sides (jerk and snap are
// where a wrong linear solve would show as jumps of O(1)).
TEST(TrajectoryMinJerk, FourTimesContinuouslyDifferentiableAtKnots) {
  const Waypoints w = random_waypoints(60, 11);
  const gt::MinJerkTrajectory traj(w.t, w.p, w.yaw);
  const double scales[5] = {scale_of(traj, 0), scale_of(traj, 1), scale_of(traj, 2),
                            scale_of(traj, 3), scale_of(traj, 4)};
  const double eps = 1e-9;
  for (std::size_t k = 1; k + 1 < w.t.size(); ++k) {
    const gt::FlatReference L = traj.evaluate(w.t[k] - eps), R = traj.evaluate(w.t[k] + eps);
    // Each derivative may change by eps times the next one; allow 1e-6 of its scale.
    EXPECT_LT((L.p - R.p).norm(), 1e-6 * scales[0]) << k;
    EXPECT_LT((L.v - R.v).norm(), 1e-6 * scales[1]) << k;
    EXPECT_LT((L.a - R.a).norm(), 1e-6 * scales[2]) << k;
    EXPECT_LT((L.j - R.j).norm(), 1e-6 * scales[3]) << k;
    EXPECT_LT((L.s - R.s).norm(), 1e-6 * scales[4]) << k;
    EXPECT_NEAR(L.yaw_rate, R.yaw_rate, 1e-6);
    EXPECT_NEAR(L.yaw_acc, R.yaw_acc, 1e-6);
  }
}

// Each reported derivative is the time derivative of the one below it.
TEST(TrajectoryMinJerk, DerivativesMatchFiniteDifferences) {
  const Waypoints w = random_waypoints(25, 3);
  const gt::MinJerkTrajectory traj(w.t, w.p, w.yaw);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(w.t.front() + 0.01, w.t.back() - 0.01);
  const double h = 1e-5;
  for (int i = 0; i < 300; ++i) {
    const double t = u(rng);
    const gt::FlatReference r = traj.evaluate(t), f = traj.evaluate(t + h), b = traj.evaluate(t - h);
    // Central differences: error h^2/6 times the third derivative, plus round-off / h.
    EXPECT_LT(((f.p - b.p) / (2 * h) - r.v).norm(), 1e-5 * (1.0 + r.v.norm()));
    EXPECT_LT(((f.v - b.v) / (2 * h) - r.a).norm(), 1e-5 * (1.0 + r.a.norm()));
    EXPECT_LT(((f.a - b.a) / (2 * h) - r.j).norm(), 1e-4 * (1.0 + r.j.norm()));
    EXPECT_LT(((f.j - b.j) / (2 * h) - r.s).norm(), 1e-3 * (1.0 + r.s.norm()));
    EXPECT_NEAR((f.yaw - b.yaw) / (2 * h), r.yaw_rate, 1e-5);
    EXPECT_NEAR((f.yaw_rate - b.yaw_rate) / (2 * h), r.yaw_acc, 1e-5);
  }
}

// Optimality: the interior derivatives minimise the jerk integral. Random perturbations of
// them all raise it; and it equals the minimiser of the (dense) quadratic J(v, a) found
// independently by finite-difference Hessian and gradient.
TEST(TrajectoryMinJerk, MinimisesTheJerkIntegral) {
  const Waypoints w = random_waypoints(12, 21);
  const gt::MinJerkTrajectory traj(w.t, w.p, w.yaw);
  const std::size_t n = w.t.size();
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> p(n), v(n), a(n);
    for (std::size_t k = 0; k < n; ++k) {
      const gt::FlatReference r = traj.evaluate(w.t[k]);
      p[k] = w.p[k](axis);
      v[k] = r.v(axis);
      a[k] = r.a(axis);
    }
    // The library's own jerk, integrated numerically, is what the Hermite formula gives.
    double J_lib = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const int m = 400;
      const double h = (w.t[i + 1] - w.t[i]) / m;
      for (int q = 0; q < m; ++q) {  // midpoint rule
        const double j = traj.evaluate(w.t[i] + (q + 0.5) * h).j(axis);
        J_lib += j * j * h;
      }
    }
    const double J0 = jerk_cost(w.t, p, v, a);
    EXPECT_NEAR(J_lib, J0, 1e-4 * J0);

    std::mt19937 rng(100 + axis);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> vp = v, ap = a;
      const double size = std::pow(10.0, -3.0 + 3.0 * (trial % 4) / 3.0);  // 1e-3 .. 1
      for (std::size_t k = 1; k + 1 < n; ++k) {
        vp[k] += size * noise(rng);
        ap[k] += size * noise(rng);
      }
      EXPECT_GT(jerk_cost(w.t, p, vp, ap), J0) << "axis " << axis << ", trial " << trial;
    }

    // Dense check: J is quadratic in z = interior (v, a); build H and g by central
    // differences (exact for a quadratic up to round-off) and solve H z = -g.
    const int dim = static_cast<int>(2 * (n - 2));
    auto cost = [&](const Eigen::VectorXd& z) {
      std::vector<double> vz(n, 0.0), az(n, 0.0);
      for (std::size_t k = 1; k + 1 < n; ++k) {
        vz[k] = z(2 * (k - 1));
        az[k] = z(2 * (k - 1) + 1);
      }
      return jerk_cost(w.t, p, vz, az);
    };
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dim);
    Eigen::MatrixXd H(dim, dim);
    Eigen::VectorXd g(dim);
    const double J00 = cost(zero);
    for (int i = 0; i < dim; ++i) {
      const Eigen::VectorXd ei = Eigen::VectorXd::Unit(dim, i);
      g(i) = (cost(ei) - cost(-ei)) / 2.0;
      for (int j = 0; j < dim; ++j) {
        const Eigen::VectorXd ej = Eigen::VectorXd::Unit(dim, j);
        H(i, j) = (cost(ei + ej) - cost(ei) - cost(ej) + J00);
      }
    }
    const Eigen::VectorXd z = H.ldlt().solve(-g);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      EXPECT_NEAR(z(2 * (k - 1)), v[k], 1e-6 * (1.0 + std::abs(v[k]))) << "v at knot " << k;
      EXPECT_NEAR(z(2 * (k - 1) + 1), a[k], 1e-6 * (1.0 + std::abs(a[k]))) << "a at knot " << k;
    }
  }
}

// The APF planner's output: one waypoint every 10 ms for 35 s (3500 waypoints), along a
// smooth path with small noise. Builds, stays finite, interpolates and is still C^4.
TEST(TrajectoryMinJerk, ThousandsOfDenseWaypoints) {
  const int n = 3500;
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<double> t(n), yaw(n);
  std::vector<Eigen::Vector3d> p(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 0.01 * k;
    const double s = t[k] / 35.0;
    p[k] = Eigen::Vector3d(10.0 * s + 0.5 * std::sin(3.0 * s), 10.0 * s, -10.0 * s) +
           Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    yaw[k] = std::remainder(4.0 * s * geoflight::math::kTwoPi, geoflight::math::kTwoPi);  // wraps
  }
  const gt::MinJerkTrajectory traj(t, p, yaw);
  EXPECT_EQ(traj.num_waypoints(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; k += 7) {
    const gt::FlatReference r = traj.evaluate(t[k]);
    EXPECT_LT((r.p - p[k]).norm(), 1e-9) << k;
    // Unwrapped: continuous yaw growing to 4 turns, equal to the waypoint modulo 2 pi.
    EXPECT_NEAR(std::remainder(r.yaw - yaw[k], geoflight::math::kTwoPi), 0.0, 1e-9) << k;
  }
  EXPECT_NEAR(traj.evaluate(t.back()).yaw - traj.evaluate(t.front()).yaw,
              4.0 * geoflight::math::kTwoPi * (t.back() / 35.0), 1e-6);
  double max_s = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const gt::FlatReference r = traj.evaluate(-1.0 + 37.0 * i / 100000.0);
    ASSERT_TRUE(r.p.allFinite() && r.v.allFinite() && r.a.allFinite() && r.j.allFinite() &&
                r.s.allFinite() && std::isfinite(r.yaw) && std::isfinite(r.yaw_rate) &&
                std::isfinite(r.yaw_acc));
    max_s = std::max(max_s, r.s.norm());
  }
  for (int k = 1; k < n - 1; k += 13) {
    const gt::FlatReference L = traj.evaluate(t[k] - 1e-10), R = traj.evaluate(t[k] + 1e-10);
    EXPECT_LT((L.s - R.s).norm(), 1e-6 * max_s) << k;
  }
}

// Yaw unwrapping: from 179 deg to -179 deg turns 2 deg, not 358.
TEST(TrajectoryMinJerk, YawTurnsTheShortWay) {
  const double a = 179.0 * geoflight::math::kPi / 180.0;
  const gt::MinJerkTrajectory traj({0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, {a, -a});
  EXPECT_NEAR(traj.evaluate(1.0).yaw - a, 2.0 * geoflight::math::kPi / 180.0, 1e-12);
  // No yaw given: yaw is zero throughout.
  const gt::MinJerkTrajectory no_yaw({0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()});
  EXPECT_EQ(no_yaw.evaluate(0.5).yaw, 0.0);
}

TEST(TrajectoryMinJerk, RejectsInvalidWaypoints) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  EXPECT_THROW(gt::MinJerkTrajectory({0.0}, {z}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, 1.0}, {z}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, 0.0}, {z, z}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({1.0, 0.0}, {z, z}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, std::nan("")}, {z, z}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, 1.0}, {z, Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())}),
               std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, 1.0}, {z, z}, {0.0}), std::invalid_argument);
  EXPECT_THROW(gt::MinJerkTrajectory({0.0, 1.0}, {z, z}, {0.0, std::nan("")}), std::invalid_argument);
}
