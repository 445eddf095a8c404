#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "fixtures.hpp"

using namespace geoflight;

namespace {
using test::table3;
/// A closed loop with the plant, the controller and the allocator, at 1 kHz.
struct Loop {
  model::QuadrotorParams vehicle;
  control::GeometricController ctrl;
  model::Allocator alloc;
  sim::QuadrotorSim plant;
  Loop(const model::QuadrotorParams& v, const control::ControllerParams& cp, const sim::SimParams& sp)
      : vehicle(v), ctrl(v, cp), alloc(v), plant(v, sp) {}
  void step(const state::FlatReference& ref) {
    const control::ControllerOutput& out = ctrl.update(plant.state(), ref);
    plant.step(alloc.allocate(out.wrench).speed_radps);
  }
};

double attitude_error(const Eigen::Matrix3d& Rd, const Eigen::Matrix3d& R) {
  return 0.5 * (Eigen::Matrix3d::Identity() - Rd.transpose() * R).trace();  // Psi of Lee et al.
}
}  // namespace

TEST(DesiredAttitude, RatesMatchFiniteDifferencesOfRd) {
  // F(t) and psi(t) as smooth polynomials; omega_d, omega_dot_d against central differences.
  auto F = [](double t) { return Eigen::Vector3d(2 * std::sin(t), -1.5 * std::cos(2 * t), 14.9 + 3 * std::sin(3 * t)); };
  auto dF = [](double t) { return Eigen::Vector3d(2 * std::cos(t), 3 * std::sin(2 * t), 9 * std::cos(3 * t)); };
  auto ddF = [](double t) { return Eigen::Vector3d(-2 * std::sin(t), 6 * std::cos(2 * t), -27 * std::sin(3 * t)); };
  auto psi = [](double t) { return 0.7 * std::sin(1.3 * t); };
  auto dpsi = [](double t) { return 0.91 * std::cos(1.3 * t); };
  auto ddpsi = [](double t) { return -1.183 * std::sin(1.3 * t); };
  auto at = [&](double t) {
    return control::desired_attitude(F(t), dF(t), ddF(t), psi(t), dpsi(t), ddpsi(t), Eigen::Vector3d::UnitX());
  };
  const double h = 1e-5;
  for (double t : {0.0, 0.4, 1.1, 2.5}) {
    const control::DesiredAttitude a = at(t), ap = at(t + h), am = at(t - h);
    EXPECT_LT(math::orthogonality_error(a.R_d), 1e-14);
    EXPECT_LT((a.R_d.col(2) - F(t).normalized()).norm(), 1e-15);
    const Eigen::Vector3d w_fd = math::vee(a.R_d.transpose() * (ap.R_d - am.R_d) / (2 * h));
    const Eigen::Vector3d wdot_fd = (ap.omega_d - am.omega_d) / (2 * h);
    EXPECT_LT((a.omega_d - w_fd).norm(), 1e-8) << t;
    EXPECT_LT((a.omega_dot_d - wdot_fd).norm(), 1e-6) << t;
    EXPECT_FALSE(a.heading_singular);
  }
}

TEST(DesiredAttitude, HeadingParallelToThrustUsesTheFallback) {
  // Thrust vector along x: the heading psi = 0 is parallel to z_b,d.
  const Eigen::Vector3d F(10, 0, 0);
  const control::DesiredAttitude a = control::desired_attitude(F, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                               0.0, 0.0, 0.0, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(a.heading_singular);
  EXPECT_TRUE(a.R_d.allFinite() && a.omega_d.allFinite() && a.omega_dot_d.allFinite());
  EXPECT_LT(math::orthogonality_error(a.R_d), 1e-14);
  EXPECT_LT((a.R_d.col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  // Even a fallback parallel to the thrust gives a rotation.
  const control::DesiredAttitude b = control::desired_attitude(F, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                               0.0, 0.0, 0.0, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(b.heading_singular);
  EXPECT_LT(math::orthogonality_error(b.R_d), 1e-14);
}

TEST(Controller, HoverAtRestGivesWeightAndNoTorque) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{});
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(1, 2, -3);
  state::FlatReference ref;
  ref.p = x.p;
  const auto& out = c.update(x, ref);
  EXPECT_NEAR(out.wrench.u_T_N, v.mass_kg * v.gravity_mps2, 1e-12);
  EXPECT_LT(out.wrench.tau_Nm.norm(), 1e-15);
  EXPECT_EQ(out.status, control::kStatusOk);
}

TEST(Controller, AttitudeErrorConvergesExponentiallyFromBelowNinetyDegrees) {
  // The inner loop (eqs. 10, 13) tracking a rotating R_d(t) = R_0 exp(t S(w)) from random
  // initial errors below 90 deg. Ideal actuators (no lag, no speed limit): the test is about
  // the control law. Lee et al. prove exponential convergence of Psi = tr(I - R_d^T R)/2.
  model::QuadrotorParams v = model::ardrone();
  for (auto& r : v.rotors) r.speed_max_radps = 1e5;
  sim::SimParams sp;
  sp.ground_enabled = false;
  sp.motor_dynamics = false;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), angle(0.05, 0.5 * math::kPi - 0.05);
  const Eigen::Vector3d w_d(0.2, -0.1, 0.3);  // constant body rate of the reference attitude
  for (int trial = 0; trial < 20; ++trial) {
    Loop loop(v, control::ControllerParams{}, sp);
    state::RigidBodyState x0;
    x0.p.z() = -1000;
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    x0.R = math::exp_so3(angle(rng) * axis);
    loop.plant.reset(x0);
    // Exponential stability of (e_R, e_omega): |z(t)| <= C |z|_peak exp(-lambda t) at every
    // step, with lambda = 0.5 1/s (the slowest mode, yaw, decays at K_omega,z / (2 I_zz) =
    // 0.92 1/s with Table I gains) and C = 3.
    double z_peak = 0.0, worst_ratio = 0.0;
    for (int k = 0; k < 10000; ++k) {
      const Eigen::Matrix3d Rd = math::exp_so3(k * 1e-3 * w_d);
      const control::ControllerOutput& out =
          loop.ctrl.update_attitude(loop.plant.state(), Rd, w_d, Eigen::Vector3d::Zero(), 14.0);
      const double z = std::sqrt(out.e_R.squaredNorm() + out.e_omega.squaredNorm());
      if (k < 500) z_peak = std::max(z_peak, z);
      else worst_ratio = std::max(worst_ratio, z / (z_peak * std::exp(-0.5 * k * 1e-3)));
      loop.plant.step(loop.alloc.allocate(out.wrench).speed_radps);
    }
    EXPECT_LT(worst_ratio, 3.0) << "trial " << trial;
    EXPECT_LT(attitude_error(math::exp_so3(1e4 * 1e-3 * w_d), loop.plant.state().R), 1e-6) << "trial " << trial;
  }
}

TEST(Controller, NegativeThrustDemandIsClampedAndFlagged) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{});
  state::RigidBodyState x;
  x.p.z() = -10;
  state::FlatReference ref;
  ref.p = x.p;
  ref.a = Eigen::Vector3d(0, 0, 3 * v.gravity_mps2);  // "fall faster than gravity"
  const auto& out = c.update(x, ref);
  EXPECT_TRUE(out.status & control::kStatusTiltLimited);
  EXPECT_GE(out.wrench.u_T_N, 0.0);
  EXPECT_LT(out.wrench.u_T_N, 0.05 * v.mass_kg * v.gravity_mps2 + 1e-9);  // the guard's floor
  EXPECT_LT(math::rotation_angle_between(out.R_d, Eigen::Matrix3d::Identity()), 1e-9);  // stays level
}

TEST(Controller, FarSetPointIsFlownWithBoundedTiltAndNoFlip) {
  const model::QuadrotorParams v = model::ardrone();
  for (bool stiff : {false, true}) {  // Table I and Table III gains
  control::ControllerParams cp;
  if (stiff) cp.gains = table3();
  Loop loop(v, cp, sim::SimParams{});
  state::RigidBodyState x0;
  x0.p.z() = -5;
  loop.plant.reset(x0);
  state::FlatReference ref;
  ref.p = Eigen::Vector3d(40, -30, -15);  // 51 m away: unsaturated, K_p e_p would reach 3570 N
  double max_tilt = 0.0;
  bool saturated_seen = false;
  for (int k = 0; k < 40000; ++k) {
    loop.step(ref);
    const Eigen::Matrix3d& R = loop.plant.state().R;
    max_tilt = std::max(max_tilt, std::acos(std::clamp(R(2, 2), -1.0, 1.0)));
    saturated_seen |= (loop.ctrl.output().status & control::kStatusPositionErrorSaturated) != 0;
  }
  EXPECT_TRUE(saturated_seen);
  EXPECT_LT(max_tilt, cp.max_tilt_rad + 0.15) << stiff;
  // Both settle. Table III used to keep a limit cycle of a few metres here: it reached the
  // set-point at 4 m/s and could not turn to brake within the rotors' 0.76 N m of roll/pitch
  // torque; the approach's braking profile now starts braking in time
  // (test_controller_saturation.cpp).
  EXPECT_LT((loop.plant.state().p - ref.p).norm(), 0.01) << stiff;
  }
}

TEST(Controller, NonFiniteInputsNeverGiveNonFiniteOrOutOfRangeCommands) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{});
  const model::Allocator alloc(v);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::uniform_int_distribution<int> pick(0, 5);
  const double bad[] = {nan, inf, -inf, 1e308, -1e308, 0.0};
  for (int i = 0; i < 20000; ++i) {
    state::RigidBodyState x;
    x.p = Eigen::Vector3d(u(rng), u(rng), u(rng));
    x.v = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
    x.R = math::exp_so3(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-3);
    x.omega = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.01;
    state::FlatReference ref;
    ref.p = Eigen::Vector3d(u(rng), u(rng), u(rng));
    ref.a = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.01;
    // Poison one random field of the state or the reference.
    double* fields[] = {&x.p.x(), &x.v.y(), &x.R(1, 2), &x.omega.z(), &ref.p.y(), &ref.a.z(),
                        &ref.j.x(), &ref.s.y(), &ref.yaw, &ref.yaw_rate};
    *fields[i % 10] = bad[pick(rng)];
    const control::ControllerOutput& out = c.update(x, ref);
    ASSERT_TRUE(std::isfinite(out.wrench.u_T_N) && out.wrench.tau_Nm.allFinite()) << i;
    ASSERT_GE(out.wrench.u_T_N, 0.0);
    ASSERT_LE(out.wrench.u_T_N, alloc.thrust_max_N() * (1 + 1e-12));
    const model::AllocationResult r = alloc.allocate(out.wrench);
    ASSERT_TRUE(r.speed_radps.allFinite());
    ASSERT_TRUE((r.speed_radps.array() >= 0.0).all() && (r.speed_radps.array() <= 838.0).all());
    if (!x.all_finite() || math::orthogonality_error(x.R) > 1e-3) {
      ASSERT_TRUE(out.status & control::kStatusNonfiniteState);
    }
  }
}

TEST(Controller, NonFiniteReferenceHoldsTheLastGoodOne) {
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{});
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0, 0, -2);
  state::FlatReference good;
  good.p = Eigen::Vector3d(0.5, 0, -2);
  const state::Wrench w_good = c.update(x, good).wrench;
  state::FlatReference bad = good;
  bad.p.x() = std::numeric_limits<double>::quiet_NaN();
  const control::ControllerOutput& out = c.update(x, bad);
  EXPECT_TRUE(out.status & control::kStatusNonfiniteReference);
  EXPECT_NEAR(out.wrench.u_T_N, w_good.u_T_N, 1e-12);
  EXPECT_LT((out.wrench.tau_Nm - w_good.tau_Nm).norm(), 1e-12);
}

TEST(Controller, NonFiniteReferenceMidPathHoldsPositionAndHeadingWithZeroRates) {
  // The hold is at the last finite reference's position and heading; its velocity,
  // acceleration, jerk, snap and yaw rates are not kept (they belong to a path no longer flown).
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{}), twin(v, control::ControllerParams{});
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0.2, -0.1, -2);
  x.v = Eigen::Vector3d(0.5, 0.3, -0.1);
  state::FlatReference moving;
  moving.p = Eigen::Vector3d(0.5, 0, -2);
  moving.v = Eigen::Vector3d(1.0, 0.5, 0.0);
  moving.a = Eigen::Vector3d(0.3, -0.2, 0.1);
  moving.j = Eigen::Vector3d(0.1, 0.2, 0.3);
  moving.s = Eigen::Vector3d(-0.1, 0.1, 0.2);
  moving.yaw = 0.4;
  moving.yaw_rate = 0.2;
  moving.yaw_acc = 0.1;
  state::FlatReference hold;
  hold.p = moving.p;
  hold.yaw = moving.yaw;
  c.update(x, moving);
  twin.update(x, moving);
  state::FlatReference bad = moving;
  bad.v.y() = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const control::ControllerOutput& out = c.update(x, bad);
    const control::ControllerOutput& expected = twin.update(x, hold);
    EXPECT_TRUE(out.status & control::kStatusNonfiniteReference);
    EXPECT_FALSE(expected.status & control::kStatusNonfiniteReference);
    EXPECT_EQ(out.wrench.u_T_N, expected.wrench.u_T_N) << k;
    EXPECT_EQ(out.wrench.tau_Nm, expected.wrench.tau_Nm) << k;
    EXPECT_EQ(out.R_d, expected.R_d) << k;
  }
}

TEST(Controller, StateCheckAcceptsNearRotationsAndRejectsSkewScaleAndReflection) {
  // A state whose R is a rotation to 3e-5 (say from a quaternion with |q|^2 = 1 + 4e-6) is flown; one
  // that is 1e-3 off SO(3) or a reflection is a corrupted state and holds the last command.
  const model::QuadrotorParams v = model::ardrone();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  state::FlatReference ref;
  ref.p = Eigen::Vector3d(0.3, -0.2, -1.5);
  for (int i = 0; i < 2000; ++i) {
    control::GeometricController c(v, control::ControllerParams{});
    state::RigidBodyState x;
    x.p = Eigen::Vector3d(0, 0, -1.5);
    x.R = math::exp_so3(Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.3);
    Eigen::Matrix3d E;
    for (int k = 0; k < 9; ++k) E(k / 3, k % 3) = n(rng);
    E /= E.norm();
    const int kind = i % 4;
    if (kind == 0) x.R += 1e-6 * E;                                   // near: flown
    if (kind == 1) x.R *= 1.0 + 4e-6;                                 // |q|^2 = 1 + 4e-6: flown
    if (kind == 2) x.R += 2e-3 * E;                                   // corrupted
    if (kind == 3) x.R.col(2) = -x.R.col(2);                          // reflection
    const double err = math::orthogonality_error(x.R);
    const control::ControllerOutput& out = c.update(x, ref);
    if (kind < 2) {
      ASSERT_LT(err, 3e-5) << i;
      EXPECT_FALSE(out.status & control::kStatusNonfiniteState) << i;
    } else {
      ASSERT_TRUE(kind == 3 || err > 1e-3) << i;
      EXPECT_TRUE(out.status & control::kStatusNonfiniteState) << i;
    }
  }
}

TEST(Controller, OverflowingFeedForwardKeepsTheAttitudeTargetWithoutIt) {
  // A finite but absurd snap overflows omega_dot_d; R_d (from the finite, bounded F_d) is kept,
  // its rates are dropped, and the status says the reference was unusable.
  const model::QuadrotorParams v = model::ardrone();
  control::GeometricController c(v, control::ControllerParams{});
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0, 0, -2);
  state::FlatReference ref;
  ref.p = Eigen::Vector3d(0.1, 0.1, -2);
  ref.yaw = 0.3;
  ref.s = Eigen::Vector3d(1e308, -1e308, 1e308);
  state::FlatReference sane = ref;
  sane.s.setZero();
  control::GeometricController twin(v, control::ControllerParams{});
  const control::ControllerOutput& expected = twin.update(x, sane);  // R_d does not depend on the snap
  const control::ControllerOutput& out = c.update(x, ref);
  EXPECT_TRUE(out.status & control::kStatusNonfiniteReference);
  EXPECT_EQ(out.R_d, expected.R_d);
  EXPECT_LT(math::orthogonality_error(out.R_d), 1e-12);
  EXPECT_EQ(out.omega_d, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.omega_dot_d, Eigen::Vector3d::Zero());
  EXPECT_TRUE(std::isfinite(out.wrench.u_T_N) && out.wrench.tau_Nm.allFinite());
}

TEST(Controller, TorqueIsEquationThirteenForDiagonalAndFullInertia) {
  // tau = -K_R e_R - K_omega e_omega + omega x J omega - J (S(omega) R^T R_d omega_d -
  // R^T R_d omega_dot_d), written out here with full matrices, against the controller (which
  // takes a shortcut for a diagonal J) over random attitudes and rates.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const bool full : {false, true}) {
    model::QuadrotorParams v = model::ardrone();
    if (full) v.inertia_kgm2 << 0.0347563, 0.002, -0.001, 0.002, 0.0458929, 0.003, -0.001, 0.003, 0.0977;
    for (auto& r : v.rotors) r.speed_max_radps = 1e5;  // no torque clamp in the way
    control::GeometricController c(v, control::ControllerParams{});
    const control::GeometricGains k = control::ControllerParams{}.gains;
    const Eigen::Matrix3d& J = v.inertia_kgm2;
    for (int i = 0; i < 200; ++i) {
      state::RigidBodyState x;
      x.R = math::exp_so3(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      x.omega = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Matrix3d Rd = math::exp_so3(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      const Eigen::Vector3d wd(u(rng), u(rng), u(rng)), wdd(u(rng), u(rng), u(rng));
      const control::ControllerOutput& out = c.update_attitude(x, Rd, wd, wdd, 14.0);
      const Eigen::Vector3d e_R = 0.5 * math::vee(Rd.transpose() * x.R - x.R.transpose() * Rd);
      const Eigen::Vector3d e_w = x.omega - x.R.transpose() * Rd * wd;
      const Eigen::Vector3d tau = -k.K_R.cwiseProduct(e_R) - k.K_omega.cwiseProduct(e_w) + x.omega.cross(J * x.omega) -
                                  J * (math::hat(x.omega) * x.R.transpose() * Rd * wd - x.R.transpose() * Rd * wdd);
      ASSERT_LT((out.wrench.tau_Nm - tau).norm(), 1e-12 * (1.0 + tau.norm())) << (full ? "full J" : "diagonal J");
      ASSERT_LT((out.e_R - e_R).norm(), 1e-14);
    }
  }
}
