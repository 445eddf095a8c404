// The worlds of the online APF runs: the city meshes load closed and finite with the
// footprints their headers state, and the obstacle lists (data/worlds/*.yaml, in the
// scenario loader's format) make flyable missions: nothing on a goal, the gas station
// across the last leg with a way round it.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/world/mesh_io.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace {

namespace gw = geoflight::world;

const std::string kData = GEOFLIGHT_DATA_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// An obstacle list is read through the scenario loader itself, wrapped in the smallest
// scenario it accepts, so that the files stay in the loader's exact format.
std::vector<gw::Obstacle> load_obstacles(const std::string& file) {
  const std::string text = "frame: NED\nmission:\n  type: apf_dynamic\n  goals: [[0, 0, -1]]\n" + read_text(kData + "/" + file);
  return geoflight::scenario::parse_scenario(text, file).obstacles;
}

struct Bounds {
  Eigen::Vector3d lo, hi;
};
Bounds bounds(const gw::TriangleMesh& m) {
  Bounds b{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (const Eigen::Vector3d& v : m.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

void expect_bounds(const Bounds& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::string& what) {
  // OBJ coordinates are read as floats.
  EXPECT_LT((b.lo - lo).cwiseAbs().maxCoeff(), 1e-6) << what << " lo " << b.lo.transpose();
  EXPECT_LT((b.hi - hi).cwiseAbs().maxCoeff(), 1e-6) << what << " hi " << b.hi.transpose();
}

gw::MeshShape load(const std::string& file, const Eigen::Vector3d& at = Eigen::Vector3d::Zero(), double yaw_deg = 0.0) {
  gw::MeshFileSpec spec;
  spec.path = "meshes/" + file;
  spec.pose.translation_m = at;
  spec.pose.R = gw::rotation_from_yaw_pitch_roll(yaw_deg * M_PI / 180.0, 0.0, 0.0);
  return gw::load_mesh(spec);
}

const std::vector<Eigen::Vector3d> kCityGoals = {{0, 0, -1}, {20, -15, -1}, {20, -13, -1}, {30, -13, -1}};

}  // namespace

TEST(OnlineApfWorlds, CityMeshesAreClosedFiniteAndStandOnTheGround) {
  struct Expect {
    const char* file;
    Eigen::Vector3d lo, hi;
  };
  const std::vector<Expect> meshes = {
      {"city_house.obj", {-3, -2.5, -4.6}, {3, 2.5, 0}},
      {"city_fast_food.obj", {-2.5, -3.5, -4}, {2.5, 3.5, 0}},
      {"city_dumpster.obj", {-0.9, -0.6, -1.4}, {0.9, 0.6, 0}},
      {"city_gas_station.obj", {-3, -4, -5.1}, {10, 4, 0}},
  };
  for (const Expect& e : meshes) {
    const gw::MeshShape m = load(e.file);
    EXPECT_TRUE(m.closed) << e.file;
    EXPECT_TRUE(gw::is_closed(m.mesh)) << e.file;
    for (const Eigen::Vector3d& v : m.mesh.vertices) ASSERT_TRUE(v.allFinite()) << e.file;
    expect_bounds(bounds(m.mesh), e.lo, e.hi, e.file);
    // Counter-clockwise from outside: the signed volume is positive.
    double volume = 0.0;
    for (const Eigen::Vector3i& t : m.mesh.triangles)
      volume += m.mesh.vertices[t[0]].dot(m.mesh.vertices[t[1]].cross(m.mesh.vertices[t[2]])) / 6.0;
    EXPECT_GT(volume, 0.5) << e.file;
  }
}

TEST(OnlineApfWorlds, HouseVolumeAndRoof) {
  const gw::MeshShape m = load("city_house.obj");
  double volume = 0.0;
  for (const Eigen::Vector3i& t : m.mesh.triangles)
    volume += m.mesh.vertices[t[0]].dot(m.mesh.vertices[t[1]].cross(m.mesh.vertices[t[2]])) / 6.0;
  EXPECT_NEAR(volume, 6.0 * 5.0 * 3.0 + 0.5 * 5.0 * 1.6 * 6.0, 1e-4);  // walls + gable prism
}

TEST(OnlineApfWorlds, GasStationPosedAcrossTheLastLeg) {
  const gw::MeshShape m = load("city_gas_station.obj", {25, -13, 0}, -90.0);
  ASSERT_TRUE(m.closed);
  expect_bounds(bounds(m.mesh), {21, -23, -5.1}, {29, -10, 0}, "posed gas station");
}

TEST(OnlineApfWorlds, GazeboObstaclesAreTableVI) {
  const std::vector<gw::Obstacle> obs = load_obstacles("worlds/gazebo_obstacles.yaml");
  ASSERT_EQ(obs.size(), 3u);
  const double expect[3][4] = {{3, 3, 0.7, 3}, {5, 5.5, 0.5, 7}, {8, 8, 0.2, 10}};
  for (int i = 0; i < 3; ++i) {
    const auto* c = std::get_if<gw::CylinderSpec>(&obs[i].shape);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->x_m, expect[i][0]);
    EXPECT_EQ(c->y_m, expect[i][1]);
    EXPECT_EQ(c->radius_m, expect[i][2]);
    EXPECT_EQ(c->height_m, expect[i][3]);
    EXPECT_EQ(c->base_z_m, 0.0);
  }
}

TEST(OnlineApfWorlds, CityIsFlyable) {
  const std::vector<gw::Obstacle> obs = load_obstacles("worlds/city_obstacles.yaml");
  EXPECT_EQ(obs.size(), 14u);
  gw::ObstacleWorld world;
  for (const gw::Obstacle& o : obs) world.add(o);
  for (std::size_t i = 0; i < world.size(); ++i) {
    if (const auto* m = std::get_if<gw::MeshShape>(&world.obstacle(i).shape)) {
      EXPECT_TRUE(m->closed) << world.obstacle(i).name;
    }
  }
  for (const Eigen::Vector3d& g : kCityGoals) {
    EXPECT_FALSE(world.inside(g));
    EXPECT_GT(world.min_distance(g, 0.25), 2.5) << "goal " << g.transpose();
  }
  // The shop blocks the last leg, centred on it (the pure APF's local minimum) ...
  EXPECT_TRUE(world.inside(Eigen::Vector3d(25, -13, -1)));
  for (double x = 23.1; x < 27.0; x += 0.5) EXPECT_TRUE(world.inside(Eigen::Vector3d(x, -13, -1))) << x;
  // ... and there is a way round it at 1 m of altitude, to the north and to the south.
  for (double x = 20.0; x <= 30.0; x += 0.5) {
    EXPECT_GT(world.min_distance(Eigen::Vector3d(x, -7.5, -1), 0.25), 2.0) << "north " << x;
    EXPECT_GT(world.min_distance(Eigen::Vector3d(x, -17.4, -1), 0.25), 0.9) << "south " << x;
  }
  // The first leg, straight from the start to (20, -15), is clear.
  for (double s = 0.0; s <= 1.0; s += 0.02) {
    const Eigen::Vector3d q = kCityGoals[0] + s * (kCityGoals[1] - kCityGoals[0]);
    EXPECT_GT(world.min_distance(q, 0.25), 1.0) << q.transpose();
  }
  // The named pieces are where REFERENCE.md section 3 puts them.
  EXPECT_TRUE(world.inside(Eigen::Vector3d(13, 16, -1)));
  // house_2 is turned by 90 deg: its ridge runs along y, the roof slopes down toward +-x.
  EXPECT_TRUE(world.inside(Eigen::Vector3d(0, 13.0, -4.3)));   // under the ridge, 2 m from the gable
  EXPECT_TRUE(world.inside(Eigen::Vector3d(0.5, 15, -4.0)));   // roof at 4.28 m there
  EXPECT_FALSE(world.inside(Eigen::Vector3d(1.5, 15, -4.0)));  // roof at 3.64 m there
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-8, 14, -1)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-5, -13, -1)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-8.6, -11.9, -0.5)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-16, -19.5, -1)));   // wall_1 runs along y
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-12.15, -16.5, -1)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(-4, -2.5, -0.4)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(22, -19, -2)));  // a canopy pillar
  EXPECT_TRUE(world.inside(Eigen::Vector3d(25, -20, -4.8)));  // the canopy
  EXPECT_FALSE(world.inside(Eigen::Vector3d(25, -20, -2)));   // under it
}
