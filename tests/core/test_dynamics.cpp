#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"

using namespace geoflight;

namespace {
using test::asymmetric_body;

sim::QuadrotorSim free_body(double dt, const model::QuadrotorParams& p = asymmetric_body()) {
  sim::SimParams sp;
  sp.dt_s = dt;
  sp.ground_enabled = false;
  sp.motor_dynamics = false;
  return sim::QuadrotorSim(p, sp);
}
}  // namespace

TEST(Dynamics, FreeFallMatchesHalfGTSquared) {
  sim::QuadrotorSim s = free_body(1e-3);
  state::RigidBodyState x0;
  x0.p = Eigen::Vector3d(1, 2, -100);
  s.reset(x0);
  const model::RotorVector off = model::RotorVector::Zero();
  for (int k = 1; k <= 3000; ++k) {
    s.step(off);
    const double t = k * 1e-3;
    ASSERT_NEAR(s.state().p.z(), -100.0 + 0.5 * 9.81 * t * t, 1e-9) << "t=" << t;
  }
  EXPECT_NEAR(s.state().p.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.state().v.z(), 9.81 * 3.0, 1e-9);
}

TEST(Dynamics, TorqueFreeBodyConservesEnergyAndAngularMomentum) {
  const model::QuadrotorParams p = asymmetric_body();
  sim::QuadrotorSim s = free_body(1e-3, p);
  state::RigidBodyState x0;
  x0.omega = Eigen::Vector3d(1.2, -0.4, 0.9);  // near the unstable intermediate axis too
  s.reset(x0);
  const Eigen::Matrix3d& I = p.inertia_kgm2;
  auto energy = [&](const state::RigidBodyState& x) { return 0.5 * x.omega.dot(I * x.omega); };
  auto momentum = [&](const state::RigidBodyState& x) { return Eigen::Vector3d(x.R * I * x.omega); };
  const double E0 = energy(s.state());
  const Eigen::Vector3d L0 = momentum(s.state());
  for (int k = 0; k < 100000; ++k) s.step(model::RotorVector::Zero());
  EXPECT_LT(std::abs(energy(s.state()) - E0) / E0, 1e-6);
  EXPECT_LT((momentum(s.state()) - L0).norm() / L0.norm(), 1e-6);
  EXPECT_LT(math::orthogonality_error(s.state().R), 1e-12);
}

TEST(Dynamics, Rk4GlobalErrorIsFourthOrder) {
  // A smooth flight: constant rotor speeds (no lag switching), tumbling body, gravity, and a
  // time-varying external force, compared at t = 2 s with a fine-step reference.
  const model::QuadrotorParams p = asymmetric_body();
  const model::RotorVector w(610.0, 640.0, 600.0, 650.0);
  auto gust = [](double t, const state::RigidBodyState&) noexcept {
    state::ExternalWrench e;
    e.f_e_N = Eigen::Vector3d(std::sin(3 * t), std::cos(2 * t), 0.5 * std::sin(t));
    e.tau_e_Nm = 0.01 * Eigen::Vector3d(std::cos(t), 0.0, std::sin(4 * t));
    return e;
  };
  auto run = [&](double dt) {
    sim::QuadrotorSim s = free_body(dt, p);
    state::RigidBodyState x0;
    x0.omega = Eigen::Vector3d(2.0, -1.0, 3.0);
    x0.rotor_speed_radps = w;
    s.reset(x0);
    const int n = static_cast<int>(std::lround(2.0 / dt));
    for (int k = 0; k < n; ++k) s.step(w, gust);
    return s.state();
  };
  const state::RigidBodyState ref = run(1e-3 / 16);
  auto err = [&](const state::RigidBodyState& x) {
    return (x.p - ref.p).norm() + (x.v - ref.v).norm() + (x.R - ref.R).norm() + (x.omega - ref.omega).norm();
  };
  const double e1 = err(run(8e-3)), e2 = err(run(4e-3)), e3 = err(run(2e-3));
  EXPECT_NEAR(e1 / e2, 16.0, 3.2) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 16.0, 3.2) << e2 << " " << e3;
}

TEST(Dynamics, RotationStaysOnSO3AfterOneHourOfFlight) {
  sim::SimParams sp;  // defaults: 1 ms, ground, motor lag
  sim::QuadrotorSim s(model::ardrone(), sp);
  state::RigidBodyState x0;
  x0.p.z() = -1e6;  // far above the ground: an hour of tumbling free flight
  x0.omega = Eigen::Vector3d(3.0, -2.0, 5.0);
  s.reset(x0);
  const model::RotorVector w(500.0, 510.0, 490.0, 505.0);
  for (int k = 0; k < 3600 * 1000; ++k) s.step(w);
  EXPECT_LT(math::orthogonality_error(s.state().R), 1e-12);
  EXPECT_TRUE(s.state().all_finite());
}

TEST(Dynamics, HoverThrustBalancesGravity) {
  const model::QuadrotorParams p = model::ardrone();
  sim::QuadrotorSim s(p, sim::SimParams{});
  const double w_hover = std::sqrt(p.mass_kg * p.gravity_mps2 / (4 * p.rotors[0].c_T));
  state::RigidBodyState x0;
  x0.p.z() = -5.0;
  x0.rotor_speed_radps.setConstant(w_hover);
  s.reset(x0);
  for (int k = 0; k < 2000; ++k) s.step(model::RotorVector::Constant(w_hover));
  EXPECT_LT((s.state().p - x0.p).norm(), 1e-9);
  EXPECT_LT(s.state().omega.norm(), 1e-12);  // X layout with alternating spins: no net torque
}

TEST(Dynamics, MotorLagIsFirstOrderWithSeparateUpAndDownConstants) {
  const model::QuadrotorParams p = model::ardrone();
  sim::QuadrotorSim s(p, sim::SimParams{});
  state::RigidBodyState x0;
  x0.p.z() = -100;
  x0.rotor_speed_radps.setConstant(400.0);
  s.reset(x0);
  const model::RotorVector cmd(600.0, 600.0, 200.0, 200.0);
  for (int k = 0; k < 10; ++k) s.step(cmd);
  const double t = 0.01;
  EXPECT_NEAR(s.state().rotor_speed_radps(0), 600.0 - 200.0 * std::exp(-t / 0.0125), 1e-4);
  EXPECT_NEAR(s.state().rotor_speed_radps(2), 200.0 + 200.0 * std::exp(-t / 0.025), 1e-4);
}

TEST(Dynamics, GroundHoldsTheVehicleUntilThrustLiftsIt) {
  const model::QuadrotorParams p = model::ardrone();
  sim::QuadrotorSim s(p, sim::SimParams{});
  s.reset(state::RigidBodyState{});
  const double w_half = std::sqrt(0.5 * p.mass_kg * p.gravity_mps2 / (4 * p.rotors[0].c_T));
  for (int k = 0; k < 500; ++k) {
    s.step(model::RotorVector::Constant(w_half));
    ASSERT_LE(s.state().p.z(), 0.0);
  }
  EXPECT_EQ(s.state().p.z(), 0.0);
  EXPECT_TRUE(s.in_ground_contact());
  const double w_lift = std::sqrt(1.5 * p.mass_kg * p.gravity_mps2 / (4 * p.rotors[0].c_T));
  for (int k = 0; k < 500; ++k) s.step(model::RotorVector::Constant(w_lift));
  EXPECT_LT(s.state().p.z(), -0.1);
  // Dropped from 1 m it stops on the ground, not under it.
  state::RigidBodyState high;
  high.p.z() = -1.0;
  s.reset(high);
  for (int k = 0; k < 2000; ++k) s.step(model::RotorVector::Zero());
  EXPECT_EQ(s.state().p.z(), 0.0);
  EXPECT_EQ(s.state().v.norm(), 0.0);
}

TEST(Dynamics, TorqueFreeDiagonalBodyConservesEnergyAndAngularMomentum) {
  // The simulator's shortcut for a diagonal inertia (the ArDrone's) keeps the same invariants.
  const model::QuadrotorParams p = model::ardrone();
  ASSERT_TRUE(p.inertia_kgm2.isDiagonal(0.0));
  sim::QuadrotorSim s = free_body(1e-3, p);
  state::RigidBodyState x0;
  x0.omega = Eigen::Vector3d(1.2, -0.4, 0.9);
  s.reset(x0);
  const Eigen::Matrix3d& I = p.inertia_kgm2;
  const double E0 = 0.5 * x0.omega.dot(I * x0.omega);
  const Eigen::Vector3d L0 = I * x0.omega;
  for (int k = 0; k < 100000; ++k) s.step(model::RotorVector::Zero());
  const state::RigidBodyState& x = s.state();
  EXPECT_LT(std::abs(0.5 * x.omega.dot(I * x.omega) - E0) / E0, 1e-6);
  EXPECT_LT((x.R * I * x.omega - L0).norm() / L0.norm(), 1e-6);
}
