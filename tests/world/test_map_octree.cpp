// The map's octree against octomap's own updates: the map writes only the voxels its scans
// changed, in one depth-first pass when the tree is next read (after 1 to 13 scans here);
// octomap's updateNode() writes every voxel of every scan in turn. Both must leave the same
// tree, node for node and bit for bit.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "test_lidar_scene.hpp"

namespace {

using geoflight::mapping::OccupancyMap;
using geoflight::mapping::OccupancyMapParams;
using geoflight::math::rotation_from_euler;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;
using geoflight::testing::lidar_scene::Scene;

octomap::point3d point(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

// The rule of occupancy_map.hpp written the plain way: the scan's hit voxels and its
// clearing rays' voxels, each once, hits never cleared, each through octomap's non-lazy
// updateNode(), frees first.
void reference_insert(octomap::OcTree& tree, const OccupancyMapParams& p, const Scan& scan, bool clearing,
                      bool clear_no_returns) {
  std::set<std::tuple<int, int, int>> hit_set;
  std::vector<octomap::OcTreeKey> hits, frees;
  std::set<std::tuple<int, int, int>> free_set;
  auto id = [](const octomap::OcTreeKey& k) { return std::make_tuple(int{k[0]}, int{k[1]}, int{k[2]}); };
  octomap::KeyRay ray;
  auto add_ray = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& end) {
    if (!tree.computeRayKeys(point(o), point(end), ray)) return;
    for (const auto& k : ray)
      if (free_set.insert(id(k)).second) frees.push_back(k);
  };
  const Eigen::Vector3d& o = scan.origin_world_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d& d = scan.direction_world[i];
    if (!scan.is_return[i]) {
      if (clear_no_returns) add_ray(o, o + p.clear_range_m * d);
      continue;
    }
    const Eigen::Vector3d& pt = scan.point_world_m[i];
    octomap::OcTreeKey key;
    const bool ground = p.reject_ground && pt.z() > -p.ground_clearance_m;
    if (!ground && scan.range_m[i] <= p.insert_max_range_m && tree.coordToKeyChecked(point(pt), key) &&
        hit_set.insert(id(key)).second)
      hits.push_back(key);
    if (clearing) {
      const double t = std::min(p.clear_range_m, scan.range_m[i] - p.clear_stop_short_m);
      if (t > 0.0) add_ray(o, o + t * d);
    }
  }
  for (const auto& k : frees)
    if (!hit_set.count(id(k))) tree.updateNode(k, false, false);
  for (const auto& k : hits) tree.updateNode(k, true, false);
}

// Every node of the tree, inner and leaf, in the iterator's depth-first order.
struct Node {
  int depth;
  int x, y, z;
  float log_odds;
  bool leaf;
  bool operator==(const Node& o) const {
    return depth == o.depth && x == o.x && y == o.y && z == o.z && log_odds == o.log_odds && leaf == o.leaf;
  }
};
std::vector<Node> nodes(const octomap::OcTree& tree) {
  std::vector<Node> out;
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    out.push_back(Node{static_cast<int>(it.getDepth()), k[0], k[1], k[2], it->getLogOdds(), it.isLeaf()});
  }
  return out;
}

Scene scene() {
  Scene s;
  s.cylinders = {{3.0, 3.0, 0.7, 3.0}, {5.0, 5.5, 0.5, 7.0}, {-2.0, 4.0, 0.25, 2.0}};
  s.boxes = {{{-4.03, -3.17, -4.0}, {-2.04, 1.06, 0.0}}, {{6.12, -5.07, -2.5}, {9.05, -3.98, 0.0}}};
  s.ground = true;
  return s;
}

void expect_same_trees(const OccupancyMapParams& p, int scans) {
  const Scene world = scene();
  LidarParams lp = LidarParams::paper_planar();
  LidarScanner lidar(world.meshes(), lp);
  OccupancyMap map(p);
  octomap::OcTree reference(p.resolution_m);
  reference.setProbHit(p.prob_hit);
  reference.setProbMiss(p.prob_miss);
  reference.setClampingThresMin(p.clamp_min);
  reference.setClampingThresMax(p.clamp_max);
  reference.setOccupancyThres(p.occupancy_threshold);
  Scan scan;
  const int gaps[] = {1, 2, 3, 5, 8, 13};  // scans between reads of the tree, in turn
  int next_read = 0, reads = 0;
  for (int k = 0; k < scans; ++k) {
    // Hovering near one place, then a pass: many voxels reach their clamps (the writes the
    // map skips), blocks get pruned and expanded again, and new space keeps appearing.
    const double s = k < scans / 2 ? 0.02 * k : 0.02 * (scans / 2) + 0.3 * (k - scans / 2);
    const Eigen::Vector3d pos(-1.0 + s, -0.5 + 0.6 * s, -(1.2 + 0.05 * s));
    lidar.scan(pos, rotation_from_euler(0.15 * std::sin(1.3 * k), 0.12 * std::cos(0.7 * k), 0.3 * k), scan);
    const bool clearing = p.clear_every_n_scans > 0 && k % p.clear_every_n_scans == 0;
    map.insert_scan(scan);
    reference_insert(reference, p, scan, clearing, clearing && p.clear_along_no_returns);
    if (k == next_read || k == scans - 1) {
      next_read = k + gaps[reads++ % 6];
      ASSERT_EQ(map.octree().size(), reference.size()) << "after scan " << k;
      ASSERT_TRUE(nodes(map.octree()) == nodes(reference)) << "after scan " << k;
    }
  }
  EXPECT_GT(map.occupied_voxels(), 500u);
}

TEST(OccupancyMapOctree, ScansLeaveTheTreeOctomapsOwnUpdatesLeave) {
  OccupancyMapParams p;
  p.clear_every_n_scans = 2;
  expect_same_trees(p, 60);
}

TEST(OccupancyMapOctree, ClearingEveryScanAndFarLeavesTheSameTreeToo) {
  OccupancyMapParams p;
  p.clear_every_n_scans = 1;
  p.clear_range_m = 12.0;
  p.clear_along_no_returns = false;
  p.reject_ground = false;
  expect_same_trees(p, 40);
}

}  // namespace
