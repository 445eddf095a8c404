// The shipped obstacle-free and offline scenarios flown with the on-board software in single
// precision (controller.precision: float: GeometricControllerF, AllocatorF, WrenchEstimatorF,
// MassEstimatorF, each cycle reading a float copy of the double plant's state), against the
// same scenarios with the double on-board software.
//
// Why these bounds:
// - Path: float keeps 24 bits, so a position of up to 16 m (these missions stay within 11 m)
//   is read to 1e-6 m and a rotor speed of 660 rad/s commanded to 4e-5 rad/s. None of these
//   flights saturates its rotors (checked below), so the loop stays in its linear, stable
//   regime, and those round-offs act as a bounded noise
//   whose effect on the path is their size times the loop's gain from a command or
//   measurement error to a position error, a few units. Paths then agree to a few
//   micrometres; we allow 1e-4 m at every logged instant and on the tracking statistics (an
//   order of magnitude of margin for the gain). A wrong-precision term, a lost feed-forward or
//   a different saturation would differ by millimetres or more. The planner of the offline
//   missions stays double and follows the measured position, so the same bound holds there.
// - Final error: its goal is held to float's resolution of the position, half an ulp of the
//   largest coordinate (below 16 m here: at most 4.8e-7 m), plus the double flight's own error; we
//   allow 1e-4 m as for the path.
// - Estimated mass: the float and double settling windows close on the same samples, so the
//   estimates differ by the force estimates' difference over g plus the rounding of a
//   window's sum. tests/core/test_estimation_float.cpp bounds the first by 1.1e-3 N on a
//   recorded flight (1.2e-4 kg; the paths here differ by micrometres, which adds nothing
//   comparable); the second is 1000 additions each off by at most 2^-24 of 1.7 kg s,
//   1e-4 kg. We allow 2.5e-4 kg.
// - Outcome: the same status, the same goals reached, and for obstacle missions the same
//   clearance within the path bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "log_table.hpp"
#include "shipped_scenarios.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"

using namespace geoflight;

namespace {

constexpr double kPathBound_m = 1e-4;
constexpr double kMassBound_kg = 2.5e-4;

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

// The whole duration (not only up to the mission's end), so that the comparison covers the
// hover after the mission as well.
sim::RunResult fly(const std::string& file, const char* precision) {
  return sim::run(scenario::load_scenario(
      data(file), {std::string("controller.precision=") + precision, "mission.stop_when_done=false"}));
}

class FloatOnboardFlight : public ::testing::TestWithParam<const char*> {};

TEST_P(FloatOnboardFlight, StaysWithinFloatRoundingOfTheDoubleFlight) {
  const sim::RunResult d = fly(GetParam(), "double");
  const sim::RunResult f = fly(GetParam(), "float");
  const sim::Summary& sd = d.summary;
  const sim::Summary& sf = f.summary;

  EXPECT_EQ(sf.status, sd.status);
  EXPECT_EQ(sd.status, "success");
  EXPECT_EQ(sf.goals_reached, sd.goals_reached);
  EXPECT_EQ(sf.collisions, 0);
  EXPECT_EQ(sf.steps, sd.steps);
  EXPECT_EQ(sd.onboard_precision, "double");
  EXPECT_EQ(sf.onboard_precision, "float");
  // The premise of the path bound: no allocation limit is hit (at the limits a flight is
  // sensitive to any perturbation; test_controller_float.cpp bounds that case separately).
  EXPECT_EQ(sd.saturated_fraction, 0.0);
  EXPECT_EQ(sf.saturated_fraction, 0.0);

  const test::LogTable ld(d.log), lf(f.log);
  ASSERT_EQ(lf.rows(), ld.rows());
  double max_path_diff_m = 0.0;
  for (std::size_t i = 0; i < ld.rows(); ++i)
    max_path_diff_m = std::max(max_path_diff_m, (lf.vec(i, "p_", "_m") - ld.vec(i, "p_", "_m")).norm());
  std::printf("%s: max |p_float - p_double| %.3e m, rms error %.6e vs %.6e m, final error %.3e vs %.3e m\n",
              GetParam(), max_path_diff_m, sf.rms_position_error_m, sd.rms_position_error_m,
              sf.final_position_error_m, sd.final_position_error_m);
  EXPECT_LT(max_path_diff_m, kPathBound_m);
  // The float flight is a flight of its own, not the double one relabelled.
  EXPECT_GT(max_path_diff_m, 0.0);

  EXPECT_NEAR(sf.rms_position_error_m, sd.rms_position_error_m, kPathBound_m);
  EXPECT_NEAR(sf.max_position_error_m, sd.max_position_error_m, kPathBound_m);
  EXPECT_NEAR(sf.steady_state_position_error_m, sd.steady_state_position_error_m, kPathBound_m);
  EXPECT_NEAR(sf.final_position_error_m, sd.final_position_error_m, kPathBound_m);

  ASSERT_EQ(sf.estimated_mass_kg.has_value(), sd.estimated_mass_kg.has_value());
  if (sd.estimated_mass_kg) {
    std::printf("%s: estimated mass %.7f (float) vs %.7f (double) kg\n", GetParam(), *sf.estimated_mass_kg,
                *sd.estimated_mass_kg);
    EXPECT_NEAR(*sf.estimated_mass_kg, *sd.estimated_mass_kg, kMassBound_kg);
  }
  ASSERT_EQ(sf.min_clearance_m.has_value(), sd.min_clearance_m.has_value());
  if (sd.min_clearance_m) {
    EXPECT_NEAR(*sf.min_clearance_m, *sd.min_clearance_m, kPathBound_m);
  }
}

// The obstacle-free scenarios and the offline APF missions (apf_offline and apf_dynamic).
INSTANTIATE_TEST_SUITE_P(ShippedScenarios, FloatOnboardFlight,
                         test::mapless_shipped_scenarios(), test::scenario_test_name);

TEST(FloatOnboardFlight, PrecisionKeyIsChecked) {
  try {
    scenario::load_scenario(data("free_flight.yaml"), {"controller.precision=half"});
    FAIL() << "precision 'half' was accepted";
  } catch (const scenario::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.precision"), std::string::npos) << what;
    EXPECT_NE(what.find("float"), std::string::npos) << what;
  }
  EXPECT_EQ(scenario::load_scenario(data("free_flight.yaml")).onboard_precision,
            scenario::Scenario::Precision::kDouble);
}

}  // namespace
