// uav_sim: fly a scenario file and write log.csv and summary.json.
// Exit codes: 0 mission succeeded, 1 flight failed, 2 bad input.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

namespace {

/// A progress bar with ETA on stderr, for runs longer than a second.
struct Progress {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  bool shown = false;
  void operator()(double f) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (el < 1.0 && !shown) return;
    shown = true;
    std::fputs(geoflight::sim::progress_bar(f, el).c_str(), stderr);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uav_sim: fly a geoflight scenario (NED frame) and write log.csv and summary.json"};
  std::string scenario_arg, out_dir = "out";
  std::vector<std::string> overrides;
  double duration = -1.0;
  bool quiet = false;
  app.add_option("--scenario,-s", scenario_arg, "scenario file, or a bare name found in the data directory")->required();
  app.add_option("--out,-o", out_dir, "output directory (created)")->capture_default_str();
  app.add_option("--set", overrides, "override a scenario value: key.path=value (repeatable)");
  app.add_option("--duration", duration, "simulated time in s (default: the scenario's)");
  app.add_flag("--quiet,-q", quiet, "no progress bar and no summary on stderr");
  bool plot = false;
  app.add_flag("--plot", plot, "render PNG figures into OUT/plots with scripts/plot_flight.py (matplotlib)");
  std::string scenario_out;
  app.add_option("--write-scenario", scenario_out,
                 "write the scenario as flown (overrides applied, a generate: section drawn) to this file, "
                 "before the flight; it flies the same flight again");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  geoflight::scenario::Scenario sc;
  try {
    sc = geoflight::scenario::load_scenario(geoflight::scenario::resolve_scenario_path(scenario_arg), overrides);
  } catch (const std::exception& e) {
    std::cerr << "uav_sim: " << e.what() << "\n";
    return 2;
  }

  // A generated world is plotted from its drawn obstacles: the file itself has only generate:.
  if (scenario_out.empty() && plot && sc.world_seed) scenario_out = (std::filesystem::path(out_dir) / "scenario.yaml").string();
  if (!scenario_out.empty()) {
    try {
      geoflight::sim::write_scenario(sc, scenario_out);
    } catch (const std::exception& e) {
      std::cerr << "uav_sim: " << e.what() << "\n";
      return 2;
    }
  }

  geoflight::sim::RunOptions opts;
  Progress progress;
  if (!quiet) opts.progress = std::ref(progress);
  opts.duration_s = duration;
  geoflight::sim::RunResult r;
  try {
    r = geoflight::sim::run(sc, opts);
  } catch (const std::exception& e) {  // set-up errors (meshes, planner parameters)
    std::cerr << "uav_sim: " << sc.source_file << ": " << e.what() << "\n";
    return 2;
  }
  try {
    geoflight::sim::write_outputs(r, out_dir);
  } catch (const std::exception& e) {
    std::cerr << "uav_sim: " << e.what() << "\n";
    return 2;
  }
  const auto& s = r.summary;
  if (plot) {
    // The plotting script sits in the source tree's scripts/ or the install's share/geoflight/.
    namespace fs = std::filesystem;
    std::string script;
    for (const fs::path& p : {fs::path(GEOFLIGHT_SOURCE_DIR) / "scripts" / "plot_flight.py",
                              fs::path(GEOFLIGHT_INSTALL_DATA_DIR) / "plot_flight.py"})
      if (fs::exists(p)) script = p.string();
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string& plotted = scenario_out.empty() ? sc.source_file : scenario_out;
    const std::string cmd = python + " '" + script + "' '" + out_dir + "' --scenario '" + plotted + "'";
    if (script.empty() || std::system(cmd.c_str()) != 0) std::cerr << "uav_sim: plotting failed (" << cmd << ")\n";
  }
  if (!quiet) {
    std::fprintf(stderr,
                 "%s: %s  goals %d/%d  final error %.4f m  max error %.4f m  collisions %d  "
                 "min clearance %s  real-time factor %.0f\n",
                 s.scenario.c_str(), s.status.c_str(), s.goals_reached, s.goals_total, s.final_position_error_m,
                 s.max_position_error_m, s.collisions,
                 s.min_clearance_m ? (std::to_string(*s.min_clearance_m) + " m").c_str() : "n/a", s.real_time_factor);
    if (!s.success()) std::fprintf(stderr, "  why: %s\n", s.status_detail.c_str());
  }
  return s.success() ? 0 : 1;
}
