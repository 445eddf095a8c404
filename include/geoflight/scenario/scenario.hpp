#pragma once
// A whole mission as read from a scenario file: the vehicle the controller believes in, the
// plant the simulator flies, gains and rates, start state, the mission (timed waypoints or
// APF goals), obstacles, disturbances, estimator and logging. Frame: NED throughout.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/world/obstacle.hpp"

namespace geoflight::scenario {

/// A bad scenario file: the message names the file, line, column, key and what was expected.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MissionKind {
  kWaypoints,   ///< a minimum-jerk trajectory through the given timed waypoints
  kApfOffline,  ///< the paper's VI-A chart: APF waypoints -> minimum-jerk trajectory
  kApfDynamic,  ///< end of VI-A: the APF force is the desired velocity, stepped in the loop
  kApfOnline,   ///< VII-B: the dynamic APF against an OctoMap built in flight from the lidar
};

/// The ArDrone's downward ultrasound altimeter as a range sensor: a 15 deg half cone of 2 rings
/// of 8 beams, 0.05-3 m, 25 Hz (beyond the paper's Table VII, which lists the lidar alone).
inline constexpr double kAltimeterHalfConeDeg = 15.0;
inline sensors::LidarParams ardrone_altimeter() {
  sensors::LidarParams p = sensors::LidarParams::downward_cone(kAltimeterHalfConeDeg * math::kPi / 180.0, 2, 8, 3.0);
  p.rate_hz = 25.0;
  return p;
}

/// kApfOnline: the sensor, the map and the map-based repulsion. The planner never sees the
/// true obstacles; they only feed the lidar and the collision check.
struct OnlineSettings {
  sensors::LidarParams lidar = sensors::LidarParams::paper_planar();  ///< Table VII
  /// The downward altimeter: its returns enter the same map, so that a roof below the planar
  /// scan plane is seen before the vehicle descends onto it.
  bool altimeter = true;
  sensors::LidarParams altimeter_params = ardrone_altimeter();
  mapping::OccupancyMapParams map;
  mapping::OnlineApfParams apf;
  bool escape = true;  ///< local-minimum escape (vortex field), beyond the paper
  planning::LocalMinimumParams escape_params;
};

struct TimedWaypoint {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

struct Mission {
  MissionKind kind = MissionKind::kWaypoints;
  std::vector<TimedWaypoint> waypoints;  ///< kWaypoints
  std::vector<Eigen::Vector3d> goals;    ///< APF missions, in order
  double goal_tolerance_m = 0.05;        ///< a goal is reached within this distance
  /// The flight ends once its mission is over (stop_when_done): every goal reached, the
  /// scripted part of the scenario past (the waypoint schedule, disturbance and fault
  /// times), and the vehicle held within goal_tolerance_m of the last goal for settle_s.
  /// Else, or if that never happens, it flies simulator.duration_s.
  bool stop_when_done = true;
  double settle_s = 5.0;
  double yaw_rad = 0.0;                  ///< desired heading of APF missions
  planning::OfflinePlannerParams offline;  ///< kApfOffline
  planning::DynamicApfParams dynamic;      ///< kApfDynamic, kApfOnline
  OnlineSettings online;                   ///< kApfOnline
  double planner_rate_hz = 100.0;          ///< kApfDynamic: how often the APF is stepped
  /// kApfOffline: the minimum-jerk trajectory is fitted through the APF waypoints taken this
  /// far apart in time (plus the last one). The APF path has kinks (the switch of eq. 18 at
  /// |e| = 1, the edge of each range of influence) that a fit through every 10 ms waypoint
  /// turns into acceleration steps; a sparser fit smooths them.
  double waypoint_spacing_s = 0.5;
  /// What the references may ask of the vehicle (mission.limits): the offline trajectory is
  /// re-timed into it and the dynamic planners' v_d shaped within it. On by default for the
  /// rotor plant, off for ideal actuators (the paper's unsaturated Simulink runs).
  bool limits_enabled = true;
  model::FlightEnvelopeParams limits;
  /// APF repulsion per obstacle: from its nearest point (the default), or summed over points
  /// sampled on its whole surface (the paper's "all points", section VII-A, figs. 31-32).
  bool all_points = false;
  double all_points_spacing_m = 0.1;  ///< surface sampling of the all-points mode
};

struct EstimatorSettings {
  bool enabled = false;
  int order = 1;                 ///< r of eqs. (23)-(25)
  double cutoff_radps = 8.0;     ///< Butterworth omega_c; the authors' K1 = 8
  bool compensate = false;       ///< feed f_e_hat, tau_e_hat into the controller
  bool adapt_mass = false;       ///< feed the converged eq. (27) mass into the controller
};

/// Fault injection (the `faults:` section).
struct RotorFault {
  int rotor = 0;               ///< 0-based index (the file says 1..4)
  double effectiveness = 1.0;  ///< share of nominal thrust and drag, 0 = stopped
  double start_s = 0.0;
};

/// Noise and bias on the state the controller and estimator are fed (the plant is untouched).
struct StateNoise {
  double position_sigma_m = 0.0;
  double velocity_sigma_mps = 0.0;
  double attitude_sigma_rad = 0.0;  ///< rotation-vector noise, body frame
  double rate_sigma_radps = 0.0;
  Eigen::Vector3d position_bias_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_bias_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_bias_radps = Eigen::Vector3d::Zero();
  bool any() const {
    return position_sigma_m > 0 || velocity_sigma_mps > 0 || attitude_sigma_rad > 0 || rate_sigma_radps > 0 ||
           !position_bias_m.isZero() || !velocity_bias_mps.isZero() || !rate_bias_radps.isZero();
  }
};

struct LidarFaults {
  double dropout_fraction = 0.0;   ///< beams turned into no-returns
  double spurious_fraction = 0.0;  ///< beams returning at a random range instead
};

struct Faults {
  std::vector<RotorFault> rotors;
  StateNoise state_noise;
  LidarFaults lidar;
};

struct Scenario {
  std::string name;
  std::string source_file;
  model::QuadrotorParams vehicle;  ///< what the controller is told
  model::QuadrotorParams plant;    ///< what the simulator flies (e.g. a heavier true mass)
  /// plant.actuators: ideal: the wrench is applied as commanded (no rotor limits, no motor
  /// lag; the paper's Simulink); rotors (default): the plant's rotors produce it.
  bool ideal_actuators = false;
  control::ControllerParams controller;
  /// controller.precision: the scalar of the on-board software (controller, allocation and
  /// estimators): double, or float as single-precision flight firmware runs it, reading a
  /// float copy of the state each cycle. The plant is double either way.
  enum class Precision { kDouble, kFloat };
  Precision onboard_precision = Precision::kDouble;
  sim::SimParams sim;
  double duration_s = 20.0;
  state::RigidBodyState start;
  Mission mission;
  sim::Disturbances disturbances;
  /// The wind field and the plant's aerodynamics (wind:, aerodynamics:; both off by default).
  sim::WindParams wind;
  sim::AeroParams aerodynamics;
  std::vector<world::Obstacle> obstacles;
  double vehicle_radius_m = 0.25;  ///< collision sphere
  EstimatorSettings estimator;
  double log_rate_hz = 100.0;
  std::uint64_t seed = 1;
  Faults faults;
  /// Set when the file's `generate:` section drew the obstacles, start, goals and duration:
  /// the world seed (generate.seed) they were drawn from.
  std::optional<std::uint64_t> world_seed;
  /// The scenario file that flies this scenario again: the file as read, with the --set
  /// overrides applied and a `generate:` section replaced by what it drew
  /// (`uav_sim --write-scenario`). Meshes the file names relative to its own folder are looked
  /// for beside the written file first, then under data/.
  std::string resolved_yaml;
};

/// Reads and validates a scenario. `overrides` are "key.path=value" strings applied to the
/// YAML tree before it is read (uav_sim --set). Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses scenario text (for tests); `label` stands for the file name in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& label,
                        const std::vector<std::string>& overrides = {});

/// A bare file name (no '/') that does not exist here is looked up in the data directory of
/// the source tree, then of the install. Returns the path to open.
std::string resolve_scenario_path(const std::string& name_or_path);

/// Every key path the loader has read so far in this process, list indices written "[]"
/// (e.g. "mission.waypoints[].t_s"). After loading every file under data/ it is the set of
/// keys the docs must describe.
std::vector<std::string> accepted_keys();

/// The data directory holding scenarios and meshes (source tree first, then install).
std::string data_directory();

}  // namespace geoflight::scenario
