// Local minima of the APF and the vortex escape (planning/local_minimum.hpp): a wall and a
// U-shaped trap between the vehicle and the goal, obstacles given by analytic box distances.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"

namespace gp = geoflight::planning;

namespace {

struct Aabb {
  Eigen::Vector3d lo, hi;
};

// One influence per box, its nearest point, as the FCL world reports obstacles.
struct BoxSource {
  std::vector<Aabb> boxes;
  gp::RepulsiveParams params;
  double radius_m = 0.25;

  void operator()(const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) const noexcept {
    for (const Aabb& b : boxes) {
      const Eigen::Vector3d p = q.cwiseMax(b.lo).cwiseMin(b.hi);
      const double d = (q - p).norm();
      gp::ObstacleInfluence o;
      o.inside = d == 0.0;
      o.eta_m = d - radius_m;
      if (o.inside) continue;  // the tests fail on clearance before this matters
      if (o.eta_m > params.eta0_m) continue;
      o.nearest_m = p;
      o.params = params;
      acc.add(o);
    }
  }
  double clearance(const Eigen::Vector3d& q) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Aabb& b : boxes) best = std::min(best, (q - q.cwiseMax(b.lo).cwiseMin(b.hi)).norm() - radius_m);
    return best;
  }
};

gp::DynamicApfParams planner_params() {
  gp::DynamicApfParams p;
  p.apf.attractive.k_a = 0.5;  // the city run's gains (section VII-B)
  p.apf.repulsive.k_r = 0.05;
  p.apf.repulsive.eta0_m = 5.5;
  p.goal_tolerance_m = 0.1;
  p.max_speed_mps = 1.5;
  return p;
}

struct Flight {
  bool reached = false;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double t_s = 0.0;
  bool planner_flagged_stuck = false;
};

template <class Source>
Flight fly_pure(const BoxSource& world, Source& source, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                double t_max_s) {
  gp::DynamicApf apf(planner_params());
  apf.reset(start, goal);
  Flight f;
  const double dt = 0.01;
  for (int k = 0; k * dt < t_max_s; ++k) {
    const gp::DesiredState& d = apf.step(apf.state().p_d, dt, source);
    f.min_clearance_m = std::min(f.min_clearance_m, world.clearance(d.p_d));
    f.planner_flagged_stuck |= d.status == gp::ApfStatus::stuck;
    f.t_s = d.t_s;
    if (d.status == gp::ApfStatus::reached) {
      f.reached = true;
      break;
    }
  }
  return f;
}

Flight fly_escape(const BoxSource& world, gp::LocalMinimumEscape<const BoxSource>& escape, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& goal, double t_max_s) {
  gp::DynamicApf apf(planner_params());
  apf.reset(start, goal);
  Flight f;
  const double dt = 0.01;
  for (int k = 0; k * dt < t_max_s; ++k) {
    const Eigen::Vector3d q = apf.state().p_d;
    escape.update(q, apf.goal(), dt);
    const gp::DesiredState& d = apf.step(q, dt, escape);
    f.min_clearance_m = std::min(f.min_clearance_m, world.clearance(d.p_d));
    f.t_s = d.t_s;
    if (d.status == gp::ApfStatus::reached) {
      f.reached = true;
      break;
    }
  }
  return f;
}

BoxSource wall_world() {
  BoxSource w;
  w.boxes = {{{4.0, -3.0, -5.0}, {4.4, 3.0, 0.0}}};
  w.params = planner_params().apf.repulsive;
  return w;
}

// A U open toward the start: the goal lies behind its bottom.
BoxSource u_trap_world() {
  BoxSource w;
  w.boxes = {{{5.0, -3.0, -5.0}, {5.4, 3.0, 0.0}},
             {{1.0, -3.4, -5.0}, {5.4, -3.0, 0.0}},
             {{1.0, 3.0, -5.0}, {5.4, 3.4, 0.0}}};
  w.params = planner_params().apf.repulsive;
  return w;
}

}  // namespace

TEST(LocalMinimum, TheAccumulatorAddsAForceExactlyAndReportsAClearanceWithoutOne) {
  const Eigen::Vector3d q(3.0, -2.0, -1.0);
  gp::RepulsionAccumulator acc(q, gp::kDefaultEtaMin_m);
  const Eigen::Vector3d f(0.3, -1.2, 0.05);
  acc.add_force(f);
  EXPECT_EQ(acc.force(), f);  // exactly: no disguise as an obstacle of eq. (20)
  EXPECT_TRUE(std::isinf(acc.min_eta_m()));
  EXPECT_EQ(acc.count(), 0);
  EXPECT_EQ(acc.max_single_force(), f.norm());
  acc.add_force(Eigen::Vector3d(std::nan(""), 0.0, 0.0));  // ignored
  EXPECT_EQ(acc.force(), f);
  acc.report_clearance(0.7, false);
  acc.report_clearance(1.5, false);
  EXPECT_EQ(acc.force(), f);
  EXPECT_EQ(acc.min_eta_m(), 0.7);
  EXPECT_FALSE(acc.inside());
  EXPECT_EQ(acc.count(), 2);
  acc.report_clearance(-0.1, true);
  EXPECT_TRUE(acc.inside());
}

TEST(LocalMinimum, TangentIsHorizontalAndPerpendicular) {
  const Eigen::Vector3d n(-0.8, 0.1, -0.3);
  const Eigen::Vector3d t = gp::LocalMinimumEscapeCore::tangent(n);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.z(), 0.0, 1e-15);
  EXPECT_NEAR(t.dot(n), 0.0, 1e-12);
  EXPECT_TRUE(gp::LocalMinimumEscapeCore::tangent(Eigen::Vector3d(0, 0, 2.0)).isZero());
}

TEST(LocalMinimum, PureApfStallsInFrontOfAWall) {
  const BoxSource world = wall_world();
  const Flight f = fly_pure(world, world, {0.0, 0.0, -1.0}, {8.0, 0.0, -1.0}, 60.0);
  EXPECT_FALSE(f.reached);
  EXPECT_TRUE(f.planner_flagged_stuck);
  EXPECT_GT(f.min_clearance_m, 0.0);
}

TEST(LocalMinimum, VortexEscapesAWallWithoutTouchingIt) {
  const BoxSource world = wall_world();
  gp::LocalMinimumEscape<const BoxSource> escape(world, planner_params().apf);
  const Flight f = fly_escape(world, escape, {0.0, 0.0, -1.0}, {8.0, 0.0, -1.0}, 120.0);
  EXPECT_TRUE(f.reached) << "t = " << f.t_s;
  EXPECT_GT(f.min_clearance_m, 0.1);
  EXPECT_EQ(escape.local_minima_detected(), 1);
  EXPECT_EQ(escape.local_minima_escaped(), 1);
  EXPECT_FALSE(escape.escaping());
}

TEST(LocalMinimum, GoalSideChoosesTheCirculation) {
  // Goal off to +y behind the wall: the escape must go round the +y end (side with t . e > 0).
  const BoxSource world = wall_world();
  gp::LocalMinimumEscapeCore core;
  const Eigen::Vector3d q(3.2, 0.0, -1.0), goal(8.0, 1.5, -1.0);
  const Eigen::Vector3d f_rep(-0.5, 0.0, 0.0), f_att = 0.5 * (goal - q).normalized();
  // Not an equilibrium (the wall's normal is -x): found by the progress window.
  for (int k = 0; k < 2000 && !core.escaping(); ++k) core.update(0.01 * k, q, goal, f_att, f_rep);
  ASSERT_TRUE(core.escaping());
  EXPECT_GT(core.vortex(f_att, f_rep, 0.5, 5.5).y(), 0.0);
  EXPECT_TRUE(core.vortex(f_att, f_rep, 5.6, 5.5).isZero());
}

TEST(LocalMinimum, VortexEscapesAUTrap) {
  const BoxSource world = u_trap_world();
  const Eigen::Vector3d start(-2.0, 0.0, -1.0), goal(9.0, 0.0, -1.0);
  const Flight pure = fly_pure(world, world, start, goal, 60.0);
  EXPECT_FALSE(pure.reached);
  gp::LocalMinimumEscape<const BoxSource> escape(world, planner_params().apf);
  const Flight f = fly_escape(world, escape, start, goal, 240.0);
  EXPECT_TRUE(f.reached) << "t = " << f.t_s << " escaped " << escape.local_minima_escaped();
  EXPECT_GT(f.min_clearance_m, 0.1);
  EXPECT_GE(escape.local_minima_escaped(), 1);
}

// The offline chart (section VI-A) with the same escape: the paper's chart stalls in front of
// the wall and inside the U; with OfflinePlannerParams::escape it reaches the goal, every
// waypoint outside the obstacles' collision radius.
gp::OfflinePlannerParams chart_params(bool escape) {
  gp::OfflinePlannerParams p;
  p.apf = planner_params().apf;
  p.goal_tolerance_m = 0.1;
  p.max_speed_mps = 1.5;
  p.max_time_s = 1000.0;
  p.max_iterations = 100000;
  p.escape = escape;
  return p;
}

gp::OfflinePlan chart(const BoxSource& world, const Eigen::Vector3d& start, const Eigen::Vector3d& goal, bool escape) {
  return gp::OfflineApfPlanner(chart_params(escape)).plan(start, goal, world);
}

TEST(LocalMinimum, OfflineChartEscapesAWallAndAUTrapItOtherwiseStallsIn) {
  for (const BoxSource& world : {wall_world(), u_trap_world()}) {
    const Eigen::Vector3d start(-2.0, 0.0, -1.0), goal(9.0, 0.0, -1.0);
    const gp::OfflinePlan pure = chart(world, start, goal, false);
    EXPECT_EQ(pure.status, gp::ApfStatus::stuck);
    EXPECT_GT(pure.final_distance_m, 3.0);
    EXPECT_EQ(pure.local_minima_detected, 0);
    const gp::OfflinePlan out = chart(world, start, goal, true);
    EXPECT_EQ(out.status, gp::ApfStatus::reached) << "ended " << out.final_distance_m << " m short";
    EXPECT_GE(out.local_minima_detected, 1);
    EXPECT_EQ(out.local_minima_escaped, out.local_minima_detected);
    EXPECT_FALSE(out.entered_obstacle);
    double clearance = std::numeric_limits<double>::infinity();
    for (const gp::Waypoint& w : out.waypoints) clearance = std::min(clearance, world.clearance(w.q_m));
    EXPECT_GT(clearance, 0.1);
    // Until the minimum is detected the chart is the paper's: the same waypoints, bit for bit.
    ASSERT_GT(pure.waypoints.size(), 200u);
    for (std::size_t k = 0; k < 200; ++k) EXPECT_EQ(pure.waypoints[k].q_m, out.waypoints[k].q_m) << k;
  }
}

TEST(LocalMinimum, OfflineChartWithTheEscapeEndsStuckWhenTheEscapeGivesUp) {
  // A closed box round the goal: no way in; the escape flips its side once, then gives up.
  BoxSource world;
  world.params = planner_params().apf.repulsive;
  world.boxes = {{{5.0, -3.0, -5.0}, {5.4, 3.0, 0.0}}, {{10.6, -3.0, -5.0}, {11.0, 3.0, 0.0}},
                 {{5.0, -3.4, -5.0}, {11.0, -3.0, 0.0}}, {{5.0, 3.0, -5.0}, {11.0, 3.4, 0.0}}};
  gp::OfflinePlannerParams p = chart_params(true);
  p.escape_params.escape_timeout_s = 20.0;
  const gp::OfflinePlan out = gp::OfflineApfPlanner(p).plan({0.0, 0.0, -1.0}, {8.0, 0.0, -1.0}, world);
  EXPECT_EQ(out.status, gp::ApfStatus::stuck);
  EXPECT_GE(out.local_minima_detected, 1);
  EXPECT_LT(out.waypoints.back().t_s, 200.0);  // gave up after two timeouts, not at max_time
  EXPECT_FALSE(out.entered_obstacle);
}

TEST(LocalMinimum, ParamsAreValidated) {
  gp::LocalMinimumParams p;
  p.vortex_gain = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.default_side = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_NO_THROW(gp::LocalMinimumParams{}.validate());
}
