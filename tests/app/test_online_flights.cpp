// Section VII-B in closed loop: lidar -> OctoMap -> online APF, the planner blind to the truth.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "geoflight/world/obstacle_world.hpp"

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"
#include "log_table.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

/// The city flight takes seconds: fly it once for the tests that read it.
const sim::RunResult& city_run() {
  static const sim::RunResult r = sim::run(scenario::load_scenario(data("city.yaml")));
  return r;
}
}  // namespace

TEST(OnlineFlights, CityMissionReachesAllFourGoalsInOrder) {
  const sim::RunResult& r = city_run();
  const sim::Summary& s = r.summary;
  EXPECT_EQ(s.status, "success") << s.status_detail;
  EXPECT_EQ(s.goals_reached, 4);
  EXPECT_EQ(s.goals_total, 4);
  EXPECT_EQ(s.collisions, 0);
  ASSERT_TRUE(s.min_clearance_m.has_value());
  EXPECT_GE(*s.min_clearance_m, 0.3);
  ASSERT_TRUE(s.local_minima_escaped.has_value());
  EXPECT_GE(*s.local_minima_escaped, 1);  // the gas station's local minimum, escaped
  // Over once the last goal is held for 5 s, well before the 150 s the file allows.
  ASSERT_TRUE(s.mission_done_s.has_value());
  ASSERT_TRUE(s.time_to_goal_s.has_value());
  EXPECT_NEAR(*s.mission_done_s, *s.time_to_goal_s + 5.0, 0.5);
  EXPECT_NEAR(s.sim_time_s, *s.mission_done_s, 1e-9);
  EXPECT_DOUBLE_EQ(s.duration_s, 150.0);
  // The shaped reference: no v_d steps at the start, the goal switches or the escape's vortex.
  ASSERT_TRUE(s.max_desired_acceleration_mps2.has_value());
  EXPECT_LE(*s.max_desired_acceleration_mps2, 6.0);
  EXPECT_LE(s.max_desired_jerk_mps3, 60.0);
  EXPECT_LT(s.saturated_fraction, 0.05);
  EXPECT_EQ(s.ground_touches, 0);
  ASSERT_TRUE(s.occupied_voxels.has_value());
  EXPECT_GT(*s.occupied_voxels, 1000);
  EXPECT_EQ(static_cast<long long>(r.map_voxels.size()), *s.occupied_voxels);
  for (const auto& v : r.map_voxels) ASSERT_LT(v.z(), -0.15 + 0.05 + 1e-9);  // no ground voxel
}

// Flown for the scenario's whole 150 s: the stalled planner holds a safe position instead of
// sliding up the gas station's wall into it (it collided at 99.87 s before the hold).
TEST(OnlineFlights, WithoutTheEscapeTheCityStallsAsInThePaperAndHolds) {
  const scenario::Scenario sc = scenario::load_scenario(data("city.yaml"), {"mission.escape.enabled=false"});
  const sim::RunResult r = sim::run(sc);
  const sim::Summary& s = r.summary;
  EXPECT_EQ(s.status, "stuck") << s.status_detail;
  EXPECT_EQ(s.goals_reached, 3);  // (0,0), (20,-15), (20,-13); never (30,-13)
  EXPECT_EQ(s.collisions, 0);
  EXPECT_NEAR(s.sim_time_s, sc.duration_s, 1e-9);
  EXPECT_NE(s.status_detail.find("held the reference at"), std::string::npos) << s.status_detail;
  EXPECT_GE(*s.min_clearance_m, 0.3);
  EXPECT_EQ(s.ground_touches, 0);
  // Held: the reference barely moves over the last 20 s.
  const test::LogTable log(r.log);
  const std::size_t px = log.column("pd_x_m"), py = log.column("pd_y_m"), pz = log.column("pd_z_m");
  const std::size_t n = log.rows(), from = n - 2000;
  const Eigen::Vector3d last(log.at(n - 1, px), log.at(n - 1, py), log.at(n - 1, pz));
  for (std::size_t i = from; i < n; ++i)
    ASSERT_LT((Eigen::Vector3d(log.at(i, px), log.at(i, py), log.at(i, pz)) - last).norm(), 0.02) << "row " << i;
}

TEST(OnlineFlights, GazeboOnlineReachesTheGoal) {
  const sim::Summary s = sim::run(scenario::load_scenario(data("gazebo_online.yaml"))).summary;
  EXPECT_EQ(s.status, "success") << s.status_detail;
  EXPECT_EQ(s.collisions, 0);
  EXPECT_GT(*s.min_clearance_m, 0.0);
}

// A 3 m roof on the way from 4 m of altitude down to a goal at 1 m behind it: the planar
// lidar's plane passes over the roof, so without the altimeter the descent runs into it; the
// altimeter maps it from above and the vehicle passes over with the clearance kept.
TEST(OnlineFlights, TheAltimeterSeesTheRoofThePlanarLidarPassesOver) {
  const std::vector<std::string> roof = {"obstacles=[{name: roof, type: box, center_m: [4, 0, -1.5], size_m: [6, 6, 3]}]",
                                         "mission.goals=[[-3, 0, -4], [11, 0, -1]]", "start.position_m=[-3, 0, 0]",
                                         "simulator.duration_s=80"};
  std::vector<std::string> blind = roof;
  blind.push_back("altimeter.enabled=false");
  const sim::Summary without = sim::run(scenario::load_scenario(data("city.yaml"), blind)).summary;
  EXPECT_EQ(without.status, "collision") << without.status_detail;  // the planar lidar's limit, shown
  EXPECT_EQ(without.goals_reached, 1);
  const sim::RunResult r = sim::run(scenario::load_scenario(data("city.yaml"), roof));
  EXPECT_EQ(r.summary.status, "success") << r.summary.status_detail;
  EXPECT_EQ(r.summary.collisions, 0);
  EXPECT_GE(*r.summary.min_clearance_m, 0.3);
  // The map holds the roof's top (z = -3), which only the altimeter looks at.
  int on_roof = 0;
  for (const Eigen::Vector3d& v : r.map_voxels)
    on_roof += std::abs(v.z() + 3.0) < 0.11 && std::abs(v.x() - 4.0) < 2.9 && std::abs(v.y()) < 2.9;
  EXPECT_GT(on_roof, 10);
}

TEST(OnlineFlights, TwentyPercentOfBeamsDroppedStillNoCollision) {
  const sim::Summary s =
      sim::run(scenario::load_scenario(data("city.yaml"), {"faults.lidar={dropout_fraction: 0.2}"})).summary;
  EXPECT_EQ(s.collisions, 0) << s.status_detail;
  EXPECT_NE(s.status, "collision");
}

// Stray returns: at OctoMap's default threshold one return makes a voxel occupied, and the
// stray voxels a take-off leaves above and below the scan plane (which no later beam passes)
// cage the city's vehicle near its first goal (fdb21fa, 1 % stray returns: no goal reached in
// 150 s). A threshold
// that takes two returns in a row keeps them out of the map and the city flies.
TEST(OnlineFlights, ATwoReturnThresholdFliesTheCityThroughStrayReturns) {
  const sim::Summary s = sim::run(scenario::load_scenario(data("city.yaml"),
                                                          {"faults.lidar={dropout_fraction: 0.3, spurious_fraction: 0.03}",
                                                           "map.occupancy_threshold=0.75"}))
                             .summary;
  EXPECT_EQ(s.status, "success") << s.status_detail;
  EXPECT_EQ(s.goals_reached, 4);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_GE(*s.min_clearance_m, 0.3);
}

TEST(OnlineFlights, BlindLidarOrEmptyWorldLeavesTheLoopFiniteAndTruthful) {
  // Every lidar beam dropped and no altimeter: an empty map; the vehicle flies the attractive
  // field alone. (The altimeter is a sensor of its own, which the lidar's faults do not blind.)
  const sim::RunResult r = sim::run(scenario::load_scenario(data("gazebo_online.yaml"),
                                                            {"faults.lidar={dropout_fraction: 1.0}", "altimeter.enabled=false"}),
                                    sim::RunOptions{20.0, {}});
  EXPECT_EQ(*r.summary.occupied_voxels, 0);
  EXPECT_TRUE(r.summary.status == "collision" || r.summary.status == "timeout" || r.summary.status == "success")
      << r.summary.status;
  EXPECT_FALSE(r.summary.status_detail.empty());
  // No obstacles at all: nothing to map, nothing to hit.
  const sim::RunResult e = sim::run(scenario::load_scenario(data("gazebo_online.yaml"), {"obstacles=[]"}));
  EXPECT_EQ(e.summary.status, "success") << e.summary.status_detail;
  EXPECT_EQ(*e.summary.occupied_voxels, 0);
}

TEST(OnlineFlights, MapAfterTheCityFlightAgreesWithTheSurfacesTheLidarSaw) {
  const scenario::Scenario sc = scenario::load_scenario(data("city.yaml"));
  const sim::RunResult& r = city_run();
  world::ObstacleWorld truth;
  for (const auto& o : sc.obstacles) truth.add(o);
  const double res = sc.mission.online.map.resolution_m;
  // Precision: an occupied voxel's centre lies within one voxel of a true surface.
  std::size_t near_surface = 0;
  for (const auto& v : r.map_voxels)
    if (std::abs(truth.min_distance(v, 0.0)) <= res || truth.inside(v)) ++near_surface;
  const double precision = static_cast<double>(near_surface) / r.map_voxels.size();
  // Recall: the voxel of a lidar return off the ground is occupied.
  std::set<std::tuple<long, long, long>> occupied;
  auto key = [&](const Eigen::Vector3d& p) {
    return std::make_tuple(std::lround(std::floor(p.x() / res)), std::lround(std::floor(p.y() / res)),
                           std::lround(std::floor(p.z() / res)));
  };
  for (const auto& v : r.map_voxels) occupied.insert(key(v));
  std::size_t hits = 0, found = 0;
  for (const auto& h : r.lidar_hits) {
    if (h.z() > -sc.mission.online.map.ground_clearance_m - res) continue;  // ground band: never mapped
    ++hits;
    found += occupied.count(key(h));
  }
  const double recall = hits ? static_cast<double>(found) / hits : 0.0;
  std::printf("map after the city flight: %zu voxels, precision %.4f, recall %.4f over %zu returns\n",
              r.map_voxels.size(), precision, recall, hits);
  EXPECT_GE(precision, 0.95);
  EXPECT_GE(recall, 0.95);
  EXPECT_GT(hits, 1000u);
}
