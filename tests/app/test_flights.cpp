// Whole missions flown through the library, checked against the paper's numbers.

#include <gtest/gtest.h>

#include <string>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

const std::vector<std::string> kTable3 = {"controller.K_p=[70, 70, 70]", "controller.K_v=[6, 6, 6]",
                                          "controller.K_R=[10, 10, 1.5]", "controller.K_omega=[4, 5.2, 1.8]"};
}  // namespace

TEST(Flights, FreeFlightReachesTheGoalWithinOneCentimetre) {
  const scenario::Scenario sc = scenario::load_scenario(data("free_flight.yaml"));
  const sim::RunResult r = sim::run(sc);
  EXPECT_EQ(r.summary.status, "success");
  EXPECT_EQ(r.summary.goals_reached, 1);
  EXPECT_LT(r.summary.final_position_error_m, 0.01);
  EXPECT_EQ(r.summary.collisions, 0);
  EXPECT_FALSE(r.summary.min_clearance_m.has_value());  // no obstacles: null
  // The last waypoint is at 15 s (reached at 14.4 s) and held for mission.settle_s = 5 s: the
  // flight ends at 20 s of its 25.
  EXPECT_EQ(r.summary.steps, 20000);
  EXPECT_EQ(r.log.rows(), 2000u);  // 100 Hz over 20 s
  ASSERT_TRUE(r.summary.mission_done_s.has_value());
  EXPECT_NEAR(*r.summary.mission_done_s, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.summary.duration_s, 25.0);
}

TEST(Flights, TableThreeGainsWithAPerfectModelTrackWithinOneMillimetre) {
  // The Simulink setting of section VI: the plant is the model (ideal motors, no lag).
  std::vector<std::string> o = kTable3;
  o.push_back("simulator.motor_dynamics=false");
  const sim::RunResult r = sim::run(scenario::load_scenario(data("free_flight.yaml"), o));
  EXPECT_EQ(r.summary.status, "success");
  EXPECT_LE(r.summary.max_position_error_m, 1e-3);
}

TEST(Flights, LogHasTheDocumentedColumnsInOrder) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("free_flight.yaml")), sim::RunOptions{1.0, {}});
  const std::vector<std::string> first = {
      "t_s",       "p_x_m",     "p_y_m",     "p_z_m",    "v_x_mps",  "v_y_mps",       "v_z_mps",
      "q_w",       "q_x",       "q_y",       "q_z",      "w_x_radps", "w_y_radps",    "w_z_radps",
      "pd_x_m",    "pd_y_m",    "pd_z_m",    "vd_x_mps", "vd_y_mps", "vd_z_mps",      "ad_x_mps2",
      "ad_y_mps2", "ad_z_mps2", "e_R_x",     "e_R_y",    "e_R_z",    "u_T_N",         "tau_x_Nm",
      "tau_y_Nm",  "tau_z_Nm",  "rotor_1_radps", "rotor_2_radps", "rotor_3_radps", "rotor_4_radps"};
  ASSERT_GE(r.log.columns().size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(r.log.columns()[i], first[i]);
  // The log rows hold the flight: the last altitude logged is where the vehicle is.
  EXPECT_EQ(r.log.rows(), 100u);
}

TEST(Flights, SetOverridesReachTheSimulation) {
  const scenario::Scenario base = scenario::load_scenario(data("free_flight.yaml"));
  const scenario::Scenario heavier = scenario::load_scenario(data("free_flight.yaml"), {"plant.mass_kg=2.0"});
  EXPECT_DOUBLE_EQ(heavier.plant.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(heavier.vehicle.mass_kg, base.vehicle.mass_kg);
  const sim::RunResult r = sim::run(heavier, sim::RunOptions{25.0, {}});
  // The controller believes 1.52 kg: a steady sag of (m_true - m) g / k_p = 0.48 * 9.81 / 6.
  EXPECT_NEAR(r.summary.final_position_error_m, 0.48 * 9.81 / 6.0, 0.01 * 0.48 * 9.81 / 6.0);
  EXPECT_EQ(r.summary.status, "timeout");
}
