#pragma once
// The obstacle world: every obstacle in an FCL broadphase manager (cylinders and boxes as FCL
// primitives, meshes as OBBRSS BVH models), queried for a sphere of radius r (the vehicle)
// at a point q. FCL stays behind a pimpl so that this header needs only Eigen.
//
// Distances are signed clearances eta_i between the sphere's surface and the obstacle's:
// eta_i = |q - q_obs| - r outside, and eta_i = -|q - q_obs| - r when q is inside (q_obs is
// then the nearest point on the surface, the way out). The ground is not an obstacle here.
// Queries are const and thread-compatible (no shared scratch state).

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geoflight/planning/apf.hpp"
#include "geoflight/world/obstacle.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::world {

/// One obstacle as seen from a query point.
struct ObstacleDistance {
  std::size_t index = 0;        ///< into ObstacleWorld::obstacle()
  double distance_m = 0.0;      ///< eta_i: signed clearance, <= 0 when penetrating
  bool inside = false;          ///< the sphere's centre is inside the obstacle
  Eigen::Vector3d nearest_m = Eigen::Vector3d::Zero();  ///< nearest point on the obstacle's surface, world frame
};

class ObstacleWorld {
 public:
  ObstacleWorld();
  ~ObstacleWorld();
  ObstacleWorld(ObstacleWorld&&) noexcept;
  ObstacleWorld& operator=(ObstacleWorld&&) noexcept;
  ObstacleWorld(const ObstacleWorld&) = delete;
  ObstacleWorld& operator=(const ObstacleWorld&) = delete;

  /// Each add validates (GeometryError naming the obstacle) and returns the obstacle's index.
  std::size_t add(Obstacle obstacle);
  std::size_t add(const CylinderSpec& c, std::optional<planning::RepulsiveParams> apf = std::nullopt,
                  std::string name = {});
  std::size_t add(const BoxSpec& b, std::optional<planning::RepulsiveParams> apf = std::nullopt,
                  std::string name = {});
  /// Loads the file (see mesh_io.hpp) and bakes the pose into the vertices.
  std::size_t add(const MeshFileSpec& m, std::optional<planning::RepulsiveParams> apf = std::nullopt,
                  std::string name = {});

  std::size_t size() const noexcept;
  const Obstacle& obstacle(std::size_t i) const;

  /// Every obstacle whose clearance eta_i <= range_m (the APF's eta_0), in no particular
  /// order. `out` is cleared and refilled; reserve size() entries once and no query allocates.
  void distances_within(const Eigen::Vector3d& q, double radius_m, double range_m,
                        std::vector<ObstacleDistance>& out) const;

  /// Clearance to the nearest obstacle (signed, as above); +infinity in an empty world.
  /// `nearest`, if given, receives that obstacle's entry.
  double min_distance(const Eigen::Vector3d& q, double radius_m, ObstacleDistance* nearest = nullptr) const;

  /// Is q inside any obstacle (analytic for cylinders and boxes, ray parity for closed meshes;
  /// an open mesh has no inside).
  bool inside(const Eigen::Vector3d& q) const;
  bool inside(std::size_t i, const Eigen::Vector3d& q) const;

  /// A sphere of radius_m at q touches or penetrates an obstacle.
  bool in_collision(const Eigen::Vector3d& q, double radius_m) const;

  /// All obstacles as world-frame triangle meshes (for the lidar's ray caster).
  std::vector<TriangleMesh> triangle_meshes(double max_chord_error_m = 1e-4) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Feeds an ObstacleWorld to the APF planners (a source in the sense of apf_planner.hpp):
/// each obstacle in range of its own eta_0_i is reported with its own k_r_i, eta_0_i, gamma,
/// or with the defaults when it carries none. Build it after the world is complete.
class WorldApfSource {
 public:
  WorldApfSource(const ObstacleWorld& world, const planning::RepulsiveParams& defaults, double vehicle_radius_m);

  void operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept;

  double max_range_m() const noexcept { return max_range_m_; }

 private:
  const ObstacleWorld* world_;
  std::vector<planning::RepulsiveParams> params_;
  double radius_m_;
  double max_range_m_ = 0.0;
  mutable std::vector<ObstacleDistance> scratch_;  // reserved once: the loop does not allocate
};

}  // namespace geoflight::world
