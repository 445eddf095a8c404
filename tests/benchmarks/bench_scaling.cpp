// How the per-step costs grow with the world. Each family keeps what the vehicle sees the
// same and grows only the rest of the world, so a cost that grows is a cost that visits
// what is far away:
//  - offline APF force and collision check: 10, 100 and 1000 cylinders at the density of the
//    paper's field (one per 10 m^2, on a grid), queried in the same cell among the first four;
//  - online APF query and map update: maps of about 1e4, 1e5 and 1e6 occupied voxels (walled
//    2 m x 2 m x 3 m buildings on a 12 m grid), queried 2 m from the first building's wall, the
//    update inserting the 720-beam scan taken there;
//  - the flight log: the memory of one hour of free_flight.yaml (100 Hz rows, one flight).

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace gw = geoflight::world;
namespace gp = geoflight::planning;
namespace gm = geoflight::mapping;

namespace {

// ---- offline: cylinders --------------------------------------------------------------------

constexpr double kSpacing_m = 3.1623;  // sqrt(10): one cylinder per 10 m^2
const gp::RepulsiveParams kRep{0.8, 2.5, 3};

gw::ObstacleWorld cylinder_grid(int n) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  gw::ObstacleWorld w;
  for (int i = 0; i < n; ++i)
    w.add(gw::CylinderSpec{kSpacing_m * (i % columns), kSpacing_m * (i / columns), 0.3, 5.0, 0.0});
  return w;
}

// In the cell between the cylinders (0,0), (1,0), (0,1), (1,1), at heights the cylinders reach.
std::vector<Eigen::Vector3d> cell_points() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.5, kSpacing_m - 0.5), uz(-4.5, -0.5);
  std::vector<Eigen::Vector3d> q(256);
  for (auto& p : q) p = Eigen::Vector3d(u(rng), u(rng), uz(rng));
  return q;
}

void BM_ScalingOfflineApfForce(benchmark::State& state) {
  const gw::ObstacleWorld w = cylinder_grid(static_cast<int>(state.range(0)));
  const gw::WorldApfSource src(w, kRep, 0.25);
  const auto q = cell_points();
  const gp::ApfParams p;
  const Eigen::Vector3d goal(30.0, 30.0, -2.0);
  std::size_t i = 0;
  double in_range = 0.0;
  for (auto _ : state) {
    const gp::ApfForce f = gp::total_force(q[i++ & 255], goal, p, src);
    in_range += f.obstacles_in_range;
    benchmark::DoNotOptimize(f.total);
  }
  state.counters["obstacles"] = static_cast<double>(w.size());
  state.counters["obstacles_in_range"] = in_range / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ScalingOfflineApfForce)->Arg(10)->Arg(100)->Arg(1000);

void BM_ScalingCollisionCheck(benchmark::State& state) {
  const gw::ObstacleWorld w = cylinder_grid(static_cast<int>(state.range(0)));
  const auto q = cell_points();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.min_distance(q[i++ & 255], 0.25));
  state.counters["obstacles"] = static_cast<double>(w.size());
}
BENCHMARK(BM_ScalingCollisionCheck)->Arg(10)->Arg(100)->Arg(1000);

// ---- online: occupancy maps ----------------------------------------------------------------

constexpr double kBlock_m = 12.0;
const Eigen::Vector3d kQuery(-3.0, 0.0, -1.0);  // 2 m from the west wall of building 0

// A building's walls as one scan's returns, cast from its centre (the rays clear its inside).
geoflight::sensors::Scan building_walls(const Eigen::Vector2d& c) {
  geoflight::sensors::Scan s;
  s.origin_world_m = Eigen::Vector3d(c.x(), c.y(), -1.5);
  for (int k = 0; k < 28; ++k) {
    const double z = -0.25 - 0.1 * k;
    for (int j = 0; j < 20; ++j) {
      const double t = -0.95 + 0.1 * j;
      for (const Eigen::Vector2d& xy : {Eigen::Vector2d(c.x() - 1.0, c.y() + t), Eigen::Vector2d(c.x() + 1.0, c.y() + t),
                                        Eigen::Vector2d(c.x() + t, c.y() - 1.0), Eigen::Vector2d(c.x() + t, c.y() + 1.0)}) {
        const Eigen::Vector3d pt(xy.x(), xy.y(), z);
        const Eigen::Vector3d d = pt - s.origin_world_m;
        s.is_return.push_back(1);
        s.range_m.push_back(d.norm());
        s.point_world_m.push_back(pt);
        s.direction_world.push_back(d.normalized());
        ++s.return_count;
      }
    }
  }
  return s;
}

struct City {
  gm::OccupancyMap map;
  gw::ObstacleWorld world;
};

// Buildings on a 12 m grid, building 0 at the origin, until the map holds `voxels`.
const City& voxel_city(long voxels) {
  static std::map<long, City> cities;
  auto it = cities.find(voxels);
  if (it != cities.end()) return it->second;
  City& city = cities[voxels];
  const long buildings = std::max(1L, voxels / 2240);  // 2240 wall voxels a building
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(buildings))));
  for (long b = 0; b < buildings; ++b) {
    const Eigen::Vector2d c(kBlock_m * static_cast<double>(b % columns), kBlock_m * static_cast<double>(b / columns));
    city.map.insert_returns(building_walls(c));
    city.world.add(gw::BoxSpec{Eigen::Vector3d(c.x(), c.y(), -1.5), Eigen::Vector3d(2.0, 2.0, 3.0)});
  }
  return city;
}

void BM_ScalingOnlineApfQuery(benchmark::State& state) {
  const City& city = voxel_city(state.range(0));
  gm::OnlineApfParams p;
  p.walk_margin_m = 0.0;  // the neighbourhood walk every query: what a cycle after a scan pays
  const gm::OnlineApfSource src(city.map, p);
  std::size_t in_range = 0;
  for (auto _ : state) {
    const gm::OnlineRepulsion r = src.query(kQuery);
    benchmark::DoNotOptimize(r.raw);
    in_range = r.voxels_in_range;
  }
  state.counters["map_voxels"] = static_cast<double>(city.map.occupied_voxels());
  state.counters["voxels_in_range"] = static_cast<double>(in_range);
}
BENCHMARK(BM_ScalingOnlineApfQuery)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

void BM_ScalingMapUpdate(benchmark::State& state) {
  City& city = const_cast<City&>(voxel_city(state.range(0)));
  geoflight::sensors::LidarScanner lidar(city.world.triangle_meshes(1e-3), geoflight::sensors::LidarParams::paper_planar());
  geoflight::sensors::Scan scan;
  lidar.scan(kQuery, Eigen::Matrix3d::Identity(), scan);
  for (auto _ : state) {
    city.map.insert_scan(scan);  // the same voxels each time: the map's size holds
    benchmark::DoNotOptimize(&city.map.octree());  // and its write into the octree
  }
  state.counters["map_voxels"] = static_cast<double>(city.map.occupied_voxels());
  state.counters["returns"] = static_cast<double>(scan.return_count);
}
BENCHMARK(BM_ScalingMapUpdate)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

// ---- the flight log ---------------------------------------------------------------------------

// The log is kept in memory as CSV text until the flight ends (io::CsvLog): its size grows
// linearly with the flight, at the log rate times the bytes of a row.
void BM_ScalingLogMemoryOneHour(benchmark::State& state) {
  const geoflight::scenario::Scenario sc = geoflight::scenario::load_scenario(std::string(GEOFLIGHT_DATA_DIR) + "/free_flight.yaml");
  geoflight::sim::RunOptions options;
  options.duration_s = 3600.0;
  std::size_t bytes = 0, rows = 0;
  for (auto _ : state) {
    const geoflight::sim::RunResult r = geoflight::sim::run(sc, options);
    bytes = r.log.text().size();
    rows = r.log.rows();
  }
  state.counters["log_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["bytes_per_row"] = static_cast<double>(bytes) / static_cast<double>(rows);
}
BENCHMARK(BM_ScalingLogMemoryOneHour)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
