#pragma once
// The paper's "all points" repulsion (section VII-A, figs. 31-32): every obstacle sampled into
// points over its whole surface, each point within eta_0 an obstacle of its own in eq. (22),
// instead of one nearest point per obstacle. The sum over many points is smoother than the
// nearest point (whose direction jumps at edges and between obstacles), and it scales with the
// sampling density: the force of a flat wall at eta is about k_r / spacing^2 times the integral
// of eq. (20) over it, so k_r is chosen for a spacing (the scenario states both).

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "geoflight/planning/apf.hpp"
#include "geoflight/world/obstacle_world.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::world {

/// Points spread over the surface of `mesh`, about one per spacing_m^2 of area, deterministic
/// (a low-discrepancy pattern per triangle, so long thin triangles are not over-sampled).
/// Every triangle larger than half a cell gets at least one point. Throws std::invalid_argument
/// for a spacing that is not positive and finite.
std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, double spacing_m);

/// A planner source over the surface points of every obstacle of a world, each obstacle's
/// points with its own k_r_i, eta_0_i, gamma (or the defaults). The clearance of a point is
/// its distance minus the vehicle radius; the inside flag is the world's.
class AllPointsApfSource {
 public:
  AllPointsApfSource(const ObstacleWorld& world, const planning::RepulsiveParams& defaults, double vehicle_radius_m,
                     double spacing_m);

  void operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept;

  std::size_t point_count() const noexcept;

 private:
  std::vector<planning::SurfacePointSource> per_obstacle_;
};

}  // namespace geoflight::world
