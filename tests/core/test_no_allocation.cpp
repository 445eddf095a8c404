// The loop's step calls must not touch the heap. Every operator new (and, outside the
// sanitizers, which own malloc, every malloc) in this test binary is counted; the counter must
// not move across the step calls.

#include <gtest/gtest.h>

// This file is the allocator: new forwards to malloc and delete to free, on purpose.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

#include "fixtures.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GEOFLIGHT_ASAN 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(GEOFLIGHT_ASAN) && defined(__GLIBC__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  ++g_allocations;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
#endif

using namespace geoflight;

TEST(NoAllocation, LoopStepCallsDoNotTouchTheHeap) {
  // Set-up may allocate.
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController ctrl(v, control::ControllerParams{});
  const model::Allocator alloc(v);
  sim::QuadrotorSim plant(v, sim::SimParams{});
  sim::Disturbances dist;
  sim::DisturbanceTerm wind;
  wind.kind = sim::DisturbanceTerm::Kind::kWindDrag;
  wind.wind_mps = Eigen::Vector3d(2, 0, 0);
  wind.drag_coefficient_Ns2pm2 = 0.1;
  dist.add(wind);
  const trajectory::MinJerkTrajectory traj({0.0, 5.0, 10.0},
                                           {Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 1, -4), Eigen::Vector3d(5, 5, -5)},
                                           {0.0, 0.5, 1.0});
  estimation::WrenchEstimatorParams ep;
  ep.mass_kg = v.mass_kg;
  ep.inertia_kgm2 = v.inertia_kgm2;
  ep.order = 4;
  ep.cutoff_radps = 8.0;
  estimation::WrenchEstimator est(ep);
  planning::ApfParams apf;
  const Eigen::Vector3d obstacle(2.0, 1.0, -2.0);
  auto source = [&](const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) noexcept {
    planning::ObstacleInfluence o;
    o.eta_m = (q - obstacle).norm();
    o.nearest_m = obstacle;
    acc.add(o);
  };

  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const state::FlatReference ref = traj.evaluate(k * 1e-3);
    const control::ControllerOutput& out = ctrl.update(plant.state(), ref);
    const model::AllocationResult cmd = alloc.allocate(out.wrench);
    plant.step(cmd.speed_radps, dist);
    estimation::WrenchEstimatorInput in;
    in.velocity_world_mps = plant.state().v;
    in.omega_body_radps = plant.state().omega;
    in.R_body_to_world = plant.state().R;
    in.thrust_N = cmd.achieved.u_T_N;
    in.torque_body_Nm = cmd.achieved.tau_Nm;
    est.step(in, 1e-3);
    const planning::ApfForce F = planning::total_force(plant.state().p, Eigen::Vector3d(5, 5, -5), apf, source);
    sink += F.total.x() + est.force_world_N().z();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The per-cycle calls of the limits work: the shaped dynamic APF (with its guards, the lead
// bound and the local-minimum escape as its source), the ideal-actuator plant step, the
// controller's achieved-thrust input, and the mass estimator.
TEST(NoAllocation, ShapedPlannerIdealPlantAndEstimatorStepsDoNotTouchTheHeap) {
  const model::QuadrotorParams v = model::ardrone();
  const model::FlightEnvelope env = model::flight_envelope(v, {});
  control::ControllerParams cp;
  cp.thrust_max_N = INFINITY;
  cp.torque_max_Nm.setConstant(INFINITY);
  control::GeometricController ctrl(v, cp);
  sim::QuadrotorSim plant(v, sim::SimParams{});
  planning::DynamicApfParams dp;
  dp.max_speed_mps = 1.5;
  dp.shaper.max_acceleration_mps2 = env.max_acceleration_mps2;
  dp.shaper.max_jerk_mps3 = env.max_jerk_mps3;
  dp.shaper.max_snap_mps4 = env.max_snap_mps4;
  dp.shaper.design_step_mps = 1.5;
  dp.reference_clearance_m = 0.3;
  dp.ground_clearance_m = 0.25;
  dp.max_lead_m = 1.0;
  dp.hold_when_stuck = true;
  planning::DynamicApf apf(dp);
  apf.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d(6, 0, -1));
  const Eigen::Vector3d obstacle(3.0, 0.0, -1.0);
  auto source = [&](const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) noexcept {
    planning::ObstacleInfluence o;
    o.eta_m = (q - obstacle).norm() - 0.5;
    o.nearest_m = obstacle;
    acc.add(o);
  };
  planning::LocalMinimumEscape<decltype(source)> escape(source, dp.apf);
  estimation::MassEstimatorParams mp;
  mp.nominal_mass_kg = v.mass_kg;
  estimation::MassEstimator mass(mp);
  planning::ReferenceShaper shaper(dp.shaper);
  shaper.reset(Eigen::Vector3d::Zero());

  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 5000; ++k) {
    if (k % 10 == 0) {
      const Eigen::Vector3d& p = plant.state().p;
      escape.update(apf.apf_point(), apf.goal(), 0.01);
      apf.step(apf.apf_point(), 0.01, escape, 0.0, &p);
      if (k == 3000) apf.set_stuck();
      shaper.track(Eigen::Vector3d(1, 2, -3), Eigen::Vector3d(0.5, 0, 0), 0.01);
    }
    const state::FlatReference ref = apf.reference_at((k % 10) * 1e-3);
    const control::ControllerOutput& out = ctrl.update(plant.state(), ref);
    ctrl.set_achieved_thrust(out.wrench.u_T_N);
    plant.step_wrench(out.wrench, state::ExternalWrench{});
    mass.update(Eigen::Vector3d(0, 0, 0.5), 1e-3);
    sink += ref.a.norm() + shaper.state().v.x() + mass.raw_mass_kg() + shaper.stopping_speed(0.5);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(apf.guard_cycles() + static_cast<long long>(apf.holding()), 0) << "the guards were not exercised";
  // The counter does count: a std::vector must register.
  const long probe = g_allocations.load();
  std::vector<double> v_probe(100);
  EXPECT_GT(g_allocations.load(), probe);
}

// The rest of the core's per-cycle calls: the controller's two loops called at their own rates,
// its attitude mode and its estimator and mass inputs; the allocation's forward map; the plant
// with an external wrench and a rotor fault; the force filter of eq. (30); the stuck monitor and
// the escape's state machine while it circulates; the shaper's own step, stop and re-seat; the
// surface-point source; the dynamic APF's goal switch.
TEST(NoAllocation, TheRemainingPerCycleCallsOfTheCoreDoNotTouchTheHeap) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController ctrl(v, control::ControllerParams{});
  const model::Allocator alloc(v);
  sim::QuadrotorSim plant(v, sim::SimParams{});
  planning::ForceFilter filter(planning::AlphaSchedule::authors_1khz());
  planning::StuckMonitor stuck(planning::StuckParams{});
  stuck.reset(0.0, 5.0);
  planning::LocalMinimumEscapeCore escape;
  const Eigen::Vector3d goal(8.0, 0.0, -1.0), q_wall(3.2, 0.0, -1.0);
  escape.reset(0.0, q_wall, goal);
  planning::ReferenceShaperParams sp;
  sp.max_acceleration_mps2 = 2.0;
  sp.max_jerk_mps3 = 10.0;
  sp.max_snap_mps4 = 40.0;
  sp.design_step_mps = 1.0;
  planning::ReferenceShaper shaper(sp);
  shaper.reset(Eigen::Vector3d::Zero());
  const planning::SurfacePointSource points({{2.0, 0.0, -1.0}, {2.0, 0.5, -1.0}, {2.0, -0.5, -1.0}},
                                            planning::RepulsiveParams{}, 0.25);
  planning::DynamicApfParams dp;
  dp.max_speed_mps = 1.0;
  planning::DynamicApf apf(dp);
  apf.reset(Eigen::Vector3d::Zero(), goal);
  state::ExternalWrench gust;
  gust.f_e_N = Eigen::Vector3d(0.3, -0.2, 0.1);
  model::RotorVector health = model::RotorVector::Ones();
  health(2) = 0.8;

  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k;
    state::FlatReference ref;
    ref.p = Eigen::Vector3d(0.5 * std::sin(t), 0.0, -1.0);
    if (k % 10 == 0) ctrl.update_outer(plant.state(), ref);
    ctrl.set_compensation(gust.f_e_N, Eigen::Vector3d::Zero());
    ctrl.set_mass(v.mass_kg);
    const control::ControllerOutput& out =
        k % 500 < 400 ? ctrl.update_inner(plant.state())
                      : ctrl.update_attitude(plant.state(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Zero(), v.mass_kg * v.gravity_mps2);
    const model::AllocationResult cmd = alloc.allocate(out.wrench);
    if (k == 1000) plant.set_rotor_effectiveness(health);
    plant.step(cmd.speed_radps, gust);
    const state::Wrench back = alloc.wrench_from_speeds(cmd.speed_radps);
    const Eigen::Vector3d& f = filter.update(Eigen::Vector3d(1.0, 0.0, 0.0), t);
    // In front of a wall (repulsion -x balancing the attraction): detected, then circulating.
    const Eigen::Vector3d f_att = 0.5 * (goal - q_wall).normalized(), f_rep(-0.5, 0.0, 0.0);
    escape.update(t, q_wall, goal, f_att, f_rep);
    const Eigen::Vector3d vortex = escape.vortex(f_att, f_rep, 0.5, 5.5);
    const bool is_stuck = stuck.update(t, 5.0, 0.0);
    shaper.step(Eigen::Vector3d(0.5, 0.0, 0.0), 1e-3);
    if (k == 1500) shaper.stop_along(Eigen::Vector3d(1.0, 0.0, 0.0));
    if (k == 2000) shaper.set_position(Eigen::Vector3d(1.0, 0.0, -1.0));
    if (k % 10 == 0) apf.step(apf.apf_point(), 0.01, points);
    if (k == 2500) apf.set_goal(Eigen::Vector3d(0.0, 4.0, -2.0));
    sink += back.u_T_N + f.x() + vortex.norm() + static_cast<double>(is_stuck) + shaper.state().p.x() +
            apf.state().p_d.x();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GE(escape.local_minima_detected(), 1) << "the escape never circulated";
}


// The plant with every aerodynamic model and wind field on: rotor and body drag, ground
// effect, mean wind with its profile, a gust and Dryden turbulence; both plant steps and the
// log's readout.
TEST(NoAllocation, AerodynamicPlantStepsDoNotTouchTheHeap) {
  const model::QuadrotorParams v = model::ardrone();
  sim::QuadrotorSim plant(v, sim::SimParams{});
  const sim::AeroParams a = test::every_aero_model();
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(3.0, 1.0, 0.0);
  w.profile_reference_height_m = 6.096;
  w.gust_count = 1;
  w.gusts[0] = {0.5, 1.0, Eigen::Vector3d(2.0, 0.0, 0.0)};
  w.dryden.enabled = true;
  ASSERT_FALSE(plant.set_aerodynamics(a, w));
  state::RigidBodyState x0;
  x0.p.z() = -2.0;
  x0.rotor_speed_radps.setConstant(650.0);
  plant.reset(x0);

  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 2) plant.step(model::RotorVector::Constant(655.0));
    else plant.step_wrench(state::Wrench{14.9, Eigen::Vector3d::Zero()});
    sink += plant.aerodynamics().force_N.x();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}
