// The lidar against analytic ray casts: ranges, no-returns, noise statistics, frames,
// determinism and the mount.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "geoflight/math/so3.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "test_lidar_scene.hpp"

namespace {

using geoflight::math::kPi;
using geoflight::sensors::LidarMount;
using geoflight::sensors::LidarParams;
using geoflight::sensors::LidarScanner;
using geoflight::sensors::Scan;
using geoflight::testing::lidar_scene::Box;
using geoflight::testing::lidar_scene::Cylinder;
using geoflight::testing::lidar_scene::Scene;

Scene paper_like_scene() {
  Scene s;
  s.cylinders = {{3.0, 3.0, 0.7, 3.0}, {5.0, 5.5, 0.5, 7.0}, {8.0, 8.0, 0.2, 10.0}};
  s.boxes = {{{-4.0, -3.0, -4.0}, {-2.0, 1.0, 0.0}}, {{6.0, -5.0, -2.5}, {9.0, -4.0, 0.0}}};
  s.ground = true;
  return s;
}

LidarParams exact(LidarParams p) {
  p.noise_sigma_m = 0.0;
  p.resolution_m = 0.0;
  return p;
}

struct Comparison {
  int compared = 0, skipped = 0, hits = 0;
  double max_error = 0.0;
  int status_mismatch = 0;
};

// Compares every beam with the analytic cast. A beam is ambiguous between the tessellation
// and the true shape where 0.1 mm of inflation changes which face it hits or whether it
// returns (edges, silhouettes, range limits), or where it grazes a curved side (the 512-gon
// differs from the circle by up to 13 um along the normal); those are skipped and counted.
Comparison compare(const Scene& scene, const LidarParams& p, const Scan& scan) {
  Comparison c;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d& o = scan.origin_world_m;
    const Eigen::Vector3d& d = scan.direction_world[i];
    const auto h = scene.cast_hit(o, d);
    const auto h_in = scene.cast_hit(o, d, 1e-4);
    const auto h_out = scene.cast_hit(o, d, -1e-4);
    auto in_range = [&](const std::optional<geoflight::testing::lidar_scene::Scene::Hit>& x) {
      return x && x->t >= p.range_min_m && x->t <= p.range_max_m;
    };
    const bool same_face = static_cast<bool>(h_in) == static_cast<bool>(h_out) &&
                           (!h_in || (h_in->shape == h_out->shape && h && h->shape == h_in->shape));
    const bool grazing_curve = h && h->part == geoflight::testing::lidar_scene::Scene::Part::kCurved && h_in && h_out &&
                               h_out->t - h_in->t > 2e-3;
    if (in_range(h_in) != in_range(h_out) || !same_face || grazing_curve) {
      ++c.skipped;
      continue;
    }
    ++c.compared;
    const bool expect = in_range(h);
    if (expect != static_cast<bool>(scan.is_return[i])) {
      ++c.status_mismatch;
      continue;
    }
    if (!expect) {
      EXPECT_TRUE(std::isinf(scan.range_m[i]));
      EXPECT_TRUE(std::isnan(scan.point_world_m[i].x()));
      continue;
    }
    ++c.hits;
    c.max_error = std::max(c.max_error, std::abs(scan.range_m[i] - h->t));
    EXPECT_NEAR((scan.point_world_m[i] - (o + scan.range_m[i] * d)).norm(), 0.0, 1e-9);
  }
  return c;
}

TEST(Lidar, LevelPlanarRangesMatchAnalyticBoxesAndCylinders) {
  const Scene scene = paper_like_scene();
  const LidarParams p = exact(LidarParams::paper_planar());
  LidarScanner lidar(scene.meshes(), p);
  Scan scan;
  int hits = 0;
  for (const Eigen::Vector3d& pos : {Eigen::Vector3d(0, 0, -1.5), Eigen::Vector3d(4.0, 4.2, -2.0),
                                    Eigen::Vector3d(1.0, -2.0, -0.8), Eigen::Vector3d(7.0, 7.0, -6.0)}) {
    lidar.scan(pos, Eigen::Matrix3d::Identity(), scan);
    ASSERT_EQ(scan.size(), 720u);
    const Comparison c = compare(scene, p, scan);
    EXPECT_EQ(c.status_mismatch, 0) << "at " << pos.transpose();
    EXPECT_LT(c.max_error, 1e-3) << "at " << pos.transpose();
    EXPECT_LT(c.skipped, 10);
    hits += c.hits;
  }
  EXPECT_GT(hits, 400);  // the scene is actually seen, not only missed
}

TEST(Lidar, TiltedVehicleMatchesAnalyticIncludingGroundAndCaps) {
  const Scene scene = paper_like_scene();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> tilt(-0.5, 0.5), yaw(-kPi, kPi), xy(-1.0, 7.0), alt(0.5, 8.0);
  for (const LidarParams& base : {LidarParams::paper_planar(), LidarParams::multi_layer(16, 15.0 * kPi / 180.0)}) {
    const LidarParams p = exact(base);
    LidarScanner lidar(scene.meshes(), p);
    Scan scan;
    int hits = 0, compared = 0, skipped = 0;
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector3d pos(xy(rng), xy(rng), -alt(rng));
      if (scene.surface_distance(pos) < 0.3 || scene.cast(pos, Eigen::Vector3d::UnitZ()).value_or(1.0) < 0.1)
        continue;  // not inside an obstacle
      const Eigen::Matrix3d R = geoflight::math::rotation_from_euler(tilt(rng), tilt(rng), yaw(rng));
      lidar.scan(pos, R, scan);
      const Comparison c = compare(scene, p, scan);
      EXPECT_EQ(c.status_mismatch, 0);
      EXPECT_LT(c.max_error, 1e-3);
      hits += c.hits;
      compared += c.compared;
      skipped += c.skipped;
    }
    EXPECT_GT(hits, compared / 4);
    EXPECT_LT(skipped, compared / 100);
  }
}

TEST(Lidar, MissesTooNearAndTooFarAreNoReturns) {
  Scene scene;
  // A wall 10 m north, 2 m wide; a second 40 m south (beyond range); a post 0.1 m west
  // of the sensor (inside range_min).
  scene.boxes = {{{10.0, -1.0, -5.0}, {10.5, 1.0, 0.0}}, {{-40.5, -5.0, -5.0}, {-40.0, 5.0, 0.0}}};
  scene.cylinders = {{0.0, -0.15, 0.04, 5.0}};
  LidarParams p = exact(LidarParams::paper_planar());
  p.mount = LidarMount{};  // identity, so sensor azimuth is body azimuth
  LidarScanner lidar(scene.meshes(), p);
  Scan scan;
  lidar.scan(Eigen::Vector3d(0, 0, -1), Eigen::Matrix3d::Identity(), scan);
  int north = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d& d = scan.direction_world[i];
    const double az = std::atan2(d.y(), d.x());
    if (std::abs(az) < std::atan(0.95 / 10.0)) {
      EXPECT_TRUE(scan.is_return[i]);
      EXPECT_NEAR(scan.range_m[i], 10.0 / std::cos(az), 1e-3);
      ++north;
    } else if (std::abs(az) > std::atan(1.05 / 10.0)) {
      EXPECT_FALSE(scan.is_return[i]) << "azimuth " << az;  // sky, the far wall or the post
      EXPECT_TRUE(std::isinf(scan.range_m[i]));
      EXPECT_TRUE(scan.point_world_m[i].hasNaN());
    }
  }
  EXPECT_GT(north, 10);
  EXPECT_EQ(scan.return_count, static_cast<std::size_t>(std::count(scan.is_return.begin(), scan.is_return.end(), 1)));
}

TEST(Lidar, RangeNoiseHasTheConfiguredSigma) {
  // A closed room: every beam of a 16-layer scanner returns.
  Scene scene;
  scene.boxes = {{{-12, -12, -20}, {12, -11, 0}}, {{-12, 11, -20}, {12, 12, 0}},
                 {{-12, -12, -20}, {-11, 12, 0}}, {{11, -12, -20}, {12, 12, 0}}};
  for (double resolution : {0.0, 0.01}) {
    LidarParams p = LidarParams::multi_layer(16, 15.0 * kPi / 180.0);
    p.resolution_m = resolution;
    p.seed = 42;
    LidarScanner lidar(scene.meshes(), p);
    Scan scan;
    double sum = 0, sum2 = 0;
    long n = 0;
    for (int k = 0; k < 5; ++k) {
      lidar.scan(Eigen::Vector3d(0.3 * k, -0.2 * k, -5.0), geoflight::math::rotation_from_euler(0, 0, 0.1 * k), scan);
      for (std::size_t i = 0; i < scan.size(); ++i) {
        const auto t = scene.cast(scan.origin_world_m, scan.direction_world[i]);
        ASSERT_TRUE(t && scan.is_return[i]);
        const double e = scan.range_m[i] - *t;
        sum += e;
        sum2 += e * e;
        ++n;
        if (resolution > 0.0) {
          const double q = scan.range_m[i] / resolution;
          EXPECT_NEAR(q, std::round(q), 1e-6);
        }
      }
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    // Rounding to a grid adds a uniform error of variance res^2 / 12.
    const double expected = std::sqrt(p.noise_sigma_m * p.noise_sigma_m + resolution * resolution / 12.0);
    EXPECT_NEAR(sd, expected, 0.1 * expected) << "resolution " << resolution;
    EXPECT_LT(std::abs(mean), 4.0 * expected / std::sqrt(static_cast<double>(n)));
  }
}

TEST(Lidar, QuantisedRangesAreWithinHalfAStepOfTheTruth) {
  const Scene scene = paper_like_scene();
  LidarParams p = LidarParams::paper_planar();
  p.noise_sigma_m = 0.0;
  LidarScanner lidar(scene.meshes(), p);
  Scan scan;
  lidar.scan(Eigen::Vector3d(0.5, 0.5, -1.5), Eigen::Matrix3d::Identity(), scan);
  int n = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.is_return[i]) continue;
    const auto t = scene.cast(scan.origin_world_m, scan.direction_world[i]);
    ASSERT_TRUE(t);
    EXPECT_LE(std::abs(scan.range_m[i] - *t), 0.5 * p.resolution_m + 1e-4);
    ++n;
  }
  EXPECT_GT(n, 50);
}

TEST(Lidar, PointsAreInTheWorldFrame) {
  const Scene scene = paper_like_scene();
  const LidarParams p = exact(LidarParams::paper_planar());
  LidarScanner lidar(scene.meshes(), p);
  const Eigen::Vector3d pos(0.5, 0.0, -1.5);
  Scan level, yawed;
  lidar.scan(pos, Eigen::Matrix3d::Identity(), level);
  // Yaw by a whole number of beam steps: the set of world rays is the same, shifted in
  // index. With the upside-down mount, world azimuth = yaw - sensor azimuth, so beam i of
  // the yawed scan is beam i - k of the level one.
  const int k = 37;
  const double step = 2.0 * kPi / 720.0;
  lidar.scan(pos, geoflight::math::rotation_from_euler(0, 0, k * step), yawed);
  int same = 0;
  for (int i = 0; i < 720; ++i) {
    const int j = ((i - k) % 720 + 720) % 720;
    ASSERT_EQ(yawed.is_return[i], level.is_return[j]) << i;
    if (!yawed.is_return[i]) continue;
    EXPECT_NEAR((yawed.point_world_m[i] - level.point_world_m[j]).norm(), 0.0, 1e-4);
    ++same;
  }
  EXPECT_GT(same, 100);
  // At an arbitrary attitude every point still lies on a true surface.
  lidar.scan(pos, geoflight::math::rotation_from_euler(0.2, -0.3, 1.234), yawed);
  for (std::size_t i = 0; i < yawed.size(); ++i) {
    if (yawed.is_return[i]) {
      EXPECT_LT(scene.surface_distance(yawed.point_world_m[i]), 1e-3);
    }
  }
}

TEST(Lidar, PaperMountIsBelowTheBodyAndMirrorsTheAzimuth) {
  Scene scene;
  scene.boxes = {{{-1.0, 5.0, -10.0}, {1.0, 6.0, 0.0}}};  // a wall to the east
  LidarParams p = exact(LidarParams::paper_planar());
  LidarScanner lidar(scene.meshes(), p);
  Scan scan;
  const Eigen::Vector3d pos(0, 0, -2.0);
  lidar.scan(pos, Eigen::Matrix3d::Identity(), scan);
  EXPECT_NEAR((scan.origin_world_m - Eigen::Vector3d(0, 0, -2.0 + 0.0455)).norm(), 0.0, 1e-12);
  // Sensor azimuth -pi/2 (beam 180) points to body +y, east, because the scan is mirrored.
  ASSERT_TRUE(scan.is_return[180]);
  EXPECT_NEAR(scan.range_m[180], 5.0, 1e-3);
  EXPECT_FALSE(scan.is_return[540]);  // sensor azimuth +pi/2 looks west
  // The same scan with an upright mount sees the wall on the other beam.
  p.mount.R_sensor_to_body.setIdentity();
  LidarScanner upright(scene.meshes(), p);
  upright.scan(pos, Eigen::Matrix3d::Identity(), scan);
  EXPECT_TRUE(scan.is_return[540]);
  EXPECT_FALSE(scan.is_return[180]);
}

TEST(Lidar, FullCircleHasNoDuplicateBeam) {
  LidarScanner lidar({}, LidarParams::paper_planar());
  const auto& d = lidar.beam_directions_sensor();
  ASSERT_EQ(d.size(), 720u);
  const double step = 2.0 * kPi / 720.0;
  EXPECT_NEAR(std::abs(std::atan2(d.front().y(), d.front().x())), kPi, 1e-12);
  EXPECT_NEAR(std::acos(std::clamp(d.back().dot(d.front()), -1.0, 1.0)), step, 1e-9);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_NEAR(std::acos(std::clamp(d[i].dot(d[i - 1]), -1.0, 1.0)), step, 1e-9);
}

TEST(Lidar, SameSeedSameScans) {
  const Scene scene = paper_like_scene();
  LidarParams p = LidarParams::paper_planar();
  p.seed = 1234;
  LidarScanner a(scene.meshes(), p), b(scene.meshes(), p);
  p.seed = 1235;
  LidarScanner c(scene.meshes(), p);
  Scan sa, sb, sc;
  bool differs = false;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d pos(0.2 * k, 0.1 * k, -1.5);
    const Eigen::Matrix3d R = geoflight::math::rotation_from_euler(0.05 * k, 0.0, 0.3 * k);
    a.scan(pos, R, sa);
    b.scan(pos, R, sb);
    c.scan(pos, R, sc);
    ASSERT_EQ(sa.is_return, sb.is_return);
    for (std::size_t i = 0; i < sa.size(); ++i)
      if (sa.is_return[i]) {
        ASSERT_EQ(sa.range_m[i], sb.range_m[i]);
        differs |= sa.range_m[i] != sc.range_m[i];
      }
  }
  EXPECT_TRUE(differs);
  // reseed() replays the sequence.
  LidarScanner d(scene.meshes(), p);
  Scan s1, s2;
  d.scan(Eigen::Vector3d(0, 0, -1.5), Eigen::Matrix3d::Identity(), s1);
  d.reseed(1235);
  d.scan(Eigen::Vector3d(0, 0, -1.5), Eigen::Matrix3d::Identity(), s2);
  EXPECT_EQ(s1.range_m, s2.range_m);
}

TEST(Lidar, ScanReusesItsBuffers) {
  const Scene scene = paper_like_scene();
  LidarScanner lidar(scene.meshes(), LidarParams::paper_planar());
  Scan scan;
  lidar.scan(Eigen::Vector3d(0, 0, -1.5), Eigen::Matrix3d::Identity(), scan);
  const auto* r = scan.range_m.data();
  const auto* pts = scan.point_world_m.data();
  lidar.scan(Eigen::Vector3d(1, 0, -1.5), Eigen::Matrix3d::Identity(), scan);
  EXPECT_EQ(r, scan.range_m.data());
  EXPECT_EQ(pts, scan.point_world_m.data());
}

TEST(Lidar, NonFinitePoseGivesOnlyNoReturns) {
  LidarScanner lidar(paper_like_scene().meshes(), LidarParams::paper_planar());
  Scan scan;
  lidar.scan(Eigen::Vector3d(std::nan(""), 0, -1), Eigen::Matrix3d::Identity(), scan);
  EXPECT_EQ(scan.return_count, 0u);
}

TEST(Lidar, RejectsBadParametersAndMeshes) {
  auto make = [](auto edit) {
    LidarParams p;
    edit(p);
    return [p] { LidarScanner l({}, p); };
  };
  EXPECT_THROW(make([](LidarParams& p) { p.rate_hz = 0; })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.beams_per_layer = 0; })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.range_max_m = 0.1; })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.noise_sigma_m = -1; })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.layer_elevations_rad.clear(); })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.azimuth_max_rad = 10.0; })(), std::invalid_argument);
  EXPECT_THROW(make([](LidarParams& p) { p.mount.R_sensor_to_body *= 2.0; })(), std::invalid_argument);
  geoflight::world::TriangleMesh bad;
  bad.vertices = {{0, 0, 0}, {1, 0, 0}};
  bad.triangles = {{0, 1, 2}};
  EXPECT_THROW(LidarScanner({bad}, LidarParams{}), std::invalid_argument);
}

}  // namespace
