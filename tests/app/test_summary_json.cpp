// summary.json (Summary::to_json): every key of docs/log_format.md in its order, nulls for
// what does not apply and for non-finite numbers, whole numbers written as before (25, not
// 25.0), strings escaped.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "geoflight/runner/runner.hpp"

namespace {

using geoflight::sim::Summary;

TEST(SummaryJson, WritesEveryKeyInTheDocumentedOrder) {
  const char* const keys[] = {
      "scenario", "status", "status_detail", "goals_reached", "goals_total", "collisions", "min_clearance_m",
      "final_position_error_m", "rms_position_error_m", "max_position_error_m", "steady_state_position_error_m",
      "max_attitude_error_rad", "max_thrust_N", "saturated_fraction", "sim_time_s", "duration_s", "mission_done_s", "wall_time_s",
      "real_time_factor", "steps", "estimated_mass_kg", "true_mass_kg", "max_repulsive_force", "path_length_m",
      "time_to_goal_s", "max_desired_acceleration_mps2", "max_desired_jerk_mps3", "thrust_saturated_fraction",
      "torque_saturated_fraction", "ground_touches", "actuators", "onboard_precision", "retimed_duration_factor",
      "reference_guard_cycles", "occupied_voxels", "local_minima_escaped", "lidar_scan_us", "map_update_us",
      "apf_query_us", "world_seed", "control_step_us"};
  const std::string j = Summary{}.to_json();
  std::size_t at = 0, n = 0;
  for (const char* k : keys) {
    const std::size_t p = j.find("\n  \"" + std::string(k) + "\": ", at);
    ASSERT_NE(p, std::string::npos) << k << " missing or out of order in\n" << j;
    at = p + 1;
    ++n;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(j.begin(), j.end(), '\n')), n + 2) << "a key that is not documented";
  EXPECT_EQ(j.substr(0, 2), "{\n");
  EXPECT_EQ(j.substr(j.size() - 2), "}\n");
}

TEST(SummaryJson, NumbersAndNulls) {
  Summary s;
  s.sim_time_s = 25.0;
  s.steps = 25000;
  s.min_clearance_m = 0.25;
  s.final_position_error_m = NAN;
  s.max_thrust_N = 17.268427763499027;
  const std::string j = s.to_json();
  EXPECT_NE(j.find("\"sim_time_s\": 25,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"steps\": 25000,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"min_clearance_m\": 0.25,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"final_position_error_m\": null,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"max_thrust_N\": 17.268427763499027,"), std::string::npos) << j;  // round trip
  EXPECT_NE(j.find("\"estimated_mass_kg\": null,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"occupied_voxels\": null,"), std::string::npos) << j;
}

TEST(SummaryJson, EscapesStrings) {
  Summary s;
  s.status_detail = "a \"quoted\" \\ name";
  EXPECT_NE(s.to_json().find("\"status_detail\": \"a \\\"quoted\\\" \\\\ name\","), std::string::npos) << s.to_json();
}

}  // namespace
