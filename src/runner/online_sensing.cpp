#include "online_sensing.hpp"

#include <chrono>

namespace geoflight::sim::detail {
namespace {

using Clock = std::chrono::steady_clock;

/// What the lidar sees: the obstacles and, when the plant has one, the ground (so that the
/// map does not flee from ground returns it cannot explain).
std::vector<world::TriangleMesh> visible_meshes(const scenario::Scenario& sc, const world::ObstacleWorld& world) {
  std::vector<world::TriangleMesh> meshes = world.triangle_meshes(1e-3);
  if (sc.sim.ground_enabled) {
    world::TriangleMesh ground;
    const double s = 1e4;
    ground.vertices = {{-s, -s, 0.0}, {s, -s, 0.0}, {s, s, 0.0}, {-s, s, 0.0}};
    ground.triangles = {{0, 1, 2}, {0, 2, 3}};
    meshes.push_back(ground);
  }
  return meshes;
}

}  // namespace

OnlineSensing::OnlineSensing(const scenario::Scenario& sc, const world::ObstacleWorld& world)
    : lidar_period_s_(1.0 / sc.mission.online.lidar.rate_hz),
      altimeter_period_s_(1.0 / sc.mission.online.altimeter_params.rate_hz) {
  const scenario::OnlineSettings& on = sc.mission.online;
  const std::vector<world::TriangleMesh> meshes = visible_meshes(sc, world);
  lidar_ = std::make_unique<sensors::LidarScanner>(meshes, on.lidar);
  if (on.altimeter) altimeter_ = std::make_unique<sensors::LidarScanner>(meshes, on.altimeter_params);
  map_ = std::make_unique<mapping::OccupancyMap>(on.map);
}

void OnlineSensing::sense(double t_s, const state::RigidBodyState& truth, LidarFaultInjector& faults,
                          RunResult& out) {
  if (t_s >= next_scan_s_ - 1e-12) {
    next_scan_s_ += lidar_period_s_;
    scan_lidar(t_s, truth, faults, out);
  }
  if (altimeter_ && t_s >= next_altimeter_s_ - 1e-12) {
    // 16 beams: not timed (lidar_scan_us and map_update_us stay the lidar's per-scan costs).
    next_altimeter_s_ += altimeter_period_s_;
    altimeter_->scan(truth.p, truth.R, altimeter_scan_);
    map_->insert_returns(altimeter_scan_);
    record_map_changes(t_s, out.map_history);
  }
}

// The map keeps its last 65536 changes of the occupied set; one scan changes far fewer (the
// city's 4 000 scans make 26 000 changes in all), so reading them after every insert loses
// none and costs one copy per change; the map code itself is untouched. A change the map has
// forgotten would be skipped.
void OnlineSensing::record_map_changes(double t_s, std::vector<MapChange>& history) {
  for (const std::size_t n = map_->occupancy_changes(); map_changes_seen_ < n; ++map_changes_seen_)
    if (const mapping::OccupancyChange* c = map_->occupancy_change(map_changes_seen_))
      history.push_back(MapChange{t_s, c->center_m, c->occupied});
}

void OnlineSensing::scan_lidar(double t_s, const state::RigidBodyState& truth, LidarFaultInjector& faults,
                               RunResult& out) {
  const auto l0 = Clock::now();
  lidar_->scan(truth.p, truth.R, scan_);
  const auto l1 = Clock::now();
  faults.corrupt(scan_);
  map_->insert_scan(scan_);
  const auto l2 = Clock::now();
  lidar_time_s_ += std::chrono::duration<double>(l1 - l0).count();
  map_time_s_ += std::chrono::duration<double>(l2 - l1).count();
  ++scans_;
  record_map_changes(t_s, out.map_history);
  if (scans_ % 40 == 1) {  // one scan a second, thinned, for the plots
    for (std::size_t b = 0; b < scan_.size(); b += 4)
      if (scan_.is_return[b]) {
        out.lidar_hits.push_back(scan_.point_world_m[b]);
        out.lidar_hit_times_s.push_back(t_s);
      }
  }
}

}  // namespace geoflight::sim::detail
