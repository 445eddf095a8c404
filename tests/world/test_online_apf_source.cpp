// OnlineApfSource against maps whose voxels are placed exactly (synthetic scans): the
// repulsion modes, resolution (in)dependence, the ground guard, the fade of the horizontal
// push from surfaces below the vehicle, the time filter and the source interface.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "test_lidar_scene.hpp"

namespace {

namespace gp = geoflight::planning;
using geoflight::mapping::OccupancyMap;
using geoflight::mapping::OccupancyMapParams;
using geoflight::math::rotation_from_euler;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;
using geoflight::testing::lidar_scene::Scene;

// Marks every point occupied with one synthetic scan (no clearing), as the lidar would.
void mark(OccupancyMap& map, const std::vector<Eigen::Vector3d>& points) {
  Scan s;
  s.origin_world_m = Eigen::Vector3d(0.0, 0.0, -20.0);
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - s.origin_world_m;
    s.is_return.push_back(1);
    s.range_m.push_back(d.norm());
    s.point_world_m.push_back(p);
    s.direction_world.push_back(d.normalized());
  }
  s.return_count = points.size();
  map.insert_scan(s);
}

OccupancyMapParams map_params(double res) {
  OccupancyMapParams p;
  p.resolution_m = res;
  p.clear_every_n_scans = 0;
  p.insert_max_range_m = 100.0;
  return p;
}

// A wall x = 3.02, y in [-2, 2], z in [z0, z1], sampled finely enough to fill every voxel.
std::vector<Eigen::Vector3d> wall_points(double z0, double z1) {
  std::vector<Eigen::Vector3d> pts;
  for (double y = -2.0; y <= 2.0; y += 0.02)
    for (double z = z0; z <= z1 + 1e-9; z += 0.02) pts.emplace_back(3.02, y, z);
  return pts;
}

geoflight::mapping::OnlineApfParams source_params(geoflight::mapping::OnlineRepulsionMode mode) {
  geoflight::mapping::OnlineApfParams p;
  p.repulsive = {0.07, 2.5, 3};
  p.mode = mode;
  p.smoothing_time_constant_s = 0.0;
  return p;
}

}  // namespace

TEST(OnlineApfSource, NormalisedSumDoesNotDependOnResolutionThePointSumDoes) {
  const Eigen::Vector3d q(2.0, 0.3, -1.5);
  Eigen::Vector3d normalised[2], sum[2];
  std::size_t used[2];
  const double res[2] = {0.1, 0.2};
  for (int i = 0; i < 2; ++i) {
    OccupancyMap map(map_params(res[i]));
    mark(map, wall_points(-3.0, -0.4));
    const geoflight::mapping::OnlineApfSource n(map, source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum));
    const geoflight::mapping::OnlineApfSource s(map, source_params(geoflight::mapping::OnlineRepulsionMode::kPointSum));
    normalised[i] = n.query(q).raw;
    const geoflight::mapping::OnlineRepulsion rs = s.query(q);
    sum[i] = rs.raw;
    used[i] = rs.voxels_used;
  }
  EXPECT_GT(used[0], 3 * used[1]);
  EXPECT_LT(normalised[0].x(), 0.0);  // pushed away from the wall (-x)
  EXPECT_LT((normalised[0] - normalised[1]).norm(), 0.3 * normalised[0].norm())
      << normalised[0].transpose() << " vs " << normalised[1].transpose();
  EXPECT_GT(sum[0].norm(), 2.5 * sum[1].norm());           // the paper's sum scales with the voxel count
  EXPECT_GT(sum[0].norm(), 20.0 * normalised[0].norm());   // and is far stronger than one point
}

TEST(OnlineApfSource, NormalisedMagnitudeIsTheNearestPointsAndOppositeWallsCancel) {
  OccupancyMap map(map_params(0.1));
  std::vector<Eigen::Vector3d> pts = wall_points(-1.6, -1.4);
  for (const Eigen::Vector3d& p : wall_points(-1.6, -1.4)) pts.emplace_back(-p.x() + 2.0, p.y(), p.z());  // x = -1.02
  mark(map, pts);
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  const geoflight::mapping::OnlineApfSource src(map, p);
  const geoflight::mapping::OnlineApfSource nearest(map, source_params(geoflight::mapping::OnlineRepulsionMode::kNearest));
  // Midway between the walls (x = 1): they cancel, in the sum as in the paper's.
  const geoflight::mapping::OnlineRepulsion mid = src.query({1.0, 0.0, -1.5});
  EXPECT_LT(std::abs(mid.raw.x()), 0.02 * gp::repulsive_magnitude(mid.min_eta_m, p.repulsive));
  // Near one wall its magnitude is at most the nearest point's, eq. (20) at min eta.
  const geoflight::mapping::OnlineRepulsion near = src.query({2.3, 0.0, -1.5});
  const geoflight::mapping::OnlineRepulsion one = nearest.query({2.3, 0.0, -1.5});
  EXPECT_NEAR(near.min_eta_m, one.min_eta_m, 1e-12);
  EXPECT_LE(near.raw.norm(), gp::repulsive_magnitude(near.min_eta_m, p.repulsive) + 1e-12);
  EXPECT_GT(near.raw.norm(), 0.8 * one.raw.norm());
  EXPECT_NEAR(one.raw.norm(), gp::repulsive_magnitude(one.min_eta_m, p.repulsive), 1e-12);
  EXPECT_LT(one.raw.x(), 0.0);
  // The cube's nearest point: the wall voxels span x in [3.0, 3.1], so eta = 0.7 - 0.25.
  EXPECT_NEAR(one.min_eta_m, 3.0 - 2.3 - 0.25, 1e-9);
}

TEST(OnlineApfSource, GroundVoxelsAreNeverObstacles) {
  OccupancyMapParams mp = map_params(0.1);
  mp.reject_ground = false;  // a map that let the ground in
  OccupancyMap map(mp);
  std::vector<Eigen::Vector3d> ground;
  for (double x = -3.0; x <= 3.0; x += 0.05)
    for (double y = -3.0; y <= 3.0; y += 0.05) ground.emplace_back(x, y, -0.02);
  mark(map, ground);
  ASSERT_GT(map.occupied_voxels(), 1000u);
  for (auto mode : {geoflight::mapping::OnlineRepulsionMode::kNormalisedSum, geoflight::mapping::OnlineRepulsionMode::kPointSum,
                    geoflight::mapping::OnlineRepulsionMode::kNearest}) {
    const geoflight::mapping::OnlineApfSource src(map, source_params(mode));
    const geoflight::mapping::OnlineRepulsion r = src.query({0.3, 0.1, -0.6});
    EXPECT_TRUE(r.raw.isZero()) << geoflight::mapping::to_string(mode);
    EXPECT_EQ(r.voxels_used, 0u) << geoflight::mapping::to_string(mode);
    EXPECT_TRUE(std::isinf(r.min_eta_m)) << geoflight::mapping::to_string(mode);
  }
  // A pole standing on that ground is still seen, in nearest mode past the ground voxels.
  std::vector<Eigen::Vector3d> pole;
  for (double z = -0.2; z >= -3.0; z -= 0.05) pole.emplace_back(1.55, 0.05, z);
  mark(map, pole);
  const geoflight::mapping::OnlineApfSource src(map, source_params(geoflight::mapping::OnlineRepulsionMode::kNearest));
  const geoflight::mapping::OnlineRepulsion r = src.query({0.3, 0.05, -0.3});
  EXPECT_NEAR(r.min_eta_m, 1.5 - 0.3 - 0.25, 1e-9);
  EXPECT_LT(r.raw.x(), 0.0);
}

TEST(OnlineApfSource, SurfacesBelowTheVehiclePushUpNotSideways) {
  // The top of an obstacle (a roof at z = -3, x in [0, 4]) seen by a tilted lidar.
  OccupancyMap map(map_params(0.1));
  std::vector<Eigen::Vector3d> roof;
  for (double x = 0.02; x <= 4.0; x += 0.05)
    for (double y = -2.0; y <= 2.0; y += 0.05) roof.emplace_back(x, y, -2.95);
  mark(map, roof);
  geoflight::mapping::OnlineApfParams with = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  geoflight::mapping::OnlineApfParams without = with;
  without.below_end_m = INFINITY;
  const geoflight::mapping::OnlineApfSource fade(map, with), raw(map, without);
  // Passing over the roof's edge 0.8 m above it (cube tops at z = -3.0).
  const Eigen::Vector3d q(-0.3, 0.0, -3.8);
  const Eigen::Vector3d f_fade = fade.query(q).raw, f_raw = raw.query(q).raw;
  EXPECT_LT(f_raw.x(), -0.1 * f_raw.norm());  // without the fix: pushed back off the obstacle
  EXPECT_NEAR(f_fade.x(), 0.0, 1e-12);        // with it: no sideways push ...
  EXPECT_NEAR(f_fade.y(), 0.0, 1e-12);
  EXPECT_LT(f_fade.z(), 0.0);                 // ... but still held up (NED: -z is up)
  EXPECT_NEAR(f_fade.z(), f_raw.z(), 0.35 * std::abs(f_raw.z()));
  // Level with a surface (a wall band spanning the vehicle's altitude) nothing changes.
  OccupancyMap wall(map_params(0.1));
  mark(wall, wall_points(-1.6, -1.4));
  const geoflight::mapping::OnlineApfSource wf(wall, with), wr(wall, without);
  EXPECT_LT((wf.query({2.0, 0.0, -1.5}).raw - wr.query({2.0, 0.0, -1.5}).raw).norm(), 1e-15);
}

TEST(OnlineApfSource, LowPassRateLimitAndCap) {
  OccupancyMap map(map_params(0.1));
  mark(map, wall_points(-1.6, -1.4));
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  p.smoothing_time_constant_s = 0.1;
  geoflight::mapping::OnlineApfSource src(map, p);
  const Eigen::Vector3d q1(1.0, 0.0, -1.5), q2(2.2, 0.0, -1.5);
  const Eigen::Vector3d r1 = src.query(q1).raw, r2 = src.query(q2).raw;
  ASSERT_GT((r2 - r1).norm(), 0.1);
  EXPECT_LT((src.update(q1, 0.01).filtered - r1).norm(), 1e-15);  // starts at the raw value
  const double a = 1.0 - std::exp(-0.01 / 0.1);
  EXPECT_LT((src.update(q2, 0.01).filtered - (r1 + a * (r2 - r1))).norm(), 1e-12);
  for (int k = 0; k < 200; ++k) src.update(q2, 0.01);
  EXPECT_LT((src.last().filtered - r2).norm(), 1e-6);
  EXPECT_LT((src.last().raw - r2).norm(), 1e-15);

  p.smoothing_time_constant_s = 0.0;
  p.max_rate_per_s = 1.0;
  p.max_force = 0.5 * r2.norm();
  geoflight::mapping::OnlineApfSource limited(map, p);
  limited.update(q1, 0.01);
  const Eigen::Vector3d f1 = limited.update(q2, 0.01).filtered;
  EXPECT_NEAR((f1 - r1).norm(), 0.01, 1e-12);  // 1 (m/s)/s for 0.01 s
  for (int k = 0; k < 1000; ++k) limited.update(q2, 0.01);
  EXPECT_NEAR(limited.last().filtered.norm(), p.max_force, 1e-12);
}

TEST(OnlineApfSource, SourceInterfaceEmitsTheFilteredForceAndTheTrueClearance) {
  OccupancyMap map(map_params(0.1));
  mark(map, wall_points(-1.6, -1.4));
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  p.smoothing_time_constant_s = 0.2;
  geoflight::mapping::OnlineApfSource src(map, p);
  const Eigen::Vector3d q1(1.0, 0.0, -1.5), q2(2.2, 0.0, -1.5);
  src.update(q1, 0.01);
  const geoflight::mapping::OnlineRepulsion& r = src.update(q2, 0.01);
  gp::ApfParams apf;
  apf.repulsive = p.repulsive;
  const gp::ApfForce F = gp::total_force(q2, Eigen::Vector3d(10, 0, -1.5), apf, src);
  EXPECT_LT((F.repulsive - r.filtered).norm(), 1e-12);
  EXPECT_GT((F.repulsive - r.raw).norm(), 1e-3);  // the filter is what the planner sees
  EXPECT_NEAR(F.min_eta_m, r.min_eta_m, 1e-15);
  EXPECT_NEAR(F.min_eta_m, 3.0 - 2.2 - 0.25, 1e-9);
  // Elsewhere (a probe): a fresh, unfiltered query.
  const gp::ApfForce G = gp::total_force(q1, Eigen::Vector3d(10, 0, -1.5), apf, src);
  EXPECT_LT((G.repulsive - src.query(q1).raw).norm(), 1e-12);
  // With nothing in range: no force, no clearance.
  OccupancyMap empty(map_params(0.1));
  const geoflight::mapping::OnlineApfSource none(empty, p);
  const gp::ApfForce H = gp::total_force(q1, Eigen::Vector3d(10, 0, -1.5), apf, none);
  EXPECT_TRUE(H.repulsive.isZero());
  EXPECT_TRUE(std::isinf(H.min_eta_m));
}

TEST(OnlineApfSource, QueriesReuseTheirBuffer) {
  OccupancyMap map(map_params(0.1));
  mark(map, wall_points(-3.0, -0.4));
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  p.reserve_voxels = 64;  // small, so the first queries grow it
  geoflight::mapping::OnlineApfSource src(map, p);
  src.update({2.0, 0.0, -1.5}, 0.01);
  const std::size_t warm = src.buffer_capacity();
  EXPECT_GE(warm, src.last().voxels_in_range);
  for (int k = 0; k < 100; ++k) src.update({2.0, 0.01 * k, -1.5}, 0.01);
  EXPECT_EQ(src.buffer_capacity(), warm);
}

TEST(OnlineApfSource, TheRangeWalkIsRedoneOnlyForAMoveAndPatchedWithTheMapsChanges) {
  OccupancyMap map(map_params(0.1));
  mark(map, wall_points(-3.0, -0.4));
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  p.walk_margin_m = 0.2;
  geoflight::mapping::OnlineApfSource src(map, p);
  geoflight::mapping::OnlineApfParams always = p;
  always.walk_margin_m = 0.0;
  const geoflight::mapping::OnlineApfSource fresh(map, always);
  const Eigen::Vector3d q(2.0, 0.0, -1.5);
  src.query(q);
  EXPECT_EQ(src.map_walks(), 1u);
  const Eigen::Vector3d q2 = q + Eigen::Vector3d(0.1, 0.05, 0.0);  // within the 0.2 m margin
  const geoflight::mapping::OnlineRepulsion reused = src.query(q2);
  EXPECT_EQ(src.map_walks(), 1u);
  const geoflight::mapping::OnlineRepulsion walked = fresh.query(q2);
  EXPECT_EQ(reused.raw, walked.raw);  // the same voxels within eta_0, in the same order
  EXPECT_EQ(reused.voxels_in_range, walked.voxels_in_range);
  const Eigen::Vector3d q3 = q + Eigen::Vector3d(0.0, 0.3, 0.0);
  src.query(q3);  // moved past the margin
  EXPECT_EQ(src.map_walks(), 2u);
  mark(map, {Eigen::Vector3d(2.65, 0.05, -1.45)});  // a new scan: the voxel [2.6, 2.7] x [0, 0.1] x [-1.5, -1.4]
  const geoflight::mapping::OnlineRepulsion after = src.query(q3);
  EXPECT_EQ(src.map_walks(), 2u);  // the new voxel is patched in, not walked for
  EXPECT_NEAR(after.min_eta_m, std::sqrt(0.6 * 0.6 + 0.2 * 0.2) - 0.25, 1e-6);  // from (2, 0.3, -1.5)
  EXPECT_EQ(after.raw, fresh.query(q3).raw);
}

// Along a flight past an obstacle that is then taken away, so that voxels become occupied and
// are freed again while the vehicle moves: the patched walk gives every query the bits a
// fresh walk gives.
TEST(OnlineApfSource, APatchedWalkEqualsAFreshWalkToTheBitThroughoutAFlight) {
  Scene with_box;
  with_box.boxes = {{{2.03, -1.02, -3.0}, {2.51, 1.04, 0.0}}, {{6.0, -6.0, -5.0}, {6.5, 6.0, 0.0}}};
  with_box.ground = true;
  Scene without_box = with_box;
  without_box.boxes.erase(without_box.boxes.begin());
  LidarScanner a(with_box.meshes(), LidarParams::paper_planar());
  LidarScanner b(without_box.meshes(), LidarParams::paper_planar());
  OccupancyMapParams mp;
  mp.clear_every_n_scans = 1;
  OccupancyMap map(mp);
  geoflight::mapping::OnlineApfParams p = source_params(geoflight::mapping::OnlineRepulsionMode::kNormalisedSum);
  p.repulsive = {0.05, 5.5, 3};
  geoflight::mapping::OnlineApfSource patched(map, p);
  geoflight::mapping::OnlineApfParams always = p;
  always.walk_margin_m = 0.0;
  geoflight::mapping::OnlineApfSource fresh(map, always);
  Scan scan;
  std::size_t freed = 0, queries = 0;
  for (int k = 0; k < 120; ++k) {
    const Eigen::Vector3d pos(-1.0 + 0.01 * k, 0.4 * std::sin(0.05 * k), -1.5 - 0.002 * k);
    (k < 50 ? a : b).scan(pos, rotation_from_euler(0.1 * std::sin(1.1 * k), 0.08 * std::cos(0.8 * k), 0.0), scan);
    const std::size_t before = map.occupancy_changes();
    map.insert_scan(scan);
    for (std::size_t i = before; i < map.occupancy_changes(); ++i) freed += !map.occupancy_change(i)->occupied;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d q = pos + Eigen::Vector3d(0.01 * j, -0.01 * j, 0.0);
      const geoflight::mapping::OnlineRepulsion r1 = patched.update(q, 0.01), r2 = fresh.update(q, 0.01);
      ASSERT_EQ(r1.raw, r2.raw) << "scan " << k << " query " << j;
      ASSERT_EQ(r1.voxels_in_range, r2.voxels_in_range);
      ASSERT_EQ(r1.min_eta_m, r2.min_eta_m);
      ++queries;
    }
  }
  EXPECT_GT(freed, 100u);  // the box's voxels were cleared while the walk was patched
  EXPECT_GT(patched.last().voxels_in_range, 100u);
  EXPECT_LT(patched.map_walks() * 10, queries);
  EXPECT_EQ(fresh.map_walks(), queries);
}

TEST(OnlineApfSource, ParamsAreValidated) {
  OccupancyMap map(map_params(0.1));
  geoflight::mapping::OnlineApfParams p;
  p.below_end_m = p.below_start_m;
  EXPECT_THROW(geoflight::mapping::OnlineApfSource(map, p), std::invalid_argument);
  p = {};
  p.smoothing_time_constant_s = -1.0;
  EXPECT_THROW(geoflight::mapping::OnlineApfSource(map, p), std::invalid_argument);
  p = {};
  p.repulsive.gamma = 4;
  EXPECT_THROW(geoflight::mapping::OnlineApfSource(map, p), std::invalid_argument);
  EXPECT_NO_THROW(geoflight::mapping::OnlineApfSource(map, geoflight::mapping::OnlineApfParams{}));
}
