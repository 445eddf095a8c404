#pragma once
// Random worlds to fly: cities (boxes, vertical cylinders and the shipped meshes) and forests
// (thin cylinders) with a start on the ground and a sequence of goals at flight altitude,
// both in free space and connected. Deterministic per seed (std::mt19937_64).
//
// A generated scenario starts from a shipped file, so vehicle, plant, gains, estimator, lidar
// and map are the shipped ones: data/gazebo_offline.yaml for apf_offline missions and
// data/city.yaml for apf_online ones. Obstacles, start, goals, duration, name and seed are
// replaced. Frame: NED (altitude h is z = -h).
//
// What the generator guarantees (and tests/app/test_generated_worlds.cpp checks):
//  * every obstacle stands on the ground and its highest point is at least
//    obstacle_top_above_flight_m above the highest flight altitude (meshes shorter than that
//    are scaled up), so the planar lidar of online missions crosses every obstacle at every
//    goal altitude. Parts of a mesh may be lower: the gas station's shop is 3.5 m tall under
//    its 5.1 m canopy. A vehicle that climbs above the band can still meet a roof it never
//    scanned;
//  * the start (z = 0, and its vertical column up to the top of the flight band) and every
//    goal are at least collision radius + goal_clearance_m from every obstacle;
//  * on a 2-D grid of grid_cell_m cells over the extent plus grid_margin_m, a cell is
//    blocked when the vehicle's sphere at any altitude of the flight band (sampled every
//    grid_slice_m) is within grid_block_clearance_m of an obstacle; the start's cell and
//    every consecutive pair of goals are connected through free cells (4-neighbour BFS).
//    The clearance along such a path is at least grid_block_clearance_m - grid_cell_m / 2.
// A draw that breaks any of these is redrawn (the whole world, from the same generator
// stream), up to max_world_draws times; then generate_world throws std::runtime_error.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"

namespace geoflight::scenario {

enum class WorldKind { kCity, kForest };

/// "city", "forest".
const char* name_of(WorldKind k) noexcept;
/// "waypoints", "apf_offline", "apf_dynamic", "apf_online", as in the scenario files.
const char* name_of(MissionKind k) noexcept;

struct WorldGeneratorParams {
  WorldKind kind = WorldKind::kCity;
  MissionKind mission = MissionKind::kApfOnline;  ///< kApfOffline or kApfOnline only

  // ---- the world ----
  double extent_m = 30.0;      ///< square side, centred on the origin: obstacles, start and goals lie inside
  int obstacles_min = 8;       ///< drawn uniformly in [min, max]; fewer if they do not fit
  int obstacles_max = 20;
  double min_gap_m = 1.0;      ///< between the footprints' bounding circles of any two obstacles
  int placement_attempts = 200;  ///< tries per obstacle before it is left out
  double obstacle_top_above_flight_m = 1.0;  ///< every top >= altitude_max_m + this

  // City: share of boxes and cylinders (the rest are meshes), and their sizes.
  double city_box_share = 0.45;
  double city_cylinder_share = 0.2;
  double box_side_min_m = 1.0;
  double box_side_max_m = 6.0;
  double building_height_min_m = 4.0;  ///< raised to the flight band's top + margin if lower
  double building_height_max_m = 12.0;
  double city_cylinder_radius_min_m = 0.3;
  double city_cylinder_radius_max_m = 1.5;
  /// Meshes under data/ (shorter ones are scaled up uniformly to reach the required top).
  std::vector<std::string> mesh_files = {"meshes/city_house.obj", "meshes/city_fast_food.obj",
                                         "meshes/city_dumpster.obj", "meshes/city_gas_station.obj",
                                         "meshes/l_building.obj"};

  // Forest: tree trunks.
  double tree_radius_min_m = 0.1;
  double tree_radius_max_m = 0.3;
  double tree_height_min_m = 5.0;
  double tree_height_max_m = 12.0;

  // ---- start and goals ----
  double altitude_min_m = 1.0;  ///< each goal's altitude is drawn in [min, max]
  double altitude_max_m = 3.0;
  int goals_min = 2;
  int goals_max = 4;
  double goal_clearance_m = 1.0;   ///< beyond the collision radius, for the start and every goal
  double edge_margin_m = 1.0;      ///< start and goals this far inside the extent
  double min_leg_m = 6.0;          ///< horizontal distance between consecutive goals (and start -> first)
  int goal_attempts = 400;         ///< tries per goal before the whole world is redrawn

  // ---- connectivity grid ----
  double grid_cell_m = 0.5;
  double grid_margin_m = 3.0;            ///< the grid reaches this far beyond the extent
  double grid_block_clearance_m = 0.5;   ///< a cell is blocked within collision radius + this
  double grid_slice_m = 0.5;             ///< altitude sampling of the flight band

  // ---- duration ----
  double base_duration_s = 30.0;     ///< duration = base + path / speed
  double planning_speed_mps = 0.3;   ///< path = grid path lengths + climbs and descents

  int max_world_draws = 50;

  /// Defaults for one kind: cities 8-20 obstacles, forests 20-40 trees.
  static WorldGeneratorParams city(MissionKind mission);
  static WorldGeneratorParams forest(MissionKind mission);

  /// std::invalid_argument naming the field.
  void validate() const;
};

/// The connectivity check on the grid described above, for the scenario's obstacles and
/// collision radius (sc.vehicle_radius_m). leg_length_m[i] is the grid path length of leg i
/// (leg 0: start -> goal 1), -1 when the leg is not connected.
struct ConnectivityReport {
  bool start_free = false;  ///< the start's column clears every obstacle by goal_clearance_m
  bool goals_free = false;  ///< every goal does
  bool connected = false;   ///< every leg has a grid path
  std::vector<double> leg_length_m;
  int free_cells = 0;
  int blocked_cells = 0;
  bool ok() const { return start_free && goals_free && connected; }
};

ConnectivityReport check_connectivity(const Scenario& sc, const WorldGeneratorParams& p);

/// One drawn obstacle as a scenario file states it (an `obstacles:` entry). Reading that entry
/// rebuilds the generator's obstacle bit for bit (the generator builds it from these values
/// with the reader's own arithmetic), so a written-out world flies as the drawn one.
struct DrawnObstacle {
  std::string type;  ///< "box", "cylinder" or "mesh"
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< box: center_m; cylinder: x, y of the axis; mesh: position_m
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();      ///< box only
  double radius_m = 0.0;                                 ///< cylinder only
  double height_m = 0.0;                                 ///< cylinder only
  double yaw_deg = 0.0;                                  ///< box and mesh
  double scale = 1.0;                                    ///< mesh only
  std::string file;                                      ///< mesh only, relative to data/
};

struct GeneratedWorld {
  Scenario scenario;
  std::vector<DrawnObstacle> drawn;  ///< scenario.obstacles as file entries, in the same order
  WorldKind kind = WorldKind::kCity;
  std::uint64_t seed = 0;
  int world_draws = 0;             ///< how many worlds were drawn before this one passed
  ConnectivityReport connectivity;
  double path_length_m = 0.0;      ///< what the duration was computed from
  /// One line: seed, kind, mission, obstacle and goal counts, path length, duration.
  std::string describe() const;
};

/// Draws a world from `seed` (the same seed and parameters give the same scenario), on the
/// shipped scenario of p.mission (see the top of this file).
GeneratedWorld generate_world_detailed(const WorldGeneratorParams& p, std::uint64_t seed);

/// The same on `base`: its vehicle, loop, mission settings, sensing and collision radius are
/// kept; obstacles, start, goals, duration, name and seed are drawn as above. p.mission must be
/// base's mission kind.
GeneratedWorld generate_world_detailed(const WorldGeneratorParams& p, std::uint64_t seed, Scenario base);

/// generate_world_detailed(p, seed).scenario
Scenario generate_world(const WorldGeneratorParams& p, std::uint64_t seed);

}  // namespace geoflight::scenario
