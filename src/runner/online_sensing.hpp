#pragma once
// apf_online's sensing: the planar lidar and the downward altimeter cast from the true pose
// against the true world (and the ground), their returns inserted into the occupancy map
// the planner sees. The scans run at their own rates, not at a whole number of steps.

#include <memory>
#include <vector>

#include "fault_injection.hpp"
#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace geoflight::sim::detail {

class OnlineSensing {
 public:
  /// Builds the ray-casting scenes (the obstacles' meshes, plus the ground when it is on) and
  /// an empty map.
  OnlineSensing(const scenario::Scenario& sc, const world::ObstacleWorld& world);

  /// The scans due by time t, from the true pose `truth`, into the map; the lidar's through
  /// `faults`. One scan a second, thinned, is kept in out.lidar_hits (with its time) for the
  /// plots, and every change of the map's occupied set in out.map_history for the viewer.
  void sense(double t_s, const state::RigidBodyState& truth, LidarFaultInjector& faults, RunResult& out);

  const mapping::OccupancyMap& map() const noexcept { return *map_; }
  /// Mean wall time of casting one lidar scan, and of inserting one into the map, in µs.
  double lidar_scan_us() const noexcept { return scans_ ? 1e6 * lidar_time_s_ / scans_ : 0.0; }
  double map_update_us() const noexcept { return scans_ ? 1e6 * map_time_s_ / scans_ : 0.0; }

 private:
  void scan_lidar(double t_s, const state::RigidBodyState& truth, LidarFaultInjector& faults, RunResult& out);
  void record_map_changes(double t_s, std::vector<MapChange>& history);

  double lidar_period_s_, altimeter_period_s_;
  std::unique_ptr<sensors::LidarScanner> lidar_;
  std::unique_ptr<sensors::LidarScanner> altimeter_;  ///< null without mission.online.altimeter
  std::unique_ptr<mapping::OccupancyMap> map_;
  sensors::Scan scan_, altimeter_scan_;
  double next_scan_s_ = 0.0, next_altimeter_s_ = 0.0;
  double lidar_time_s_ = 0.0, map_time_s_ = 0.0;
  long long scans_ = 0;
  std::size_t map_changes_seen_ = 0;  ///< the map's change log up to here is in the history
};

}  // namespace geoflight::sim::detail
