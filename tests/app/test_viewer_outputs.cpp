// What the viewer reads besides the log: the map's history, the timed lidar sample and
// scene.json (docs/log_format.md).

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/world/obstacle.hpp"

using namespace geoflight;

namespace {
std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

using Key = std::tuple<long, long, long>;
Key key(const Eigen::Vector3d& c, double res) {
  return {std::lround(std::floor(c.x() / res)), std::lround(std::floor(c.y() / res)), std::lround(std::floor(c.z() / res))};
}

const sim::RunResult& online_run() {
  static const sim::RunResult r = [] {
    sim::RunOptions o;
    o.duration_s = 6.0;
    return sim::run(scenario::load_scenario(data("gazebo_online.yaml")), o);
  }();
  return r;
}
}  // namespace

// Replaying every change of the occupied set gives the map the flight ended with, voxel for
// voxel; a voxel is only freed while occupied, and the changes come in time order.
TEST(ViewerOutputs, MapHistoryReplaysToTheFinalMap) {
  const sim::RunResult& r = online_run();
  const double res = 0.1;
  ASSERT_FALSE(r.map_history.empty());
  std::set<Key> occupied;
  double last_t = 0.0;
  std::size_t freed = 0, at_half_time = 0;
  for (const sim::MapChange& c : r.map_history) {
    ASSERT_GE(c.t_s, last_t);
    ASSERT_LE(c.t_s, r.summary.sim_time_s);
    last_t = c.t_s;
    const Key k = key(c.center_m, res);
    if (c.occupied) {
      ASSERT_TRUE(occupied.insert(k).second) << "occupied twice without being freed";
    } else {
      ASSERT_EQ(occupied.erase(k), 1u) << "freed while not occupied";
      ++freed;
    }
    if (c.t_s <= 0.5 * r.summary.sim_time_s) at_half_time = occupied.size();
  }
  std::set<Key> final_map;
  for (const Eigen::Vector3d& v : r.map_voxels) final_map.insert(key(v, res));
  EXPECT_EQ(occupied, final_map);
  EXPECT_LT(at_half_time, final_map.size());  // the map grew over the flight
  std::printf("%zu changes (%zu frees) for %zu voxels\n", r.map_history.size(), freed, final_map.size());
}

// One time per sampled return: one scan a second (the 1st, 41st, ... of the 40 Hz lidar).
TEST(ViewerOutputs, LidarSampleCarriesTheTimesOfItsScans) {
  const sim::RunResult& r = online_run();
  ASSERT_EQ(r.lidar_hit_times_s.size(), r.lidar_hits.size());
  ASSERT_FALSE(r.lidar_hits.empty());
  std::set<double> scans(r.lidar_hit_times_s.begin(), r.lidar_hit_times_s.end());
  for (double t : scans) EXPECT_NEAR(t, std::round(t), 1e-9);  // scan 40 k + 1 is at k s
  EXPECT_GE(scans.size(), 4u);
}

// scene.json holds the obstacles as flown: the loader's own shapes, as triangles in NED.
TEST(ViewerOutputs, SceneJsonDescribesTheWorldAsFlown) {
  const scenario::Scenario sc = scenario::load_scenario(data("city.yaml"));
  const nlohmann::json j = nlohmann::json::parse(sim::scene_json(sc));
  EXPECT_EQ(j["frame"], "NED");
  EXPECT_EQ(j["mission"], "apf_online");
  EXPECT_DOUBLE_EQ(j["map_resolution_m"].get<double>(), sc.mission.online.map.resolution_m);
  ASSERT_EQ(j["goals_m"].size(), sc.mission.goals.size());
  for (std::size_t i = 0; i < sc.mission.goals.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(j["goals_m"][i][a].get<double>(), sc.mission.goals[i][a], 1e-4);
  ASSERT_EQ(j["rotors"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& p = j["rotors"][i]["position_m"];
    EXPECT_NEAR(std::hypot(p[0].get<double>(), p[1].get<double>()), sc.plant.rotors[i].arm_length_m, 1e-4);
  }
  ASSERT_EQ(j["obstacles"].size(), sc.obstacles.size());
  for (std::size_t i = 0; i < sc.obstacles.size(); ++i) {
    const world::Obstacle& o = sc.obstacles[i];
    const auto& jo = j["obstacles"][i];
    EXPECT_EQ(jo["name"], o.name);
    const std::vector<double> v = jo["vertices_m"].get<std::vector<double>>();
    const std::vector<int> t = jo["triangles"].get<std::vector<int>>();
    ASSERT_EQ(v.size() % 3, 0u);
    ASSERT_EQ(t.size() % 3, 0u);
    ASSERT_FALSE(t.empty());
    for (int idx : t) ASSERT_LT(static_cast<std::size_t>(idx), v.size() / 3);
    if (const auto* m = std::get_if<world::MeshShape>(&o.shape)) {
      EXPECT_EQ(jo["kind"], "mesh");
      ASSERT_EQ(v.size(), 3 * m->mesh.vertices.size());
      for (std::size_t k = 0; k < m->mesh.vertices.size(); ++k)
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(v[3 * k + a], m->mesh.vertices[k][a], 5e-5 + 1e-12);
    } else if (const auto* b = std::get_if<world::BoxSpec>(&o.shape)) {
      EXPECT_EQ(jo["kind"], "box");
      for (std::size_t k = 0; k < v.size(); k += 3) {  // every vertex on the box's corners
        const Eigen::Vector3d local = b->R.transpose() * (Eigen::Vector3d(v[k], v[k + 1], v[k + 2]) - b->center_m);
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::fabs(local[a]), 0.5 * b->size_m[a], 1e-4);
      }
    }
  }
}

// Waypoint missions: the goals are the waypoints after the first, and there is no map.
TEST(ViewerOutputs, SceneJsonOfAWaypointMission) {
  const scenario::Scenario sc = scenario::load_scenario(data("free_flight.yaml"));
  const nlohmann::json j = nlohmann::json::parse(sim::scene_json(sc));
  EXPECT_EQ(j["mission"], "waypoints");
  EXPECT_TRUE(j["map_resolution_m"].is_null());
  EXPECT_TRUE(j["obstacles"].empty());
  ASSERT_EQ(j["goals_m"].size(), sc.mission.waypoints.size() - 1);
  EXPECT_NEAR(j["goals_m"].back()[2].get<double>(), sc.mission.waypoints.back().position_m.z(), 1e-4);
}
