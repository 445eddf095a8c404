// libFuzzer target: the mesh loaders on arbitrary bytes. The first byte picks the format
// (even: .obj, odd: .stl); the rest is written to a temporary file of that extension and
// loaded through load_mesh_file. The load must either succeed or throw (GeometryError, or at
// worst another std::exception); anything else is a bug in the loader.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "geoflight/world/mesh_io.hpp"

namespace {

/// One file per process and extension, rewritten for every input.
std::string temp_path(const char* ext) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/geoflight_fuzz_mesh_" + std::to_string(getpid()) + ext;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::string obj = temp_path(".obj");
  static const std::string stl = temp_path(".stl");
  static const bool cleanup = [] {
    std::atexit([] {
      std::remove(obj.c_str());
      std::remove(stl.c_str());
    });
    return true;
  }();
  (void)cleanup;
  const std::string& path = (data[0] & 1u) ? stl : obj;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    if (!out) std::abort();  // the harness itself failed, not the loader
  }
  geoflight::world::TriangleMesh mesh;
  try {
    mesh = geoflight::world::load_mesh_file(path);
  } catch (const geoflight::world::GeometryError&) {
    return 0;  // the expected way to reject a file
  } catch (const std::exception&) {
    return 0;  // tolerated: std::exception derived
  }
  // What a loader returns must be valid: validate_mesh throwing here is a loader bug.
  try {
    geoflight::world::validate_mesh(mesh, path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_mesh: loader returned an invalid mesh: %s\n", e.what());
    std::abort();
  }
  return 0;
}
