#pragma once
// Test worlds for the lidar and map tests: boxes, vertical cylinders and a ground plane,
// both as triangle meshes (what the scanner casts against) and as analytic shapes (what
// the tests compare with). NED: the ground is z = 0, a cylinder of height h spans [-h, 0].

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "geoflight/math/constants.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::testing::lidar_scene {

struct Box {
  Eigen::Vector3d min, max;
};
struct Cylinder {
  double x, y, r, h;
};

struct Scene {
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  bool ground = false;
  double ground_half_size_m = 200.0;
  int cylinder_segments = 512;  // chord error r (1 - cos(pi / 512)) = 1.9e-5 r

  std::vector<world::TriangleMesh> meshes() const;
  enum class Part { kPlane, kCurved };  // kCurved: a tessellated cylinder side
  struct Hit {
    double t;
    int shape;  // which face group was hit first
    Part part;
  };
  std::optional<Hit> cast_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double inflate_m = 0.0) const;
  /// Nearest t in [0, inf) at which the ray o + t d (|d| = 1) meets a shape inflated by
  /// `inflate_m`, or nullopt.
  std::optional<double> cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double inflate_m = 0.0) const;
  /// Distance from p to the nearest true surface (box faces, cylinder sides and caps,
  /// ground plane).
  double surface_distance(const Eigen::Vector3d& p, bool include_ground = true) const;
};

inline world::TriangleMesh make_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  world::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Two triangles per face, counter-clockwise seen from outside.
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

inline world::TriangleMesh make_cylinder(const Cylinder& c, int segments) {
  world::TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = math::kTwoPi * i / segments;
    m.vertices.emplace_back(c.x + c.r * std::cos(a), c.y + c.r * std::sin(a), 0.0);
    m.vertices.emplace_back(c.x + c.r * std::cos(a), c.y + c.r * std::sin(a), -c.h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(c.x, c.y, 0.0);
  m.vertices.emplace_back(c.x, c.y, -c.h);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    m.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(bottom, 2 * j, 2 * i);
    m.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

inline world::TriangleMesh make_ground(double half_size_m) {
  world::TriangleMesh m;
  const double s = half_size_m;
  m.vertices = {{-s, -s, 0.0}, {s, -s, 0.0}, {s, s, 0.0}, {-s, s, 0.0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

/// The benchmarks' scene: three cylinders of different radii, two boxes and the ground.
inline Scene benchmark_scene() {
  Scene s;
  s.cylinders = {{3.0, 3.0, 0.7, 3.0}, {5.0, 5.5, 0.5, 7.0}, {8.0, 8.0, 0.2, 10.0}};
  s.boxes = {{{-4.0, -3.0, -4.0}, {-2.0, 1.0, 0.0}}, {{6.0, -5.0, -2.5}, {9.0, -4.0, 0.0}}};
  s.ground = true;
  return s;
}

inline std::vector<world::TriangleMesh> Scene::meshes() const {
  std::vector<world::TriangleMesh> out;
  for (const auto& b : boxes) out.push_back(make_box(b.min, b.max));
  for (const auto& c : cylinders) out.push_back(make_cylinder(c, cylinder_segments));
  if (ground) out.push_back(make_ground(ground_half_size_m));
  return out;
}

namespace detail {
inline std::optional<double> ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                                     const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

inline std::optional<double> ray_cylinder_side(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Cylinder& c) {
  const double ox = o.x() - c.x, oy = o.y() - c.y;
  const double A = d.x() * d.x() + d.y() * d.y();
  if (A < 1e-15) return std::nullopt;
  const double B = 2.0 * (ox * d.x() + oy * d.y());
  const double C = ox * ox + oy * oy - c.r * c.r;
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return std::nullopt;
  for (double s : {-1.0, 1.0}) {
    const double t = (-B + s * std::sqrt(disc)) / (2.0 * A);
    const double z = o.z() + t * d.z();
    if (t >= 0.0 && z >= -c.h && z <= 0.0) return t;
  }
  return std::nullopt;
}

inline std::optional<double> ray_cylinder_caps(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Cylinder& c) {
  std::optional<double> best;
  if (std::abs(d.z()) < 1e-15) return best;
  for (double zc : {0.0, -c.h}) {
    const double t = (zc - o.z()) / d.z();
    const double x = o.x() - c.x + t * d.x(), y = o.y() - c.y + t * d.y();
    if (t >= 0.0 && x * x + y * y <= c.r * c.r && (!best || t < *best)) best = t;
  }
  return best;
}
}  // namespace detail

inline std::optional<Scene::Hit> Scene::cast_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double e) const {
  std::optional<Hit> best;
  int id = 0;
  auto consider = [&](std::optional<double> t, Part part) {
    if (t && (!best || *t < best->t)) best = Hit{*t, id, part};
    ++id;
  };
  const Eigen::Vector3d E = Eigen::Vector3d::Constant(e);
  for (const auto& b : boxes) consider(detail::ray_box(o, d, b.min - E, b.max + E), Part::kPlane);
  for (const auto& c : cylinders) {
    // Inflating a cylinder standing on the ground: wider and taller, base moves to z = +e.
    const Cylinder ci{c.x, c.y, c.r + e, c.h + 2.0 * e};
    const Eigen::Vector3d oi = o - Eigen::Vector3d(0, 0, e);
    consider(detail::ray_cylinder_side(oi, d, ci), Part::kCurved);
    consider(detail::ray_cylinder_caps(oi, d, ci), Part::kPlane);
  }
  if (ground && std::abs(d.z()) > 1e-15) {
    const double t = (-e - o.z()) / d.z();
    const Eigen::Vector3d p = o + t * d;
    consider(t >= 0.0 && std::abs(p.x()) <= ground_half_size_m && std::abs(p.y()) <= ground_half_size_m
                 ? std::optional<double>(t)
                 : std::nullopt,
             Part::kPlane);
  }
  return best;
}

inline std::optional<double> Scene::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double e) const {
  const auto h = cast_hit(o, d, e);
  return h ? std::optional<double>(h->t) : std::nullopt;
}

inline double Scene::surface_distance(const Eigen::Vector3d& p, bool include_ground) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : boxes) {
    const Eigen::Vector3d q = p.cwiseMax(b.min).cwiseMin(b.max);
    double d = (p - q).norm();
    if (d == 0.0) d = std::min((p - b.min).minCoeff(), (b.max - p).minCoeff());  // inside
    best = std::min(best, d);
  }
  for (const auto& c : cylinders) {
    const double rho = std::hypot(p.x() - c.x, p.y() - c.y);
    const double dr = rho - c.r;                             // > 0 outside radially
    const double dz = std::max(-c.h - p.z(), p.z() - 0.0);  // > 0 outside axially
    double d;
    if (dr <= 0.0 && dz <= 0.0) d = std::min(-dr, -dz);
    else d = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    best = std::min(best, d);
  }
  if (ground && include_ground) best = std::min(best, std::abs(p.z()));
  return best;
}

}  // namespace geoflight::testing::lidar_scene
