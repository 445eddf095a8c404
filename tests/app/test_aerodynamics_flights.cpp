// Issue 21 in the loop: the shipped turbulence pairs (hover and waypoint flight in moderate
// Dryden turbulence, MIL-F-8785C at 10 m, with and without compensation), the ground-effect
// take-off and landing, and the gusty gazebo_offline. The estimator sees the aerodynamic
// force as f_e and its compensation cuts the RMS position error by at least 40 %.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "log_table.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

/// RMS over the log of |f_e_hat - f_aero| and of |f_aero - mean|, N: how much of the
/// aerodynamic force's variation the estimate follows.
struct Following {
  double residual_N = 0.0, variation_N = 0.0;
};
Following estimate_following(const test::LogTable& log) {
  const char* f[3] = {"f_aero_x_N", "f_aero_y_N", "f_aero_z_N"};
  const char* e[3] = {"f_e_hat_x_N", "f_e_hat_y_N", "f_e_hat_z_N"};
  const std::size_t n = log.rows();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t r = 0; r < n; ++r)
    for (int i = 0; i < 3; ++i) mean(i) += log.at(r, f[i]) / n;
  Following out;
  for (std::size_t r = 0; r < n; ++r)
    for (int i = 0; i < 3; ++i) {
      out.residual_N += std::pow(log.at(r, e[i]) - log.at(r, f[i]), 2) / n;
      out.variation_N += std::pow(log.at(r, f[i]) - mean(i), 2) / n;
    }
  out.residual_N = std::sqrt(out.residual_N);
  out.variation_N = std::sqrt(out.variation_N);
  return out;
}

sim::RunOptions for_seconds(double duration_s) {
  sim::RunOptions o;
  o.duration_s = duration_s;
  return o;
}

class TurbulencePair : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(TurbulencePair, CompensationCutsTheRmsPositionErrorByAtLeast40Percent) {
  const std::string name = GetParam();
  const scenario::Scenario on = scenario::load_scenario(data(name + ".yaml"));
  const scenario::Scenario off = scenario::load_scenario(data(name + "_uncompensated.yaml"));
  // The pair differs in the compensation alone, and flies the specification's moderate
  // intensity at a stated altitude.
  ASSERT_TRUE(on.estimator.compensate);
  ASSERT_FALSE(off.estimator.compensate);
  ASSERT_EQ(on.estimator.cutoff_radps, off.estimator.cutoff_radps);
  ASSERT_TRUE(on.wind.dryden.enabled);
  EXPECT_EQ(on.wind.dryden.intensity, sim::TurbulenceIntensity::kModerate);
  EXPECT_EQ(on.wind.dryden.seed, off.wind.dryden.seed);
  EXPECT_EQ(on.wind.dryden.altitude_m, -on.start.p.z());

  const sim::RunResult r_on = sim::run(on), r_off = sim::run(off);
  EXPECT_EQ(r_on.summary.status, "success");
  EXPECT_EQ(r_off.summary.status, "success");
  const double rms_on = r_on.summary.rms_position_error_m, rms_off = r_off.summary.rms_position_error_m;
  RecordProperty("rms_compensated_m", std::to_string(rms_on));
  RecordProperty("rms_uncompensated_m", std::to_string(rms_off));
  RecordProperty("estimator_cutoff_radps", std::to_string(on.estimator.cutoff_radps));
  std::printf("%s: RMS position error %.4f m compensated, %.4f m without (%.0f %% less), cutoff %.1f rad/s\n",
              name.c_str(), rms_on, rms_off, 100.0 * (1.0 - rms_on / rms_off), on.estimator.cutoff_radps);
  EXPECT_LE(rms_on, 0.6 * rms_off);

  // Both flights fly the same air: the logged wind is the same sample by sample while the
  // vehicles are near each other (the wind has no spatial part here).
  const test::LogTable log_on(r_on.log), log_off(r_off.log);
  ASSERT_EQ(log_on.rows(), log_off.rows());
  for (std::size_t row = 0; row < log_on.rows(); row += 97)
    ASSERT_EQ(log_on.at(row, "wind_y_mps"), log_off.at(row, "wind_y_mps")) << row;

  // The estimate follows the aerodynamic force (f_e is what the model lacks): its residual
  // is well below the force's own variation.
  const Following fol = estimate_following(log_on);
  EXPECT_LT(fol.residual_N, 0.5 * fol.variation_N) << fol.residual_N << " vs " << fol.variation_N;
}

INSTANTIATE_TEST_SUITE_P(Shipped, TurbulencePair, ::testing::Values("turbulence_hover", "turbulence_waypoints"));

TEST(AerodynamicsFlights, GroundEffectGivesExtraThrustNearTheGroundOnly) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("ground_effect.yaml")));
  EXPECT_EQ(r.summary.status, "success");
  const test::LogTable log(r.log);
  const double weight = 1.52 * 9.81;
  double near_max = 0.0, high_max = 0.0;
  for (std::size_t row = 0; row < log.rows(); ++row) {
    const double h = -log.at(row, "p_z_m"), up = -log.at(row, "f_aero_z_N");
    if (h > 0.9) high_max = std::max(high_max, up);
    if (h < 0.06 && h > 0.0) near_max = std::max(near_max, up);
  }
  // At h <= 0.5 r the thrust is 4/3 of its value out of ground effect: about weight / 3 more;
  // at 1 m (10 r) the ratio is 1.0004.
  EXPECT_GT(near_max, 0.25 * weight);
  EXPECT_LT(high_max, 0.002 * weight);
}

TEST(AerodynamicsFlights, GustyGazeboOfflineReachesItsGoalWithoutCollision) {
  const scenario::Scenario sc = scenario::load_scenario(data("gazebo_offline_gusty.yaml"));
  ASSERT_EQ(sc.wind.gust_count, 2);
  const sim::RunResult r = sim::run(sc);
  EXPECT_EQ(r.summary.status, "success");
  EXPECT_EQ(r.summary.collisions, 0);
  // The logged wind is the mean plus the first gust, which peaks at mid-gust (t = 7 s).
  const test::LogTable log(r.log);
  const Eigen::Vector3d peak = sc.wind.mean_mps + sc.wind.gusts[0].amplitude_mps;
  for (std::size_t row = 0; row < log.rows(); ++row) {
    if (std::abs(log.at(row, "t_s") - 7.0) > 1e-9) continue;
    const Eigen::Vector3d w(log.at(row, "wind_x_mps"), log.at(row, "wind_y_mps"), log.at(row, "wind_z_mps"));
    EXPECT_LT((w - peak).norm(), 1e-3 * peak.norm()) << w.transpose();
  }
  // The gusts move the vehicle: over the first gust its error exceeds the calm run's.
  const sim::RunResult calm = sim::run(scenario::load_scenario(data("gazebo_offline.yaml")));
  const test::LogTable calm_log(calm.log);
  auto max_error_in_gust = [](const test::LogTable& l) {
    double e = 0.0;
    for (std::size_t row = 0; row < l.rows(); ++row) {
      const double t = l.at(row, "t_s");
      if (t < 6.0 || t > 9.0) continue;
      e = std::max(e, (l.vec(row, "p_", "_m") - l.vec(row, "pd_", "_m")).norm());
    }
    return e;
  };
  EXPECT_GT(max_error_in_gust(log), 2.0 * max_error_in_gust(calm_log));
}

TEST(AerodynamicsFlights, ModelsOffLogNoAerodynamicColumns) {
  const sim::RunResult r = sim::run(scenario::load_scenario(data("free_flight.yaml")), for_seconds(2.0));
  const test::LogTable log(r.log);
  EXPECT_FALSE(log.has("wind_x_mps"));
  EXPECT_FALSE(log.has("f_aero_x_N"));
}

TEST(AerodynamicsFlights, TurbulentFlightIsDeterministicBySeed) {
  const scenario::Scenario sc = scenario::load_scenario(data("turbulence_hover.yaml"));
  const sim::RunResult a = sim::run(sc, for_seconds(5.0)), b = sim::run(sc, for_seconds(5.0));
  EXPECT_EQ(a.log.text(), b.log.text());
  const sim::RunResult other =
      sim::run(scenario::load_scenario(data("turbulence_hover.yaml"), {"wind.turbulence.seed=22"}), for_seconds(5.0));
  EXPECT_NE(a.log.text(), other.log.text());
}
