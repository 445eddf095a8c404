// The online APF chain without the runner (section VII-B): true world -> lidar (Table VII,
// level, yaw 0, 40 Hz) -> occupancy map -> OnlineApfSource -> DynamicApf, with the measured
// position equal to the planned one. The planner sees only the map; the true world (FCL)
// only judges the clearance.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace {

namespace gp = geoflight::planning;
namespace gw = geoflight::world;
using geoflight::mapping::OccupancyMap;
using geoflight::mapping::OccupancyMapParams;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;

const std::string kData = GEOFLIGHT_DATA_DIR;
constexpr double kRadius = 0.25;  // the vehicle's collision sphere

std::vector<gw::Obstacle> load_obstacles(const std::string& file) {
  std::ifstream in(kData + "/" + file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = "frame: NED\nmission:\n  type: apf_dynamic\n  goals: [[0, 0, -1]]\n" + ss.str();
  return geoflight::scenario::parse_scenario(text, file).obstacles;
}

gw::TriangleMesh ground_quad(double half_size_m) {
  gw::TriangleMesh m;
  const double s = half_size_m;
  m.vertices = {{-s, -s, 0.0}, {s, -s, 0.0}, {s, s, 0.0}, {-s, s, 0.0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// The true world, its lidar and the map the planner builds.
struct Rig {
  gw::ObstacleWorld world;
  std::unique_ptr<LidarScanner> lidar;
  OccupancyMap map;
  Scan scan;

  explicit Rig(const std::string& obstacles_file, const OccupancyMapParams& mp = {})
      : Rig(load_obstacles(obstacles_file), mp) {}
  Rig(const std::vector<gw::Obstacle>& obstacles, const OccupancyMapParams& mp = {}) : map(mp) {
    for (const gw::Obstacle& o : obstacles) world.add(o);
    std::vector<gw::TriangleMesh> meshes = world.triangle_meshes(1e-3);
    meshes.push_back(ground_quad(200.0));
    lidar = std::make_unique<LidarScanner>(meshes, LidarParams::paper_planar());
  }
  void sense(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
    lidar->scan(p, R, scan);
    map.insert_scan(scan);
  }
};

struct FlightOptions {
  gp::DynamicApfParams apf;
  geoflight::mapping::OnlineApfParams online;
  bool escape = false;
  double t_max_s = 60.0;
  double wobble_rad = 0.0;  // attitude oscillation amplitude (0: level, as the brief asks)
};

struct FlightResult {
  int goals_reached = 0;
  double t_s = 0.0;
  double min_true_clearance_m = std::numeric_limits<double>::infinity();
  double min_map_clearance_m = std::numeric_limits<double>::infinity();
  double max_rep = 0.0;
  double max_rep_jump = 0.0;  // largest |F_rep(k) - F_rep(k-1)| the planner saw
  int escaped = 0;
  std::size_t max_voxels_in_range = 0;
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
};

FlightResult fly(Rig& rig, const Eigen::Vector3d& start, const std::vector<Eigen::Vector3d>& goals,
                 const FlightOptions& o) {
  geoflight::mapping::OnlineApfSource online(rig.map, o.online);
  gp::LocalMinimumEscape<geoflight::mapping::OnlineApfSource> escape(online, o.apf.apf);
  gp::DynamicApf apf(o.apf);
  apf.reset(start, goals.front());
  FlightResult r;
  const double dt = 0.01, scan_period = 1.0 / 40.0;
  double next_scan = 0.0;
  Eigen::Vector3d q = start, rep_prev = Eigen::Vector3d::Zero();
  std::size_t goal = 0;
  for (int k = 0; k * dt < o.t_max_s; ++k) {
    const double t = k * dt;
    if (t >= next_scan - 1e-9) {
      const Eigen::Matrix3d R = geoflight::math::rotation_from_euler(o.wobble_rad * std::sin(7.0 * t),
                                                                     o.wobble_rad * std::cos(5.0 * t), 0.0);
      rig.sense(q, R);
      next_scan += scan_period;
    }
    const geoflight::mapping::OnlineRepulsion& rep = online.update(q, dt);
    r.max_voxels_in_range = std::max(r.max_voxels_in_range, rep.voxels_in_range);
    r.min_map_clearance_m = std::min(r.min_map_clearance_m, rep.min_eta_m);
    const gp::DesiredState& d = o.escape ? (escape.update(q, apf.goal(), dt), apf.step(q, dt, escape))
                                         : apf.step(q, dt, online);
    if (k > 0) r.max_rep_jump = std::max(r.max_rep_jump, (rep.filtered - rep_prev).norm());
    rep_prev = rep.filtered;
    r.max_rep = std::max(r.max_rep, rep.filtered.norm());
    q = d.p_d;  // measured = planned
    r.min_true_clearance_m = std::min(r.min_true_clearance_m, rig.world.min_distance(q, kRadius));
    r.t_s = d.t_s;
    if (d.status == gp::ApfStatus::reached) {
      ++r.goals_reached;
      if (++goal == goals.size()) break;
      apf.set_goal(goals[goal]);
    }
  }
  r.escaped = escape.local_minima_escaped();
  r.end = q;
  return r;
}

// Section VII-B, Gazebo: k_a 0.5, k_r 0.07, eta_0 2.5 (gamma 3 as the authors flew).
FlightOptions gazebo_options() {
  FlightOptions o;
  o.apf.apf.attractive.k_a = 0.5;
  o.apf.apf.repulsive = {0.07, 2.5, 3};
  o.apf.goal_tolerance_m = 0.1;
  o.apf.max_speed_mps = 1.5;
  o.online.repulsive = o.apf.apf.repulsive;
  o.online.vehicle_radius_m = kRadius;
  o.t_max_s = 60.0;
  return o;
}

// Section VII-B, test_city: k_a 0.5, k_r 0.05, eta_0 5.5.
FlightOptions city_options() {
  FlightOptions o = gazebo_options();
  o.apf.apf.repulsive = {0.05, 5.5, 3};
  o.online.repulsive = o.apf.apf.repulsive;
  o.t_max_s = 150.0;
  return o;
}

const std::vector<Eigen::Vector3d> kCityGoals = {{20, -15, -1}, {20, -13, -1}, {30, -13, -1}};

}  // namespace

TEST(OnlineApf, GazeboToTheHighGoalWithoutTouching) {
  Rig rig("worlds/gazebo_obstacles.yaml");
  const FlightResult r = fly(rig, {0, 0, -1}, {{10, 10, -10}}, gazebo_options());
  EXPECT_EQ(r.goals_reached, 1) << "ended at " << r.end.transpose() << " t " << r.t_s;
  EXPECT_GT(r.min_true_clearance_m, 0.0);
  EXPECT_GT(rig.map.occupied_voxels(), 0u);
  std::printf("gazebo high: t %.1f s, min true clearance %.3f m, max |F_rep| %.3f, max jump %.4f, voxels in range %zu\n",
              r.t_s, r.min_true_clearance_m, r.max_rep, r.max_rep_jump, r.max_voxels_in_range);
}

TEST(OnlineApf, GazeboLowGoalGoesRoundAllThree) {
  Rig rig("worlds/gazebo_obstacles.yaml");
  const FlightResult r = fly(rig, {0, 0, -1}, {{10, 10, -1}}, gazebo_options());
  EXPECT_EQ(r.goals_reached, 1) << "ended at " << r.end.transpose() << " t " << r.t_s;
  EXPECT_GT(r.min_true_clearance_m, 0.0);
  std::printf("gazebo low: t %.1f s, min true clearance %.3f m, max |F_rep| %.3f\n", r.t_s, r.min_true_clearance_m,
              r.max_rep);
}

TEST(OnlineApf, CityPureApfStallsInFrontOfTheGasStation) {
  Rig rig("worlds/city_obstacles.yaml");
  FlightOptions o = city_options();
  o.t_max_s = 90.0;
  const FlightResult r = fly(rig, {0, 0, -1}, kCityGoals, o);
  EXPECT_EQ(r.goals_reached, 2);  // as in the paper: never the last goal
  EXPECT_LT(r.end.x(), 23.0);     // held west of the shop
  EXPECT_GT(r.min_true_clearance_m, 0.0);
  std::printf("city pure: %d goals, end %s, min true clearance %.3f m\n", r.goals_reached,
              [&] { std::ostringstream s; s << r.end.transpose(); return s.str(); }().c_str(), r.min_true_clearance_m);
}

TEST(OnlineApf, CityWithTheEscapeReachesEveryGoal) {
  Rig rig("worlds/city_obstacles.yaml");
  FlightOptions o = city_options();
  o.escape = true;
  // The paper's whole mission: take off from the ground to 1 m, then the three goals.
  std::vector<Eigen::Vector3d> goals = {{0, 0, -1}};
  goals.insert(goals.end(), kCityGoals.begin(), kCityGoals.end());
  const FlightResult r = fly(rig, {0, 0, 0}, goals, o);
  EXPECT_EQ(r.goals_reached, 4) << "ended at " << r.end.transpose() << " t " << r.t_s;
  EXPECT_GE(r.escaped, 1);
  EXPECT_GT(r.min_true_clearance_m, 0.0);
  std::printf("city escape: t %.1f s, %d escaped, min true clearance %.3f m, max |F_rep| %.3f, voxels in range %zu\n",
              r.t_s, r.escaped, r.min_true_clearance_m, r.max_rep, r.max_voxels_in_range);
}

// The paper's spikes (section VII-B, fig. 36): climbing over obs_1 toward the high goal with
// the attitude oscillating (0.1 rad), so that the tilted lidar maps the top and sides of the
// cylinders in bursts. Measured per planner step: without the low-pass, newly mapped close voxels
// make F_rep jump; the 50 ms low-pass takes the jumps out at no cost in clearance or time. (In
// this architecture points do not flicker from scan to scan as the authors' did: the map keeps
// them; the sideways kick from a top seen below is covered in test_online_apf_source.cpp.)
TEST(OnlineApf, LowPassTakesTheSpikesOutOfTheClimb) {
  FlightResult r[2];
  for (int filtered = 0; filtered < 2; ++filtered) {
    Rig rig("worlds/gazebo_obstacles.yaml");
    FlightOptions o = gazebo_options();
    o.wobble_rad = 0.1;
    o.online.smoothing_time_constant_s = filtered ? 0.05 : 0.0;
    r[filtered] = fly(rig, {0, 0, -1}, {{10, 10, -10}}, o);
    EXPECT_EQ(r[filtered].goals_reached, 1);
    EXPECT_GT(r[filtered].min_true_clearance_m, 0.25);
  }
  std::printf("climb with wobble: max |dF_rep| per step %.4f unfiltered, %.4f with tau 0.05 s; t %.1f vs %.1f s\n",
              r[0].max_rep_jump, r[1].max_rep_jump, r[0].t_s, r[1].t_s);
  EXPECT_GT(r[0].max_rep_jump, 0.05);
  EXPECT_LT(r[1].max_rep_jump, 0.25 * r[0].max_rep_jump);
  EXPECT_LT(std::abs(r[1].t_s - r[0].t_s), 2.0);
}
