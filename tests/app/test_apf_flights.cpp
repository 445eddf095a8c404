// Sections VI-A and VII-A: offline and dynamic APF missions flown in closed loop.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

/// Largest |a_d| in the log over the first `seconds`.
double initial_peak_acceleration(const io::CsvLog& log, double seconds) {
  const auto& cols = log.columns();
  std::size_t ax = 0;
  while (cols[ax] != "ad_x_mps2") ++ax;
  std::istringstream in(std::string(log.text()));
  std::string line;
  std::getline(in, line);  // header
  double peak = 0.0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    if (v[0] > seconds) break;
    peak = std::max(peak, std::sqrt(v[ax] * v[ax] + v[ax + 1] * v[ax + 1] + v[ax + 2] * v[ax + 2]));
  }
  return peak;
}

void expect_clean_success(const sim::Summary& s) {
  EXPECT_EQ(s.status, "success") << s.scenario;
  EXPECT_EQ(s.goals_reached, s.goals_total) << s.scenario;
  EXPECT_EQ(s.collisions, 0) << s.scenario;
  ASSERT_TRUE(s.min_clearance_m.has_value()) << s.scenario;
  EXPECT_GT(*s.min_clearance_m, 0.0) << s.scenario;
  ASSERT_TRUE(s.max_repulsive_force.has_value());
  EXPECT_GT(*s.max_repulsive_force, 0.0) << s.scenario;  // the obstacles were felt
  ASSERT_TRUE(s.time_to_goal_s.has_value());
}
}  // namespace

TEST(ApfFlights, SimulinkOfflineTracksWithinThePapersFigure) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("simulink_offline.yaml")));
  expect_clean_success(r.summary);
  EXPECT_LE(r.summary.max_position_error_m, 1.3e-3);  // the paper's Simulink |e_p|
  ASSERT_TRUE(r.summary.path_length_m.has_value());
  EXPECT_GT(*r.summary.path_length_m, std::sqrt(300.0));  // longer than the straight line
}

TEST(ApfFlights, TheForceFilterCutsTheInitialAccelerationPeak) {
  // As the paper fitted it: through every 10 ms waypoint (figs. 10 and 13).
  const std::string every = "mission.planner.waypoint_spacing_s=0.01";
  const sim::RunResult on =
      sim::run(scenario::load_scenario(data("simulink_offline.yaml"), {every}), sim::RunOptions{3.0, {}});
  const sim::RunResult off = sim::run(
      scenario::load_scenario(data("simulink_offline.yaml"), {every, "mission.planner.filter.mode=off"}),
      sim::RunOptions{3.0, {}});
  const double peak_on = initial_peak_acceleration(on.log, 2.0), peak_off = initial_peak_acceleration(off.log, 2.0);
  std::printf("initial peak |a_d|, every waypoint: filter on %.3f m/s^2, off %.3f m/s^2\n", peak_on, peak_off);
  EXPECT_LT(peak_on, 0.1 * peak_off);
  // With the default sparser fit the filter still cuts it.
  const sim::RunResult on2 = sim::run(scenario::load_scenario(data("simulink_offline.yaml")), sim::RunOptions{3.0, {}});
  const sim::RunResult off2 = sim::run(
      scenario::load_scenario(data("simulink_offline.yaml"), {"mission.planner.filter.mode=off"}), sim::RunOptions{3.0, {}});
  const double p_on2 = initial_peak_acceleration(on2.log, 2.0), p_off2 = initial_peak_acceleration(off2.log, 2.0);
  std::printf("initial peak |a_d|, 0.5 s fit: filter on %.3f m/s^2, off %.3f m/s^2\n", p_on2, p_off2);
  EXPECT_LT(p_on2, 0.5 * p_off2);
}

TEST(ApfFlights, GazeboOfflineReachesTheGoal) {
  expect_clean_success(sim::run(scenario::load_scenario(data("gazebo_offline.yaml"))).summary);
}

TEST(ApfFlights, DynamicApfReachesTheGoal) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("dynamic_apf.yaml")));
  expect_clean_success(r.summary);
}

TEST(ApfFlights, ShorterRangeOfInfluenceStillAvoidsTheObstacles) {
  // The paper's first variation (figs. 17-19): eta_0 from 2.5 to 0.5 m.
  const sim::RunResult r = sim::run(scenario::load_scenario(data("simulink_offline.yaml"), {"mission.apf.eta0_m=0.5"}));
  expect_clean_success(r.summary);
}

TEST(ApfFlights, BadObstacleSpecsAreScenarioErrors) {
  EXPECT_THROW(scenario::load_scenario(data("simulink_offline.yaml"), {"obstacles.0.radius_m=-0.3"}),
               scenario::ScenarioError);
  EXPECT_THROW(scenario::load_scenario(data("simulink_offline.yaml"),
                                       {"obstacles.0.type=mesh", "obstacles.0.file=meshes/missing.obj"}),
               scenario::ScenarioError);
}
