// Loads a scenario through the installed geoflight::world and flies it briefly.
// Usage: world_consumer SCENARIO_FILE. Exit 0 when the run ends without divergence or collision.

#include <cstdio>
#include <exception>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/runner/runner.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: world_consumer SCENARIO_FILE\n");
    return 2;
  }
  try {
    const geoflight::scenario::Scenario sc = geoflight::scenario::load_scenario(argv[1]);
    geoflight::sim::RunOptions options;
    options.duration_s = 1.0;
    const geoflight::sim::RunResult r = geoflight::sim::run(sc, options);
    std::printf("world_consumer: %s: %s after %.3f s, %zu log columns\n", sc.name.c_str(),
                r.summary.status.c_str(), r.summary.sim_time_s, r.log.columns().size());
    return r.summary.status == "diverged" || r.summary.status == "collision" ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "world_consumer: %s\n", e.what());
    return 2;
  }
}
