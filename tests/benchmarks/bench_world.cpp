// Cost of the obstacle world's per-step queries: a sphere against 10 cylinders (FCL
// primitives through the broadphase) and against a ~1000-triangle mesh.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "geoflight/world/obstacle_world.hpp"

namespace gw = geoflight::world;

namespace {

// Ten cylinders over a 10 m x 10 m field, as in the paper's scenes.
gw::ObstacleWorld ten_cylinders() {
  gw::ObstacleWorld w;
  const double xy[10][2] = {{3, 3}, {5, 5.5}, {8, 8}, {4.5, 5}, {2, 2}, {7, 2}, {2, 7}, {9, 4}, {5, 9}, {6, 7}};
  for (int i = 0; i < 10; ++i) w.add(gw::CylinderSpec{xy[i][0], xy[i][1], 0.2 + 0.05 * i, 3.0 + i, 0.0});
  return w;
}

// A closed cylinder mesh of 896 triangles (r = 1 m at 0.1 mm chord error).
gw::ObstacleWorld one_mesh() {
  gw::ObstacleWorld w;
  gw::MeshShape m;
  m.mesh = gw::to_triangle_mesh(gw::CylinderSpec{5.0, 5.0, 1.0, 6.0, 0.0});
  m.source = "tessellated cylinder";
  w.add(gw::Obstacle{m, std::nullopt, "mesh"});
  return w;
}

std::vector<Eigen::Vector3d> query_points(double lo, double hi) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(lo, hi), uz(-8.0, -0.5);
  std::vector<Eigen::Vector3d> q(256);
  for (auto& p : q) p = Eigen::Vector3d(u(rng), u(rng), uz(rng));
  return q;
}

void BM_DistancesWithin_10Cylinders(benchmark::State& state) {
  const gw::ObstacleWorld w = ten_cylinders();
  const auto q = query_points(0.0, 10.0);
  std::vector<gw::ObstacleDistance> out;
  out.reserve(w.size());
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    w.distances_within(q[i++ & 255], 0.25, 2.5, out);
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["obstacles_in_range"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DistancesWithin_10Cylinders);

void BM_MinDistance_10Cylinders(benchmark::State& state) {
  const gw::ObstacleWorld w = ten_cylinders();
  const auto q = query_points(0.0, 10.0);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.min_distance(q[i++ & 255], 0.25));
}
BENCHMARK(BM_MinDistance_10Cylinders);

void BM_DistancesWithin_Mesh896(benchmark::State& state) {
  const gw::ObstacleWorld w = one_mesh();
  const auto q = query_points(3.0, 7.0);  // all within eta_0 of the mesh
  std::vector<gw::ObstacleDistance> out;
  out.reserve(1);
  std::size_t i = 0;
  for (auto _ : state) {
    w.distances_within(q[i++ & 255], 0.25, 2.5, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DistancesWithin_Mesh896);

void BM_Inside_Mesh896(benchmark::State& state) {
  const gw::ObstacleWorld w = one_mesh();
  const auto q = query_points(4.0, 6.0);  // inside the mesh's bounding box: the parity test runs
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.inside(q[i++ & 255]));
}
BENCHMARK(BM_Inside_Mesh896);

}  // namespace

BENCHMARK_MAIN();
