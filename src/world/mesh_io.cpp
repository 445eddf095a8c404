#include "geoflight/world/mesh_io.hpp"

#include <tiny_obj_loader.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

// Set by CMake for the library; the fallbacks let the file be compiled on its own.
#ifndef GEOFLIGHT_SOURCE_DATA_DIR
#define GEOFLIGHT_SOURCE_DATA_DIR "data"
#endif
#ifndef GEOFLIGHT_INSTALL_DATA_DIR
#define GEOFLIGHT_INSTALL_DATA_DIR "/usr/local/share/geoflight"
#endif

namespace geoflight::world {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw GeometryError("mesh file '" + path + "': " + what);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// tinyobjloader skips what it cannot parse (a vertex with a word for a coordinate reads as
// 0), so the OBJ is scanned first: every `v` needs three numbers, every `f` three references.
void prescan_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the file (expected a readable Wavefront OBJ)");
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    const std::string where = "line " + std::to_string(lineno) + ": ";
    if (tag == "v") {
      for (int i = 0; i < 3; ++i) {
        std::string tok;
        if (!(ls >> tok)) fail(path, where + "vertex with fewer than 3 coordinates (expected 'v x y z')");
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0') fail(path, where + "vertex coordinate '" + tok + "' is not a number");
        if (!std::isfinite(x)) fail(path, where + "vertex coordinate '" + tok + "' is not finite");
      }
    } else if (tag == "f") {
      int refs = 0;
      std::string tok;
      while (ls >> tok) {
        char* end = nullptr;
        const long idx = std::strtol(tok.c_str(), &end, 10);
        if (end == tok.c_str() || idx == 0 || (*end != '\0' && *end != '/'))
          fail(path, where + "face reference '" + tok + "' is not a vertex index (expected 'f i j k', 1-based)");
        ++refs;
      }
      if (refs < 3) fail(path, where + "face with fewer than 3 vertices");
    }
  }
}

std::uint32_t read_u32_le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float read_f32_le(const unsigned char* p) {
  const std::uint32_t u = read_u32_le(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void write_u32_le(std::ostream& out, std::uint32_t u) {
  const char b[4] = {static_cast<char>(u & 0xff), static_cast<char>((u >> 8) & 0xff),
                     static_cast<char>((u >> 16) & 0xff), static_cast<char>((u >> 24) & 0xff)};
  out.write(b, 4);
}

void write_f32_le(std::ostream& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  write_u32_le(out, u);
}

}  // namespace

void validate_mesh(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw GeometryError("mesh '" + source + "': empty (expected at least one triangle)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw GeometryError("mesh '" + source + "': vertex " + std::to_string(i) + " is not finite");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || mesh.triangles[t][k] >= n)
        throw GeometryError("mesh '" + source + "': triangle " + std::to_string(t) + " refers to vertex " +
                            std::to_string(mesh.triangles[t][k]) + " of " + std::to_string(n));
}

TriangleMesh load_obj(const std::string& path) {
  prescan_obj(path);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  // No material directory: geometry only; a missing .mtl must not fail the load.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), nullptr, true))
    fail(path, "not a valid Wavefront OBJ: " + err);
  TriangleMesh mesh;
  mesh.vertices.reserve(attrib.vertices.size() / 3);
  for (std::size_t i = 0; i + 2 < attrib.vertices.size(); i += 3)
    mesh.vertices.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
  for (const tinyobj::shape_t& s : shapes) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < s.mesh.num_face_vertices.size(); ++f) {
      const std::size_t nv = s.mesh.num_face_vertices[f];
      if (nv != 3) fail(path, "face " + std::to_string(f) + " of shape '" + s.name + "' was not triangulated");
      mesh.triangles.emplace_back(s.mesh.indices[offset].vertex_index, s.mesh.indices[offset + 1].vertex_index,
                                  s.mesh.indices[offset + 2].vertex_index);
      offset += nv;
    }
  }
  validate_mesh(mesh, path);
  return mesh;
}

TriangleMesh load_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file (expected a readable binary STL)");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 84) fail(path, "only " + std::to_string(bytes.size()) + " bytes (a binary STL has an 84-byte header)");
  const std::uint32_t n = read_u32_le(bytes.data() + 80);
  const std::uint64_t expected = 84ull + 50ull * n;
  if (bytes.size() != expected) {
    const bool ascii = std::string(bytes.begin(), bytes.begin() + 5) == "solid";
    fail(path, "size " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(expected) + " for " +
                   std::to_string(n) + " triangles" + (ascii ? " (ASCII STL is not supported; use binary)" : ""));
  }
  if (n == 0) fail(path, "no triangles");
  TriangleMesh mesh;
  std::map<std::array<float, 3>, int> index;  // merges the copies STL keeps of shared vertices
  for (std::uint32_t t = 0; t < n; ++t) {
    const unsigned char* rec = bytes.data() + 84 + 50ull * t;
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      const unsigned char* v = rec + 12 + 12 * k;  // the stored normal is ignored: winding decides
      const std::array<float, 3> p{read_f32_le(v), read_f32_le(v + 4), read_f32_le(v + 8)};
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        fail(path, "triangle " + std::to_string(t) + " has a non-finite vertex");
      auto it = index.find(p);
      if (it == index.end()) {
        it = index.emplace(p, static_cast<int>(mesh.vertices.size())).first;
        mesh.vertices.emplace_back(p[0], p[1], p[2]);
      }
      tri[k] = it->second;
    }
    mesh.triangles.push_back(tri);
  }
  validate_mesh(mesh, path);
  return mesh;
}

void write_stl(const TriangleMesh& mesh, const std::string& path) {
  validate_mesh(mesh, path);
  std::ofstream out(path, std::ios::binary);
  if (!out) fail(path, "cannot open the file for writing");
  char header[80] = {};
  std::strncpy(header, "geoflight binary STL", sizeof header - 1);
  out.write(header, sizeof header);
  write_u32_le(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    Eigen::Vector3d nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0.0) nrm.normalize();
    for (int k = 0; k < 3; ++k) write_f32_le(out, nrm[k]);
    for (const Eigen::Vector3d* v : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) write_f32_le(out, (*v)[k]);
    out.write("\0\0", 2);
  }
  if (!out) fail(path, "write failed");
}

TriangleMesh load_mesh_file(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return load_obj(path);
  if (ext == ".stl") return load_stl(path);
  fail(path, "unknown extension '" + ext + "' (expected .obj or .stl)");
}

bool is_closed(const TriangleMesh& mesh) {
  // Directed edges: a closed, consistently oriented surface uses each (a, b) once and its
  // reverse (b, a) once.
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto rev = directed.find({edge.second, edge.first});
    if (rev == directed.end() || rev->second != 1) return false;
  }
  return !mesh.triangles.empty();
}

TriangleMesh apply_pose(const TriangleMesh& mesh, const MeshPose& pose) {
  validate(pose);
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) out.vertices.push_back(pose.translation_m + pose.R * (pose.scale * v));
  out.triangles = mesh.triangles;
  if (pose.R.determinant() < 0.0)
    for (Eigen::Vector3i& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

std::string resolve_data_path(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(path)) return path;
  std::string tried = "'" + path + "'";
  if (fs::path(path).is_relative()) {
    for (const char* dir : {GEOFLIGHT_SOURCE_DATA_DIR, GEOFLIGHT_INSTALL_DATA_DIR}) {
      const fs::path p = fs::path(dir) / path;
      if (fs::exists(p)) return p.string();
      tried += ", '" + p.string() + "'";
    }
  }
  throw GeometryError("mesh file '" + path + "': not found (looked at " + tried + ")");
}

MeshShape load_mesh(const MeshFileSpec& spec) {
  const std::string file = resolve_data_path(spec.path);
  MeshShape shape;
  shape.mesh = apply_pose(load_mesh_file(file), spec.pose);
  validate_mesh(shape.mesh, file);
  shape.source = file;
  shape.closed = is_closed(shape.mesh);
  return shape;
}

}  // namespace geoflight::world
