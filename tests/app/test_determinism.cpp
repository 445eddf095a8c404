// The same scenario flown twice gives the same log.csv, byte for byte: no clock, no
// uninitialised value and no unordered container may reach the numbers. Checked on
// free_flight.yaml, on every data/*.yaml with obstacles, and on an obstacle scenario written
// here (cylinder, box and mesh obstacles, gusts, wind drag and the estimator compensating),
// so that the check bites even before data/ has one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "process.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

// Long enough to leave the ground, pass the obstacles' influence and let the estimator
// settle; short enough for the sanitizer build.
constexpr const char* kDuration = "6";

constexpr const char* kObstacleScenario = R"(frame: NED
name: determinism_obstacles
simulator: {dt_s: 0.001, duration_s: 10}
start: {position_m: [0, 0, 0]}
mission:
  type: waypoints
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 8, position_m: [6, 2, -2], yaw_deg: 20}
obstacles:
  - {type: cylinder, center_m: [3, 3], radius_m: 0.5, height_m: 4}
  - {type: box, center_m: [3, -2, -1], size_m: [1, 1, 2], yaw_pitch_roll_deg: [30, 0, 0]}
  - {type: mesh, file: meshes/unit_cube.stl, position_m: [7, 4, -1]}
disturbances:
  - {type: sinusoid, force_N: [0.5, 0.3, 0.1], torque_Nm: [0.002, 0, 0], frequency_hz: 0.7}
  - {type: wind_drag, wind_mps: [2, 0, 0], drag_coefficient_Ns2pm2: 0.05}
estimator: {enabled: true, order: 2, cutoff_radps: 8, compensate: true}
log: {rate_hz: 100}
)";

/// uav_sim --scenario file --out dir --duration kDuration --quiet.
ProcessOutcome fly(const fs::path& scenario, const fs::path& out) {
  return run_process({GEOFLIGHT_UAV_SIM, "--scenario", scenario.string(), "--out", out.string(), "--duration",
                      kDuration, "--quiet"},
                     300);
}

/// Flies `scenario` into two directories and compares the logs.
void expect_identical_logs(const fs::path& scenario, const fs::path& tmp) {
  SCOPED_TRACE(scenario.string());
  const fs::path a = tmp / (scenario.stem().string() + "_a"), b = tmp / (scenario.stem().string() + "_b");
  const ProcessOutcome sa = fly(scenario, a), sb = fly(scenario, b);
  ASSERT_TRUE(sa.exited && sb.exited) << "uav_sim did not exit normally";
  ASSERT_LE(sa.code, 1) << "uav_sim rejected the scenario";
  EXPECT_EQ(sa.code, sb.code) << "the two runs ended differently";
  const std::string la = read_file(a / "log.csv"), lb = read_file(b / "log.csv");
  ASSERT_FALSE(la.empty()) << "no log.csv";
  if (la == lb) return;
  const auto diff = std::mismatch(la.begin(), la.end(), lb.begin(), lb.end());
  const auto at = static_cast<std::size_t>(diff.first - la.begin());
  const std::size_t line = static_cast<std::size_t>(std::count(la.begin(), diff.first, '\n')) + 1;
  ADD_FAILURE() << "log.csv differs at byte " << at << " (line " << line << "), sizes " << la.size() << " and "
                << lb.size() << ":\n  " << la.substr(la.rfind('\n', at) + 1, 200) << "\n  "
                << lb.substr(lb.rfind('\n', at) + 1, 200);
}

}  // namespace

TEST(Determinism, FreeFlightLogIsByteIdentical) {
  TempDir tmp("geoflight_determinism");
  ASSERT_FALSE(tmp.path().empty());
  expect_identical_logs(fs::path(GEOFLIGHT_DATA_DIR) / "free_flight.yaml", tmp.path());
}

TEST(Determinism, ObstacleScenariosLogsAreByteIdentical) {
  TempDir tmp("geoflight_determinism");
  ASSERT_FALSE(tmp.path().empty());
  const fs::path own = tmp.path() / "determinism_obstacles.yaml";
  {
    std::ofstream out(own, std::ios::binary);
    out << kObstacleScenario;
  }
  std::vector<fs::path> files = {own};
  for (const auto& e : fs::directory_iterator(GEOFLIGHT_DATA_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    if (read_file(e.path()).find("\nobstacles:") != std::string::npos) files.push_back(e.path());
  }
  for (const fs::path& f : files) expect_identical_logs(f, tmp.path());
}
