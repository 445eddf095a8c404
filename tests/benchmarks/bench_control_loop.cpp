// Timing of the flight loop's step calls on one core: controller (outer + inner +
// allocation) on one fixed state, on a ring of states recorded from a demanding flight (in
// double and in float) and on a ring at the vehicle's limits, one RK4 plant step (also with
// every aerodynamic model on), one full 1 kHz closed-loop step, and the latency distributions
// of 1e6 ring controller steps and of 1e6 loop steps (p50, p99, p99.9, max in ns).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

#include "../core/fixtures.hpp"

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

// Rings of states and references that differ in every field the controller reads from one
// cycle to the next: stepping through them, nothing the controller caches (the heading's
// sin/cos, the last R_d) is reused, as in flight. 1024 cases (320 KiB) stay in L2.
struct RingCase {
  state::RigidBodyState x;
  state::FlatReference ref;
};
constexpr std::size_t kRingSize = 1024;

// What a demanding flight feeds the controller: the states and references of a closed-loop
// flight through 41 random waypoints 2.5 s apart (10 m legs, the heading turning up to 135
// degrees a leg), recorded every 71 ms, so that consecutive cases are far apart in time.
// Up to 9.3 m/s, 41 degrees of tilt, 1.8 rad/s of yaw rate, 2 rad/s of body rate; 15 % of
// its cases saturate the rotors (the counter `saturated_pct`), against 0-3 % in the shipped
// scenarios.
std::vector<RingCase> fly_flight_ring() {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> t, yaw;
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(2.5 * k);
    p.push_back(k == 0 ? Eigen::Vector3d(0.0, 0.0, -3.0) : Eigen::Vector3d(10.0 * u(rng), 10.0 * u(rng), -3.0 + 2.0 * u(rng)));
    yaw.push_back(k == 0 ? 0.0 : 0.75 * math::kPi * u(rng));
  }
  const trajectory::MinJerkTrajectory traj(t, p, yaw);
  Fixture f;
  state::RigidBodyState x0;
  x0.p = p[0];
  x0.rotor_speed_radps.setConstant(660.0);
  f.plant.reset(x0);
  std::vector<RingCase> ring;
  for (long k = 0; ring.size() < kRingSize; ++k) {
    const state::FlatReference ref = traj.evaluate(1e-3 * static_cast<double>(k));
    if (k % 71 == 0) ring.push_back({f.plant.state(), ref});
    const control::ControllerOutput& out = f.ctrl.update(f.plant.state(), ref);
    const model::AllocationResult r = f.alloc.allocate(out.wrench);
    f.ctrl.set_achieved_thrust(r.achieved.u_T_N);
    f.plant.step(r.speed_radps);
  }
  return ring;
}

// Flown once per process (82 000 steps): the three benchmarks that step through it, each
// called several times by the library, share it.
const std::vector<RingCase>& flight_ring() {
  static const std::vector<RingCase> ring = fly_flight_ring();
  return ring;
}

// The vehicle at its limits: position and velocity errors of metres and m/s, tilts up to 35
// degrees at any heading whatever the reference's, body rates, and references with
// acceleration, jerk, snap, yaw rate and yaw acceleration. Nearly every case asks for more
// torque than the rotors have, so the tilt and thrust guards and the allocator's limited
// path run in 99 % of its cycles.
std::vector<RingCase> saturated_ring() {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) { return Eigen::Vector3d(scale * u(rng), scale * u(rng), scale * u(rng)); };
  std::vector<RingCase> ring(kRingSize);
  for (RingCase& c : ring) {
    c.ref.p = vec(20.0);
    c.ref.v = vec(3.0);
    c.ref.a = vec(3.0);
    c.ref.j = vec(5.0);
    c.ref.s = vec(10.0);
    c.ref.yaw = math::kPi * u(rng);
    c.ref.yaw_rate = u(rng);
    c.ref.yaw_acc = 2.0 * u(rng);
    c.x.p = c.ref.p + vec(3.0);
    c.x.v = c.ref.v + vec(2.0);
    const Eigen::Vector3d tilt(0.6 * u(rng), 0.6 * u(rng), 0.0);
    c.x.R = math::rotation_from_euler(tilt.x(), tilt.y(), math::kPi * u(rng));
    c.x.omega = vec(2.0);
    c.x.rotor_speed_radps.setConstant(660.0);
  }
  return ring;
}

// The controller and allocation step on a ring: what a flight pays per cycle. The counter
// saturated_pct is the share of the ring's cases whose allocation saturated.
void ring_steps(benchmark::State& state, const std::vector<RingCase>& ring) {
  Fixture f;
  std::size_t i = 0, saturated = 0;
  for (const RingCase& c : ring) saturated += f.alloc.allocate(f.ctrl.update(c.x, c.ref).wrench).saturated();
  for (auto _ : state) {
    const RingCase& c = ring[i];
    i = (i + 1) & (ring.size() - 1);
    const control::ControllerOutput& out = f.ctrl.update(c.x, c.ref);
    const model::AllocationResult r = f.alloc.allocate(out.wrench);
    benchmark::DoNotOptimize(r);
  }
  state.counters["saturated_pct"] = 100.0 * static_cast<double>(saturated) / static_cast<double>(ring.size());
}
}  // namespace

static void BM_ControllerStepRing(benchmark::State& state) { ring_steps(state, flight_ring()); }
BENCHMARK(BM_ControllerStepRing);

static void BM_ControllerStepRingSaturated(benchmark::State& state) { ring_steps(state, saturated_ring()); }
BENCHMARK(BM_ControllerStepRingSaturated);

// The flight ring through the single-precision controller and allocator (the ring converted
// to float once, outside the timing), as a float flight computer runs them.
static void BM_ControllerStepRingFloat(benchmark::State& state) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricControllerF ctrl(v, control::ControllerParams{});
  const model::AllocatorF alloc(v);
  std::vector<state::RigidBodyStateF> xs;
  std::vector<state::FlatReferenceF> refs;
  for (const RingCase& c : flight_ring()) {
    xs.push_back(c.x.cast<float>());
    refs.push_back(c.ref.cast<float>());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const control::ControllerOutputF& out = ctrl.update(xs[i], refs[i]);
    i = (i + 1) & (xs.size() - 1);
    const model::AllocationResultF r = alloc.allocate(out.wrench);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ControllerStepRingFloat);

// Each of 1e6 ring steps timed alone with steady_clock. clock_ns is the median of an empty
// timed interval, the clock's own share of every sample (not subtracted).
static void ring_latency(benchmark::State& state, const std::vector<RingCase>& ring) {
  for (auto _ : state) {
    Fixture f;
    constexpr int n = 1000000;
    std::vector<double> ns(n), empty(100000);
    for (double& e : empty) {
      const auto t0 = std::chrono::steady_clock::now();
      e = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    for (int k = 0; k < n; ++k) {
      const RingCase& c = ring[static_cast<std::size_t>(k) & (ring.size() - 1)];
      const auto t0 = std::chrono::steady_clock::now();
      const control::ControllerOutput& out = f.ctrl.update(c.x, c.ref);
      const model::AllocationResult r = f.alloc.allocate(out.wrench);
      benchmark::DoNotOptimize(r);
      ns[k] = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(ns.begin(), ns.end());
    std::sort(empty.begin(), empty.end());
    state.counters["p50_ns"] = ns[n / 2];
    state.counters["p99_ns"] = ns[static_cast<std::size_t>(0.99 * n)];
    state.counters["p99.9_ns"] = ns[static_cast<std::size_t>(0.999 * n)];
    state.counters["max_ns"] = ns.back();
    state.counters["clock_ns"] = empty[empty.size() / 2];
  }
}

static void BM_ControllerStepRingLatency(benchmark::State& state) { ring_latency(state, flight_ring()); }
BENCHMARK(BM_ControllerStepRingLatency)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

static void BM_ControllerStepRingSaturatedLatency(benchmark::State& state) { ring_latency(state, saturated_ring()); }
BENCHMARK(BM_ControllerStepRingSaturatedLatency)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

// The step on one fixed state (a flight at 3 s): kept for comparison with earlier
// measurements; the cached heading makes it flattering (issue 17).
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

// Plant steps at a fixed rotor command, restarted should the vehicle climb 1 km.
static void rk4_steps(benchmark::State& state, sim::QuadrotorSim& plant) {
  const model::RotorVector cmd(655.0, 662.0, 658.0, 661.0);
  for (auto _ : state) {
    plant.step(cmd);
    benchmark::DoNotOptimize(plant.state());
    if (plant.state().p.z() < -1e3) plant.reset(state::RigidBodyState{});
  }
}

static void BM_Rk4Step(benchmark::State& state) {
  Fixture f;
  rk4_steps(state, f.plant);
}
BENCHMARK(BM_Rk4Step);

// The same step with every aerodynamic model on (docs/aerodynamics.md): rotor drag, body
// drag, ground effect, a mean wind with its height profile, a gust and Dryden turbulence
// (sampled at wind.update_rate_hz, 100 Hz). Issue 21 holds it within 1.5x of BM_Rk4Step.
static void BM_Rk4StepAerodynamics(benchmark::State& state) {
  Fixture f;
  const sim::AeroParams a = test::every_aero_model();
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(5.0, 0.0, 0.0);
  w.profile_reference_height_m = 6.096;
  w.gust_count = 1;
  w.gusts[0] = {0.0, 1e9, Eigen::Vector3d(2.0, 1.0, 0.0)};  // active at every stage
  w.dryden.enabled = true;
  if (f.plant.set_aerodynamics(a, w)) state.SkipWithError("aerodynamics refused");
  rk4_steps(state, f.plant);
}
BENCHMARK(BM_Rk4StepAerodynamics);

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
