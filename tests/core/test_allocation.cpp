#include <gtest/gtest.h>

#include <random>

#include "geoflight/model/allocation.hpp"

using namespace geoflight::model;

TEST(AllocationMatrix, PlusLayoutIsEquation4) {
  const QuadrotorParams p = plus_layout();
  const double lcT = p.rotors[0].arm_length_m * p.rotors[0].c_T, cQ = p.rotors[0].c_Q(), cT = p.rotors[0].c_T;
  Eigen::Matrix4d eq4;
  eq4 << 0, -lcT, 0, lcT,  //
      lcT, 0, -lcT, 0,     //
      -cQ, cQ, -cQ, cQ,    //
      cT, cT, cT, cT;
  EXPECT_LT((allocation_matrix(p) - eq4).norm(), 1e-18);
}

TEST(AllocationMatrix, ArDroneIsEquation29InTheFrdFrame) {
  // Eq. (29) is RotorS's matrix in its FLU body frame; in FRD the pitch and yaw rows flip sign.
  Eigen::Matrix4d eq29;
  const double a = 5.44e-7, q = 1.37e-7, t = 8.55e-6;
  eq29 << -a, a, a, -a,  //
      -a, a, -a, a,      //
      -q, -q, q, q,      //
      t, t, t, t;
  const Eigen::Matrix4d flu_to_frd = Eigen::Vector4d(1, -1, -1, 1).asDiagonal();
  const Eigen::Matrix4d A = allocation_matrix(ardrone());
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(A(r, c), (flu_to_frd * eq29)(r, c), 0.01 * std::abs(eq29(r, c))) << r << "," << c;
  // And exactly: 0.09 * 8.54858e-6 * sin 45 deg (REFERENCE.md).
  EXPECT_NEAR(std::abs(A(0, 0)), 0.09 * 8.54858e-6 * std::sqrt(0.5), 1e-20);
}

// The ArDrone (X), the plus layout, and an X whose rotors differ (limits and thrust
// coefficients): the allocator's limited path has a shortcut for identical rotors, and this
// vehicle takes its general pair-by-pair path.
enum class Layout { kX, kPlus, kUnequalRotors };
QuadrotorParams vehicle(Layout layout) {
  if (layout == Layout::kPlus) return plus_layout();
  QuadrotorParams p = ardrone();
  if (layout == Layout::kUnequalRotors) {
    p.rotors[1].speed_max_radps = 760.0;
    p.rotors[2].speed_min_radps = 120.0;
    p.rotors[3].c_T *= 1.05;
  }
  return p;
}
class AllocatorTest : public ::testing::TestWithParam<Layout> {};

TEST_P(AllocatorTest, FeasibleWrenchRoundTripsExactly) {
  const QuadrotorParams p = vehicle(GetParam());
  const Allocator alloc(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> w(150.0, 750.0);  // inside every rotor's range
  for (int i = 0; i < 1000; ++i) {
    RotorVector speeds;
    for (int k = 0; k < 4; ++k) speeds(k) = w(rng);
    const Wrench demand = alloc.wrench_from_speeds(speeds);
    const AllocationResult r = alloc.allocate(demand);
    EXPECT_FALSE(r.saturated());
    EXPECT_LT((r.speed_radps - speeds).norm(), 1e-8);
    EXPECT_NEAR(r.achieved.u_T_N, demand.u_T_N, 1e-12);
    EXPECT_LT((r.achieved.tau_Nm - demand.tau_Nm).norm(), 1e-14);
    EXPECT_LT(r.unallocated.tau_Nm.norm() + std::abs(r.unallocated.u_T_N), 1e-12);
  }
}

TEST_P(AllocatorTest, InfeasibleDemandsKeepRollPitchAndThrustBeforeYaw) {
  const QuadrotorParams p = vehicle(GetParam());
  const Allocator alloc(p);
  RotorVector w_min, w_max;
  for (int k = 0; k < 4; ++k) w_min(k) = p.rotors[k].speed_min_radps, w_max(k) = p.rotors[k].speed_max_radps;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> thrust(0.0, 40.0), tau_rp(-1.0, 1.0), tau_y(-0.3, 0.3);
  int yaw_only_cut = 0, thrust_cut = 0, rp_cut = 0;
  for (int i = 0; i < 5000; ++i) {
    const Wrench d{thrust(rng), Eigen::Vector3d(tau_rp(rng), tau_rp(rng), tau_y(rng))};
    const AllocationResult r = alloc.allocate(d);
    // Speeds always within limits.
    EXPECT_TRUE((r.speed_radps.array() >= w_min.array() * (1 - 1e-12)).all() &&
                (r.speed_radps.array() <= w_max.array() * (1 + 1e-12)).all());
    // The reported residual is what was really lost.
    const Wrench got = alloc.wrench_from_speeds(r.speed_radps);
    EXPECT_NEAR(r.unallocated.u_T_N, d.u_T_N - got.u_T_N, 1e-9);
    EXPECT_LT((r.unallocated.tau_Nm - (d.tau_Nm - got.tau_Nm)).norm(), 1e-9);
    // Roll/pitch is never rotated, only scaled.
    const double s_rp = got.tau_Nm.head<2>().norm() / d.tau_Nm.head<2>().norm();
    EXPECT_LE(s_rp, 1.0 + 1e-9);
    EXPECT_LT((got.tau_Nm.head<2>() - s_rp * d.tau_Nm.head<2>()).norm(), 1e-9);
    // Yaw is given up first: asking for yaw never costs thrust or roll/pitch.
    const Wrench no_yaw = alloc.allocate(Wrench{d.u_T_N, {d.tau_Nm.x(), d.tau_Nm.y(), 0.0}}).achieved;
    EXPECT_LE(std::abs(got.u_T_N - d.u_T_N), std::abs(no_yaw.u_T_N - d.u_T_N) + 1e-9);
    EXPECT_GE(got.tau_Nm.head<2>().norm(), no_yaw.tau_Nm.head<2>().norm() - 1e-9);
    EXPECT_LE(std::abs(got.tau_Nm.z()), std::abs(d.tau_Nm.z()) + 1e-12);
    EXPECT_GE(got.tau_Nm.z() * d.tau_Nm.z(), -1e-15);
    if (r.yaw_limited && !r.roll_pitch_limited && !r.thrust_limited) {
      ++yaw_only_cut;
      EXPECT_NEAR(got.u_T_N, d.u_T_N, 1e-9);
      EXPECT_LT((got.tau_Nm.head<2>() - d.tau_Nm.head<2>()).norm(), 1e-9);
    }
    if (r.roll_pitch_limited) {
      ++rp_cut;
      // Maximal: no total thrust would have carried more of the roll/pitch demand.
      for (double u : {0.0, 5.0, 12.0, 18.0, 24.0}) {
        const Wrench other = alloc.allocate(Wrench{u, {d.tau_Nm.x(), d.tau_Nm.y(), 0.0}}).achieved;
        EXPECT_LE(other.tau_Nm.head<2>().norm(), got.tau_Nm.head<2>().norm() + 1e-9);
      }
    }
    if (r.thrust_limited && !r.roll_pitch_limited) {
      ++thrust_cut;
    }
    if (!r.thrust_limited) {
      EXPECT_NEAR(got.u_T_N, d.u_T_N, 1e-9);
    }
  }
  EXPECT_GT(yaw_only_cut, 50);  // the sampled demands exercise every case
  EXPECT_GT(thrust_cut, 50);
  EXPECT_GT(rp_cut, 50);
}

TEST_P(AllocatorTest, NonFiniteDemandGivesFiniteSpeeds) {
  const Allocator alloc(vehicle(GetParam()));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Wrench& d : {Wrench{nan, {0, 0, 0}}, Wrench{inf, {nan, 1, -inf}}, Wrench{-inf, {inf, inf, inf}}}) {
    const AllocationResult r = alloc.allocate(d);
    EXPECT_TRUE(r.speed_radps.allFinite());
    EXPECT_TRUE((r.speed_radps.array() >= 0.0).all() && (r.speed_radps.array() <= 838.0).all());
    EXPECT_TRUE(r.demand_nonfinite);
  }
  // Finite but absurd: the products overflow to +-Inf and their sums to NaN inside the inverse map.
  const double big = std::numeric_limits<double>::max();
  for (const Wrench& d : {Wrench{big, {big, -big, big}}, Wrench{-big, {big, big, -big}}, Wrench{1.0, {big, big, 0}}}) {
    const AllocationResult r = alloc.allocate(d);
    EXPECT_TRUE(r.speed_radps.allFinite());
    EXPECT_TRUE((r.speed_radps.array() >= 0.0).all() && (r.speed_radps.array() <= 838.0).all());
    EXPECT_FALSE(r.demand_nonfinite);
    EXPECT_TRUE(r.saturated());
  }
}

TEST_P(AllocatorTest, OneNonFiniteComponentIsDroppedAndTheRestAllocatedExactly) {
  const QuadrotorParams p = vehicle(GetParam());
  const Allocator alloc(p);
  const Wrench hover = alloc.wrench_from_speeds(RotorVector(600.0, 610.0, 620.0, 630.0));
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d u_tau(hover.u_T_N, hover.tau_Nm.x(), hover.tau_Nm.y(), hover.tau_Nm.z());
      Eigen::Vector4d expected = u_tau;
      u_tau(k) = bad;
      expected(k) = 0.0;
      const AllocationResult r = alloc.allocate(Wrench{u_tau(0), u_tau.tail<3>()});
      EXPECT_TRUE(r.demand_nonfinite) << k;
      EXPECT_TRUE(r.speed_radps.allFinite()) << k;
      if (k == 0) continue;  // no thrust at all cannot carry the torques
      // Without the bad component the hover demand is feasible: the rest is met exactly.
      EXPECT_FALSE(r.saturated()) << k;
      EXPECT_NEAR(r.achieved.u_T_N, expected(0), 1e-12) << k;
      EXPECT_LT((r.achieved.tau_Nm - expected.tail<3>()).norm(), 1e-14) << k;
    }
  }
}

TEST_P(AllocatorTest, RotorsAtTheirLimitsAreMarked) {
  const QuadrotorParams p = vehicle(GetParam());
  const Allocator alloc(p);
  const double hi = p.rotors[0].speed_max_radps;
  for (unsigned mask = 0; mask < 16; ++mask) {
    RotorVector speeds(500.0, 520.0, 540.0, 560.0);
    unsigned expected = 0;
    for (int i = 0; i < 4; ++i) {
      if (mask & (1u << i)) {
        speeds(i) = (i % 2 == 0) ? p.rotors[i].speed_min_radps : p.rotors[i].speed_max_radps;
        expected |= 1u << i;
      }
    }
    const AllocationResult r = alloc.allocate(alloc.wrench_from_speeds(speeds));
    EXPECT_EQ(r.saturated_rotors, expected) << mask;
    EXPECT_LT((r.speed_radps.cwiseAbs2() - speeds.cwiseAbs2()).norm(), 1e-9 * hi * hi) << mask;
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, AllocatorTest,
                         ::testing::Values(Layout::kX, Layout::kPlus, Layout::kUnequalRotors));

// The shortcut for identical rotors (the widest pair bounds the roll/pitch fraction) against
// the general pair-by-pair bound: the same vehicle with one rotor's top speed a part in 1e12
// higher takes the general path, and every infeasible demand comes out the same.
TEST(Allocator, IdenticalRotorsShortcutMatchesThePairBounds) {
  for (const QuadrotorParams& same : {ardrone(), plus_layout()}) {
    QuadrotorParams nudged = same;
    nudged.rotors[2].speed_max_radps *= 1.0 + 1e-12;
    const Allocator fast(same), general(nudged);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> thrust(-5.0, 45.0), tau_rp(-1.5, 1.5), tau_y(-0.4, 0.4);
    int limited = 0;
    for (int i = 0; i < 20000; ++i) {
      const Wrench d{thrust(rng), Eigen::Vector3d(tau_rp(rng), tau_rp(rng), tau_y(rng))};
      const AllocationResult a = fast.allocate(d), b = general.allocate(d);
      limited += a.roll_pitch_limited;
      // In w^2, where the allocation works (near a stopped rotor the square root magnifies).
      const double w2_max = same.rotors[0].speed_max_radps * same.rotors[0].speed_max_radps;
      EXPECT_LT((a.speed_radps.cwiseAbs2() - b.speed_radps.cwiseAbs2()).cwiseAbs().maxCoeff(), 1e-9 * w2_max) << i;
      EXPECT_EQ(a.roll_pitch_limited, b.roll_pitch_limited) << i;
      EXPECT_EQ(a.thrust_limited, b.thrust_limited) << i;
      EXPECT_EQ(a.yaw_limited, b.yaw_limited) << i;
    }
    EXPECT_GT(limited, 2000);  // the shortcut was taken, and often
  }
}

TEST(Vehicle, ValidationRejectsBadParameters) {
  QuadrotorParams p = ardrone();
  p.mass_kg = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = ardrone();
  p.inertia_kgm2(0, 0) = -0.1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = ardrone();
  for (auto& r : p.rotors) r.angle_rad = 0.0;  // all rotors on one arm: singular eq. (4)
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_NO_THROW(ardrone().validate());
}
