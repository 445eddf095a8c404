// The flight monitor skips the true-world distance query while the clearance cannot have fallen
// to its least value so far (it is 1-Lipschitz in the position). Skipping must change nothing:
// logged every step, each row's clearance is the distance the world gives at that row's
// position, the summary's minimum is the least of them, and a collision ends the flight at
// the first step whose clearance is <= 0. (The shipped scenarios' logs are also byte-identical
// to those of a query every step.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/world/obstacle_world.hpp"
#include "log_table.hpp"

using namespace geoflight;

namespace {

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

world::ObstacleWorld true_world(const scenario::Scenario& sc) {
  world::ObstacleWorld w;
  for (const world::Obstacle& o : sc.obstacles) w.add(o);
  return w;
}

std::vector<double> clearances_at_logged_positions(const scenario::Scenario& sc, const test::LogTable& log) {
  const world::ObstacleWorld w = true_world(sc);
  std::vector<double> out;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const Eigen::Vector3d p(log.at(i, "p_x_m"), log.at(i, "p_y_m"), log.at(i, "p_z_m"));
    out.push_back(w.min_distance(p, sc.vehicle_radius_m));
  }
  return out;
}

// free_flight's straight line to [10, 10, -10] with a pole at [5, 5 + offset_m] beside it.
scenario::Scenario free_flight_with_pole(double offset_m) {
  scenario::Scenario sc = scenario::load_scenario(data("free_flight.yaml"), {"log.rate_hz=1000"});
  world::CylinderSpec pole;
  pole.x_m = 5.0;
  pole.y_m = 5.0 + offset_m;
  pole.radius_m = 0.3;
  pole.height_m = 20.0;
  world::ObstacleWorld one;
  one.add(pole);
  sc.obstacles = {one.obstacle(0)};
  return sc;
}

// A waypoint mission logs no clearance, so only the monitor's own checks see the pole.
TEST(ClearanceMonitor, TheLeastClearanceIsTheLeastOverEveryStep) {
  const scenario::Scenario sc = free_flight_with_pole(0.9);
  const sim::RunResult r = sim::run(sc);
  EXPECT_EQ(r.summary.status, "success");
  const test::LogTable log(r.log);
  ASSERT_EQ(log.rows(), static_cast<std::size_t>(r.summary.steps));  // a row every step
  const std::vector<double> truth = clearances_at_logged_positions(sc, log);
  const double least = *std::min_element(truth.begin(), truth.end());
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  // The log prints ten digits: positions, and so clearances, agree to ~1e-9 m.
  EXPECT_NEAR(*r.summary.min_clearance_m, least, 1e-8);
  EXPECT_LT(least, 0.5);  // it passes close: the skip had to stop and measure there
}

TEST(ClearanceMonitor, ACollisionEndsTheFlightAtItsFirstStep) {
  const scenario::Scenario sc = free_flight_with_pole(0.0);  // right in the way
  const sim::RunResult r = sim::run(sc);
  EXPECT_EQ(r.summary.status, "collision");
  const test::LogTable log(r.log);
  const std::vector<double> truth = clearances_at_logged_positions(sc, log);
  ASSERT_EQ(log.rows() + 1, static_cast<std::size_t>(r.summary.steps));  // the colliding step is not logged
  for (std::size_t i = 0; i < truth.size(); ++i) ASSERT_GT(truth[i], 0.0) << "row " << i << " collided unnoticed";
  ASSERT_TRUE(r.summary.min_clearance_m.has_value());
  EXPECT_LE(*r.summary.min_clearance_m, 0.0);
  EXPECT_LT(truth.back(), 0.01);  // the step before was about to touch
}

// Where the log carries the clearance, each row's is measured at that row's position.
TEST(ClearanceMonitor, LoggedClearancesAreTheWorldsAtTheLoggedPositions) {
  const scenario::Scenario sc = scenario::load_scenario(data("dynamic_apf.yaml"));
  const sim::RunResult r = sim::run(sc);
  const test::LogTable log(r.log);
  ASSERT_GT(log.rows(), 1000u);
  const std::vector<double> truth = clearances_at_logged_positions(sc, log);
  for (std::size_t i = 0; i < log.rows(); ++i) ASSERT_NEAR(log.at(i, "clearance_m"), truth[i], 1e-8) << "row " << i;
}

}  // namespace
