// Flight within the vehicle's limits: the paper's variations of sections VI-A and VII-A flown
// with the ideal actuators of its Simulink and with the ArDrone's real rotors, the paper's
// qualitative observations, and the bounds every shipped scenario's reference keeps.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"
#include "log_table.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

struct Variation {
  const char* name;
  const char* file;
  std::vector<std::string> set;
};

// Each with the gains the paper used at that point (data/*.yaml headers).
const std::vector<Variation>& paper_variations() {
  static const std::vector<Variation> v = {
      {"eta0 0.5", "simulink_offline.yaml", {"mission.apf.eta0_m=0.5"}},
      {"k_a 3.8", "simulink_offline.yaml", {"mission.apf.k_a=3.8"}},
      {"k_a 3.8, eta0 6.5", "simulink_offline.yaml", {"mission.apf.k_a=3.8", "mission.apf.eta0_m=6.5"}},
      {"filter off, Table I",
       "simulink_offline.yaml",
       {"mission.planner.filter.mode=off", "controller.K_p=[6,6,6]", "controller.K_v=[4.7,4.7,4.7]",
        "controller.K_R=[2,2.3,0.15]", "controller.K_omega=[0.4,0.52,0.18]"}},
      {"dynamic, k_r 0.03", "dynamic_apf.yaml", {}},
      {"all points, k_r 0.05", "gazebo_offline.yaml", {"mission.apf.repulsion=all_points", "mission.apf.k_r=0.05"}},
  };
  return v;
}

sim::RunResult fly(const Variation& v, const std::string& actuators) {
  std::vector<std::string> set = v.set;
  set.push_back("plant.actuators=" + actuators);
  return sim::run(scenario::load_scenario(data(v.file), set));
}

/// Largest change of a 3-vector column group between consecutive log rows, per second.
double max_rate(const test::LogTable& log, const std::string& x_column) {
  const std::size_t c = log.column(x_column), t = log.column("t_s");
  double peak = 0.0;
  for (std::size_t i = 1; i < log.rows(); ++i) {
    const Eigen::Vector3d d(log.at(i, c) - log.at(i - 1, c), log.at(i, c + 1) - log.at(i - 1, c + 1),
                            log.at(i, c + 2) - log.at(i - 1, c + 2));
    peak = std::max(peak, d.norm() / (log.at(i, t) - log.at(i - 1, t)));
  }
  return peak;
}

void expect_goal_without_collision(const sim::Summary& s, const std::string& what) {
  EXPECT_EQ(s.status, "success") << what << ": " << s.status_detail;
  EXPECT_EQ(s.goals_reached, s.goals_total) << what;
  EXPECT_EQ(s.collisions, 0) << what;
  ASSERT_TRUE(s.min_clearance_m.has_value()) << what;
  EXPECT_GT(*s.min_clearance_m, 0.0) << what;
}

TEST(FlightLimits, EveryPaperVariationReachesItsGoalWithIdealActuators) {
  for (const Variation& v : paper_variations()) {
    const sim::RunResult r = fly(v, "ideal");
    expect_goal_without_collision(r.summary, std::string(v.name) + " (ideal)");
    EXPECT_EQ(r.summary.actuators, "ideal");
    EXPECT_EQ(r.summary.saturated_fraction, 0.0) << v.name;
  }
}

TEST(FlightLimits, ThePapersObservationsHoldWithIdealActuators) {
  const auto& v = paper_variations();
  // eta0 0.5: the repulsion acts late and steeply; the force spikes (fig. 17) against the base case.
  const sim::RunResult base = sim::run(scenario::load_scenario(data("simulink_offline.yaml")));
  const sim::RunResult narrow = fly(v[0], "ideal");
  const test::LogTable lb(base.log), ln(narrow.log);
  EXPECT_GT(max_rate(ln, "F_rep_x"), 2.0 * max_rate(lb, "F_rep_x"));
  // eta0 6.5 smooths the total force of k_a 3.8 (figs. 20 and 22).
  const test::LogTable l25(fly(v[1], "ideal").log), l65(fly(v[2], "ideal").log);
  EXPECT_LT(max_rate(l65, "F_rep_x"), max_rate(l25, "F_rep_x"));
  // All points: a smoother a_d than the nearest point of each obstacle (fig. 31).
  const test::LogTable nearest(sim::run(scenario::load_scenario(data("gazebo_offline.yaml"), {"plant.actuators=ideal"})).log);
  const test::LogTable all(fly(v[5], "ideal").log);
  EXPECT_LT(max_rate(all, "ad_x_mps2"), max_rate(nearest, "ad_x_mps2"));
}

TEST(FlightLimits, WithTheArDronesRotorsTheVariationsFlyWithinTheLimits) {
  for (const Variation& v : paper_variations()) {
    const sim::RunResult r = fly(v, "rotors");
    const sim::Summary& s = r.summary;
    expect_goal_without_collision(s, std::string(v.name) + " (rotors)");
    EXPECT_EQ(s.actuators, "rotors");
    EXPECT_LT(s.saturated_fraction, 0.05) << v.name;
    if (std::string(v.name).rfind("k_a 3.8", 0) == 0) {  // the fast runs: the base case takes 30 s
      ASSERT_TRUE(s.time_to_goal_s.has_value()) << v.name;
      EXPECT_LE(*s.time_to_goal_s, 12.0) << v.name;
    }
  }
}

// Every shipped scenario (rotors, as shipped or switched to them): the reference stays within
// 6 m/s^2 and 60 m/s^3 and the rotors saturate in under 5 % of the control cycles.
TEST(FlightLimits, ShippedScenariosKeepTheirReferencesFlyable) {
  struct Case {
    const char* file;
    std::vector<std::string> set;
    double duration_s;  // < 0: the scenario's
  };
  const std::vector<Case> cases = {
      {"free_flight.yaml", {}, -1},
      {"disturbance_rejection.yaml", {}, -1},
      {"mass_estimation.yaml", {}, -1},
      {"gazebo_offline.yaml", {}, -1},
      {"gazebo_online.yaml", {}, -1},
      {"simulink_offline.yaml", {"plant.actuators=rotors"}, -1},
      {"dynamic_apf.yaml", {"plant.actuators=rotors"}, -1},
  };
  for (const Case& c : cases) {
    const sim::Summary s = sim::run(scenario::load_scenario(data(c.file), c.set), sim::RunOptions{c.duration_s, {}}).summary;
    EXPECT_EQ(s.actuators, "rotors") << c.file;
    ASSERT_TRUE(s.max_desired_acceleration_mps2.has_value()) << c.file;
    EXPECT_LE(*s.max_desired_acceleration_mps2, 6.0) << c.file;
    EXPECT_LE(s.max_desired_jerk_mps3, 60.0) << c.file;
    EXPECT_LT(s.saturated_fraction, 0.05) << c.file << ": " << s.status_detail;
    EXPECT_EQ(s.collisions, 0) << c.file;
    EXPECT_EQ(s.ground_touches, 0) << c.file;
  }
}

}  // namespace
