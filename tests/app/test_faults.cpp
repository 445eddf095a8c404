// Injected faults: the loop stays finite and the status says what happened.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

/// Every number in the log is finite and every rotor speed within [0, 838] rad/s.
void expect_finite_log(const io::CsvLog& log) {
  std::istringstream in(std::string(log.text()));
  std::string line;
  std::getline(in, line);
  std::size_t first_rotor = 0;
  while (log.columns()[first_rotor] != "rotor_1_radps") ++first_rotor;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::size_t col = 0;
    for (std::string cell; std::getline(ss, cell, ','); ++col) {
      const double v = std::stod(cell);
      ASSERT_TRUE(std::isfinite(v)) << log.columns()[col] << " in " << line;
      if (col >= first_rotor && col < first_rotor + 4) {
        ASSERT_GE(v, 0.0);
        ASSERT_LE(v, 838.0 + 1e-9);
      }
    }
  }
}
}  // namespace

TEST(Faults, HalfARotorEndsWithAStatusThatSaysWhy) {
  for (int rotor = 1; rotor <= 4; ++rotor) {
    const scenario::Scenario sc = scenario::load_scenario(
        data("free_flight.yaml"),
        {"faults.rotors=[{rotor: " + std::to_string(rotor) + ", effectiveness: 0.5, start_s: 5}]"});
    const sim::RunResult r = sim::run(sc);
    expect_finite_log(r.log);
    if (r.summary.status != "success") {
      EXPECT_NE(r.summary.status_detail.find("rotor " + std::to_string(rotor) + " at 50 %"), std::string::npos)
          << r.summary.status_detail;
      EXPECT_NE(r.summary.status_detail.find("rotor limits hit"), std::string::npos) << r.summary.status_detail;
    }
  }
}

TEST(Faults, AStoppedRotorNeverGivesNonFiniteOrOutOfRangeCommands) {
  const sim::RunResult r = sim::run(scenario::load_scenario(
      data("free_flight.yaml"), {"faults.rotors=[{rotor: 2, effectiveness: 0, start_s: 3}]"}));
  expect_finite_log(r.log);
  EXPECT_NE(r.summary.status, "success");
  EXPECT_FALSE(r.summary.status_detail.empty());
}

TEST(Faults, StateNoiseKeepsTheFlightCloseAndFinite) {
  const sim::RunResult r = sim::run(scenario::load_scenario(
      data("free_flight.yaml"),
      {"faults.state_noise={position_sigma_m: 0.01, velocity_sigma_mps: 0.02, attitude_sigma_rad: 0.002, "
       "rate_sigma_radps: 0.01}"}));
  expect_finite_log(r.log);
  EXPECT_LT(r.summary.final_position_error_m, 0.1);
  EXPECT_LT(r.summary.max_position_error_m, 0.1);
  // A position bias moves the vehicle by the bias: the controller believes what it is told.
  const sim::RunResult b = sim::run(
      scenario::load_scenario(data("free_flight.yaml"), {"faults.state_noise={position_bias_m: [0.2, 0, 0]}"}));
  EXPECT_NEAR(b.summary.final_position_error_m, 0.2, 0.01);
}
