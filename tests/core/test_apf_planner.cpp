// The APF planners of section VI-A on the paper's Table II scene and on a local minimum,
// with obstacles given by analytic distances (the FCL world is tested in tests/world).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "geoflight/planning/apf_planner.hpp"

namespace gp = geoflight::planning;

namespace {

// A vertical cylinder standing on the ground (NED): axis at (x, y), z in [-h, 0].
struct Cyl {
  double x, y, r, h;
};

// Nearest surface point of the cylinder to q and the signed distance (negative inside).
double cylinder_distance(const Cyl& c, const Eigen::Vector3d& q, Eigen::Vector3d* nearest) {
  const Eigen::Vector2d d(q.x() - c.x, q.y() - c.y);
  const double rho = d.norm();
  const bool in_z = q.z() >= -c.h && q.z() <= 0.0;
  if (rho <= c.r && in_z) {  // inside: leave through the side, the top or the bottom
    const double side = c.r - rho, top = q.z() + c.h, bottom = -q.z();
    *nearest = q;
    if (side <= top && side <= bottom) {
      const Eigen::Vector2d u = rho > 0.0 ? Eigen::Vector2d(d / rho) : Eigen::Vector2d(1.0, 0.0);
      nearest->x() = c.x + c.r * u.x();
      nearest->y() = c.y + c.r * u.y();
      return -side;
    }
    nearest->z() = top <= bottom ? -c.h : 0.0;
    return -std::min(top, bottom);
  }
  Eigen::Vector2d xy = rho > c.r ? Eigen::Vector2d(Eigen::Vector2d(c.x, c.y) + c.r * d / rho)
                                 : Eigen::Vector2d(q.x(), q.y());
  *nearest = Eigen::Vector3d(xy.x(), xy.y(), std::clamp(q.z(), -c.h, 0.0));
  return (q - *nearest).norm();
}

struct CylinderSource {
  std::vector<Cyl> cyls;
  gp::RepulsiveParams params;
  void operator()(const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) const {
    for (const Cyl& c : cyls) {
      gp::ObstacleInfluence o;
      o.eta_m = cylinder_distance(c, q, &o.nearest_m);
      if (o.eta_m > params.eta0_m) continue;
      o.inside = o.eta_m < 0.0;
      o.params = params;
      acc.add(o);
    }
  }
};

// An axis-aligned box: nearest point by clamping (outside only is enough for a wall test).
struct BoxSource {
  Eigen::Vector3d lo, hi;
  gp::RepulsiveParams params;
  void operator()(const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) const {
    gp::ObstacleInfluence o;
    o.nearest_m = q.cwiseMax(lo).cwiseMin(hi);
    o.eta_m = (q - o.nearest_m).norm();
    if (o.eta_m > params.eta0_m) return;
    o.params = params;
    acc.add(o);
  }
};

// The paper's Table II scene: k_a 0.8, k_r 0.8, eta_0 2.5, gamma 3.
CylinderSource table2() { return CylinderSource{{{4.5, 5.0, 0.3, 10.0}, {2.0, 2.0, 0.2, 3.0}}, {0.8, 2.5, 3}}; }

gp::OfflinePlannerParams table2_params() {
  gp::OfflinePlannerParams p;
  p.apf.attractive.k_a = 0.8;
  p.apf.repulsive = {0.8, 2.5, 3};
  p.dt_s = 0.01;
  p.goal_tolerance_m = 0.05;
  return p;
}

const Eigen::Vector3d kStart(0.0, 0.0, 0.0);
const Eigen::Vector3d kGoal(10.0, 10.0, -10.0);  // 10 m altitude in NED

double max_accel(const std::vector<gp::Waypoint>& w, double t_end, double dt) {
  double a = 0.0;
  for (std::size_t k = 1; k < w.size() && w[k].t_s <= t_end; ++k)
    a = std::max(a, (w[k].v_mps - w[k - 1].v_mps).norm() / dt);
  return a;
}

}  // namespace

TEST(OfflineApf, Table2SceneReachesGoalWithEveryWaypointOutside) {
  const CylinderSource scene = table2();
  const gp::OfflineApfPlanner planner(table2_params());
  const gp::OfflinePlan plan = planner.plan(kStart, kGoal, scene);
  ASSERT_EQ(plan.status, gp::ApfStatus::reached) << gp::to_string(plan.status);
  EXPECT_LT((plan.waypoints.back().q_m - kGoal).norm(), 0.05);
  EXPECT_FALSE(plan.entered_obstacle);
  for (const gp::Waypoint& w : plan.waypoints) {
    Eigen::Vector3d n;
    for (const Cyl& c : scene.cyls) ASSERT_GT(cylinder_distance(c, w.q_m, &n), 0.0) << w.t_s;
  }
  // Timed waypoints with period T_s, consistent with q_k = q_{k-1} + v T_s.
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    ASSERT_NEAR(plan.waypoints[k].t_s - plan.waypoints[k - 1].t_s, 0.01, 1e-12);
    ASSERT_LT((plan.waypoints[k].q_m - plan.waypoints[k - 1].q_m - 0.01 * plan.waypoints[k].v_mps).norm(), 1e-12);
  }
  EXPECT_GE(plan.path_length_m, (kGoal - kStart).norm());
  EXPECT_GT(plan.max_repulsive_force, 0.0);  // the obstacles were felt
  EXPECT_GT(plan.min_eta_m, 0.0);
}

TEST(OfflineApf, FilterCutsTheInitialAccelerationPeak) {
  const CylinderSource scene = table2();
  gp::OfflinePlannerParams p = table2_params();
  p.alpha = gp::AlphaSchedule::off();
  const gp::OfflinePlan raw = gp::OfflineApfPlanner(p).plan(kStart, kGoal, scene);
  p.alpha = gp::AlphaSchedule::authors_waypoint();
  const gp::OfflinePlan filtered = gp::OfflineApfPlanner(p).plan(kStart, kGoal, scene);
  ASSERT_EQ(raw.status, gp::ApfStatus::reached);
  ASSERT_EQ(filtered.status, gp::ApfStatus::reached);
  // Unfiltered, v jumps from rest to |F| ~ k_a in one step: a ~ k_a / T_s = 80 m/s^2.
  const double a_raw = max_accel(raw.waypoints, 1.0, p.dt_s);
  const double a_filt = max_accel(filtered.waypoints, 1.0, p.dt_s);
  EXPECT_GT(a_raw, 0.5 * p.apf.attractive.k_a / p.dt_s);
  EXPECT_LT(a_filt, 0.1 * a_raw);
}

TEST(OfflineApf, StuckInTheSymmetricLocalMinimumBehindAWideWall) {
  // Goal straight behind a wall 20 m wide and 20 m tall, start on its axis of symmetry: the
  // repulsion is exactly opposite the attraction, so eq. (22) has an equilibrium in front.
  const BoxSource wall{Eigen::Vector3d(4.8, -10.0, -15.0), Eigen::Vector3d(5.2, 10.0, 5.0), {0.8, 2.5, 3}};
  gp::OfflinePlannerParams p = table2_params();
  p.stuck.window_s = 5.0;
  const gp::OfflinePlan plan = gp::OfflineApfPlanner(p).plan(Eigen::Vector3d(0.0, 0.0, -5.0),
                                                              Eigen::Vector3d(10.0, 0.0, -5.0), wall);
  EXPECT_EQ(plan.status, gp::ApfStatus::stuck) << gp::to_string(plan.status);
  const Eigen::Vector3d end = plan.waypoints.back().q_m;
  EXPECT_LT(end.x(), 4.8);
  EXPECT_GT(end.x(), 4.8 - 2.5);
  EXPECT_LT(plan.iterations, p.max_iterations);
  EXPECT_FALSE(plan.entered_obstacle);
}

TEST(OfflineApf, SpeedLimitAndIterationBudgetAreHonoured) {
  const CylinderSource scene = table2();
  gp::OfflinePlannerParams p = table2_params();
  p.apf.attractive.k_a = 3.8;  // the paper's fast run, |F| well above the limit
  p.max_speed_mps = 0.5;
  const gp::OfflinePlan plan = gp::OfflineApfPlanner(p).plan(kStart, kGoal, scene);
  EXPECT_EQ(plan.status, gp::ApfStatus::reached);
  for (const gp::Waypoint& w : plan.waypoints) ASSERT_LE(w.v_mps.norm(), 0.5 + 1e-12);
  p.max_iterations = 100;
  const gp::OfflinePlan cut = gp::OfflineApfPlanner(p).plan(kStart, kGoal, scene);
  EXPECT_EQ(cut.status, gp::ApfStatus::max_iterations);
  EXPECT_EQ(cut.waypoints.size(), 101u);
}

TEST(OfflineApf, SurfacePointModeAlsoAvoidsTheObstacles) {
  // The authors' discretisation: 9 angles x 50 heights per cylinder, and their k_r = 0.05
  // for the sum over all points (section VII-A).
  std::vector<Eigen::Vector3d> pts = gp::discretise_cylinder_surface(4.5, 5.0, 0.3, 10.0, 9, 50);
  const auto more = gp::discretise_cylinder_surface(2.0, 2.0, 0.2, 3.0, 9, 50);
  pts.insert(pts.end(), more.begin(), more.end());
  const gp::SurfacePointSource points(pts, {0.05, 2.5, 3});
  const gp::OfflinePlan plan = gp::OfflineApfPlanner(table2_params()).plan(kStart, kGoal, points);
  ASSERT_EQ(plan.status, gp::ApfStatus::reached) << gp::to_string(plan.status);
  const CylinderSource exact = table2();
  for (const gp::Waypoint& w : plan.waypoints) {
    Eigen::Vector3d n;
    for (const Cyl& c : exact.cyls) ASSERT_GT(cylinder_distance(c, w.q_m, &n), 0.0) << w.t_s;
  }
}

TEST(DynamicApf, IntegratesVelocityDifferencesAccelerationAndReachesTheGoal) {
  gp::DynamicApfParams p;
  p.apf.attractive.k_a = 0.8;
  p.apf.repulsive = {0.8, 2.5, 3};
  p.alpha = gp::AlphaSchedule::authors_waypoint();
  const CylinderSource scene = table2();
  gp::DynamicApf apf(p);
  apf.reset(kStart, kGoal, 0.0);
  const double dt = 0.01, yaw_rate = 0.1;
  gp::DesiredState prev = apf.state();
  bool reached = false;
  for (int k = 0; k < 20000 && !reached; ++k) {
    const gp::DesiredState& s = apf.step(prev.p_d, dt, scene, yaw_rate);
    ASSERT_LT((s.p_d - prev.p_d - s.v_d * dt).norm(), 1e-12);
    ASSERT_LT((s.a_d - (s.v_d - prev.v_d) / dt).norm(), 1e-9);
    ASSERT_NEAR(s.yaw_rad, yaw_rate * s.t_s, 1e-9);
    ASSERT_NE(s.status, gp::ApfStatus::stuck);
    Eigen::Vector3d n;
    for (const Cyl& c : scene.cyls) ASSERT_GT(cylinder_distance(c, s.p_d, &n), 0.0);
    reached = s.status == gp::ApfStatus::reached;
    prev = s;
  }
  EXPECT_TRUE(reached);
  EXPECT_NEAR(prev.yaw_accel_radps2, 0.0, 1e-12);
}

TEST(DynamicApf, ReportsStuckBehindTheWallAndKeepsTheReferenceSmooth) {
  const BoxSource wall{Eigen::Vector3d(4.8, -10.0, -15.0), Eigen::Vector3d(5.2, 10.0, 5.0), {0.8, 2.5, 3}};
  gp::DynamicApfParams p;
  p.apf.repulsive = wall.params;
  p.stuck.window_s = 5.0;
  p.alpha = gp::AlphaSchedule::authors_waypoint();
  gp::DynamicApf apf(p);
  apf.reset(Eigen::Vector3d(0.0, 0.0, -5.0), Eigen::Vector3d(10.0, 0.0, -5.0));
  double a_max = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const gp::DesiredState& s = apf.step(apf.state().p_d, 0.01, wall);
    a_max = std::max(a_max, s.a_d.norm());
  }
  EXPECT_EQ(apf.state().status, gp::ApfStatus::stuck);
  EXPECT_LT(apf.state().p_d.x(), 4.8);
  EXPECT_LT(a_max, 5.0);
}
