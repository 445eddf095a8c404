// Timing of the flight loop's step calls on one core: controller (outer + inner +
// allocation), one RK4 plant step, one full 1 kHz closed-loop step, and the latency
// distribution of 1e6 loop steps (p50, p99, p99.9, max in ns).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

using namespace geoflight;

namespace {
struct Fixture {
  model::QuadrotorParams v = model::ardrone();
  control::GeometricController ctrl{v, control::ControllerParams{}};
  model::Allocator alloc{v};
  sim::QuadrotorSim plant{v, sim::SimParams{}};
  trajectory::MinJerkTrajectory traj{{0.0, 15.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d(10, 10, -10)}, {0.0, 0.0}};
  long long k = 0;
  Fixture() {
    state::RigidBodyState x0;
    x0.p.z() = -1.0;
    x0.rotor_speed_radps.setConstant(660.0);
    plant.reset(x0);
  }
  void loop_step() {
    const double t = 1e-3 * static_cast<double>(k++ % 15000);
    const state::FlatReference ref = traj.evaluate(t);
    const control::ControllerOutput& out = ctrl.update(plant.state(), ref);
    plant.step(alloc.allocate(out.wrench).speed_radps);
  }
};
}  // namespace

static void BM_ControllerStep(benchmark::State& state) {
  Fixture f;
  for (int i = 0; i < 3000; ++i) f.loop_step();  // a state in flight, not at rest
  const state::RigidBodyState x = f.plant.state();
  state::FlatReference ref = f.traj.evaluate(3.0);
  double wiggle = 0.0;
  for (auto _ : state) {
    ref.p.x() += (wiggle = -wiggle + 1e-9);  // defeat hoisting
    const control::ControllerOutput& out = f.ctrl.update(x, ref);
    const model::AllocationResult r = f.alloc.allocate(out.wrench);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ControllerStep);

static void BM_Rk4Step(benchmark::State& state) {
  Fixture f;
  const model::RotorVector cmd(655.0, 662.0, 658.0, 661.0);
  for (auto _ : state) {
    f.plant.step(cmd);
    benchmark::DoNotOptimize(f.plant.state());
    if (f.plant.state().p.z() < -1e3) f.plant.reset(state::RigidBodyState{});
  }
}
BENCHMARK(BM_Rk4Step);

static void BM_ClosedLoopStep(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    f.loop_step();
    benchmark::DoNotOptimize(f.plant.state());
  }
}
BENCHMARK(BM_ClosedLoopStep);

static void BM_LoopLatencyDistribution(benchmark::State& state) {
  for (auto _ : state) {
    Fixture f;
    constexpr int n = 1000000;
    std::vector<double> ns(n);
    for (int i = 0; i < n; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      f.loop_step();
      ns[i] = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(ns.begin(), ns.end());
    state.counters["p50_ns"] = ns[n / 2];
    state.counters["p99_ns"] = ns[static_cast<std::size_t>(0.99 * n)];
    state.counters["p99.9_ns"] = ns[static_cast<std::size_t>(0.999 * n)];
    state.counters["max_ns"] = ns.back();
  }
}
BENCHMARK(BM_LoopLatencyDistribution)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
