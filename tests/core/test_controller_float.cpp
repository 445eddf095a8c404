// The single-precision controller and allocator (GeometricControllerF, AllocatorF) flying the
// double plant, as flight firmware would in software-in-the-loop: each cycle reads a float copy
// of the state and reference and sends float rotor speeds. The same flights with the double
// controller are the reference; the bounds follow from float's resolution.
//
// Why these bounds: float keeps 24 bits, a relative step of 6e-8 (half an ulp). Positions of
// up to 10 m are read to 6e-7 m, rotor speeds of 660 rad/s commanded to 4e-5 rad/s. The
// closed loop is stable, so these round-offs act as a small bounded noise on the state and the
// command: its effect on the path is their size times the loop's gain from a command error to
// a position error, a few units here (the rotor lag and inertia filter it). So paths should
// agree to a few micrometres; we allow 1e-4 m (an order of magnitude of margin for the gain)
// at every instant, and the same 1e-4 m on the tracking statistics. A controller that did part
// of its arithmetic in the wrong precision, lost a feed-forward term or saturated differently
// would differ by millimetres to metres.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <optional>
#include <vector>

#include "fixtures.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace geoflight {
namespace {

struct Flight {
  std::vector<Eigen::Vector3d> path;  ///< plant position every 10 ms
  double rms_error_m = 0.0, max_error_m = 0.0, final_error_m = 0.0;
  int saturated_cycles = 0;
  unsigned status_bits = 0;  ///< OR of every cycle's controller status
};

/// Flies `ref(t)` for duration_s at 1 kHz (outer loop at `outer_rate_hz`) with the controller
/// and allocator in S against the double plant starting at `start`.
template <class S, class Reference>
Flight fly(const control::ControllerParams& params, const state::RigidBodyState& start, double duration_s,
           Reference&& ref) {
  const model::QuadrotorParams vehicle = model::ardrone();
  ParamError error;
  std::optional<control::GeometricControllerT<S>> ctrl = control::GeometricControllerT<S>::create(vehicle, params, error);
  const std::optional<model::AllocatorT<S>> alloc = model::AllocatorT<S>::create(vehicle, error);
  EXPECT_TRUE(ctrl && alloc) << (error ? error.message : "");
  sim::SimParams sp;
  sp.dt_s = 1e-3;
  sim::QuadrotorSim plant(vehicle, sp);
  plant.reset(start);
  const int outer_every = static_cast<int>(std::lround(1000.0 / params.outer_rate_hz));
  const long ticks = std::lround(duration_s * 1000.0);
  Flight f;
  double sum2 = 0.0;
  for (long k = 0; k < ticks; ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    const state::FlatReference r = ref(t);
    const state::RigidBodyStateT<S> x = plant.state().template cast<S>();
    if (k % outer_every == 0) ctrl->update_outer(x, r.template cast<S>());
    const control::ControllerOutputT<S>& out = ctrl->update_inner(x);
    const model::AllocationResultT<S> cmd = alloc->allocate(out.wrench);
    ctrl->set_achieved_thrust(cmd.achieved.u_T_N);
    f.saturated_cycles += cmd.saturated() ? 1 : 0;
    f.status_bits |= out.status;
    plant.step(cmd.speed_radps.template cast<double>());
    const double e = (plant.state().p - ref(t + 1e-3).p).norm();
    sum2 += e * e;
    f.max_error_m = std::max(f.max_error_m, e);
    if (k % 10 == 0) f.path.push_back(plant.state().p);
  }
  f.rms_error_m = std::sqrt(sum2 / static_cast<double>(ticks));
  f.final_error_m = (plant.state().p - ref(duration_s).p).norm();
  return f;
}

double max_deviation_m(const Flight& a, const Flight& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.path.size(), b.path.size()); ++i) d = std::max(d, (a.path[i] - b.path[i]).norm());
  return d;
}

void expect_same_flight(const Flight& f, const Flight& d, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(f.path.size(), d.path.size());
  EXPECT_LT(max_deviation_m(f, d), 1e-4);
  EXPECT_NEAR(f.rms_error_m, d.rms_error_m, 1e-4);
  EXPECT_NEAR(f.max_error_m, d.max_error_m, 1e-4);
  EXPECT_NEAR(f.final_error_m, d.final_error_m, 1e-4);
  // Saturation is a threshold: a cycle at its edge may fall either side in float.
  EXPECT_NEAR(f.saturated_cycles, d.saturated_cycles, 0.01 * d.saturated_cycles + 3);
  EXPECT_EQ(f.status_bits, d.status_bits);
}

state::RigidBodyState hovering_at(const Eigen::Vector3d& p) {
  state::RigidBodyState x;
  x.p = p;
  const model::QuadrotorParams v = model::ardrone();
  x.rotor_speed_radps.setConstant(std::sqrt(v.mass_kg * v.gravity_mps2 / (4.0 * v.rotors[0].c_T)));
  return x;
}

// The fixed-rate loop example: hover at 2 m, then a 1 m step north, east and up (Table I
// gains, outer loop at 100 Hz); the step saturates the rotors for a while.
TEST(ControllerFloat, HoverAndStepMatchesDouble) {
  control::ControllerParams params;
  params.outer_rate_hz = 100.0;
  const Eigen::Vector3d start(0.0, 0.0, -2.0), target(1.0, 1.0, -3.0);
  const auto ref = [&](double t) {
    state::FlatReference r;
    r.p = t >= 1.0 ? target : start;
    return r;
  };
  const Flight d = fly<double>(params, hovering_at(start), 10.0, ref);
  const Flight f = fly<float>(params, hovering_at(start), 10.0, ref);
  EXPECT_LT(d.final_error_m, 0.01);
  EXPECT_LT(f.final_error_m, 0.01);
  EXPECT_GT(d.saturated_cycles, 0);  // the step reaches the rotor limits
  expect_same_flight(f, d, "hover and step");
}

// Random minimum-jerk waypoints with yaw, 3 s apart, Table III gains at 1 kHz: every
// feed-forward term (acceleration, jerk, snap, yaw rate and acceleration) is exercised.
TEST(ControllerFloat, MinimumJerkWaypointsMatchDouble) {
  for (unsigned seed : {3u, 11u}) {
    const test::Waypoints w = test::random_waypoints(6, seed);
    std::vector<double> t{0.0};
    std::vector<Eigen::Vector3d> p{Eigen::Vector3d(0.0, 0.0, -1.0)};
    std::vector<double> yaw{0.0};
    for (std::size_t i = 0; i < w.t.size(); ++i) {
      t.push_back(3.0 * static_cast<double>(i + 1));  // 3 s apart: the ArDrone saturates only briefly
      p.push_back(w.p[i] + Eigen::Vector3d(0.0, 0.0, -4.0));
      yaw.push_back(w.yaw[i]);
    }
    const trajectory::MinJerkTrajectory traj(t, p, yaw);
    // Past its last waypoint the trajectory holds it (zero velocity and higher derivatives).
    const auto ref = [&](double time) { return traj.evaluate(time); };
    control::ControllerParams params;
    params.gains = test::table3();
    const double duration = t.back() + 3.0;
    const Flight d = fly<double>(params, hovering_at(p[0]), duration, ref);
    const Flight f = fly<float>(params, hovering_at(p[0]), duration, ref);
    EXPECT_LT(d.final_error_m, 0.01) << seed;
    expect_same_flight(f, d, seed == 3u ? "waypoints, seed 3" : "waypoints, seed 11");
  }
}

// A 10 m step with Table III gains: the approach-speed saturation, the braking profile, the
// tilt and thrust guards all act, and the rotors saturate for seconds. There the flight is
// sensitive to any perturbation (an allocation at the edge of feasibility jumps between its
// exact and its limited branch), so float is held to what a perturbation of its own size does
// to the double flight: the start moved by 1e-6 m, float's resolution at 10 m.
TEST(ControllerFloat, TenMetreStepAtTheLimitsStaysWithinDoublesSensitivity) {
  control::ControllerParams params;
  params.gains = test::table3();
  const Eigen::Vector3d start(0.0, 0.0, -2.0), target(10.0, 0.0, -2.0);
  const auto ref = [&](double) {
    state::FlatReference r;
    r.p = target;
    return r;
  };
  const Flight d = fly<double>(params, hovering_at(start), 12.0, ref);
  const Flight nudged = fly<double>(params, hovering_at(start + Eigen::Vector3d(1e-6, 0.0, 0.0)), 12.0, ref);
  const Flight f = fly<float>(params, hovering_at(start), 12.0, ref);
  EXPECT_LT(d.final_error_m, 0.01);
  EXPECT_LT(f.final_error_m, 0.01);
  EXPECT_NE(d.status_bits & control::kStatusPositionErrorSaturated, 0u);
  EXPECT_EQ(f.status_bits, d.status_bits);
  const double sensitivity = max_deviation_m(nudged, d);
  std::printf("10 m step: float deviates %.3g m from double, a 1e-6 m nudge %.3g m\n", max_deviation_m(f, d),
              sensitivity);
  EXPECT_LT(max_deviation_m(f, d), 10.0 * sensitivity + 1e-4);
  EXPECT_NEAR(f.rms_error_m, d.rms_error_m, 10.0 * std::abs(nudged.rms_error_m - d.rms_error_m) + 1e-4);
}

// The float allocator against the double one over random demands, feasible and not. Where
// both take the same branch (the same limit flags) they agree on w^2 = speed^2, the quantity
// they compute, to 64 float ulps of w2_max (the speeds themselves differ more near a stopped
// rotor: sqrt is steep at 0). Demands within float's tolerance of the feasibility edge may
// take the other branch in float; they are a thin band (1 of these 20 000 demands).
TEST(ControllerFloat, AllocatorMatchesDouble) {
  const model::QuadrotorParams v = model::ardrone();
  const model::Allocator ad(v);
  const model::AllocatorF af(v);
  const double w2_max = v.rotors[0].speed_max_radps * v.rotors[0].speed_max_radps;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), thrust(0.0, 40.0);
  int other_branch = 0, compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const state::Wrench w{thrust(rng), Eigen::Vector3d(0.6 * u(rng), 0.6 * u(rng), 0.1 * u(rng))};
    const model::AllocationResult rd = ad.allocate(w);
    const model::AllocationResultF rf = af.allocate(w.cast<float>());
    if (rf.thrust_limited != rd.thrust_limited || rf.roll_pitch_limited != rd.roll_pitch_limited ||
        rf.yaw_limited != rd.yaw_limited) {
      ++other_branch;
      continue;
    }
    ++compared;
    const model::RotorVector w2f = rf.speed_radps.cast<double>().cwiseAbs2(), w2d = rd.speed_radps.cwiseAbs2();
    EXPECT_LT((w2f - w2d).cwiseAbs().maxCoeff(), 64.0 * 1.19e-7 * w2_max) << i;
  }
  EXPECT_LT(other_branch, 20) << compared;
  EXPECT_GT(compared, 19000);
}

}  // namespace
}  // namespace geoflight
