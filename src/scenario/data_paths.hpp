#pragma once
// Where the loader finds files a scenario names: the data directory (GEOFLIGHT_DATA_DIR, the
// source tree's data/, the install's share/geoflight) and mesh files relative to the scenario.

#include <string>

namespace geoflight::scenario::detail {

struct FileLookup {
  std::string path;   ///< the file found; empty when none was
  std::string tried;  ///< every place looked at, quoted, for the error message
};

/// A relative mesh path is looked for beside the scenario file first, then in the current
/// directory, then in each data directory (GEOFLIGHT_DATA_DIR when set, the source tree's
/// data/, the install's). An absolute path is taken as it is.
FileLookup find_mesh_file(const std::string& path, const std::string& scenario_file);

}  // namespace geoflight::scenario::detail
