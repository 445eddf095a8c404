// Cost of one APF evaluation, eq. (22), with 10 obstacles: analytic distances (the core
// alone) and FCL distances from the obstacle world; plus the paper's surface-point mode,
// one dynamic-APF step and a whole offline plan of the Table II scene.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace gp = geoflight::planning;
namespace gw = geoflight::world;

namespace {

const double kXY[10][2] = {{3, 3}, {5, 5.5}, {8, 8}, {4.5, 5}, {2, 2}, {7, 2}, {2, 7}, {9, 4}, {5, 9}, {6, 7}};
const gp::RepulsiveParams kRep{0.8, 2.5, 3};
const Eigen::Vector3d kGoal(10.0, 10.0, -10.0);

struct AnalyticCylinders {
  double x[10], y[10], r[10], h[10];
  void operator()(const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) const noexcept {
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector2d d(q.x() - x[i], q.y() - y[i]);
      const double rho = d.norm();
      Eigen::Vector3d n(q.x(), q.y(), std::clamp(q.z(), -h[i], 0.0));
      if (rho > r[i]) n.head<2>() = Eigen::Vector2d(x[i], y[i]) + r[i] * d / rho;
      gp::ObstacleInfluence o;
      o.eta_m = (q - n).norm();
      if (o.eta_m > kRep.eta0_m) continue;
      o.nearest_m = n;
      o.params = kRep;
      acc.add(o);
    }
  }
};

AnalyticCylinders analytic() {
  AnalyticCylinders a{};
  for (int i = 0; i < 10; ++i) {
    a.x[i] = kXY[i][0];
    a.y[i] = kXY[i][1];
    a.r[i] = 0.2 + 0.05 * i;
    a.h[i] = 3.0 + i;
  }
  return a;
}

std::vector<Eigen::Vector3d> query_points() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 10.0), uz(-8.0, -0.5);
  std::vector<Eigen::Vector3d> q(256);
  for (auto& p : q) p = Eigen::Vector3d(u(rng), u(rng), uz(rng));
  return q;
}

void BM_TotalForce_10AnalyticCylinders(benchmark::State& state) {
  const AnalyticCylinders src = analytic();
  const auto q = query_points();
  const gp::ApfParams p;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gp::total_force(q[i++ & 255], kGoal, p, src).total);
}
BENCHMARK(BM_TotalForce_10AnalyticCylinders);

void BM_TotalForce_10FclCylinders(benchmark::State& state) {
  gw::ObstacleWorld w;
  for (int i = 0; i < 10; ++i) w.add(gw::CylinderSpec{kXY[i][0], kXY[i][1], 0.2 + 0.05 * i, 3.0 + i, 0.0});
  const gw::WorldApfSource src(w, kRep, 0.0);
  const auto q = query_points();
  const gp::ApfParams p;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gp::total_force(q[i++ & 255], kGoal, p, src).total);
}
BENCHMARK(BM_TotalForce_10FclCylinders);

void BM_TotalForce_SurfacePoints_10x450(benchmark::State& state) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10; ++i) {
    const auto c = gp::discretise_cylinder_surface(kXY[i][0], kXY[i][1], 0.2 + 0.05 * i, 3.0 + i, 9, 50);
    pts.insert(pts.end(), c.begin(), c.end());
  }
  const gp::SurfacePointSource src(pts, {0.05, 2.5, 3});
  const auto q = query_points();
  const gp::ApfParams p;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gp::total_force(q[i++ & 255], kGoal, p, src).total);
}
BENCHMARK(BM_TotalForce_SurfacePoints_10x450);

void BM_DynamicApfStep_10AnalyticCylinders(benchmark::State& state) {
  const AnalyticCylinders src = analytic();
  gp::DynamicApfParams p;
  p.alpha = gp::AlphaSchedule::authors_waypoint();
  gp::DynamicApf apf(p);
  apf.reset(Eigen::Vector3d::Zero(), kGoal);
  for (auto _ : state) {
    const gp::DesiredState& s = apf.step(apf.state().p_d, 0.01, src);
    benchmark::DoNotOptimize(s.a_d);
    if (s.status == gp::ApfStatus::reached) apf.reset(Eigen::Vector3d::Zero(), kGoal);
  }
}
BENCHMARK(BM_DynamicApfStep_10AnalyticCylinders);

void BM_OfflinePlan_Table2_Fcl(benchmark::State& state) {
  gw::ObstacleWorld w;
  w.add(gw::CylinderSpec{4.5, 5.0, 0.3, 10.0, 0.0});
  w.add(gw::CylinderSpec{2.0, 2.0, 0.2, 3.0, 0.0});
  const gw::WorldApfSource src(w, kRep, 0.0);
  gp::OfflinePlannerParams p;
  p.apf.repulsive = kRep;
  const gp::OfflineApfPlanner planner(p);
  std::size_t n = 0;
  for (auto _ : state) {
    const gp::OfflinePlan plan = planner.plan(Eigen::Vector3d::Zero(), kGoal, src);
    n = plan.waypoints.size();
    benchmark::DoNotOptimize(plan.path_length_m);
  }
  state.counters["waypoints"] = static_cast<double>(n);
}
BENCHMARK(BM_OfflinePlan_Table2_Fcl)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
