#pragma once
// Mesh files: OBJ through tinyobjloader, binary STL by a small reader of our own. Every
// loader checks what it reads and throws GeometryError naming the file and the problem.

#include <string>

#include "geoflight/world/obstacle.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::world {

/// A Wavefront OBJ: all shapes merged, polygons triangulated, file units and frame.
TriangleMesh load_obj(const std::string& path);

/// A binary STL (80-byte header, uint32 count, 50 bytes per triangle); identical vertices are
/// merged so that the result is an indexed mesh whose closedness can be checked.
TriangleMesh load_stl(const std::string& path);

/// By extension, case-insensitive: .obj or .stl.
TriangleMesh load_mesh_file(const std::string& path);

/// Writes a binary STL (used by tests and to hand meshes to other tools).
void write_stl(const TriangleMesh& mesh, const std::string& path);

/// Throws GeometryError naming `source` unless the mesh has vertices and triangles, finite
/// coordinates and triangle indices in range.
void validate_mesh(const TriangleMesh& mesh, const std::string& source);

/// Every edge used exactly twice, once in each direction: closed and consistently oriented.
bool is_closed(const TriangleMesh& mesh);

/// p -> translation + R (scale p) for every vertex; a mirroring pose also reverses the
/// triangles so that they stay counter-clockwise from outside.
TriangleMesh apply_pose(const TriangleMesh& mesh, const MeshPose& pose);

/// `path` if it exists, else the same path under the data directory (build tree, then the
/// installed share/geoflight); throws GeometryError listing where it looked.
std::string resolve_data_path(const std::string& path);

/// Loads, validates and poses a mesh file into a world-frame MeshShape.
MeshShape load_mesh(const MeshFileSpec& spec);

}  // namespace geoflight::world
