// ObstacleWorld on analytic obstacles: FCL's distances and world-frame nearest points must
// match closed-form values for cylinders and (rotated) boxes, inside and out.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "geoflight/world/obstacle_world.hpp"

namespace gw = geoflight::world;

namespace {

constexpr double kTol = 1e-9;
constexpr double kVehicleRadius = 0.1;

// Reference: signed distance from the point q to a vertical cylinder and its nearest surface
// point, written independently of the library.
double cylinder_reference(const gw::CylinderSpec& c, const Eigen::Vector3d& q, Eigen::Vector3d* n) {
  const double z_lo = c.base_z_m - c.height_m, z_hi = c.base_z_m;
  const Eigen::Vector2d d(q.x() - c.x_m, q.y() - c.y_m);
  const double rho = d.norm();
  if (rho <= c.radius_m && q.z() >= z_lo && q.z() <= z_hi) {
    const double side = c.radius_m - rho, top = q.z() - z_lo, bottom = z_hi - q.z();
    *n = q;
    if (side <= std::min(top, bottom)) {
      n->head<2>() = Eigen::Vector2d(c.x_m, c.y_m) + c.radius_m * d / rho;
      return -side;
    }
    n->z() = top < bottom ? z_lo : z_hi;
    return -std::min(top, bottom);
  }
  *n = q;
  if (rho > c.radius_m) n->head<2>() = Eigen::Vector2d(c.x_m, c.y_m) + c.radius_m * d / rho;
  n->z() = std::clamp(q.z(), z_lo, z_hi);
  return (q - *n).norm();
}

double box_reference(const gw::BoxSpec& b, const Eigen::Vector3d& q, Eigen::Vector3d* n) {
  const Eigen::Vector3d h = 0.5 * b.size_m;
  const Eigen::Vector3d p = b.R.transpose() * (q - b.center_m);
  if ((p.cwiseAbs().array() <= h.array()).all()) {
    double best = 1e300;
    Eigen::Vector3d s = p;
    for (int k = 0; k < 3; ++k) {
      for (double sign : {-1.0, 1.0}) {
        const double gap = std::abs(sign * h[k] - p[k]);
        if (gap < best) {
          best = gap;
          s = p;
          s[k] = sign * h[k];
        }
      }
    }
    *n = b.center_m + b.R * s;
    return -best;
  }
  const Eigen::Vector3d s = p.cwiseMax(-h).cwiseMin(h);
  *n = b.center_m + b.R * s;
  return (p - s).norm();
}

void expect_matches(const gw::ObstacleDistance& d, double ref, const Eigen::Vector3d& ref_n, const Eigen::Vector3d& q) {
  const bool inside = ref < 0.0;
  ASSERT_EQ(d.inside, inside) << q.transpose();
  ASSERT_NEAR(d.distance_m, ref - kVehicleRadius, kTol) << q.transpose();
  ASSERT_LT((d.nearest_m - ref_n).norm(), kTol) << q.transpose() << " | " << d.nearest_m.transpose() << " vs "
                                                << ref_n.transpose();
}

}  // namespace

TEST(GeometryPrimitives, CylinderDistancesAndNearestPointsMatchAnalytic) {
  const gw::CylinderSpec c{3.0, 3.0, 0.7, 3.0, 0.0};
  gw::ObstacleWorld world;
  world.add(c);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 6.0), uz(-5.0, 2.0);
  int inside = 0;
  std::vector<gw::ObstacleDistance> within;
  for (int k = 0; k < 1000; ++k) {
    // Half the points in the cylinder's bounding box so that insides are well covered.
    const Eigen::Vector3d q = k % 2 ? Eigen::Vector3d(ux(rng), ux(rng), uz(rng))
                                    : Eigen::Vector3d(3.0 + (ux(rng) - 3.0) / 4.0, 3.0 + (ux(rng) - 3.0) / 4.0,
                                                      -3.0 * (uz(rng) + 5.0) / 7.0);
    Eigen::Vector3d ref_n;
    const double ref = cylinder_reference(c, q, &ref_n);
    gw::ObstacleDistance d;
    const double md = world.min_distance(q, kVehicleRadius, &d);
    expect_matches(d, ref, ref_n, q);
    ASSERT_DOUBLE_EQ(md, d.distance_m);
    ASSERT_EQ(world.inside(q), ref < 0.0);
    ASSERT_EQ(world.in_collision(q, kVehicleRadius), ref - kVehicleRadius <= 0.0);
    world.distances_within(q, kVehicleRadius, 100.0, within);
    ASSERT_EQ(within.size(), 1u);
    expect_matches(within[0], ref, ref_n, q);
    inside += ref < 0.0;
  }
  EXPECT_GT(inside, 100);
}

TEST(GeometryPrimitives, RotatedBoxDistancesAndNearestPointsMatchAnalytic) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), u(-4.0, 4.0), usz(0.3, 3.0);
  int inside = 0;
  for (int b_i = 0; b_i < 10; ++b_i) {
    gw::BoxSpec b;
    b.center_m = Eigen::Vector3d(u(rng), u(rng), u(rng));
    b.size_m = Eigen::Vector3d(usz(rng), usz(rng), usz(rng));
    b.R = gw::rotation_from_yaw_pitch_roll(ang(rng), 0.5 * ang(rng), ang(rng));
    gw::ObstacleWorld world;
    world.add(b);
    for (int k = 0; k < 100; ++k) {
      const double spread = k % 2 ? 3.0 : 0.6;
      const Eigen::Vector3d q = b.center_m + spread * Eigen::Vector3d(u(rng), u(rng), u(rng)) / 4.0 * b.size_m.maxCoeff();
      Eigen::Vector3d ref_n;
      const double ref = box_reference(b, q, &ref_n);
      gw::ObstacleDistance d;
      world.min_distance(q, kVehicleRadius, &d);
      expect_matches(d, ref, ref_n, q);
      ASSERT_EQ(world.inside(0, q), ref < 0.0);
      inside += ref < 0.0;
    }
  }
  EXPECT_GT(inside, 100);
}

TEST(GeometryPrimitives, DistancesWithinReportsExactlyTheObstaclesInRange) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 20.0), ur(0.2, 1.0), uh(1.0, 10.0), ang(-3.0, 3.0);
  gw::ObstacleWorld world;
  std::vector<gw::CylinderSpec> cyls;
  std::vector<gw::BoxSpec> boxes;
  for (int i = 0; i < 10; ++i) {
    cyls.push_back({u(rng), u(rng), ur(rng), uh(rng), 0.0});
    world.add(cyls.back());
  }
  for (int i = 0; i < 10; ++i) {
    gw::BoxSpec b;
    b.center_m = Eigen::Vector3d(u(rng), u(rng), -u(rng) / 4.0);
    b.size_m = Eigen::Vector3d(ur(rng), 2.0 * ur(rng), ur(rng));
    b.R = gw::rotation_from_yaw_pitch_roll(ang(rng), 0.0, 0.0);
    boxes.push_back(b);
    world.add(b);
  }
  ASSERT_EQ(world.size(), 20u);
  std::vector<gw::ObstacleDistance> out;
  out.reserve(world.size());
  const double range = 2.5;
  std::size_t total = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng), -u(rng) / 2.0);
    std::set<std::size_t> expected;
    double best = 1e300;
    std::vector<double> ref(world.size());
    std::vector<Eigen::Vector3d> ref_n(world.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
      ref[i] = (i < 10 ? cylinder_reference(cyls[i], q, &ref_n[i]) : box_reference(boxes[i - 10], q, &ref_n[i])) -
               kVehicleRadius;
      if (ref[i] <= range) expected.insert(i);
      best = std::min(best, ref[i]);
    }
    world.distances_within(q, kVehicleRadius, range, out);
    std::set<std::size_t> got;
    for (const gw::ObstacleDistance& d : out) {
      got.insert(d.index);
      ASSERT_NEAR(d.distance_m, ref[d.index], kTol);
      ASSERT_LT((d.nearest_m - ref_n[d.index]).norm(), kTol);
    }
    ASSERT_EQ(got, expected) << q.transpose();
    ASSERT_EQ(got.size(), out.size());  // no duplicates
    ASSERT_NEAR(world.min_distance(q, kVehicleRadius), best, kTol);
    total += out.size();
  }
  EXPECT_GT(total, 300u);  // the range test is not vacuous
}

TEST(GeometryPrimitives, BoxFromHalfExtentsAndYawPitchRoll) {
  const Eigen::Matrix3d R = gw::rotation_from_yaw_pitch_roll(0.5 * 3.14159265358979323846, 0.0, 0.0);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);  // yaw turns north to east
  const gw::BoxSpec b = gw::BoxSpec::from_half_extents(Eigen::Vector3d(1.0, 0.0, -2.0), Eigen::Vector3d(2.0, 0.5, 1.0), R);
  gw::ObstacleWorld world;
  world.add(b);
  // The box's long (local x) axis now points east: 2 m east of the centre is on the face.
  EXPECT_NEAR(world.min_distance(Eigen::Vector3d(1.0, 3.0, -2.0), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(world.min_distance(Eigen::Vector3d(2.0, 0.0, -2.0), 0.0), 0.5, 1e-12);
}

TEST(GeometryPrimitives, InvalidSpecsThrowNamingTheProblem) {
  gw::ObstacleWorld world;
  try {
    world.add(gw::CylinderSpec{0.0, 0.0, -0.5, 3.0, 0.0}, std::nullopt, "pole");
    FAIL() << "negative radius accepted";
  } catch (const gw::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pole"), std::string::npos) << e.what();
  }
  gw::BoxSpec b;
  b.size_m = Eigen::Vector3d(1.0, -1.0, 1.0);
  EXPECT_THROW(world.add(b), gw::GeometryError);
  b.size_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  b.R = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(world.add(b), gw::GeometryError);
  EXPECT_THROW(world.add(gw::CylinderSpec{0.0, 0.0, 1.0, std::nan(""), 0.0}), gw::GeometryError);
  EXPECT_THROW(world.add(gw::CylinderSpec{0.0, 0.0, 1.0, 2.0, 0.0}, geoflight::planning::RepulsiveParams{0.8, 2.5, 5}),
               gw::GeometryError);
  EXPECT_EQ(world.size(), 0u);  // nothing half-added
  EXPECT_EQ(world.min_distance(Eigen::Vector3d::Zero(), 0.1), std::numeric_limits<double>::infinity());
}
