// One 720-beam scan (and one 16-layer scan) in a scene of about 10k triangles.

#include <benchmark/benchmark.h>

#include "../world/test_lidar_scene.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"

namespace {

using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;

geoflight::testing::lidar_scene::Scene bench_scene() {
  geoflight::testing::lidar_scene::Scene s = geoflight::testing::lidar_scene::benchmark_scene();
  s.cylinder_segments = 800;  // 3 x 3200 + 24 + 2 = 9626 triangles
  return s;
}

void scan_bench(benchmark::State& state, const LidarParams& params) {
  LidarScanner lidar(bench_scene().meshes(), params);
  Scan scan;
  const Eigen::Matrix3d R = geoflight::math::rotation_from_euler(0.05, -0.08, 0.7);
  double yaw = 0.0;
  for (auto _ : state) {
    yaw += 1e-3;  // move a little so that nothing is cached between iterations
    lidar.scan(Eigen::Vector3d(0.5 + yaw, 0.2, -1.5), R, scan);
    benchmark::DoNotOptimize(scan.return_count);
  }
  state.counters["beams"] = static_cast<double>(lidar.beam_count());
  state.counters["returns"] = static_cast<double>(scan.return_count);
}

void BM_LidarScanPlanar720(benchmark::State& state) { scan_bench(state, LidarParams::paper_planar()); }
void BM_LidarScan16Layers(benchmark::State& state) {
  scan_bench(state, LidarParams::multi_layer(16, 15.0 * geoflight::math::kPi / 180.0));
}
void BM_LidarBuildScene(benchmark::State& state) {
  const auto meshes = bench_scene().meshes();
  for (auto _ : state) {
    LidarScanner lidar(meshes, LidarParams::paper_planar());
    benchmark::DoNotOptimize(lidar.beam_count());
  }
}

BENCHMARK(BM_LidarScanPlanar720)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarScan16Layers)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarBuildScene)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
