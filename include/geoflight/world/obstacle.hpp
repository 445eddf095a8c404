#pragma once
// Obstacle descriptions for the world (NED: z down, the ground is z = 0). Plain structs that
// say what an obstacle is; ObstacleWorld turns them into FCL objects, mesh_io loads files.

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include "geoflight/planning/apf.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::world {

/// Any geometry problem: a file that cannot be read or parsed, an empty or non-finite mesh, a
/// negative size. The message names the file or the obstacle and what was expected.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A vertical cylinder with its axis at (x, y). It stands on z = base_z_m and rises by
/// height_m, i.e. it spans z in [base_z_m - height_m, base_z_m] (NED, so up is -z).
struct CylinderSpec {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  double height_m = 0.0;
  double base_z_m = 0.0;  ///< 0: on the ground
};

/// A box of edge lengths size_m along its own axes, centred at center_m, rotated by R
/// (box frame to world frame).
struct BoxSpec {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();

  static BoxSpec from_half_extents(const Eigen::Vector3d& center_m, const Eigen::Vector3d& half_extents_m,
                                   const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    return BoxSpec{center_m, 2.0 * half_extents_m, R};
  }
};

/// R = Rz(yaw) Ry(pitch) Rx(roll): the aerospace ZYX convention, angles in radians.
Eigen::Matrix3d rotation_from_yaw_pitch_roll(double yaw_rad, double pitch_rad, double roll_rad);

/// Applied to a mesh at load time: p_world = translation_m + R (scale * p_file). Baking it
/// into the vertices keeps the FCL transform of every mesh at identity, so FCL's nearest
/// points (returned in the mesh's own frame) are already world points.
struct MeshPose {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double scale = 1.0;
};

/// A mesh file (.obj, or binary .stl) and its pose. A relative path is looked up as given,
/// then under the data directory (so "meshes/unit_cube.obj" works from anywhere).
struct MeshFileSpec {
  std::string path;
  MeshPose pose{};
};

/// A mesh already in the world frame. `closed` (every edge shared by exactly two triangles
/// with opposite orientation) is what makes an inside test meaningful.
struct MeshShape {
  TriangleMesh mesh;
  std::string source;  ///< file name or a caller's label, for messages
  bool closed = false;
};

struct Obstacle {
  std::variant<CylinderSpec, BoxSpec, MeshShape> shape;
  std::optional<planning::RepulsiveParams> apf;  ///< k_r_i, eta_0_i, gamma; else the planner's default
  std::string name;
};

/// Throw GeometryError naming `what` if a size is negative, zero or non-finite.
void validate(const CylinderSpec& c, const std::string& what = "cylinder");
void validate(const BoxSpec& b, const std::string& what = "box");
void validate(const MeshPose& p, const std::string& what = "mesh pose");

/// The obstacle's surface as triangles in the world frame, counter-clockwise from outside.
/// Cylinders are tessellated with a chord (sagitta) error below max_chord_error_m, with caps.
TriangleMesh to_triangle_mesh(const Obstacle& o, double max_chord_error_m = 1e-4);
TriangleMesh to_triangle_mesh(const CylinderSpec& c, double max_chord_error_m = 1e-4);
TriangleMesh to_triangle_mesh(const BoxSpec& b);

}  // namespace geoflight::world
