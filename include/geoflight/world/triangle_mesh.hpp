#pragma once
// A triangle soup in the world frame: what meshes load into, what analytic obstacles are
// tessellated into for ray casting, and what the lidar scene is built from.

#include <Eigen/Core>
#include <vector>

namespace geoflight::world {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   ///< world frame, m
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices, counter-clockwise seen from outside
};

}  // namespace geoflight::world
