#include "data_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "geoflight/scenario/scenario.hpp"

namespace geoflight::scenario {
namespace fs = std::filesystem;
namespace {

/// GEOFLIGHT_DATA_DIR when it names a directory, the source tree's data/ when it exists, the
/// install's share/geoflight: in that order.
std::vector<fs::path> data_directories() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("GEOFLIGHT_DATA_DIR"); env && fs::is_directory(env)) dirs.emplace_back(env);
  if (fs::is_directory(GEOFLIGHT_SOURCE_DATA_DIR)) dirs.emplace_back(GEOFLIGHT_SOURCE_DATA_DIR);
  dirs.emplace_back(GEOFLIGHT_INSTALL_DATA_DIR);
  return dirs;
}

}  // namespace

std::string data_directory() { return data_directories().front().string(); }

std::string resolve_scenario_path(const std::string& name) {
  if (fs::exists(name) || name.find('/') != std::string::npos) return name;
  const fs::path candidate = fs::path(data_directory()) / name;
  if (fs::exists(candidate)) return candidate.string();
  return name;  // let the open fail with the name the user gave
}

namespace detail {

FileLookup find_mesh_file(const std::string& path, const std::string& scenario_file) {
  const fs::path p(path);
  if (p.is_absolute()) return {fs::exists(p) ? path : "", "'" + path + "'"};
  std::vector<fs::path> candidates;
  const fs::path beside = fs::path(scenario_file).parent_path();
  if (!beside.empty()) candidates.push_back(beside / p);
  candidates.push_back(p);
  for (const fs::path& dir : data_directories()) candidates.push_back(dir / p);
  FileLookup out;
  for (const fs::path& c : candidates) {
    out.tried += (out.tried.empty() ? "'" : ", '") + c.string() + "'";
    if (fs::exists(c)) {
      out.path = c.string();
      return out;
    }
  }
  return out;
}

}  // namespace detail
}  // namespace geoflight::scenario
