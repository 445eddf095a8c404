#pragma once
// The scenario loader's readers, one per parameter struct, each in the file of its section.
// A reader reads only its own keys; what a key's value means for planning or flight is the
// runner's business, not the loader's.

#include <cmath>
#include <string>
#include <vector>

#include "geoflight/math/constants.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/scenario/world_generator.hpp"
#include "yaml_reader.hpp"

namespace geoflight::scenario::detail {

inline constexpr double kInf = INFINITY;
inline constexpr double kDeg = math::kPi / 180.0;
inline constexpr double kBig = 1e6;  // positions and lengths beyond a thousand kilometres are typos

// vehicle: and plant: (read_vehicle.cpp)
/// `base` supplies what the section leaves out.
model::QuadrotorParams read_vehicle(const Section& s, const model::QuadrotorParams& base);
/// plant: the true vehicle, `vehicle` unless overridden, and its actuators.
void read_plant(const Section& s, Scenario& sc);

// controller: (read_controller.cpp)
control::ControllerParams read_controller(const Section& s, control::ControllerParams base);
Scenario::Precision read_controller_precision(const Section& s);  ///< controller.precision
/// The loop runs at the plant step; a controller rate it cannot divide evenly is an error.
void check_controller_rates(const Section& top, const Scenario& sc);

// simulator: and start: (read_simulator.cpp)
void read_simulator(const Section& s, Scenario& sc);
state::RigidBodyState read_start(const Section& s);
/// With the ground on, the start must be on or above it.
void check_start_above_ground(const Section& top, const Scenario& sc);

// mission: (read_mission.cpp: goals, waypoints, planner, limits; read_mission_apf.cpp: the forces)
void read_mission(const Section& m, Scenario& sc);
planning::RepulsiveParams read_repulsive(const Section& s, const planning::RepulsiveParams& base);
planning::ApfParams read_apf(const Section& s);
planning::AlphaSchedule read_filter(const Section& s);
planning::StuckParams read_stuck(const Section& s);
/// escape: the local-minimum escape's settings; `escape` its on/off switch.
planning::LocalMinimumParams read_escape(const Section& s, planning::LocalMinimumParams base, bool& escape);
/// online: the map-based repulsion's own keys (the APF's gains come from mission.apf).
mapping::OnlineApfParams read_online_apf(const Section& s, mapping::OnlineApfParams base);

// obstacles: and disturbances: (read_world.cpp); lidar:, altimeter:, map: (read_sensing.cpp)
void read_obstacles(const Section& top, Scenario& sc);
void read_disturbances(const Section& top, Scenario& sc);
void read_sensing(const Section& top, Scenario& sc);
// wind: and aerodynamics: (read_wind.cpp)
void read_wind(const Section& top, Scenario& sc);
void read_aerodynamics(const Section& top, Scenario& sc);

// generate: (read_generate.cpp): the generator's parameters for the file's mission kind, and
// what it drew as scenario-file nodes, every number in the shortest text that reads back exact.
WorldGeneratorParams read_generate(const Section& g, MissionKind mission);
YAML::Node drawn_obstacles(const std::vector<DrawnObstacle>& drawn);
YAML::Node exact_points(const std::vector<Eigen::Vector3d>& points);
YAML::Node exact_vector(const Eigen::Vector3d& v);
YAML::Node exact_number(double v);

// estimator:, faults:, log: (read_estimator.cpp, read_faults.cpp, read_log.cpp)
EstimatorSettings read_estimator(const Section& s);
Faults read_faults(const Section& s, bool ideal_actuators);
double read_log_rate(const Section& s, double base_hz);

/// Runs `params.check()` on what has been read so far and reports a failure at `key`:
/// called after each key, it names the key that made the parameters invalid (everything
/// else is still its valid default), and check() stays the one check of those values.
template <class Params>
void check_valid(const Section& s, const std::string& key, const Params& params, const char* what) {
  if (const ParamError e = params.check()) s.fail(key, std::string("a valid ") + what + " (" + describe(e) + ")");
}

}  // namespace geoflight::scenario::detail
