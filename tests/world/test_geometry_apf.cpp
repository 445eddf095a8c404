// The APF planners fed by the FCL obstacle world: the paper's Table II scene planned through
// WorldApfSource, and per-obstacle APF parameters honoured.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace gp = geoflight::planning;
namespace gw = geoflight::world;

namespace {

gw::ObstacleWorld table2_world() {
  gw::ObstacleWorld w;
  w.add(gw::CylinderSpec{4.5, 5.0, 0.3, 10.0, 0.0}, std::nullopt, "obs_1");
  w.add(gw::CylinderSpec{2.0, 2.0, 0.2, 3.0, 0.0}, std::nullopt, "obs_2");
  return w;
}

}  // namespace

TEST(GeometryApf, Table2ScenePlannedAgainstTheFclWorldReachesTheGoalCollisionFree) {
  const gw::ObstacleWorld world = table2_world();
  const gp::RepulsiveParams rep{0.8, 2.5, 3};
  const gw::WorldApfSource source(world, rep, 0.0);
  gp::OfflinePlannerParams p;
  p.apf.attractive.k_a = 0.8;
  p.apf.repulsive = rep;
  const Eigen::Vector3d start(0.0, 0.0, 0.0), goal(10.0, 10.0, -10.0);
  const gp::OfflinePlan plan = gp::OfflineApfPlanner(p).plan(start, goal, source);
  ASSERT_EQ(plan.status, gp::ApfStatus::reached) << gp::to_string(plan.status);
  EXPECT_FALSE(plan.entered_obstacle);
  EXPECT_GT(plan.max_repulsive_force, 0.0);
  // An ArDrone-sized sphere (0.25 m) along the path stays clear of both cylinders.
  double clearance = 1e300;
  for (const gp::Waypoint& w : plan.waypoints) {
    ASSERT_FALSE(world.in_collision(w.q_m, 0.25)) << w.t_s;
    clearance = std::min(clearance, world.min_distance(w.q_m, 0.0));
  }
  EXPECT_NEAR(clearance, plan.min_eta_m, 1e-12);
}

TEST(GeometryApf, WorldSourceGivesTheSameForceAsAnalyticDistances) {
  const gw::ObstacleWorld world = table2_world();
  const gp::RepulsiveParams rep{0.8, 2.5, 2};
  const double radius = 0.2;
  const gw::WorldApfSource source(world, rep, radius);
  gp::ApfParams p;
  p.repulsive = rep;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 7.0), uz(-12.0, 1.0);
  const Eigen::Vector3d goal(10.0, 10.0, -10.0);
  const double cx[2] = {4.5, 2.0}, cy[2] = {5.0, 2.0}, cr[2] = {0.3, 0.2}, ch[2] = {10.0, 3.0};
  int felt = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng), uz(rng));
    Eigen::Vector3d expect = gp::attractive_force(q, goal, p.attractive);
    bool skip = false;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d d(q.x() - cx[i], q.y() - cy[i]);
      if (d.norm() <= cr[i] && q.z() >= -ch[i] && q.z() <= 0.0) skip = true;  // inside: not this test
      Eigen::Vector3d n(q.x(), q.y(), std::clamp(q.z(), -ch[i], 0.0));
      if (d.norm() > cr[i]) n.head<2>() = Eigen::Vector2d(cx[i], cy[i]) + cr[i] * d / d.norm();
      gp::ObstacleInfluence o;
      o.eta_m = (q - n).norm() - radius;
      o.nearest_m = n;
      o.params = rep;
      if (o.eta_m <= rep.eta0_m) expect += gp::repulsive_force(q, o, p.eta_min_m);
    }
    if (skip) continue;
    const gp::ApfForce F = gp::total_force(q, goal, p, source);
    ASSERT_LT((F.total - expect).norm(), 1e-9 * (1.0 + expect.norm())) << q.transpose();
    felt += F.obstacles_in_range > 0;
  }
  EXPECT_GT(felt, 200);
}

TEST(GeometryApf, PerObstacleParametersOverrideTheDefaults) {
  gw::ObstacleWorld world;
  world.add(gw::CylinderSpec{0.0, 0.0, 0.5, 10.0, 0.0}, gp::RepulsiveParams{2.0, 6.0, 3}, "wide influence");
  world.add(gw::CylinderSpec{20.0, 0.0, 0.5, 10.0, 0.0});  // uses the defaults
  const gp::RepulsiveParams defaults{0.8, 2.5, 3};
  const gw::WorldApfSource source(world, defaults, 0.0);
  EXPECT_DOUBLE_EQ(source.max_range_m(), 6.0);
  // 4.5 m from both axes' surfaces: only the obstacle with eta_0 = 6 m is felt.
  for (const double x : {5.0, 15.0}) {
    gp::RepulsionAccumulator acc(Eigen::Vector3d(x, 0.0, -5.0), gp::kDefaultEtaMin_m);
    source(acc.query_point(), acc);
    EXPECT_EQ(acc.count(), x < 10.0 ? 1 : 0) << x;
    if (x < 10.0) {
      EXPECT_NEAR(acc.force().x(), gp::repulsive_magnitude(4.5, {2.0, 6.0, 3}), 1e-12);
      EXPECT_NEAR(acc.force().tail<2>().norm(), 0.0, 1e-12);
    }
  }
}
