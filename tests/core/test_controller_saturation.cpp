// The controller at the vehicle's limits (docs/equations.md, "The controller at its limits"):
// large steps with the paper's Table III gains on the real ArDrone rotors, the thrust guard's
// priorities, the achieved thrust in the acceleration model, and infinite (ideal) limits.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "fixtures.hpp"

using namespace geoflight;

namespace {
using test::table3;

/// Controller -> allocator -> plant at 1 kHz, the allocator's achieved thrust reported back.
struct SatLoop {
  control::GeometricController ctrl;
  model::Allocator alloc;
  sim::QuadrotorSim plant;
  model::AllocationResult last;
  SatLoop(const model::QuadrotorParams& v, const control::ControllerParams& cp, const sim::SimParams& sp)
      : ctrl(v, cp), alloc(v), plant(v, sp) {}
  void step(const state::FlatReference& ref) {
    const control::ControllerOutput& out = ctrl.update(plant.state(), ref);
    last = alloc.allocate(out.wrench);
    ctrl.set_achieved_thrust(last.achieved.u_T_N);
    plant.step(last.speed_radps);
  }
};

}  // namespace

TEST(ControllerSaturation, TableIIITenMetreStepsConvergeWithoutALimitCycle) {
  // The paper's Table III gains on the ArDrone's real rotors (838 rad/s, 0.09 m arm, motor lag):
  // a 10 m step along x and a 10 m diagonal step with 5.8 m of climb, from hover. Before the
  // approach had a braking profile, the vehicle reached the set-point at 4 m/s, could not turn
  // to brake within its 0.76 N m of roll/pitch torque, overshot by 1-3 m and kept cycling with
  // the rotors saturated. Now: below 1 cm over the last 5 s, with no rotor saturated.
  const model::QuadrotorParams v = model::ardrone();
  control::ControllerParams cp;
  cp.gains = table3();
  sim::SimParams sp;
  sp.ground_enabled = false;
  const Eigen::Vector3d start(0, 0, -5);
  const double d = 10.0 / std::sqrt(3.0);
  for (const Eigen::Vector3d& step : {Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(d, d, -d)}) {
    SatLoop loop(v, cp, sp);
    state::RigidBodyState x0;
    x0.p = start;
    x0.rotor_speed_radps = loop.alloc.allocate(state::Wrench{v.mass_kg * v.gravity_mps2, {}}).speed_radps;
    loop.plant.reset(x0);
    state::FlatReference ref;
    ref.p = start + step;
    double max_tilt = 0.0, late_error = 0.0;
    int late_saturated = 0;
    const int steps = 20000, late = 15000;
    for (int k = 0; k < steps; ++k) {
      loop.step(ref);
      const state::RigidBodyState& s = loop.plant.state();
      max_tilt = std::max(max_tilt, std::acos(std::clamp(s.R(2, 2), -1.0, 1.0)));
      if (k >= late) {
        late_error = std::max(late_error, (s.p - ref.p).norm());
        late_saturated += loop.last.saturated() || loop.last.saturated_rotors != 0;
      }
    }
    EXPECT_LT(late_error, 0.01) << step.transpose();
    EXPECT_EQ(late_saturated, 0) << step.transpose();
    EXPECT_LT(max_tilt, cp.max_tilt_rad) << step.transpose();
  }
}

// ---- the guards, open loop (these use the API added with the limits) ----------------------

TEST(ControllerSaturation, ThrustGuardKeepsHorizontalBrakingAndTheWeightShare) {
  // The vehicle flies at 6 m/s towards +x and sinks at 3 m/s; the reference holds still. The
  // demand (braking along -x, climbing) is far beyond the 24 N the rotors give. The guard keeps
  // the weight share m g first, then the horizontal braking, then what is left for climbing.
  const model::QuadrotorParams v = model::ardrone();
  control::ControllerParams cp;
  cp.gains = table3();
  control::GeometricController c(v, cp);
  const double T = c.params().thrust_max_N, W = v.mass_kg * v.gravity_mps2;
  ASSERT_NEAR(T, 24.0, 0.05);
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0, 0, -5);
  state::FlatReference ref;
  ref.p = x.p;
  for (const double sink : {3.0, 1.0, -0.2}) {  // the last asks less than the weight
    x.v = Eigen::Vector3d(6, 0, sink);
    const control::ControllerOutput& out = c.update(x, ref);
    const Eigen::Vector3d F = out.F_d;
    EXPECT_TRUE(out.status & control::kStatusThrustClamped) << sink;
    EXPECT_LE(F.norm(), T * (1 + 1e-12)) << sink;
    EXPECT_NEAR(F.y(), 0.0, 1e-12);
    EXPECT_GT(F.x(), 0.0);  // brakes: the thrust force is -u_T z_b,d, so F_d.x > 0 pushes towards -x
    // The unguarded vertical demand: K_v,z sink + m g (the position term is zero).
    const double Fz_demand = 6.0 * sink + W;
    const double hold = std::min(Fz_demand, W);
    EXPECT_GE(F.z(), hold - 1e-9) << sink;  // never below the weight share while it fits
    // Horizontal: all of the braking that fits beside the weight share and in the tilt cone.
    const double h_room = std::min(std::sqrt(T * T - hold * hold), T * std::sin(cp.max_tilt_rad));
    const double h_demand = std::min(6.0 * 6.0, Fz_demand * std::tan(cp.max_tilt_rad));
    EXPECT_NEAR(F.x(), std::min(h_demand, h_room), 1e-9) << sink;
    // The rest goes to the vertical part, up to its demand.
    EXPECT_NEAR(F.z(), std::min(Fz_demand, std::sqrt(T * T - F.x() * F.x())), 1e-9) << sink;
    // Tilt within the guard.
    EXPECT_LE(std::atan2(F.x(), F.z()), cp.max_tilt_rad + 1e-12) << sink;
  }
  // With the old priority (vertical first), a 3 m/s sink would have left no horizontal braking
  // at all: 6 * 3 + W = 32.9 N > T. Now the braking is sqrt(T^2 - W^2) = 18.8 N.
  x.v = Eigen::Vector3d(6, 0, 3.0);
  EXPECT_NEAR(c.update(x, ref).F_d.x(), std::sqrt(T * T - W * W), 1e-9);
}

TEST(ControllerSaturation, AchievedThrustDrivesTheAccelerationModel) {
  // F_d' = K_v (K_v^-1 K_p e_v + e_p'') - m j with m e_p'' = G - u_T R e3: u_T is the achieved
  // thrust when the loop reports it, else the command. With R = I, a change du of u_T changes
  // F_d' by K_v,z du / m along e3, so omega_d changes by (b_i . e3) K_v,z du / (m |F_d|).
  const model::QuadrotorParams v = model::ardrone();
  const control::ControllerParams cp;  // Table I
  control::GeometricController told(v, cp), untold(v, cp), nan_told(v, cp), echo(v, cp);
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0.3, -0.2, -2);
  x.v = Eigen::Vector3d(0.1, 0.2, 0.0);
  state::FlatReference ref;
  ref.p = Eigen::Vector3d(0, 0, -2);
  for (auto* c : {&told, &untold, &nan_told, &echo}) c->update(x, ref);
  const double u_cmd = untold.output().wrench.u_T_N;
  EXPECT_EQ(untold.achieved_thrust_N(), u_cmd);  // reset to the command by the inner loop
  const double du = -3.0;
  told.set_achieved_thrust(u_cmd + du);
  nan_told.set_achieved_thrust(std::numeric_limits<double>::quiet_NaN());
  nan_told.set_achieved_thrust(std::numeric_limits<double>::infinity());
  echo.set_achieved_thrust(u_cmd);
  EXPECT_EQ(told.achieved_thrust_N(), u_cmd + du);
  EXPECT_EQ(nan_told.achieved_thrust_N(), u_cmd);
  const control::ControllerOutput a = told.update(x, ref), b = untold.update(x, ref);
  const control::ControllerOutput n = nan_told.update(x, ref), e = echo.update(x, ref);
  EXPECT_EQ(n.omega_d, b.omega_d);  // non-finite values are ignored
  EXPECT_EQ(e.omega_d, b.omega_d);  // reporting the command changes nothing
  EXPECT_EQ(a.F_d, b.F_d);          // F_d itself does not depend on it
  const double nF = b.F_d.norm();
  const double dFz = cp.gains.K_v.z() * (-du) / v.mass_kg;  // e_p'' gains -du/m along e3
  EXPECT_NEAR(a.omega_d.x() - b.omega_d.x(), -b.R_d(2, 1) * dFz / nF, 1e-9);
  EXPECT_NEAR(a.omega_d.y() - b.omega_d.y(), b.R_d(2, 0) * dFz / nF, 1e-9);
  EXPECT_GT(std::abs(a.omega_d.y() - b.omega_d.y()), 1e-3);
}

TEST(ControllerSaturation, InfiniteLimitsAreAnIdealActuatorAndNeverGiveNaN) {
  const model::QuadrotorParams v = model::ardrone();
  const double inf = std::numeric_limits<double>::infinity();
  control::ControllerParams cp;
  cp.gains = table3();
  cp.thrust_max_N = inf;
  cp.torque_max_Nm = Eigen::Vector3d::Constant(inf);
  control::GeometricController c(v, cp);
  EXPECT_EQ(c.params().thrust_max_N, inf);
  state::RigidBodyState x;
  x.p = Eigen::Vector3d(0, 0, -5);
  x.v = Eigen::Vector3d(30, -20, 15);
  x.R = math::exp_so3(Eigen::Vector3d(0.3, -0.2, 0.5));
  x.omega = Eigen::Vector3d(5, -4, 3);
  state::FlatReference ref;
  ref.p = Eigen::Vector3d(200, 100, -50);
  const control::ControllerOutput& out = c.update(x, ref);
  ASSERT_TRUE(std::isfinite(out.wrench.u_T_N) && out.wrench.tau_Nm.allFinite());
  ASSERT_TRUE(out.F_d.allFinite() && out.R_d.allFinite() && out.omega_d.allFinite() && out.omega_dot_d.allFinite());
  ASSERT_GT(out.F_d.dot(x.R.col(2)), 0.0);
  EXPECT_FALSE(out.status & control::kStatusThrustClamped);
  EXPECT_NEAR(out.wrench.u_T_N, out.F_d.dot(x.R.col(2)), 1e-12 * out.F_d.norm());
  // No torque clamp: eq. (13) as it stands, far beyond what the rotors give (1.5 N m).
  const control::ControllerOutput& att =
      c.update_attitude(x, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 14.0);
  EXPECT_GT(att.wrench.tau_Nm.cwiseAbs().maxCoeff(), 10.0);
  ASSERT_TRUE(att.wrench.tau_Nm.allFinite());

  control::ControllerParams bad = cp;
  bad.torque_max_Nm.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(control::GeometricController(v, bad), std::invalid_argument);
  bad.torque_max_Nm.x() = -1.0;
  EXPECT_THROW(control::GeometricController(v, bad), std::invalid_argument);
  bad = cp;
  bad.thrust_max_N = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(control::GeometricController(v, bad), std::invalid_argument);
  bad = cp;
  bad.thrust_min_N = inf;
  EXPECT_THROW(control::GeometricController(v, bad), std::invalid_argument);
}

TEST(ControllerSaturation, RollPitchTorqueIsLimitedAlongItsOwnDirection) {
  // A large roll-mostly attitude error: the roll/pitch demand is scaled as a vector into the
  // torque box, not clipped per axis (which would turn it towards the diagonal); yaw on its own.
  const model::QuadrotorParams v = model::ardrone();
  control::ControllerParams cp;
  cp.gains = table3();
  cp.torque_max_Nm = Eigen::Vector3d(0.5, 0.5, 0.05);
  control::GeometricController limited(v, cp);
  control::ControllerParams free = cp;
  free.torque_max_Nm = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  control::GeometricController unlimited(v, free);
  state::RigidBodyState x;
  x.R = math::exp_so3(Eigen::Vector3d(0.8, 0.3, 0.4));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Eigen::Vector3d t = limited.update_attitude(x, I, z, z, 14.0).wrench.tau_Nm;
  const Eigen::Vector3d u = unlimited.update_attitude(x, I, z, z, 14.0).wrench.tau_Nm;
  ASSERT_GT(std::abs(u.x()), 0.5);
  EXPECT_NEAR(std::abs(t.x()), 0.5, 1e-12);  // the binding axis reaches its limit
  EXPECT_LE(std::abs(t.y()), 0.5);
  EXPECT_NEAR(t.x() * u.y() - t.y() * u.x(), 0.0, 1e-12);  // same direction
  EXPECT_GT(t.x() * u.x(), 0.0);
  EXPECT_NEAR(std::abs(t.z()), std::min(std::abs(u.z()), 0.05), 1e-12);
  // Within the box nothing changes.
  x.R = math::exp_so3(Eigen::Vector3d(0.01, -0.005, 0.002));
  EXPECT_EQ(limited.update_attitude(x, I, z, z, 14.0).wrench.tau_Nm,
            unlimited.update_attitude(x, I, z, z, 14.0).wrench.tau_Nm);
}
