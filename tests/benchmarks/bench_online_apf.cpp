// One online APF query at planner rate: the map range query plus eq. (20) per voxel, in each
// repulsion mode, on a map built by flying the city at 1 m (a few thousand voxels within
// eta_0 = 5.5 m of the vehicle near the gas station), and the escape wrapper on top.

#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace {

namespace gp = geoflight::planning;
using geoflight::mapping::OccupancyMap;

// The city mapped along the mission's legs at 1 m, level, plus a climb from the ground, with
// the attitude wobbling so that several voxel layers are filled.
const OccupancyMap& city_map() {
  static const OccupancyMap map = [] {
    std::ifstream in(std::string(GEOFLIGHT_DATA_DIR) + "/worlds/city_obstacles.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    const auto sc = geoflight::scenario::parse_scenario(
        "frame: NED\nmission:\n  type: apf_dynamic\n  goals: [[0, 0, -1]]\n" + ss.str(), "city");
    geoflight::world::ObstacleWorld world;
    for (const auto& o : sc.obstacles) world.add(o);
    std::vector<geoflight::world::TriangleMesh> meshes = world.triangle_meshes(1e-3);
    geoflight::world::TriangleMesh ground;
    ground.vertices = {{-200, -200, 0}, {200, -200, 0}, {200, 200, 0}, {-200, 200, 0}};
    ground.triangles = {{0, 1, 2}, {0, 2, 3}};
    meshes.push_back(ground);
    geoflight::sensors::LidarScanner lidar(meshes, geoflight::sensors::LidarParams::paper_planar());
    OccupancyMap m;
    geoflight::sensors::Scan scan;
    const Eigen::Vector3d path[] = {{0, 0, -1}, {20, -15, -1}, {20, -8, -1}, {30, -8, -1}, {30, -13, -1}};
    int k = 0;
    for (int leg = 0; leg + 1 < 5; ++leg)
      for (double s = 0.0; s < 1.0; s += 0.005, ++k) {
        const Eigen::Vector3d p = path[leg] + s * (path[leg + 1] - path[leg]);
        lidar.scan(p, geoflight::math::rotation_from_euler(0.08 * std::sin(0.7 * k), 0.08 * std::cos(0.5 * k), 0.0),
                   scan);
        m.insert_scan(scan);
      }
    return m;
  }();
  return map;
}

const Eigen::Vector3d kInFront(22.1, -13.0, -1.0);  // where the pure APF stalls, 0.9 m off the shop

geoflight::mapping::OnlineApfParams params(geoflight::mapping::OnlineRepulsionMode mode) {
  geoflight::mapping::OnlineApfParams p;
  p.mode = mode;
  return p;
}

// Map unchanged between queries: the range walk is reused (what most 100 Hz cycles between
// 40 Hz scans see); walk_margin_m = 0 redoes the walk every query (what a cycle after a scan pays).
void query_bench(benchmark::State& state, geoflight::mapping::OnlineRepulsionMode mode, double walk_margin_m = 0.2) {
  geoflight::mapping::OnlineApfParams p = params(mode);
  p.walk_margin_m = walk_margin_m;
  const geoflight::mapping::OnlineApfSource src(city_map(), p);
  std::size_t n = 0;
  for (auto _ : state) {
    const geoflight::mapping::OnlineRepulsion r = src.query(kInFront);
    benchmark::DoNotOptimize(r.raw);
    n = r.voxels_in_range;
  }
  state.counters["voxels_in_range"] = static_cast<double>(n);
  state.counters["map_voxels"] = static_cast<double>(city_map().occupied_voxels());
}
void BM_OnlineApfQueryNormalisedSum(benchmark::State& s) { query_bench(s, geoflight::mapping::OnlineRepulsionMode::kNormalisedSum); }
void BM_OnlineApfQueryNormalisedSumWithWalk(benchmark::State& s) {
  query_bench(s, geoflight::mapping::OnlineRepulsionMode::kNormalisedSum, 0.0);
}
void BM_OnlineApfQueryPointSum(benchmark::State& s) { query_bench(s, geoflight::mapping::OnlineRepulsionMode::kPointSum); }
void BM_OnlineApfQueryNearest(benchmark::State& s) { query_bench(s, geoflight::mapping::OnlineRepulsionMode::kNearest); }

// One planner cycle as the runner will run it: update (query + filter), the escape's update,
// DynamicApf::step through the escape wrapper.
void BM_OnlineApfPlannerCycle(benchmark::State& state) {
  geoflight::mapping::OnlineApfSource src(city_map(), params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum));
  gp::DynamicApfParams dp;
  dp.apf.attractive.k_a = 0.5;
  dp.apf.repulsive = {0.05, 5.5, 3};
  dp.max_speed_mps = 1.5;
  gp::LocalMinimumEscape<geoflight::mapping::OnlineApfSource> escape(src, dp.apf);
  gp::DynamicApf apf(dp);
  apf.reset(kInFront, Eigen::Vector3d(30, -13, -1));
  for (auto _ : state) {
    const Eigen::Vector3d q = kInFront;  // stay put: the same neighbourhood every cycle
    src.update(q, 0.01);
    escape.update(q, apf.goal(), 0.01);
    benchmark::DoNotOptimize(apf.step(q, 0.01, escape).v_d);
  }
}

}  // namespace

BENCHMARK(BM_OnlineApfQueryNormalisedSum)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OnlineApfQueryNormalisedSumWithWalk)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OnlineApfQueryPointSum)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OnlineApfQueryNearest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OnlineApfPlannerCycle)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
