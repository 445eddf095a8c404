// A flight ends when its mission is over (mission.stop_when_done, mission.settle_s): every
// goal reached, the scripted events past, the estimator settled and the last goal held for
// the settling time. Stopping early must change nothing but the length: the log is the first
// part of the whole-duration flight's log, byte for byte, and the outcome is the same.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "log_table.hpp"
#include "shipped_scenarios.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"

using namespace geoflight;

namespace {

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

sim::RunResult fly(const std::string& file, std::vector<std::string> overrides = {}) {
  return sim::run(scenario::load_scenario(data(file), overrides));
}

class MissionEnd : public ::testing::TestWithParam<const char*> {};

// The early-stopped log is a prefix of the full one: the stop decides only where it ends.
TEST_P(MissionEnd, StopsEarlyWithTheSameLogAndOutcome) {
  const sim::RunResult early = fly(GetParam());
  const sim::RunResult full = fly(GetParam(), {"mission.stop_when_done=false"});
  const sim::Summary& e = early.summary;
  const sim::Summary& f = full.summary;
  ASSERT_TRUE(e.mission_done_s.has_value()) << e.status_detail;
  EXPECT_FALSE(f.mission_done_s.has_value());
  EXPECT_NEAR(e.sim_time_s, *e.mission_done_s, 1e-9);
  EXPECT_LT(e.sim_time_s, f.sim_time_s);
  EXPECT_DOUBLE_EQ(e.duration_s, f.duration_s);
  EXPECT_NEAR(f.sim_time_s, f.duration_s, 1e-9);
  ASSERT_TRUE(e.time_to_goal_s.has_value());
  // Not before the last goal was reached and held for the settling time (5 s by default).
  EXPECT_GE(*e.mission_done_s, *e.time_to_goal_s + 5.0 - 1e-9);

  const std::string_view le = early.log.text(), lf = full.log.text();
  ASSERT_LT(le.size(), lf.size());
  EXPECT_EQ(lf.substr(0, le.size()), le);
  EXPECT_EQ(e.status, f.status);
  EXPECT_EQ(e.status, "success");
  EXPECT_EQ(e.goals_reached, f.goals_reached);
  EXPECT_EQ(e.collisions, f.collisions);
  EXPECT_EQ(e.time_to_goal_s, f.time_to_goal_s);
  EXPECT_EQ(e.min_clearance_m.has_value(), f.min_clearance_m.has_value());
  if (f.min_clearance_m) {
    EXPECT_EQ(*e.min_clearance_m, *f.min_clearance_m);  // the hover after the mission is no closer
  }
  EXPECT_EQ(e.max_position_error_m, f.max_position_error_m);
  if (f.estimated_mass_kg) {
    ASSERT_TRUE(e.estimated_mass_kg.has_value());
    EXPECT_NEAR(*e.estimated_mass_kg, *f.estimated_mass_kg, 1e-3);  // settled windows: 1 g
  }
}

// The shipped scenarios that reach their goals (the online ones: test_online_flights.cpp).
INSTANTIATE_TEST_SUITE_P(ShippedScenarios, MissionEnd,
                         test::mapless_shipped_scenarios(), test::scenario_test_name);

// disturbance_rejection holds its goal from t = 0, but a second wrench starts at 10 s: the
// mission is not over before it, nor before the vehicle is back within 1 mm for 5 s.
TEST(MissionEndRules, WaitsForTheLastScriptedDisturbanceAndTheHold) {
  const sim::RunResult r = fly("disturbance_rejection.yaml");
  ASSERT_TRUE(r.summary.mission_done_s.has_value());
  EXPECT_GE(*r.summary.mission_done_s, 15.0 - 1e-9);
  // The step pushed the vehicle out of the 1 mm tolerance, so the hold restarted after 10 s.
  const test::LogTable log(r.log);
  double last_outside_s = -1.0;
  for (std::size_t i = 0; i < log.rows(); ++i)
    if ((log.vec(i, "p_", "_m") - Eigen::Vector3d(0, 0, -3)).norm() >= 1e-3) last_outside_s = log.at(i, "t_s");
  EXPECT_GT(last_outside_s, 10.0);
  EXPECT_GE(*r.summary.mission_done_s, last_outside_s + 5.0 - 0.01 - 1e-9);  // the log is 100 Hz
  EXPECT_LT(r.summary.steady_state_position_error_m, 1e-3);
}

TEST(MissionEndRules, SettleTimeMovesTheEnd) {
  const sim::RunResult a = fly("free_flight.yaml", {"mission.settle_s=1"});
  const sim::RunResult b = fly("free_flight.yaml", {"mission.settle_s=3"});
  ASSERT_TRUE(a.summary.mission_done_s && b.summary.mission_done_s);
  EXPECT_NEAR(*b.summary.mission_done_s - *a.summary.mission_done_s, 2.0, 1e-9);
  // Longer than the duration: flown to the end, a success that never got to stop early.
  const sim::RunResult c = fly("free_flight.yaml", {"mission.settle_s=100"});
  EXPECT_FALSE(c.summary.mission_done_s.has_value());
  EXPECT_EQ(c.summary.status, "success");
  EXPECT_NEAR(c.summary.sim_time_s, 25.0, 1e-9);
}

TEST(MissionEndRules, BadKeysAreReported) {
  for (const char* bad : {"mission.settle_s=-1", "mission.stop_when_done=maybe"}) {
    try {
      scenario::load_scenario(data("free_flight.yaml"), {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const scenario::ScenarioError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
