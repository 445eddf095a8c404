// docs/scenario_reference.md and the scenario loader stay in step: every shipped scenario
// loads, every key the loader read while loading them has its own table row in the reference
// (first cell `key`, a mention in prose does not count), and every key the reference
// documents is one the loader really reads.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"

namespace fs = std::filesystem;
using geoflight::scenario::accepted_keys;

namespace {

const fs::path kData = GEOFLIGHT_DATA_DIR;
const fs::path kReference = kData / ".." / "docs" / "scenario_reference.md";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kData))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// Loads every data/*.yaml; returns "file: error" for each that fails.
std::vector<std::string> load_all_shipped() {
  std::vector<std::string> failures;
  for (const fs::path& f : shipped_scenarios()) {
    try {
      geoflight::scenario::load_scenario(f.string());
    } catch (const std::exception& e) {
      failures.push_back(f.filename().string() + ": " + e.what());
    }
  }
  return failures;
}

/// The key column of the reference's tables: rows that start with "| `key` |".
std::set<std::string> documented_table_keys(const std::string& md) {
  std::set<std::string> keys;
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    if (end != std::string::npos) keys.insert(line.substr(3, end - 3));
  }
  return keys;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

// Every branch of the loader: both vehicle sections with shared and per-rotor settings, each
// mission type with all its options, each obstacle and disturbance type, estimator and log.
constexpr const char* kEveryKeyWaypoints = R"(
frame: NED
name: every_key_waypoints
vehicle:
  layout: x
  mass_kg: 1.52
  inertia_kgm2: [0.0347563, 0.0458929, 0.0977]
  gravity_mps2: 9.81
  rotor: {angle_deg: 45, arm_length_m: 0.09, spin_direction: 1, c_T: 8.54858e-6, c_Q_over_c_T_m: 0.016,
          speed_min_radps: 0, speed_max_radps: 838, spin_up_time_constant_s: 0.0125, spin_down_time_constant_s: 0.025}
  rotors:
    - {angle_deg: 45, arm_length_m: 0.09, spin_direction: 1, c_T: 8.54858e-6, c_Q_over_c_T_m: 0.016,
       speed_min_radps: 0, speed_max_radps: 838, spin_up_time_constant_s: 0.0125, spin_down_time_constant_s: 0.025}
    - {angle_deg: -135}
    - {angle_deg: -45, spin_direction: -1}
    - {angle_deg: 135, spin_direction: -1}
plant:
  layout: base
  mass_kg: 1.6335
  inertia_kgm2: [0.0347563, 0, 0, 0, 0.0458929, 0, 0, 0, 0.0977]
  gravity_mps2: 9.8
  rotor: {angle_deg: 45, arm_length_m: 0.09, spin_direction: 1, c_T: 8.54858e-6, c_Q_over_c_T_m: 0.016,
          speed_min_radps: 0, speed_max_radps: 838, spin_up_time_constant_s: 0.0125, spin_down_time_constant_s: 0.025}
  rotors:
    - {angle_deg: 45, arm_length_m: 0.09, spin_direction: 1, c_T: 8.54858e-6, c_Q_over_c_T_m: 0.016,
       speed_min_radps: 0, speed_max_radps: 838, spin_up_time_constant_s: 0.0125, spin_down_time_constant_s: 0.025}
    - {angle_deg: -135}
    - {angle_deg: -45, spin_direction: -1}
    - {angle_deg: 135, spin_direction: -1}
controller:
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 100
  inner_rate_hz: 1000
  max_approach_speed_mps: 4
  max_velocity_error_mps: 20
  max_tilt_deg: 50
simulator: {dt_s: 0.001, duration_s: 5, ground: true, motor_dynamics: true, collision_radius_m: 0.25, seed: 7}
start: {position_m: [0, 0, -1], velocity_mps: [0, 0, 0], roll_pitch_yaw_deg: [0, 0, 10], omega_radps: [0, 0, 0]}
mission:
  type: waypoints
  goal_tolerance_m: 0.05
  yaw_deg: 0
  waypoints:
    - {t_s: 0, position_m: [0, 0, -1], yaw_deg: 10}
    - {t_s: 4, position_m: [1, 0, -1]}
disturbances:
  - {type: constant, start_s: 1, end_s: 2, force_N: [0.1, 0, 0], torque_Nm: [0, 0, 0.01]}
  - {type: sinusoid, force_N: [0, 0.1, 0], frequency_hz: 0.5, phase_deg: 90}
  - {type: wind_drag, wind_mps: [2, 0, 0], drag_coefficient_Ns2pm2: 0.05}
wind:
  mean_mps: [3, 1, 0]
  profile_reference_height_m: 6.096
  roughness_length_m: 0.0457
  gusts:
    - {start_s: 1, duration_s: 2, amplitude_mps: [1, 0, 0]}
  turbulence: {model: dryden, intensity: light, altitude_m: 10, airspeed_mps: 4, seed: 3}
  update_rate_hz: 200
aerodynamics:
  rotor_drag_Ns_per_m_rad: 8.06428e-5
  body_drag_Ns2pm2: [0.005, 0.005, 0.01]
  ground_effect: {rotor_radius_m: 0.1, min_height_radii: 0.5}
estimator: {enabled: true, order: 2, cutoff_radps: 8, compensate: true, adapt_mass: false}
faults:
  rotors:
    - {rotor: 2, effectiveness: 0.8, start_s: 3}
  state_noise: {position_sigma_m: 0.01, velocity_sigma_mps: 0.01, attitude_sigma_rad: 0.001, rate_sigma_radps: 0.001,
                position_bias_m: [0, 0, 0], velocity_bias_mps: [0, 0, 0], rate_bias_radps: [0, 0, 0.001]}
  lidar: {dropout_fraction: 0.01, spurious_fraction: 0.01}
log: {rate_hz: 50}
)";

constexpr const char* kEveryKeyApf = R"(
frame: NED
mission:
  type: apf_offline
  goal_tolerance_m: 0.1
  yaw_deg: 0
  goals: [[10, 10, -10]]
  apf: {k_a: 0.8, switch_distance_m: 1, k_r: 0.8, eta0_m: 2.5, gamma: 3, eta_min_m: 0.05}
  planner:
    dt_s: 0.01
    max_speed_mps: 2
    max_time_s: 100
    filter: {mode: quadratic, alpha0: 5e-7, rate_per_s: 500, alpha_min: 5e-7, alpha_max: 0.5}
    stuck: {min_force: 0.001, force_hold_s: 0.5, window_s: 10, min_progress_m: 0.05, active_beyond_m: 1}
  limits: {enabled: true, thrust_fraction: 0.8, torque_fraction: 0.5, max_acceleration_mps2: 2,
           max_jerk_mps3: 10, max_snap_mps4: 40}
obstacles:
  - {name: c, type: cylinder, center_m: [4.5, 5], radius_m: 0.3, height_m: 10, base_z_m: 0,
     apf: {k_r: 0.5, eta0_m: 2, gamma: 2}}
  - {name: b, type: box, center_m: [2, 8, -1], size_m: [1, 1, 2], yaw_pitch_roll_deg: [30, 0, 0]}
  - {name: m, type: mesh, file: meshes/unit_cube.obj, position_m: [8, 2, -0.5], yaw_pitch_roll_deg: [0, 0, 0],
     scale: 1}
)";

constexpr const char* kEveryKeyOnline = R"(
frame: NED
mission:
  type: apf_online
  goals: [[0, 0, -1], [20, -15, -1]]
  apf: {k_a: 0.5, k_r: 0.05, eta0_m: 5.5}
  planner: {dt_s: 0.01, max_speed_mps: 1.5}
  online: {mode: normalised_sum, smoothing_time_constant_s: 0.05, below_start_m: 0.35, below_end_m: 0.65,
           max_force: 10, max_rate_per_s: 100}
  escape: {enabled: true, vortex_gain: 1.5, release_distance_m: 0.5, escape_timeout_s: 60, probe_distance_m: 1.5}
lidar: {rate_hz: 40, beams_per_layer: 720, layers_deg: [0], range_min_m: 0.25, range_max_m: 30, resolution_m: 0.01,
        noise_sigma_m: 0.01, mount_position_m: [0, 0, 0.0455], upside_down: true}
altimeter: {enabled: true, rate_hz: 25, half_cone_deg: 15, range_max_m: 3, noise_sigma_m: 0.01}
map: {resolution_m: 0.1, insert_max_range_m: 30, clear_range_m: 6, clear_every_n_scans: 4, ground_clearance_m: 0.15,
      prob_hit: 0.7, prob_miss: 0.4, clamp_min: 0.1192, clamp_max: 0.971, occupancy_threshold: 0.75}
obstacles:
  - {name: c, type: cylinder, center_m: [10, -7], radius_m: 0.5, height_m: 3}
)";

// A drawn world: the generate: section reads every key of its own (their defaults otherwise).
constexpr const char* kEveryKeyGenerate = R"(
frame: NED
mission:
  type: apf_offline
  apf: {k_a: 0.5, k_r: 0.7, eta0_m: 2.5}
generate: {world: forest, seed: 2, extent_m: 20, obstacles_min: 5, obstacles_max: 10}
)";

}  // namespace

TEST(DocsKeys, EveryShippedScenarioLoads) {
  ASSERT_FALSE(shipped_scenarios().empty()) << "no *.yaml under " << kData;
  const std::vector<std::string> failures = load_all_shipped();
  EXPECT_TRUE(failures.empty()) << "shipped scenarios that do not load:" << join(failures);
}

TEST(DocsKeys, EveryKeyReadFromShippedScenariosIsDocumented) {
  ASSERT_TRUE(fs::is_regular_file(kReference)) << kReference << " is missing";
  ASSERT_TRUE(load_all_shipped().empty()) << "a shipped scenario does not load (see EveryShippedScenarioLoads)";
  const std::set<std::string> documented = documented_table_keys(read_text(kReference));
  std::vector<std::string> missing;
  for (const std::string& key : accepted_keys())
    if (!documented.count(key)) missing.push_back(key);
  EXPECT_FALSE(accepted_keys().empty());
  EXPECT_TRUE(missing.empty()) << "keys the loader accepts but docs/scenario_reference.md does not describe "
                               << "(add a table row `key` | unit | default | allowed | meaning):" << join(missing);
}

TEST(DocsKeys, ReferenceMatchesEveryLoaderBranch) {
  ASSERT_TRUE(fs::is_regular_file(kReference)) << kReference << " is missing";
  ASSERT_NO_THROW(geoflight::scenario::parse_scenario(kEveryKeyWaypoints, "every_key_waypoints.yaml"));
  ASSERT_NO_THROW(geoflight::scenario::parse_scenario(kEveryKeyApf, "every_key_apf.yaml"));
  ASSERT_NO_THROW(geoflight::scenario::parse_scenario(kEveryKeyOnline, "every_key_online.yaml"));
  ASSERT_NO_THROW(geoflight::scenario::parse_scenario(kEveryKeyGenerate, "every_key_generate.yaml"));
  const std::set<std::string> documented = documented_table_keys(read_text(kReference));
  const std::vector<std::string> accepted = accepted_keys();
  std::vector<std::string> undocumented;
  for (const std::string& key : accepted)
    if (!documented.count(key)) undocumented.push_back(key);
  EXPECT_TRUE(undocumented.empty()) << "keys the loader reads but the reference lacks:" << join(undocumented);
  // The other way round: a documented key the loader never reads is stale (renamed or gone).
  const std::set<std::string> read(accepted.begin(), accepted.end());
  std::vector<std::string> stale;
  for (const std::string& key : documented)
    if (!read.count(key)) stale.push_back(key);
  EXPECT_TRUE(stale.empty()) << "keys documented in docs/scenario_reference.md that the loader does not read "
                             << "(or that the every-key scenarios above do not exercise yet):" << join(stale);
}
