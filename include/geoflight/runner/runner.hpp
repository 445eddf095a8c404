#pragma once
// The closed-loop runner: owns time and loop rates and wires one step in one direction,
// reference -> controller -> allocation -> plant (-> estimator -> controller next cycle),
// checks collisions against the true world, logs, and summarises the flight.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geoflight/io/csv_log.hpp"
#include "geoflight/scenario/scenario.hpp"

namespace geoflight::sim {

/// summary.json. Keys are never renamed; optional ones are null when they do not apply.
struct Summary {
  std::string scenario;
  std::string status = "timeout";  ///< success, collision, timeout, diverged or stuck
  std::string status_detail;       ///< why, in a sentence (faults, saturation, where)
  int goals_reached = 0;
  int goals_total = 0;
  int collisions = 0;
  std::optional<double> min_clearance_m;  ///< null without obstacles
  double final_position_error_m = 0.0;    ///< |p - last goal| at the end
  double rms_position_error_m = 0.0;      ///< |p - p_d| over the run
  double max_position_error_m = 0.0;
  double steady_state_position_error_m = 0.0;  ///< RMS |p - p_d| over the last 2 s
  double max_attitude_error_rad = 0.0;    ///< angle of R_d^T R
  double max_thrust_N = 0.0;              ///< commanded u_T
  double saturated_fraction = 0.0;        ///< control cycles with an allocation limit hit
  double sim_time_s = 0.0;                ///< flown: the mission's end, else the duration
  double duration_s = 0.0;                ///< asked (simulator.duration_s or RunOptions)
  std::optional<double> mission_done_s;   ///< when the mission was over (mission.stop_when_done)
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  long long steps = 0;
  std::optional<double> estimated_mass_kg;  ///< eq. (27), null without the estimator
  double true_mass_kg = 0.0;
  std::optional<double> max_repulsive_force;  ///< APF missions
  std::optional<double> path_length_m;        ///< planned path (APF missions)
  std::optional<double> time_to_goal_s;       ///< when the last goal was first reached
  std::optional<double> max_desired_acceleration_mps2;  ///< peak |a_d| of the reference
  double max_desired_jerk_mps3 = 0.0;         ///< peak |j_d| (a_d differenced where it steps)
  double thrust_saturated_fraction = 0.0;     ///< control cycles with the total thrust limited
  double torque_saturated_fraction = 0.0;     ///< control cycles with a torque axis limited
  int ground_touches = 0;                     ///< touch-downs after take-off, landings excepted
  std::string actuators = "rotors";           ///< rotors or ideal (plant.actuators)
  std::string onboard_precision = "double";   ///< double or float (controller.precision)
  std::optional<double> retimed_duration_factor;    ///< offline: duration after / before the re-timing
  std::optional<long long> reference_guard_cycles;  ///< dynamic planners: cycles the clearance or ground guard acted
  double control_step_us = 0.0;               ///< mean wall time of controller + allocation
  std::optional<long long> occupied_voxels;   ///< online missions: the map at the end
  std::optional<int> local_minima_escaped;    ///< apf_online and apf_offline with the escape
  std::optional<double> lidar_scan_us;        ///< mean wall time of one scan
  std::optional<double> map_update_us;        ///< mean wall time of inserting one scan
  std::optional<double> apf_query_us;         ///< mean wall time of one planner cycle
  std::optional<long long> world_seed;        ///< generate.seed when the scenario drew its world

  std::string to_json() const;
  bool success() const { return status == "success"; }
};

struct RunOptions {
  double duration_s = -1.0;  ///< < 0: the scenario's
  /// Called now and then (every 1 % of the steps) with the fraction done, for progress bars.
  /// It may throw to abandon the flight (an interrupt): run() then throws that exception and
  /// returns nothing.
  std::function<void(double fraction)> progress;
  /// Format log.csv on a second thread while the loop flies (on a machine with more than one
  /// core): the same text, without the loop waiting for it. Off, the loop formats each row.
  bool log_thread = true;
};

/// A voxel of the online map that became occupied, or stopped being occupied, at t_s (the
/// time of the scan that changed it): replaying these in order gives the map at any time.
struct MapChange {
  double t_s = 0.0;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  bool occupied = false;
};

struct RunResult {
  Summary summary;
  io::CsvLog log{{}};
  std::vector<Eigen::Vector3d> map_voxels;  ///< online missions: occupied voxel centres at the end
  std::vector<Eigen::Vector3d> lidar_hits;  ///< online missions: a sample of the returns, world frame
  std::vector<double> lidar_hit_times_s;    ///< the time of each of lidar_hits' scans
  std::vector<MapChange> map_history;       ///< online missions: every change of the occupied set
  /// scene.json: the world as flown, for viewers (obstacles as world-frame triangles, goals,
  /// start, the vehicle's rotors); scene_json() of the scenario.
  std::string scene;
};

RunResult run(const scenario::Scenario& sc, const RunOptions& options = {});

/// One frame of the progress bar uav_sim and the Python package draw: "\r[====    ]  40%  ETA
/// 12.3 s" from the fraction done and the wall time so far, with a newline once done.
std::string progress_bar(double fraction, double elapsed_s);

/// The scene of a flight as JSON (docs/log_format.md, scene.json): what a viewer draws besides
/// the log. Every obstacle as world NED triangles (cylinders tessellated to 5 mm), with its
/// kind and name; goals, start, collision radius, map resolution and the rotors' arm tips.
std::string scene_json(const scenario::Scenario& sc);

/// Writes what uav_sim writes into `out_dir` (created when missing): log.csv, summary.json,
/// scene.json and, for online missions, map_voxels.csv (x_m,y_m,z_m, 0.1 mm), lidar_hits.csv
/// (t_s,x_m,y_m,z_m) and map_history.csv (t_s,x_m,y_m,z_m,occupied). Each file
/// is written under a temporary name and renamed, so that an interrupted write never leaves a
/// partial file behind. Throws std::runtime_error naming the file it could not write.
void write_outputs(const RunResult& result, const std::string& out_dir);

/// Writes sc.resolved_yaml, the scenario file that flies `sc` again (its folders created when
/// missing), as write_outputs writes its files. Throws std::runtime_error naming the file.
void write_scenario(const scenario::Scenario& sc, const std::string& path);

}  // namespace geoflight::sim
