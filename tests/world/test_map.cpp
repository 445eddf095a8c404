// The online occupancy map: what it holds after scanning a known world, and its queries
// against brute force over its own voxels.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "test_lidar_scene.hpp"

namespace {

using geoflight::mapping::OccupancyMap;
using geoflight::mapping::OccupancyMapParams;
using geoflight::mapping::VoxelState;
using geoflight::math::kPi;
using geoflight::math::rotation_from_euler;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;
using geoflight::testing::lidar_scene::Scene;

// Table VI's cylinders, two boxes off the voxel grid, and the ground.
Scene known_scene() {
  Scene s;
  s.cylinders = {{3.0, 3.0, 0.7, 3.0}, {5.0, 5.5, 0.5, 7.0}, {8.0, 8.0, 0.2, 10.0}};
  s.boxes = {{{-4.03, -3.17, -4.0}, {-2.04, 1.06, 0.0}}, {{6.12, -5.07, -2.5}, {9.05, -3.98, 0.0}}};
  s.ground = true;
  return s;
}

// A flight past the obstacles, 2.5 m off the diagonal, with the attitude wobbling as in
// the paper's runs (so the planar lidar also sees the ground and the cylinder tops).
struct Pose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};
std::vector<Pose> flight(int n) {
  std::vector<Pose> out;
  for (int k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / (n - 1);
    const double x = -2.0 + 12.0 * s;
    const Eigen::Vector3d p(x, x - 2.5, -(1.5 + 2.0 * s));
    out.push_back({p, rotation_from_euler(0.12 * std::sin(1.3 * k), 0.1 * std::cos(0.9 * k), 0.4 * k)});
  }
  return out;
}

struct Scanned {
  OccupancyMap map;
  std::vector<Eigen::Vector3d> true_points;  // noise-free hit points of inserted beams
  int ground_hits = 0;
};

Scanned scan_scene(const Scene& scene, const LidarParams& lidar_params, const OccupancyMapParams& map_params,
                   const std::vector<Pose>& poses) {
  LidarScanner lidar(scene.meshes(), lidar_params);
  Scanned out{OccupancyMap(map_params), {}, 0};
  Scan scan;
  for (const Pose& pose : poses) {
    lidar.scan(pose.p, pose.R, scan);
    out.map.insert_scan(scan);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!scan.is_return[i]) continue;
      const auto t = scene.cast(scan.origin_world_m, scan.direction_world[i]);
      if (!t) continue;
      const Eigen::Vector3d q = scan.origin_world_m + *t * scan.direction_world[i];
      if (scan.point_world_m[i].z() > -map_params.ground_clearance_m) ++out.ground_hits;
      // Away from the ground cut-off, so that noise does not decide whether it was inserted.
      if (q.z() < -map_params.ground_clearance_m - 0.05) out.true_points.push_back(q);
    }
  }
  return out;
}

TEST(OccupancyMap, SeesTheKnownSceneWithHighPrecisionAndRecall) {
  const Scene scene = known_scene();
  for (const LidarParams& lp : {LidarParams::paper_planar(), LidarParams::multi_layer(16, 15.0 * kPi / 180.0, 360)}) {
    const OccupancyMapParams mp;
    const Scanned s = scan_scene(scene, lp, mp, flight(40));
    std::vector<Eigen::Vector3d> centers;
    s.map.occupied_voxel_centers(centers);
    ASSERT_GT(centers.size(), 500u);
    EXPECT_EQ(centers.size(), s.map.occupied_voxels());
    // Precision: an occupied voxel is within one voxel of a true (non-ground) surface.
    std::size_t near_surface = 0;
    for (const auto& c : centers) near_surface += scene.surface_distance(c, false) <= mp.resolution_m;
    const double precision = static_cast<double>(near_surface) / centers.size();
    // Recall: the voxel of every true hit point is occupied.
    std::size_t seen = 0;
    for (const auto& q : s.true_points) seen += s.map.is_occupied(q);
    const double recall = static_cast<double>(seen) / s.true_points.size();
    EXPECT_GE(precision, 0.95) << centers.size() << " voxels";
    EXPECT_GE(recall, 0.95) << s.true_points.size() << " points";
    EXPECT_GT(s.ground_hits, 100);  // the ground was in view, and...
    for (const auto& c : centers) EXPECT_LT(c.z(), -mp.ground_clearance_m + mp.resolution_m) << c.transpose();
  }
}

TEST(OccupancyMap, TheGroundNeverBecomesOccupied) {
  Scene ground_only;
  ground_only.ground = true;
  OccupancyMapParams mp;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tilt(-0.6, 0.6), alt(0.3, 5.0), yaw(-kPi, kPi);
  for (const LidarParams& lp : {LidarParams::paper_planar(), LidarParams::multi_layer(16, 15.0 * kPi / 180.0, 180)}) {
    LidarScanner lidar(ground_only.meshes(), lp);
    OccupancyMap map(mp);
    Scan scan;
    std::size_t returns = 0;
    for (int k = 0; k < 30; ++k) {
      lidar.scan(Eigen::Vector3d(0.3 * k, -0.2 * k, -alt(rng)), rotation_from_euler(tilt(rng), tilt(rng), yaw(rng)), scan);
      returns += scan.return_count;
      map.insert_scan(scan);
    }
    EXPECT_GT(returns, 1000u);
    EXPECT_EQ(map.occupied_voxels(), 0u);
    std::vector<Eigen::Vector3d> c;
    EXPECT_EQ(map.occupied_within(Eigen::Vector3d(3, -2, -1), 30.0, c), 0u);
  }
  // With the filter off the same flight does map the ground: the filter is what keeps it out.
  mp.reject_ground = false;
  LidarScanner lidar(ground_only.meshes(), LidarParams::paper_planar());
  OccupancyMap map(mp);
  Scan scan;
  lidar.scan(Eigen::Vector3d(0, 0, -1), rotation_from_euler(0.3, 0, 0), scan);
  map.insert_scan(scan);
  EXPECT_GT(map.occupied_voxels(), 10u);
}

// A roof 0.6 m below the vehicle: the planar lidar's plane passes over it and maps nothing;
// the downward altimeter (LidarParams::downward_cone) maps its top, without moving the lidar's
// clearing schedule, and never maps the ground.
TEST(OccupancyMap, TheAltimeterMapsARoofBelowThePlanarScanPlaneAndNeverTheGround) {
  Scene roof;
  roof.boxes = {{{-3.0, -3.0, -3.0}, {3.0, 3.0, 0.0}}};  // 6 x 6 m, 3 m tall
  roof.ground = true;
  const Eigen::Vector3d over_roof(0.5, -0.4, -3.6), over_ground(8.0, 0.0, -1.5);
  const LidarParams alt = LidarParams::downward_cone(15.0 * kPi / 180.0, 2, 8, 3.0);
  LidarScanner planar(roof.meshes(), LidarParams::paper_planar()), down(roof.meshes(), alt);
  OccupancyMap map{OccupancyMapParams{}};
  Scan scan;
  planar.scan(over_roof, Eigen::Matrix3d::Identity(), scan);
  map.insert_scan(scan);
  EXPECT_EQ(map.occupied_voxels(), 0u);
  EXPECT_EQ(map.scans_inserted(), 1u);
  const std::size_t r0 = map.revision();

  down.scan(over_roof, Eigen::Matrix3d::Identity(), scan);
  ASSERT_EQ(scan.size(), 16u);
  EXPECT_EQ(scan.return_count, 16u);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    // Every beam within the 15 deg cone about straight down, hitting the roof at z = -3.
    EXPECT_GE(scan.direction_world[i].z(), std::cos(15.0 * kPi / 180.0) - 1e-12) << i;
    EXPECT_NEAR(scan.point_world_m[i].z(), -3.0, 0.05) << i;
  }
  map.insert_returns(scan);
  EXPECT_EQ(map.scans_inserted(), 1u);  // the lidar's clearing schedule is its own
  EXPECT_GT(map.revision(), r0);        // but caches of the map's contents see the change
  EXPECT_GT(map.occupied_voxels(), 0u);
  std::vector<Eigen::Vector3d> c;
  map.occupied_voxel_centers(c);
  for (const Eigen::Vector3d& v : c) {
    EXPECT_NEAR(v.z(), -3.0, 0.11);
    EXPECT_LE(std::hypot(v.x() - over_roof.x(), v.y() - over_roof.y()), 0.6 * std::tan(15.0 * kPi / 180.0) + 0.2);
  }
  // The free space between the sensor and the roof is known free: the beams cleared it.
  EXPECT_EQ(map.state(Eigen::Vector3d(over_roof.x(), over_roof.y(), -3.45)), VoxelState::kFree);

  const std::size_t before = map.occupied_voxels();
  down.scan(over_ground, Eigen::Matrix3d::Identity(), scan);
  EXPECT_EQ(scan.return_count, 16u);
  map.insert_returns(scan);
  EXPECT_EQ(map.occupied_voxels(), before);  // ground hits are rejected as the lidar's are
  EXPECT_THROW(LidarParams::downward_cone(0.0, 2, 8, 3.0), std::invalid_argument);
  EXPECT_THROW(LidarParams::downward_cone(0.2, 0, 8, 3.0), std::invalid_argument);
}

TEST(OccupancyMap, EmptyMapAndNoReturnScansGiveEmptyFiniteQueries) {
  OccupancyMap map;
  auto check_empty = [](const OccupancyMap& m) {
    std::vector<Eigen::Vector3d> c(3, Eigen::Vector3d::Ones());
    EXPECT_EQ(m.occupied_voxels(), 0u);
    EXPECT_EQ(m.occupied_within(Eigen::Vector3d(1, 2, -3), 5.0, c), 0u);
    EXPECT_TRUE(c.empty());
    const auto n = m.nearest_occupied(Eigen::Vector3d(1, 2, -3), 5.0);
    EXPECT_FALSE(n.found);
    EXPECT_TRUE(std::isfinite(n.distance_m));
    const auto f = m.fcl_clearance(Eigen::Vector3d(1, 2, -3), 0.3);
    EXPECT_FALSE(f.found);
    EXPECT_FALSE(f.collision);
    EXPECT_TRUE(std::isfinite(f.distance_m));
  };
  check_empty(map);
  // A scan in empty space: every beam is a no-return.
  LidarScanner lidar({}, LidarParams::multi_layer(4, 0.2));
  Scan scan;
  lidar.scan(Eigen::Vector3d(0, 0, -2), Eigen::Matrix3d::Identity(), scan);
  ASSERT_EQ(scan.return_count, 0u);
  map.insert_scan(scan);
  check_empty(map);
  // ...but it did clear the space around the sensor.
  const Eigen::Vector3d& o = scan.origin_world_m;
  const Eigen::Vector3d& d = scan.direction_world[100];
  EXPECT_EQ(map.state(o + 2.0 * d), VoxelState::kFree);
  EXPECT_EQ(map.state(o + 20.0 * d), VoxelState::kUnknown);  // beyond clear_range_m
}

// A map with some structure, for the query tests.
const OccupancyMap& query_map() {
  static const Scanned s = [] {
    LidarParams lp = LidarParams::multi_layer(16, 15.0 * kPi / 180.0, 360);
    return scan_scene(known_scene(), lp, OccupancyMapParams{}, flight(10));
  }();
  return s.map;
}

TEST(OccupancyMap, RangeQueryEqualsBruteForce) {
  const OccupancyMap& map = query_map();
  std::vector<Eigen::Vector3d> all, got;
  map.occupied_voxel_centers(all);
  ASSERT_GT(all.size(), 1000u);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> xy(-4.0, 10.0), z(-6.0, 0.0), radius(0.05, 4.0);
  int nonempty = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q(xy(rng), xy(rng), z(rng));
    const double r = radius(rng);
    std::vector<Eigen::Vector3d> expect;
    for (const auto& c : all)
      if ((c - q).norm() <= r) expect.push_back(c);
    ASSERT_EQ(map.occupied_within(q, r, got), expect.size());
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    };
    std::sort(expect.begin(), expect.end(), less);
    std::sort(got.begin(), got.end(), less);
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_NEAR((got[i] - expect[i]).norm(), 0.0, 1e-9);
    nonempty += !got.empty();
  }
  EXPECT_GT(nonempty, 50);
}

double cube_distance(const Eigen::Vector3d& q, const Eigen::Vector3d& c, double h) {
  return (q.cwiseMax((c.array() - h).matrix()).cwiseMin((c.array() + h).matrix()) - q).norm();
}

TEST(OccupancyMap, NearestAndFclDistanceEqualBruteForceOverVoxelCubes) {
  const OccupancyMap& map = query_map();
  const double h = 0.5 * map.params().resolution_m;
  std::vector<Eigen::Vector3d> all;
  map.occupied_voxel_centers(all);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-4.0, 10.0), z(-6.0, 0.0);
  int found = 0, collisions = 0;
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector3d q(xy(rng), xy(rng), z(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& c : all) brute = std::min(brute, cube_distance(q, c, h));
    const auto n = map.nearest_occupied(q, 3.0);
    ASSERT_EQ(n.found, brute <= 3.0);
    if (n.found) {
      ++found;
      EXPECT_NEAR(n.distance_m, brute, 1e-9);
      EXPECT_NEAR((n.point_m - q).norm(), n.distance_m, 1e-9);
      EXPECT_TRUE(map.is_occupied(n.center_m));
    }
    // FCL treats each occupied leaf as a box of its size: the same cubes. Its sphere-box
    // distance is closed-form, so the tolerance is round-off (1e-6 m).
    const double r = 0.3;
    const auto f = map.fcl_clearance(q, r);
    ASSERT_TRUE(f.found);
    EXPECT_EQ(f.collision, brute < r);
    EXPECT_NEAR(f.distance_m, std::max(0.0, brute - r), 1e-6) << q.transpose();
    if (!f.collision) {
      EXPECT_NEAR((f.nearest_map_point_m - q).norm(), f.distance_m + r, 1e-6);
      EXPECT_TRUE(map.is_occupied(map.voxel_center(f.nearest_map_point_m + 1e-6 * (f.nearest_map_point_m - q).normalized())));
    } else {
      ++collisions;
    }
  }
  EXPECT_GT(found, 20);
  EXPECT_LT(collisions, 60);
}

// Synthetic scans straight into the map: points at given places, seen from `origin`.
Scan points_scan(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& pts) {
  Scan s;
  s.origin_world_m = origin;
  for (const auto& p : pts) {
    s.is_return.push_back(1);
    s.range_m.push_back((p - origin).norm());
    s.point_world_m.push_back(p);
    s.direction_world.push_back((p - origin).normalized());
  }
  s.return_count = pts.size();
  return s;
}

TEST(OccupancyMap, PrunedBlocksCountAndQueryAsTheirVoxels) {
  OccupancyMapParams mp;
  mp.clear_every_n_scans = 0;
  OccupancyMap map(mp);
  // A solid, octree-aligned 4 x 4 x 4 block, hit until clamped, which octomap prunes.
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) pts.emplace_back(0.8 + 0.1 * i + 0.05, 1.2 + 0.1 * j + 0.05, -1.6 + 0.1 * k + 0.05);
  const Scan s = points_scan(Eigen::Vector3d(0, 0, -3), pts);
  for (int n = 0; n < 10; ++n) map.insert_scan(s);
  EXPECT_EQ(map.occupied_voxels(), 64u);
  std::vector<Eigen::Vector3d> c;
  const Eigen::Vector3d q(0.85, 1.25, -1.55);  // a corner voxel's centre
  std::size_t expect = 0;
  for (const auto& p : pts) expect += (p - q).norm() <= 0.25;
  EXPECT_EQ(map.occupied_within(q, 0.25, c), expect);
  EXPECT_TRUE(map.nearest_occupied(Eigen::Vector3d(0.5, 1.3, -1.3), 1.0).found);
  EXPECT_NEAR(map.nearest_occupied(Eigen::Vector3d(0.5, 1.3, -1.3), 1.0).distance_m, 0.3, 1e-6);
  EXPECT_NEAR(map.fcl_clearance(Eigen::Vector3d(0.5, 1.3, -1.3), 0.1).distance_m, 0.2, 1e-6);
}

TEST(OccupancyMap, ClearingRemovesAnObstacleThatLeft) {
  Scene with_box;
  with_box.boxes = {{{3.03, -1.02, -3.0}, {3.51, 1.04, 0.0}}};
  with_box.boxes.push_back({{8.0, -10.0, -5.0}, {8.5, 10.0, 0.0}});  // a wall behind it
  Scene without_box = with_box;
  without_box.boxes.erase(without_box.boxes.begin());
  OccupancyMapParams mp;
  mp.clear_range_m = 10.0;
  LidarScanner a(with_box.meshes(), LidarParams::paper_planar());
  LidarScanner b(without_box.meshes(), LidarParams::paper_planar());
  OccupancyMap map(mp);
  Scan scan;
  const Eigen::Vector3d p(0, 0, -1.5);
  for (int k = 0; k < 4; ++k) {
    a.scan(p, Eigen::Matrix3d::Identity(), scan);
    map.insert_scan(scan);
  }
  EXPECT_TRUE(map.is_occupied(Eigen::Vector3d(3.05, 0.0, -1.5)));
  for (int k = 0; k < 80; ++k) {
    b.scan(p, Eigen::Matrix3d::Identity(), scan);
    map.insert_scan(scan);
  }
  std::vector<Eigen::Vector3d> c;
  EXPECT_EQ(map.occupied_within(Eigen::Vector3d(3.3, 0.0, -1.5), 1.5, c), 0u);
  EXPECT_TRUE(map.is_occupied(Eigen::Vector3d(8.05, 0.0, -1.5)));  // the wall stays
}

TEST(OccupancyMap, RejectsBadParameters) {
  auto make = [](auto edit) {
    OccupancyMapParams p;
    edit(p);
    return [p] { OccupancyMap m(p); };
  };
  EXPECT_THROW(make([](OccupancyMapParams& p) { p.resolution_m = 0.0; })(), std::invalid_argument);
  EXPECT_THROW(make([](OccupancyMapParams& p) { p.clear_every_n_scans = -1; })(), std::invalid_argument);
  EXPECT_THROW(make([](OccupancyMapParams& p) { p.clear_range_m = -1.0; })(), std::invalid_argument);
  EXPECT_THROW(make([](OccupancyMapParams& p) { p.prob_hit = 0.4; })(), std::invalid_argument);
  EXPECT_THROW(make([](OccupancyMapParams& p) { p.ground_clearance_m = std::nan(""); })(), std::invalid_argument);
  EXPECT_NO_THROW(make([](OccupancyMapParams&) {})());
}

}  // namespace
