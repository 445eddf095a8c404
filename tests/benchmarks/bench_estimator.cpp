// One step of the r-order momentum wrench estimator (eqs. 23-26) for r = 1, 4, 6, 8, in double
// (BM_WrenchEstimatorStep) and in float (BM_WrenchEstimatorStepFloat).
// Target: <= 100 ns for r = 4. Also counts heap allocations inside the step (must be 0).
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "allocation_counter.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/math/so3.hpp"

namespace ge = geoflight::estimation;

/// The ArDrone's mass and inertia, the order from the benchmark's argument, 10 rad/s cut-off.
static ge::WrenchEstimatorParams ardrone_params(const benchmark::State& state) {
  ge::WrenchEstimatorParams p;
  p.mass_kg = 1.52;
  p.inertia_kgm2 = Eigen::Vector3d(0.0347563, 0.0458929, 0.0977).asDiagonal();
  p.order = static_cast<int>(state.range(0));
  p.cutoff_radps = 10.0;
  return p;
}

// One step in scalar S (double: WrenchEstimator, float: WrenchEstimatorF), the same samples
// rounded to S.
template <class S>
static void wrench_estimator_step(benchmark::State& state) {
  ge::WrenchEstimatorParams p = ardrone_params(state);
  p.nominal_dt_s = 1e-3;
  ge::WrenchEstimatorT<S> est(p);
  const S dt = static_cast<S>(1e-3);
  // Two alternating, slightly different samples so that nothing is constant-folded.
  ge::WrenchEstimatorInputT<S> in[2];
  for (int i = 0; i < 2; ++i) {
    in[i].velocity_world_mps = Eigen::Vector3d(0.1 * i, -0.2, 0.3).cast<S>();
    in[i].omega_body_radps = Eigen::Vector3d(0.5, -0.3 * i, 1.2).cast<S>();
    in[i].R_body_to_world = geoflight::math::rotation_from_euler(0.1, -0.05 * i, 0.3).cast<S>();
    in[i].thrust_N = static_cast<S>(14.9 + 0.01 * i);
    in[i].torque_body_Nm = Eigen::Vector3d(0.01, 0.0, -0.002 * i).cast<S>();
  }
  est.update(in[1], dt);
  int k = 0;
  const long before = g_allocations.load();
  for (auto _ : state) {
    est.update(in[k], dt);
    k ^= 1;
    benchmark::DoNotOptimize(est.wrench().data());
    benchmark::ClobberMemory();
  }
  const long allocations = g_allocations.load() - before;
  state.counters["heap_allocs"] = static_cast<double>(allocations);
  if (allocations != 0) state.SkipWithError("the estimator step allocated on the heap");
  if (est.status() != ge::EstimatorStatus::kOk) state.SkipWithError("estimator rejected a sample");
}
static void BM_WrenchEstimatorStep(benchmark::State& state) { wrench_estimator_step<double>(state); }
BENCHMARK(BM_WrenchEstimatorStep)->Arg(1)->Arg(4)->Arg(6)->Arg(8);
static void BM_WrenchEstimatorStepFloat(benchmark::State& state) { wrench_estimator_step<float>(state); }
BENCHMARK(BM_WrenchEstimatorStepFloat)->Arg(1)->Arg(4)->Arg(6)->Arg(8);

// The one-off cost paid when dt changes (or on the first step): the matrix exponential.
static void BM_WrenchEstimatorRediscretise(benchmark::State& state) {
  ge::WrenchEstimator est(ardrone_params(state));
  ge::WrenchEstimatorInput in;
  in.thrust_N = 14.9;
  est.update(in, 1e-3);
  double dt[2] = {1e-3, 1.001e-3};
  int k = 0;
  for (auto _ : state) {
    est.update(in, dt[k]);
    k ^= 1;
    benchmark::DoNotOptimize(est.wrench().data());
  }
}
BENCHMARK(BM_WrenchEstimatorRediscretise)->Arg(4);

BENCHMARK_MAIN();
