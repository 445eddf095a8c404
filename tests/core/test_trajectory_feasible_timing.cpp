// Re-timing minimum-jerk references into the vehicle's flight envelope (fit_within_envelope).
// Every property is checked by an independent sampling (1 ms) of the result, not by the
// function's own samples.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/math/constants.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/trajectory/feasible_timing.hpp"
#include "fixtures.hpp"

namespace gt = geoflight::trajectory;
namespace gm = geoflight::model;
namespace gc = geoflight::control;

namespace {
using geoflight::test::Waypoints;
using geoflight::test::random_waypoints;


/// The worst demand of a trajectory over a 1 ms sampling, each as a ratio to its bound (<= 1:
/// met), the rotors' as the largest excess of w^2 beyond [w_min^2, w_max^2] over w_max^2.
struct Check {
  double acc = 0.0, jerk = 0.0, thrust = 0.0, tilt = 0.0;
  double rotor_excess = -INFINITY;  ///< <= 0: every rotor within its range
  bool ok(double tol = 1e-9) const {
    return acc <= 1.0 + tol && jerk <= 1.0 + tol && thrust <= 1.0 + tol && tilt <= 1.0 + tol && rotor_excess <= tol;
  }
  bool kinematics_ok() const { return acc <= 1.0 && jerk <= 1.0 && thrust <= 1.0 && tilt <= 1.0; }
};

Check check(const gt::MinJerkTrajectory& traj, const gm::QuadrotorParams& v, const gm::FlightEnvelope& e,
            double dt = 1e-3) {
  const Eigen::Matrix4d A_inv = gm::allocation_matrix(v).inverse();
  const Eigen::Matrix3d& J = v.inertia_kgm2;
  Check c;
  const double t0 = traj.start_time(), t1 = traj.end_time();
  const long n = static_cast<long>(std::ceil((t1 - t0) / dt));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(t0 + dt * static_cast<double>(k), t1);
    const gt::FlatReference r = traj.evaluate(t);
    if (std::isfinite(e.max_acceleration_mps2)) c.acc = std::max(c.acc, r.a.norm() / e.max_acceleration_mps2);
    if (std::isfinite(e.max_jerk_mps3)) c.jerk = std::max(c.jerk, r.j.norm() / e.max_jerk_mps3);
    const Eigen::Vector3d F = e.mass_kg * (Eigen::Vector3d(0.0, 0.0, e.gravity_mps2) - r.a);
    if (std::isfinite(e.thrust_max_N)) c.thrust = std::max(c.thrust, F.norm() / e.thrust_max_N);
    c.tilt = std::max(c.tilt, std::acos(std::clamp(F.z() / F.norm(), -1.0, 1.0)) / e.max_tilt_rad);
    const Eigen::Vector3d xc(std::cos(r.yaw), std::sin(r.yaw), 0.0);
    const gc::DesiredAttitude att =
        gc::desired_attitude(F, -e.mass_kg * r.j, -e.mass_kg * r.s, r.yaw, r.yaw_rate, r.yaw_acc, xc);
    const Eigen::Vector3d tau = J * att.omega_dot_d + att.omega_d.cross(J * att.omega_d);
    Eigen::Vector4d wrench;
    wrench << tau / e.torque_fraction, F.norm();
    const Eigen::Vector4d w2 = A_inv * wrench;
    for (int i = 0; i < gm::kRotors; ++i) {
      const double lo = v.rotors[i].speed_min_radps * v.rotors[i].speed_min_radps;
      const double hi = v.rotors[i].speed_max_radps * v.rotors[i].speed_max_radps;
      c.rotor_excess = std::max(c.rotor_excess, std::max(w2(i) - hi, lo - w2(i)) / hi);
    }
  }
  return c;
}

/// The paper-like start (k_a = 3.8): from rest, 17.3 m towards (10, 10, -10) in 3 s, a
/// waypoint every 0.5 s at cruise speed; `hold` more waypoints at the goal.
Waypoints paper_like(int hold = 0) {
  Waypoints w;
  const Eigen::Vector3d goal(10.0, 10.0, -10.0);
  for (int k = 0; k <= 6; ++k) {
    w.t.push_back(0.5 * k);
    w.p.push_back(goal * (k / 6.0));
  }
  for (int k = 1; k <= hold; ++k) {
    w.t.push_back(3.0 + 0.5 * k);
    w.p.push_back(goal);
  }
  w.yaw.assign(w.t.size(), 0.3);
  return w;
}

/// Same positions and yaws at the (new) knot times.
void expect_through_waypoints(const gt::MinJerkTrajectory& traj, const Waypoints& w) {
  ASSERT_EQ(traj.num_waypoints(), w.t.size());
  EXPECT_EQ(traj.start_time(), w.t.front());
  for (std::size_t k = 0; k < w.t.size(); ++k) {
    const gt::FlatReference r = traj.evaluate(traj.times()[k]);
    EXPECT_LT((r.p - w.p[k]).norm(), 1e-9) << "knot " << k;
    EXPECT_NEAR(std::remainder(r.yaw - w.yaw[k], geoflight::math::kTwoPi), 0.0, 1e-9) << "knot " << k;
  }
}

std::vector<double> durations(const std::vector<double>& t) {
  std::vector<double> h;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) h.push_back(t[k + 1] - t[k]);
  return h;
}

/// The least uniform stretch lambda (t -> t_0 + lambda (t - t_0)) that the independent 1 ms
/// check accepts, by bisection to 0.1 %.
double just_feasible_uniform(const Waypoints& w, const gm::QuadrotorParams& v, const gm::FlightEnvelope& e) {
  auto ok = [&](double lambda) {
    std::vector<double> t = w.t;
    for (double& x : t) x = w.t[0] + lambda * (x - w.t[0]);
    return check(gt::MinJerkTrajectory(t, w.p, w.yaw), v, e).ok();
  };
  double lo = 1.0, hi = 2.0;
  while (!ok(hi)) lo = hi, hi *= 2.0;
  while (hi - lo > 1e-3 * lo) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? hi : lo) = mid;
  }
  return hi;
}

const gm::QuadrotorParams kVehicle = gm::ardrone();
const gm::FlightEnvelope kEnvelope = gm::flight_envelope(gm::ardrone(), {});

}  // namespace

TEST(FeasibleTiming, EnvelopeOfTheArDroneIsTheBriefs) {
  // The numbers the tests below are built around.
  EXPECT_NEAR(kEnvelope.max_acceleration_mps2, 2.83, 0.01);
  EXPECT_NEAR(kEnvelope.max_jerk_mps3, 11.2, 0.05);
  EXPECT_NEAR(kEnvelope.thrust_max_N, 19.2, 0.05);
  EXPECT_NEAR(kEnvelope.torque_available_Nm.x(), 0.58, 0.005);
}

TEST(FeasibleTiming, FeasibleInputComesBackWithIdenticalTimes) {
  // A slow, smooth flight: 5 m in 20 s.
  Waypoints w;
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0;
    w.t.push_back(1.0 * k);
    w.p.emplace_back(5.0 * s, 2.0 * std::sin(3.0 * s), -1.0 * s);
    w.yaw.push_back(0.5 * s);
  }
  ASSERT_TRUE(check(gt::MinJerkTrajectory(w.t, w.p, w.yaw), kVehicle, kEnvelope).ok());
  gt::TimingReport rep;
  const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  EXPECT_EQ(out.times(), w.t);
  EXPECT_FALSE(rep.changed);
  EXPECT_EQ(rep.iterations, 0);
  EXPECT_TRUE(rep.feasible);
  EXPECT_EQ(rep.duration_after_s, rep.duration_before_s);
}

TEST(FeasibleTiming, RetimedOutputIsAFixedPoint) {
  // What fit_within_envelope returns is feasible input: fed back, it keeps its times exactly.
  // Its demand is close to the bounds, so this is the hard case of "a feasible input".
  for (const Waypoints& w0 : {paper_like(2), random_waypoints(12, 3)}) {
    gt::TimingReport rep;
    const gt::MinJerkTrajectory once = gt::fit_within_envelope(w0.t, w0.p, w0.yaw, kVehicle, kEnvelope, &rep);
    ASSERT_TRUE(rep.changed);
    EXPECT_GT(rep.max_acceleration_mps2, 0.8 * kEnvelope.max_acceleration_mps2);
    gt::TimingReport rep2;
    const gt::MinJerkTrajectory twice = gt::fit_within_envelope(once.times(), w0.p, w0.yaw, kVehicle, kEnvelope, &rep2);
    EXPECT_EQ(twice.times(), once.times());
    EXPECT_FALSE(rep2.changed);
  }
}

TEST(FeasibleTiming, PaperLikeStartMeetsEveryBoundAtOneMillisecond) {
  const Waypoints w = paper_like(4);
  const Check before = check(gt::MinJerkTrajectory(w.t, w.p, w.yaw), kVehicle, kEnvelope);
  ASSERT_FALSE(before.ok());
  EXPECT_GT(before.acc, 1.3);
  gt::TimingReport rep;
  const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  const Check after = check(out, kVehicle, kEnvelope);
  EXPECT_TRUE(after.ok()) << "acc " << after.acc << " jerk " << after.jerk << " thrust " << after.thrust << " tilt "
                          << after.tilt << " rotor " << after.rotor_excess;
  expect_through_waypoints(out, w);
  EXPECT_TRUE(rep.feasible);
  EXPECT_TRUE(rep.changed);
  EXPECT_GT(rep.duration_after_s, rep.duration_before_s);
  EXPECT_DOUBLE_EQ(rep.duration_after_s, out.end_time() - out.start_time());
  EXPECT_LE(rep.max_acceleration_mps2, kEnvelope.max_acceleration_mps2);
  EXPECT_LE(rep.max_jerk_mps3, kEnvelope.max_jerk_mps3);
  EXPECT_LE(rep.max_thrust_N, kEnvelope.thrust_max_N);
  EXPECT_LE(rep.max_tilt_rad, kEnvelope.max_tilt_rad);
  EXPECT_LE(rep.max_torque_share, kEnvelope.torque_fraction);
}

TEST(FeasibleTiming, RandomWaypointsMeetEveryBoundAtOneMillisecond) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Waypoints w = random_waypoints(15, seed);
    ASSERT_FALSE(check(gt::MinJerkTrajectory(w.t, w.p, w.yaw), kVehicle, kEnvelope).ok()) << "seed " << seed;
    gt::TimingReport rep;
    const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
    const Check after = check(out, kVehicle, kEnvelope);
    EXPECT_TRUE(after.ok()) << "seed " << seed << ": acc " << after.acc << " jerk " << after.jerk << " thrust "
                            << after.thrust << " tilt " << after.tilt << " rotor " << after.rotor_excess;
    EXPECT_TRUE(rep.feasible) << "seed " << seed;
    EXPECT_FALSE(rep.uniform) << "seed " << seed;
    // Few refits (without the neighbours' stretch, up to 28 were needed).
    EXPECT_LE(rep.iterations, 15) << "seed " << seed;
    expect_through_waypoints(out, w);
    // Stretching never shortens a segment.
    const std::vector<double> h0 = durations(w.t), h1 = durations(out.times());
    for (std::size_t i = 0; i < h0.size(); ++i) EXPECT_GE(h1[i], h0[i] * (1.0 - 1e-12)) << "seed " << seed;
  }
}

TEST(FeasibleTiming, NoLongerThanTheJustFeasibleUniformStretch) {
  // The uniform stretch that the 1 ms check just accepts is an upper bound on what is needed.
  // The re-timing aims 1 % inside the bounds (kTimingMargin), which costs at most
  // 1/sqrt(0.99) - 1 = 0.5 % of duration over the just-feasible one; the bisection is 0.1 %.
  const double slack = 1.0 / std::sqrt(gt::kTimingMargin) + 1e-3;
  {
    const Waypoints w = paper_like();
    const double lambda = just_feasible_uniform(w, kVehicle, kEnvelope);
    gt::TimingReport rep;
    gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
    // Here the demand is concentrated at the start and the end: segment-wise is much shorter.
    EXPECT_FALSE(rep.uniform);
    EXPECT_LT(rep.duration_after_s, 0.85 * lambda * rep.duration_before_s);
  }
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Waypoints w = random_waypoints(10, seed);
    const double lambda = just_feasible_uniform(w, kVehicle, kEnvelope);
    gt::TimingReport rep;
    gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
    EXPECT_LE(rep.duration_after_s, slack * lambda * rep.duration_before_s) << "seed " << seed;
    EXPECT_NEAR(rep.uniform_scale, lambda, 0.01 * lambda) << "seed " << seed;
  }
}

TEST(FeasibleTiming, ViolationAtTheStartOnlyStretchesTheStart) {
  // From rest to 1.5 m/s within the first 0.5 s (about 2x the acceleration bound), then a long
  // cruise and a gentle stop (0.25 m/s^2): only the start violates.
  Waypoints w;
  const double v = 1.5, t_cruise = 10.0, t_stop = 6.0;
  for (double t = 0.0; t <= t_cruise + 1e-9; t += 0.5) {
    w.t.push_back(t);
    w.p.emplace_back(t == 0.0 ? 0.0 : v * t, 0.0, -0.2 * t);
  }
  for (double s = 0.5; s <= t_stop + 1e-9; s += 0.5) {
    const double x = v * t_cruise + v * s - 0.5 * (v / t_stop) * s * s;
    w.t.push_back(t_cruise + s);
    w.p.emplace_back(x, 0.0, -0.2 * t_cruise - 0.2 * s + 0.1 * s * s / t_stop);
  }
  w.yaw.assign(w.t.size(), 0.0);
  const Check before = check(gt::MinJerkTrajectory(w.t, w.p, w.yaw), kVehicle, kEnvelope);
  ASSERT_FALSE(before.ok());
  gt::TimingReport rep;
  const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  EXPECT_TRUE(check(out, kVehicle, kEnvelope).ok());
  EXPECT_FALSE(rep.uniform);
  const std::vector<double> h0 = durations(w.t), h1 = durations(out.times());
  EXPECT_GT(h1[0], 1.2 * h0[0]);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < h0.size(); ++i)
    if (std::abs(h1[i] - h0[i]) > 1e-9) changed = i + 1;
  EXPECT_LE(changed, 4u) << "segments beyond the first few were stretched";
}

TEST(FeasibleTiming, SnapThatAsksTooMuchTorqueIsStretched) {
  // A quick lateral shimmy of +-2 mm every 0.2 s: |a|, |j|, thrust and tilt are all within
  // the envelope, but the snap asks the rotors for more roll torque than they have.
  Waypoints w;
  for (int k = 0; k <= 12; ++k) {
    w.t.push_back(0.2 * k);
    w.p.emplace_back(0.0, (k % 2 == 0 ? 1.0 : -1.0) * (k == 0 || k == 12 ? 0.0 : 0.002), 0.0);
  }
  w.yaw.assign(w.t.size(), 0.0);
  const gt::MinJerkTrajectory in(w.t, w.p, w.yaw);
  const Check before = check(in, kVehicle, kEnvelope);
  ASSERT_TRUE(before.kinematics_ok()) << "acc " << before.acc << " jerk " << before.jerk;
  ASSERT_GT(before.rotor_excess, 0.0);
  gt::TimingReport rep;
  const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  EXPECT_TRUE(rep.changed);
  EXPECT_GT(rep.duration_after_s, 1.1 * rep.duration_before_s);
  EXPECT_TRUE(check(out, kVehicle, kEnvelope).ok());
  EXPECT_LE(rep.max_torque_share, kEnvelope.torque_fraction);
  expect_through_waypoints(out, w);

  // The same reference on a vehicle with 1 m arms (REFERENCE.md: torque authority was the
  // binding limit) needs no change.
  gm::QuadrotorParams long_arms = kVehicle;
  for (gm::Rotor& r : long_arms.rotors) r.arm_length_m = 1.0;
  const gm::FlightEnvelope e_long = gm::flight_envelope(long_arms, {});
  ASSERT_TRUE(check(in, long_arms, e_long).ok());
  gt::TimingReport rep_long;
  EXPECT_EQ(gt::fit_within_envelope(w.t, w.p, w.yaw, long_arms, e_long, &rep_long).times(), w.t);
  EXPECT_FALSE(rep_long.changed);
}

TEST(FeasibleTiming, QuickYawTurnIsStretchedForYawTorque) {
  // Hovering in place while turning 1 rad and back within 0.6 s: no acceleration at all, only
  // the yaw torque (the rotors' drag, c_Q / c_T = 16 mm) is out of reach.
  Waypoints w;
  w.t = {0.0, 0.3, 0.6};
  w.p.assign(3, Eigen::Vector3d(1.0, 2.0, -3.0));
  w.yaw = {0.0, 1.0, 0.0};
  const gt::MinJerkTrajectory in(w.t, w.p, w.yaw);
  const Check before = check(in, kVehicle, kEnvelope);
  ASSERT_EQ(before.acc, 0.0);
  ASSERT_GT(before.rotor_excess, 0.0);
  gt::TimingReport rep;
  const gt::MinJerkTrajectory out = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  EXPECT_GT(rep.duration_after_s, rep.duration_before_s);
  EXPECT_TRUE(check(out, kVehicle, kEnvelope).ok());
  expect_through_waypoints(out, w);
}

TEST(FeasibleTiming, Deterministic) {
  const Waypoints w = random_waypoints(15, 11);
  const gt::MinJerkTrajectory a = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope);
  const gt::MinJerkTrajectory b = gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope);
  EXPECT_EQ(a.times(), b.times());
}

TEST(FeasibleTiming, BadInputThrows) {
  const Waypoints w = paper_like();
  auto fit = [&](std::vector<double> t, std::vector<Eigen::Vector3d> p, std::vector<double> yaw,
                 const gm::QuadrotorParams& v = kVehicle, const gm::FlightEnvelope& e = kEnvelope) {
    return gt::fit_within_envelope(std::move(t), p, yaw, v, e);
  };
  EXPECT_THROW(fit({0.0}, {Eigen::Vector3d::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(fit({0.0, 1.0}, {Eigen::Vector3d::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(fit({0.0, 0.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, {}), std::invalid_argument);
  EXPECT_THROW(fit({1.0, 0.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, {}), std::invalid_argument);
  EXPECT_THROW(fit({0.0, NAN}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, {}), std::invalid_argument);
  EXPECT_THROW(fit({0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(NAN)}, {}), std::invalid_argument);
  EXPECT_THROW(fit(w.t, w.p, {0.0, 1.0}), std::invalid_argument);  // yaw neither empty nor one per waypoint
  std::vector<double> bad_yaw = w.yaw;
  bad_yaw[2] = INFINITY;
  EXPECT_THROW(fit(w.t, w.p, bad_yaw), std::invalid_argument);

  gm::FlightEnvelope e = kEnvelope;
  e.thrust_max_N = kVehicle.mass_kg * kVehicle.gravity_mps2;  // cannot even hover with margin
  EXPECT_THROW(fit(w.t, w.p, w.yaw, kVehicle, e), std::invalid_argument);
  e = kEnvelope;
  e.max_acceleration_mps2 = 0.0;
  EXPECT_THROW(fit(w.t, w.p, w.yaw, kVehicle, e), std::invalid_argument);
  e = kEnvelope;
  e.max_jerk_mps3 = NAN;
  EXPECT_THROW(fit(w.t, w.p, w.yaw, kVehicle, e), std::invalid_argument);
  e = kEnvelope;
  e.max_tilt_rad = 2.0;
  EXPECT_THROW(fit(w.t, w.p, w.yaw, kVehicle, e), std::invalid_argument);
  e = kEnvelope;
  e.torque_fraction = 0.0;
  EXPECT_THROW(fit(w.t, w.p, w.yaw, kVehicle, e), std::invalid_argument);
  gm::QuadrotorParams v = kVehicle;
  v.mass_kg = -1.0;
  EXPECT_THROW(fit(w.t, w.p, w.yaw, v, kEnvelope), std::invalid_argument);
  // Valid input still works after all that (no state).
  EXPECT_NO_THROW(fit(w.t, w.p, w.yaw));
}

TEST(FeasibleTiming, SixtySegmentCost) {
  // The runner's size: the paper-like start then 54 more segments (a hold at the goal);
  // reported, and bounded loosely so that a regression to something quadratic shows.
  const Waypoints w = paper_like(54);
  ASSERT_EQ(w.t.size(), 61u);
  gt::TimingReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  const int reps = 5;
  for (int k = 0; k < reps; ++k) gt::fit_within_envelope(w.t, w.p, w.yaw, kVehicle, kEnvelope, &rep);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf("60 segments: %.2f ms, %d refits, %.2f s -> %.2f s (uniform would be x%.2f)\n", ms, rep.iterations,
              rep.duration_before_s, rep.duration_after_s, rep.uniform_scale);
  EXPECT_TRUE(rep.feasible);
  EXPECT_LT(ms, 100.0);
}
