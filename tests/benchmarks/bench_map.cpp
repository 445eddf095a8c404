// The online map: one update from a 720-beam scan (marking only, and with clearing, with the
// octree written after every scan or once a second), the range query and nearest-voxel query
// the APF uses, and the FCL sphere-vs-octree distance.

#include <benchmark/benchmark.h>

#include <vector>

#include "../world/test_lidar_scene.hpp"
#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"

namespace {

using geoflight::mapping::OccupancyMap;
using geoflight::mapping::OccupancyMapParams;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;

// The benchmark scene with two walls, so that more beams return.
geoflight::testing::lidar_scene::Scene bench_scene() {
  geoflight::testing::lidar_scene::Scene s = geoflight::testing::lidar_scene::benchmark_scene();
  s.boxes.push_back({{-20.0, -20.0, -6.0}, {20.0, -19.5, 0.0}});
  s.boxes.push_back({{19.5, -20.0, -6.0}, {20.0, 20.0, 0.0}});
  return s;
}

// Scans along a short flight, so the map holds a few thousand voxels as in flight.
std::vector<Scan> flight_scans(int n) {
  LidarScanner lidar(bench_scene().meshes(), LidarParams::paper_planar());
  std::vector<Scan> scans(n);
  for (int k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / n;
    lidar.scan(Eigen::Vector3d(-1.0 + 10.0 * s, -3.5 + 10.0 * s, -1.5 - 2.0 * s),
               geoflight::math::rotation_from_euler(0.1 * std::sin(k), 0.1 * std::cos(k), 0.3 * k), scans[k]);
  }
  return scans;
}

// The octree is written when it is next read (occupancy_map.cpp): each timed update here
// reads it after every `read_every` scans, so that the write is paid as in flight.
void update_bench(benchmark::State& state, int clear_every, int read_every) {
  OccupancyMapParams p;
  p.clear_every_n_scans = clear_every;
  OccupancyMap map(p);
  const std::vector<Scan> scans = flight_scans(64);
  for (const Scan& s : scans) map.insert_scan(s);  // warm: the tree exists, buffers sized
  std::size_t k = 0;
  for (auto _ : state) {
    map.insert_scan(scans[k++ % scans.size()]);
    if (k % read_every == 0) benchmark::DoNotOptimize(&map.octree());
  }
  state.counters["voxels"] = static_cast<double>(map.occupied_voxels());
}
// Every scan marks its hits; 1 in 4 also clears to 6 m. The mean over a cycle of 4 is the
// per-scan cost at 40 Hz. The tree is read after every scan (an APF query that walks a new
// neighbourhood every 25 ms), except in the last: once a second, about once a metre flown,
// which is how often the online APF walks the map in flight.
void BM_MapUpdateMarkOnly(benchmark::State& state) { update_bench(state, 0, 1); }
void BM_MapUpdateClearEveryScan(benchmark::State& state) { update_bench(state, 1, 1); }
void BM_MapUpdateDefault(benchmark::State& state) { update_bench(state, 4, 1); }
void BM_MapUpdateDefaultReadEverySecond(benchmark::State& state) { update_bench(state, 4, 40); }

const OccupancyMap& bench_map() {
  static const OccupancyMap map = [] {
    OccupancyMap m;
    for (const Scan& s : flight_scans(200)) m.insert_scan(s);
    return m;
  }();
  return map;
}

void BM_MapOccupiedWithin(benchmark::State& state) {
  const OccupancyMap& map = bench_map();
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(100000);
  const double radius = static_cast<double>(state.range(0)) / 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.occupied_within(Eigen::Vector3d(3.0, 1.5, -2.0), radius, centers));
  }
  state.counters["found"] = static_cast<double>(centers.size());
  state.counters["voxels"] = static_cast<double>(map.occupied_voxels());
}

void BM_MapNearestOccupied(benchmark::State& state) {
  const OccupancyMap& map = bench_map();
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.nearest_occupied(Eigen::Vector3d(3.0, 1.5, -2.0), 2.5));
  }
}

void BM_MapFclSphereDistance(benchmark::State& state) {
  const OccupancyMap& map = bench_map();
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.fcl_clearance(Eigen::Vector3d(3.0, 1.5, -2.0), 0.3));
  }
  state.counters["voxels"] = static_cast<double>(map.occupied_voxels());
}

BENCHMARK(BM_MapUpdateMarkOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapUpdateClearEveryScan)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapUpdateDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapUpdateDefaultReadEverySecond)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapOccupiedWithin)->Arg(10)->Arg(25)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapNearestOccupied)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapFclSphereDistance)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
