// Section V in the loop: the paper's mass run and disturbance rejection with compensation.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }
}  // namespace

TEST(EstimationFlights, MassRunEstimatesTheTrueMassAndSagsByTheProportionalBias) {
  const scenario::Scenario sc = scenario::load_scenario(data("mass_estimation.yaml"));
  ASSERT_DOUBLE_EQ(sc.vehicle.mass_kg, 1.52);
  ASSERT_DOUBLE_EQ(sc.plant.mass_kg, 1.6335);
  const sim::RunResult r = sim::run(sc);
  ASSERT_TRUE(r.summary.estimated_mass_kg.has_value());
  EXPECT_NEAR(*r.summary.estimated_mass_kg, 1.6335, 0.001 * 1.6335);  // the paper's first try: 1.6288
  EXPECT_DOUBLE_EQ(r.summary.true_mass_kg, 1.6335);
  // Without compensation: the steady vertical error of a P position loop, (m_true - m) g / k_p.
  const double bias = (1.6335 - 1.52) * sc.vehicle.gravity_mps2 / sc.controller.gains.K_p.z();
  EXPECT_NEAR(r.summary.steady_state_position_error_m, bias, 0.05 * bias);
  EXPECT_EQ(r.summary.status, "success");
}

TEST(EstimationFlights, CompensationRemovesTheMassBias) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("mass_estimation.yaml"), {"estimator.compensate=true"}));
  EXPECT_LT(r.summary.steady_state_position_error_m, 1e-3);
  EXPECT_EQ(r.summary.status, "success");
}

TEST(EstimationFlights, MassAdaptationRemovesTheMassBias) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("mass_estimation.yaml"), {"estimator.adapt_mass=true"}));
  EXPECT_LT(r.summary.steady_state_position_error_m, 1e-3);
}

TEST(EstimationFlights, ConstantAndStepWrenchesAreRejected) {
  const scenario::Scenario sc = scenario::load_scenario(data("disturbance_rejection.yaml"));
  ASSERT_EQ(sc.disturbances.size(), 2);
  const sim::RunResult r = sim::run(sc);
  EXPECT_LT(r.summary.steady_state_position_error_m, 1e-3);
  EXPECT_EQ(r.summary.status, "success");
  // Without compensation the same wrench holds the vehicle off by at least |f| / k_p (the
  // torque adds a tilt, so more).
  const sim::RunResult off =
      sim::run(scenario::load_scenario(data("disturbance_rejection.yaml"), {"estimator.compensate=false"}));
  EXPECT_GT(off.summary.steady_state_position_error_m, Eigen::Vector3d(-0.4, 0.2, 0.2).norm() / 6.0);
}

TEST(EstimationFlights, CompensationAndMassAdaptationTogetherAreRejected) {
  EXPECT_THROW(scenario::load_scenario(data("mass_estimation.yaml"),
                                       {"estimator.compensate=true", "estimator.adapt_mass=true"}),
               scenario::ScenarioError);
}
