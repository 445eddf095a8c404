#include "geoflight/world/surface_points.hpp"

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoflight::world {

std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("sample_surface: spacing_m must be positive and finite");
  const double cell = spacing_m * spacing_m;
  // The R2 sequence (the plastic number's powers): well spread in the unit square for any count.
  constexpr double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &A = mesh.vertices[t.x()], &B = mesh.vertices[t.y()], &C = mesh.vertices[t.z()];
    const double area = 0.5 * (B - A).cross(C - A).norm();
    const long n = std::lround(area / cell);
    if (n == 0 && area < 0.5 * cell) continue;
    for (long k = 0; k < std::max(1L, n); ++k) {
      double u = std::fmod(0.5 + a1 * static_cast<double>(k + 1), 1.0);
      double v = std::fmod(0.5 + a2 * static_cast<double>(k + 1), 1.0);
      if (u + v > 1.0) {  // fold the square onto the triangle
        u = 1.0 - u;
        v = 1.0 - v;
      }
      out.push_back(A + u * (B - A) + v * (C - A));
    }
  }
  return out;
}

AllPointsApfSource::AllPointsApfSource(const ObstacleWorld& world, const planning::RepulsiveParams& defaults,
                                       double vehicle_radius_m, double spacing_m) {
  defaults.validate();
  const std::vector<TriangleMesh> meshes = world.triangle_meshes(0.1 * spacing_m);
  per_obstacle_.reserve(meshes.size());
  for (std::size_t i = 0; i < meshes.size(); ++i)
    per_obstacle_.emplace_back(sample_surface(meshes[i], spacing_m), world.obstacle(i).apf.value_or(defaults),
                               vehicle_radius_m);
}

void AllPointsApfSource::operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept {
  for (const planning::SurfacePointSource& s : per_obstacle_) s(q, acc);
}

std::size_t AllPointsApfSource::point_count() const noexcept {
  std::size_t n = 0;
  for (const planning::SurfacePointSource& s : per_obstacle_) n += s.points().size();
  return n;
}

}  // namespace geoflight::world
