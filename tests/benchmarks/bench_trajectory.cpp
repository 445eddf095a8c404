// MinJerkTrajectory on the APF planner's output size: 3000 waypoints, one every 10 ms.
// evaluate() must not allocate; construction may (it is timed separately).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "allocation_counter.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace {

struct Waypoints {
  std::vector<double> t, yaw;
  std::vector<Eigen::Vector3d> p;
};

Waypoints apf_like(int n) {
  Waypoints w;
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k, s = t / (0.01 * n);
    w.t.push_back(t);
    w.p.emplace_back(10.0 * s + 0.5 * std::sin(7.0 * s), 10.0 * s - 0.3 * std::sin(5.0 * s), -10.0 * s);
    w.yaw.push_back(0.2 * std::sin(3.0 * s));
  }
  return w;
}
}  // namespace


static void BM_MinJerkEvaluate(benchmark::State& state) {
  const Waypoints w = apf_like(static_cast<int>(state.range(0)));
  const geoflight::trajectory::MinJerkTrajectory traj(w.t, w.p, w.yaw);
  // A 1 kHz sweep over the whole trajectory, wrapping around.
  const double t_end = traj.end_time();
  double t = 0.0;
  const long before = g_allocations.load();
  for (auto _ : state) {
    const geoflight::state::FlatReference r = traj.evaluate(t);
    benchmark::DoNotOptimize(r);
    t += 1e-3;
    if (t > t_end) t = 0.0;
  }
  const long allocations = g_allocations.load() - before;
  state.counters["heap_allocs"] = static_cast<double>(allocations);
  if (allocations != 0) state.SkipWithError("evaluate() allocated on the heap");
}
BENCHMARK(BM_MinJerkEvaluate)->Arg(3000);

static void BM_MinJerkBuild(benchmark::State& state) {
  const Waypoints w = apf_like(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    geoflight::trajectory::MinJerkTrajectory traj(w.t, w.p, w.yaw);
    benchmark::DoNotOptimize(traj);
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_MinJerkBuild)->Arg(300)->Arg(3000)->Arg(30000)->Unit(benchmark::kMicrosecond)->Complexity();

BENCHMARK_MAIN();
