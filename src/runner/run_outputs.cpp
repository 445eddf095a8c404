// What uav_sim and the Python package show and write of a flight: the progress bar, and the
// flight's files.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "geoflight/runner/runner.hpp"

namespace geoflight::sim {
namespace {
namespace fs = std::filesystem;

/// Writes `text` to `p` through a sibling temporary file and a rename (atomic on POSIX).
void write_file(const fs::path& p, std::string_view text) {
  fs::path tmp = p;
  tmp += ".part";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw std::runtime_error("cannot write " + p.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) throw std::runtime_error("cannot write " + p.string() + " (" + ec.message() + ")");
}

std::string points_csv(const std::vector<Eigen::Vector3d>& pts) {
  std::string text = "x_m,y_m,z_m\n";
  char buf[120];
  for (const auto& p : pts) {
    const int n = std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f\n", p.x(), p.y(), p.z());
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

// t_s (the time of the scan, 10 digits as log.csv) before each point.
std::string timed_points_csv(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& t_s) {
  std::string text = "t_s,x_m,y_m,z_m\n";
  char buf[160];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d& p = pts[i];
    const int n = std::snprintf(buf, sizeof buf, "%.10g,%.4f,%.4f,%.4f\n", i < t_s.size() ? t_s[i] : 0.0, p.x(), p.y(),
                                p.z());
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

std::string map_history_csv(const std::vector<MapChange>& changes) {
  std::string text = "t_s,x_m,y_m,z_m,occupied\n";
  char buf[160];
  for (const MapChange& c : changes) {
    const int n = std::snprintf(buf, sizeof buf, "%.10g,%.4f,%.4f,%.4f,%d\n", c.t_s, c.center_m.x(), c.center_m.y(),
                                c.center_m.z(), c.occupied ? 1 : 0);
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace

std::string progress_bar(double f, double elapsed_s) {
  const int width = 30, filled = static_cast<int>(f * width);
  const double eta = f > 0 ? elapsed_s * (1.0 - f) / f : 0.0;
  char line[128];
  std::snprintf(line, sizeof line, "\r[%.*s%*s] %3.0f%%  ETA %5.1f s%s", filled, "==============================",
                width - filled, "", 100.0 * f, eta, f >= 1.0 ? "\n" : "");
  return line;
}

void write_outputs(const RunResult& r, const std::string& out_dir) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + " (" + ec.message() + ")");
  write_file(dir / "log.csv", r.log.text());
  write_file(dir / "summary.json", r.summary.to_json());
  if (!r.scene.empty()) write_file(dir / "scene.json", r.scene);
  if (!r.map_voxels.empty()) write_file(dir / "map_voxels.csv", points_csv(r.map_voxels));
  if (!r.lidar_hits.empty()) write_file(dir / "lidar_hits.csv", timed_points_csv(r.lidar_hits, r.lidar_hit_times_s));
  if (!r.map_history.empty()) write_file(dir / "map_history.csv", map_history_csv(r.map_history));
}

void write_scenario(const scenario::Scenario& sc, const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + p.parent_path().string() + " (" + ec.message() + ")");
  write_file(p, sc.resolved_yaml);
}

}  // namespace geoflight::sim
