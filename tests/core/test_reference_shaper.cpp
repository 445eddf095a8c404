// The reference shaper of the dynamic planners: the bounds hold for any command sequence,
// a design-sized step is met without overshoot, the outputs are each other's exact
// derivatives, and with no bounds it is the paper's pass-through.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/reference_shaper.hpp"

namespace {

namespace gp = geoflight::planning;

gp::ReferenceShaperParams ardrone_bounds(double design_step_mps) {
  const geoflight::model::FlightEnvelope e = geoflight::model::flight_envelope(geoflight::model::ardrone(), {});
  gp::ReferenceShaperParams p;
  p.max_acceleration_mps2 = e.max_acceleration_mps2;
  p.max_jerk_mps3 = e.max_jerk_mps3;
  p.max_snap_mps4 = e.max_snap_mps4;
  p.design_step_mps = design_step_mps;
  return p;
}

struct Peaks {
  double a = 0, j = 0, s = 0;
};

TEST(ReferenceShaper, ADesignStepIsMetWithinTheBoundsAndWithoutOvershoot) {
  const gp::ReferenceShaperParams p = ardrone_bounds(1.5);
  gp::ReferenceShaper shaper(p);
  shaper.reset(Eigen::Vector3d::Zero());
  const Eigen::Vector3d cmd(1.5 / std::sqrt(2.0), -1.5 / std::sqrt(2.0), 0.0);
  Peaks pk;
  double max_speed = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const gp::ShapedReference& x = shaper.step(cmd, 0.01);
    pk.a = std::max(pk.a, x.a.norm());
    pk.j = std::max(pk.j, x.j.norm());
    pk.s = std::max(pk.s, x.s.norm());
    max_speed = std::max(max_speed, x.v.norm());
  }
  // The linear part is sized so that this step touches a bound and no saturation is needed
  // (the discrete loop is within a few per cent of the continuous peaks).
  EXPECT_LE(pk.a, 1.03 * p.max_acceleration_mps2);
  EXPECT_LE(pk.j, 1.03 * p.max_jerk_mps3);
  EXPECT_LE(pk.s, p.max_snap_mps4 * (1.0 + 1e-12));
  EXPECT_GT(std::max({pk.a / p.max_acceleration_mps2, pk.j / p.max_jerk_mps3, pk.s / p.max_snap_mps4}), 0.9)
      << "the time constant is not the smallest the bounds allow";
  EXPECT_LE(max_speed, 1.5 * 1.005) << "a triple real pole does not overshoot";
  EXPECT_NEAR((shaper.state().v - cmd).norm(), 0.0, 1e-6);
}

TEST(ReferenceShaper, BoundsHoldForRandomCommandSequences) {
  const gp::ReferenceShaperParams p = ardrone_bounds(1.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 200);
  for (int trial = 0; trial < 20; ++trial) {
    gp::ReferenceShaper shaper(p);
    shaper.reset(Eigen::Vector3d::Zero());
    Peaks pk;
    Eigen::Vector3d cmd = Eigen::Vector3d::Zero();
    int left = 0;
    for (int k = 0; k < 3000; ++k) {
      if (left-- <= 0) {  // steps up to three times the design step, held for 10 ms..2 s
        cmd = 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        left = hold(rng);
      }
      const gp::ShapedReference& x = shaper.step(cmd, 0.01);
      ASSERT_TRUE(x.p.allFinite() && x.v.allFinite() && x.a.allFinite() && x.j.allFinite());
      pk.a = std::max(pk.a, x.a.norm());
      pk.j = std::max(pk.j, x.j.norm());
      pk.s = std::max(pk.s, x.s.norm());
    }
    EXPECT_LE(pk.s, p.max_snap_mps4 * (1.0 + 1e-12)) << "trial " << trial;
    EXPECT_LE(pk.j, p.max_jerk_mps3 * 1.05) << "trial " << trial;
    EXPECT_LE(pk.a, p.max_acceleration_mps2 * 1.15) << "trial " << trial;
  }
}

TEST(ReferenceShaper, OutputsAreEachOthersExactDerivatives) {
  gp::ReferenceShaper shaper(ardrone_bounds(1.0));
  shaper.reset(Eigen::Vector3d(1.0, 2.0, -3.0));
  const double dt = 0.01;
  for (int k = 0; k < 300; ++k) {
    const gp::ShapedReference before = shaper.state();
    const gp::ShapedReference& x = shaper.step(Eigen::Vector3d(std::sin(0.05 * k), 1.0, -0.5), dt);
    // A constant snap over the cycle: each quantity is the integral of the next one.
    const Eigen::Vector3d j_mid = before.j + 0.5 * dt * x.s;
    EXPECT_NEAR((x.j - before.j - x.s * dt).norm(), 0.0, 1e-12);
    EXPECT_NEAR((x.a - before.a - dt * j_mid).norm(), 0.0, 1e-9);
    EXPECT_NEAR((x.v - before.v - dt * before.a - 0.5 * dt * dt * before.j - dt * dt * dt / 6.0 * x.s).norm(), 0.0, 1e-12);
  }
}

TEST(ReferenceShaper, WithoutBoundsItIsThePapersPassThrough) {
  gp::ReferenceShaper shaper;  // no bounds
  shaper.reset(Eigen::Vector3d::Zero());
  const gp::ShapedReference& x = shaper.step(Eigen::Vector3d(1.0, 0.0, 0.0), 0.01);
  EXPECT_EQ(x.v, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(x.a.x(), 100.0);  // (v - v_prev) / T_s
  EXPECT_DOUBLE_EQ(x.p.x(), 0.01);
}

TEST(ReferenceShaper, StopAlongRemovesOnlyTheMotionThatWay) {
  gp::ReferenceShaper shaper(ardrone_bounds(1.0));
  shaper.reset(Eigen::Vector3d::Zero());
  for (int k = 0; k < 100; ++k) shaper.step(Eigen::Vector3d(1.0, 1.0, 0.0), 0.01);
  shaper.stop_along(Eigen::Vector3d::UnitX());
  EXPECT_LE(shaper.state().v.x(), 0.0);
  EXPECT_LE(shaper.state().a.x(), 0.0);
  EXPECT_GT(shaper.state().v.y(), 0.5);
  shaper.stop_along(-Eigen::Vector3d::UnitY());  // moving away from -y: nothing to remove
  EXPECT_GT(shaper.state().v.y(), 0.5);
}

TEST(ReferenceShaper, RejectsBadBounds) {
  gp::ReferenceShaperParams p;
  p.max_acceleration_mps2 = -1.0;
  EXPECT_THROW(gp::ReferenceShaper{p}, std::invalid_argument);
  p = ardrone_bounds(1.0);
  p.design_step_mps = 0.0;
  EXPECT_THROW(gp::ReferenceShaper{p}, std::invalid_argument);
}

// The dynamic APF with the shaper: goal switches and the start no longer step v_d, and the
// reference it hands a faster controller (reference_at) is continuous across cycles.
TEST(DynamicApfShaped, GoalSwitchesKeepTheReferenceWithinTheBounds) {
  gp::DynamicApfParams p;
  p.apf.attractive.k_a = 0.8;
  p.max_speed_mps = 1.5;
  p.shaper = ardrone_bounds(1.5);
  gp::DynamicApf apf(p);
  auto no_obstacles = [](const Eigen::Vector3d&, gp::RepulsionAccumulator&) {};
  apf.reset(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(5, 0, -1));
  geoflight::state::FlatReference prev = apf.reference_at(0.0);
  double max_a = 0.0, max_jump = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k == 500) apf.set_goal(Eigen::Vector3d(5, 5, -1));   // mid-flight: a 90 deg turn
    if (k == 1200) apf.set_goal(Eigen::Vector3d(0, 0, -1));  // a reversal
    apf.step(apf.apf_point(), 0.01, no_obstacles);
    for (int i = 0; i < 10; ++i) {  // a 1 kHz controller samples the cycle
      const geoflight::state::FlatReference r = apf.reference_at(0.001 * i);
      max_a = std::max(max_a, r.a.norm());
      max_jump = std::max(max_jump, (r.p - prev.p).norm());
      prev = r;
    }
  }
  EXPECT_LE(max_a, 1.15 * p.shaper.max_acceleration_mps2);
  EXPECT_LE(max_jump, 1.5 * 0.001 * 1.01) << "the reference position moves at most v_max per ms";
  EXPECT_LT((apf.state().p_d - Eigen::Vector3d(0, 0, -1)).norm(), 0.05);
}

TEST(DynamicApfShaped, HoldsWhenStuckAndNeverGoesUnderTheGround) {
  gp::DynamicApfParams p;
  p.apf.attractive.k_a = 0.8;
  p.max_speed_mps = 1.5;
  p.shaper = ardrone_bounds(1.5);
  p.hold_when_stuck = true;
  p.ground_clearance_m = 0.25;
  gp::DynamicApf apf(p);
  auto no_obstacles = [](const Eigen::Vector3d&, gp::RepulsionAccumulator&) {};
  // A ceiling 2.5 m up pushes down harder than the goal at 1 m of altitude pulls: the APF
  // alone would drive the reference under the ground (the generated-city failure).
  auto ceiling = [](const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) {
    gp::ObstacleInfluence o;
    o.nearest_m = Eigen::Vector3d(q.x(), q.y(), -2.5);
    o.eta_m = q.z() + 2.5;
    o.params.k_r = 20.0;
    o.params.eta0_m = 4.0;
    acc.add(o);
  };
  apf.reset(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, -1));
  for (int k = 0; k < 300; ++k) apf.step(apf.apf_point(), 0.01, no_obstacles);
  apf.set_goal(Eigen::Vector3d(10, 0, -1));
  double max_z = -INFINITY;
  for (int k = 0; k < 1000; ++k) {
    apf.step(apf.apf_point(), 0.01, ceiling);
    max_z = std::max({max_z, apf.state().p_d.z(), apf.apf_point().z()});
  }
  EXPECT_LE(max_z, -0.25 + 1e-12);
  EXPECT_GT(apf.guard_cycles(), 0);
  // Declared stuck: the APF point stops at once and the reference brakes onto it and holds.
  apf.set_stuck();
  apf.step(apf.apf_point(), 0.01, ceiling);
  const Eigen::Vector3d held = apf.apf_point();
  for (int k = 0; k < 1000; ++k) apf.step(apf.apf_point(), 0.01, ceiling);
  EXPECT_TRUE(apf.holding());
  EXPECT_EQ(apf.apf_point(), held);
  EXPECT_LT((apf.state().p_d - held).norm(), 0.01);
  EXPECT_LT(apf.state().v_d.norm(), 0.01);
}

TEST(DynamicApfShaped, TheLeadOverTheVehicleIsBounded) {
  gp::DynamicApfParams p;
  p.apf.attractive.k_a = 0.8;
  p.max_speed_mps = 1.5;
  p.shaper = ardrone_bounds(1.5);
  p.max_lead_m = 1.0;
  gp::DynamicApf apf(p);
  auto no_obstacles = [](const Eigen::Vector3d&, gp::RepulsionAccumulator&) {};
  apf.reset(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(20, 0, -1));
  const Eigen::Vector3d stuck_vehicle(0, 0, -1);  // a vehicle that does not follow at all
  double max_lead = 0.0, max_reference_lead = 0.0;
  for (int k = 0; k < 2000; ++k) {
    apf.step(apf.apf_point(), 0.01, no_obstacles, 0.0, &stuck_vehicle);
    max_lead = std::max(max_lead, (apf.apf_point() - stuck_vehicle).norm());
    max_reference_lead = std::max(max_reference_lead, (apf.state().p_d - stuck_vehicle).norm());
  }
  EXPECT_LE(max_lead, 1.0 + 0.02);
  EXPECT_GT(max_lead, 0.5);
  // The shaped reference brakes onto the APF point within its bounds: a bounded overshoot.
  EXPECT_LE(max_reference_lead, 1.5);
}

}  // namespace
