// The single-precision plant (QuadrotorSimF): the physics it must keep, and its agreement
// with the double plant, each within a bound derived from float's rounding.
//
// u = 2^-24 is the unit round-off of float: a stored result is off by at most u of itself,
// and a sum of n terms by at most n u of the sum of their magnitudes. Two facts carry the
// bounds below:
//  - rounding that accumulates: a quantity updated N times is off by at most the sum of its
//    N roundings, u |q_k| each, so bounds grow linearly with the step count (the worst case;
//    typical errors are a random walk, far smaller);
//  - an integrated quantity q += dq rounds to within |dq| of itself (q is one of the
//    candidates), so a quantity whose increments sum to D in magnitude stays within 2 D.
// Every bound below is that arithmetic; none has a margin factor.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fixtures.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"

namespace geoflight {
namespace {

using test::asymmetric_body;

constexpr double u = 0x1p-24;  // unit round-off of float
constexpr double kDt = 1e-3;

sim::SimParams free_params(bool motor_dynamics) {
  sim::SimParams sp;
  sp.dt_s = kDt;
  sp.ground_enabled = false;
  sp.motor_dynamics = motor_dynamics;
  return sp;
}

template <class S>
sim::QuadrotorSimT<S> make_plant(const model::QuadrotorParams& v, const sim::SimParams& sp) {
  return sim::QuadrotorSimT<S>(v, sp);
}

double hover_speed(const model::QuadrotorParams& v) {
  return std::sqrt(v.mass_kg * v.gravity_mps2 / (4.0 * v.rotors[0].c_T));
}

// Hover: all four rotors at w_h = sqrt(m g / (4 c_T)), rounded to float.
//  - Thrust: w_h rounded (u, so 2u in w^2), w^2 (u), c_T (u), c_T w^2 (u), the sum of four
//    (3u): |u_T - m g| <= 8 u m g.
//  - Weight m g in float: m, g and their product rounded, 3u. The vertical acceleration left
//    is a <= (8 + 3) u g (the difference of the two near-equal forces is exact).
//  - Roll and pitch: each torque is a sum of four products A_ki w^2 that cancel in exact
//    arithmetic; rounding A_ki (u), the product (u) and the sum (3u) leaves |tau_k| <= 5u
//    sum_i |A_ki| w^2, an angular acceleration alpha = |tau| / J_min.
//  - Over T, integrated with the "within 2 D" rule at each level: v_z <= 2 a T and
//    z <= 2 a T^2; omega <= 2 alpha T, tilt <= 2 alpha T^2, horizontal v <= (4/3) g alpha T^3
//    and horizontal p <= (2/3) g alpha T^4 (the tilt tips the thrust m g sideways). The tilt
//    is read as |vee(R)| = sin(tilt), whose entries carry R's own rounding, at most
//    sqrt(3) 7.3u = 13u (see RotationStaysOnSO3).
TEST(SimFloat, HoverIsAnEquilibrium) {
  const model::QuadrotorParams v = model::ardrone();
  sim::QuadrotorSimF plant = make_plant<float>(v, free_params(true));
  const float w_h = static_cast<float>(hover_speed(v));
  state::RigidBodyStateF x0;
  x0.p = Eigen::Vector3f(1.0f, -2.0f, -3.0f);
  x0.rotor_speed_radps.setConstant(w_h);
  plant.reset(x0);
  const model::RotorVectorT<float> cmd = model::RotorVectorT<float>::Constant(w_h);

  const double W = v.mass_kg * v.gravity_mps2, g = v.gravity_mps2;
  EXPECT_LE(std::abs(static_cast<double>(plant.rotor_wrench(cmd)(3)) - W), 8 * u * W);

  const Eigen::Matrix4d A = model::allocation_matrix(v);
  const double w2 = static_cast<double>(w_h) * static_cast<double>(w_h);
  const double tau_x = 5 * u * A.row(0).cwiseAbs().sum() * w2, tau_y = 5 * u * A.row(1).cwiseAbs().sum() * w2;
  const double J_min = v.inertia_kgm2.diagonal().minCoeff();
  const double alpha = std::hypot(tau_x, tau_y) / J_min, a = 11 * u * g;

  const int N = 1000;
  const double T = N * kDt;
  for (int k = 0; k < N; ++k) plant.step(cmd);
  const state::RigidBodyState x = plant.state().cast<double>();
  const Eigen::Vector3d dp = x.p - x0.p.cast<double>();
  EXPECT_LE(std::abs(x.v.z()), 2 * a * T);
  EXPECT_LE(std::abs(dp.z()), 2 * a * T * T);
  EXPECT_LE(x.omega.norm(), 2 * alpha * T);
  EXPECT_LE(math::vee(x.R).norm(), 2 * alpha * T * T + 13 * u);  // sin(tilt), see RotationStaysOnSO3 for 13u
  EXPECT_LE(x.v.head<2>().norm(), 4.0 / 3.0 * g * alpha * T * T * T);
  EXPECT_LE(dp.head<2>().norm(), 2.0 / 3.0 * g * alpha * T * T * T * T);
  EXPECT_EQ(x.rotor_speed_radps, cmd.cast<double>());  // at its command: the lag has nothing to do
  std::printf("hover %d steps: |dz| %.2e m (bound %.2e), |dp_xy| %.2e m (bound %.2e)\n", N, std::abs(dp.z()),
              2 * a * T * T, dp.head<2>().norm(), 2.0 / 3.0 * g * alpha * T * T * T * T);
}

// Free fall from rest at the origin, rotors stopped: z = g t^2 / 2, v_z = g t.
//  - The acceleration m g / m in float: m, g, m g, 1/m and the product, 5u. The velocity step
//    h a: the four equal stages summed (3u), h (u) and h/6 (u) and the product (u), 6u more:
//    each step adds c = h g (1 + e) with |e| <= 11 u.
//  - v after k steps: its k additions round by at most u |v_j| = u j c each, at most
//    u c k^2 / 2 together: |v - g t| <= g t u (11 + k/2).
//  - z: each step adds h (v + h a / 2) formed with 8u of rounding, from a v already off by
//    u (11 + k/2); summing the v error over the steps gives u k / 3 of z, the additions to z
//    (u |z_j| each) another u k / 3: |z - g t^2/2| <= (g t^2/2) u (19 + 2k/3).
// x and y have zero increments: they must not move at all.
TEST(SimFloat, FreeFallMatchesTheAnalyticSolution) {
  const model::QuadrotorParams v = model::ardrone();
  sim::QuadrotorSimF plant = make_plant<float>(v, free_params(false));
  state::RigidBodyStateF x0;
  x0.p = Eigen::Vector3f(0.0f, 0.0f, 0.0f);
  x0.p.head<2>() << 1.25f, -3.5f;
  plant.reset(x0);
  const double g = v.gravity_mps2;
  double worst_v = 0.0, worst_z = 0.0;  // error / bound
  for (int k = 1; k <= 3000; ++k) {
    plant.step(model::RotorVectorT<float>::Zero());
    const double t = k * kDt;
    const state::RigidBodyState x = plant.state().cast<double>();
    const double v_bound = g * t * u * (11 + k / 2.0), z_bound = 0.5 * g * t * t * u * (19 + 2.0 * k / 3.0);
    ASSERT_LE(std::abs(x.v.z() - g * t), v_bound) << "t=" << t;
    ASSERT_LE(std::abs(x.p.z() - 0.5 * g * t * t), z_bound) << "t=" << t;
    worst_v = std::max(worst_v, std::abs(x.v.z() - g * t) / v_bound);
    worst_z = std::max(worst_z, std::abs(x.p.z() - 0.5 * g * t * t) / z_bound);
    ASSERT_EQ(plant.state().p.x(), 1.25f);
    ASSERT_EQ(plant.state().p.y(), -3.5f);
  }
  std::printf("free fall 3000 steps: largest error / bound: v %.3f, z %.3f\n", worst_v, worst_z);
}

// Torque-free body (asymmetric J): E = omega.J omega / 2 and |J omega| are constants of the
// motion. Each step rounds each component of omega by at most u |omega_i|, which moves E by
// at most u sum_i |omega_i (J omega)_i| <= u lambda_max |omega|^2 <= 2 kappa u E (kappa =
// lambda_max / lambda_min of J) and |J omega| by at most lambda_max u |omega| <= kappa u
// |J omega|. The increment h omega' (|omega'| <= kappa |omega|^2) carries the ~20 roundings
// of the four stages, a relative 20 u h kappa |omega| more per step. J and J^-1 are rounded
// separately, so the float body is Euler's equation for J' = (J^-1 rounded)^-1 with a
// gyroscopic term in J rounded: E' = omega.J' omega / 2 is kept exactly, E is within 2 kappa
// u of it, and |J omega| drifts at a relative rate of at most 4 kappa u |omega|. RK4's own
// truncation error is what the double plant shows on the same flight.
TEST(SimFloat, TorqueFreeRotationConservesEnergyAndMomentum) {
  const model::QuadrotorParams p = asymmetric_body();
  sim::QuadrotorSimF f = make_plant<float>(p, free_params(false));
  sim::QuadrotorSim d = make_plant<double>(p, free_params(false));
  state::RigidBodyState x0;
  x0.omega = Eigen::Vector3d(1.2, -0.4, 0.9);  // near the unstable intermediate axis too
  f.reset(x0.cast<float>());
  d.reset(x0);
  const Eigen::Matrix3d& J = p.inertia_kgm2;
  auto energy = [&](const state::RigidBodyState& x) { return 0.5 * x.omega.dot(J * x.omega); };
  auto momentum = [&](const state::RigidBodyState& x) { return (J * x.omega).norm(); };
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  const double kappa = lambda.maxCoeff() / lambda.minCoeff();
  const state::RigidBodyState xf0 = f.state().cast<double>();  // omega as rounded to float
  const double E0 = energy(xf0), L0 = momentum(xf0);
  const double w_max = std::sqrt(2.0 * E0 / lambda.minCoeff());  // |omega| on the energy ellipsoid

  const int N = 10000;
  for (int k = 0; k < N; ++k) {
    f.step(model::RotorVectorT<float>::Zero());
    d.step(model::RotorVector::Zero());
  }
  const double T = N * kDt, per_step = u * kDt * 20 * kappa * w_max;
  const double rk4_E = std::abs(energy(d.state()) - energy(x0)) / energy(x0);
  const double rk4_L = std::abs(momentum(d.state()) - momentum(x0)) / momentum(x0);
  const double E_bound = rk4_E + 2 * kappa * u + N * (2 * kappa * u + per_step);
  const double L_bound = rk4_L + 4 * kappa * u * w_max * T + N * (kappa * u + per_step);
  const state::RigidBodyState x = f.state().cast<double>();
  const double E_err = std::abs(energy(x) - E0) / E0, L_err = std::abs(momentum(x) - L0) / L0;
  EXPECT_LE(E_err, E_bound);
  EXPECT_LE(L_err, L_bound);
  std::printf("torque-free %d steps: dE/E %.2e (bound %.2e), d|J w|/|J w| %.2e (bound %.2e), double %.1e %.1e\n",
              N, E_err, E_bound, L_err, L_bound, rk4_E, rk4_L);
}

// R on SO(3): after every step one Bjorck iteration Q <- Q (3I - Q^T Q) / 2 takes R back.
// In exact arithmetic it squares the defect it is given (about 50u, far below u after
// squaring). In float, Q^T Q is off by at most 3u per entry (three-term dot products of unit
// columns), 3I - Q^T Q by 5u on the diagonal, and the product (Q / 2) M by 3u of |Q_ij| plus
// sqrt(3)/2 * 5u from M: each entry of the result is off by at most 7.3u, the matrix by
// 3 * 7.3u = 22u in the Frobenius norm, so |R^T R - I|_F <= 2 * 22u = 44u (22 float eps,
// eps = 2^-23), whatever the step count. Without the projection the defect would grow
// with every step.
TEST(SimFloat, RotationStaysOnSO3) {
  sim::QuadrotorSimF plant = make_plant<float>(asymmetric_body(), free_params(false));
  state::RigidBodyStateF x0;
  x0.omega = Eigen::Vector3f(3.0f, -2.0f, 5.0f);
  plant.reset(x0);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    plant.step(model::RotorVectorT<float>::Zero());
    worst = std::max(worst, math::orthogonality_error(plant.state().R.cast<double>()));
  }
  EXPECT_LE(worst, 44 * u);
  std::printf("SO(3) 1e5 steps: largest |R^T R - I| %.2e = %.1f u (bound 44 u)\n", worst, worst / u);
}

// The same rotor commands and disturbances in both plants for 3 s, the float plant against
// the double one. The vehicle is the "+" layout with opposite rotors at equal speeds: the two
// large entries of each torque row of eq. (4) (roll: the arms at 90 and 270 deg, pitch: 0 and
// 180 deg) are exact negatives in float times equal w^2, so they cancel exactly; the other
// two are sin(pi) and cos(pi/2) in double, 1e-16 of an arm's. The flight is a climb with yaw
// and a horizontal drift under the disturbances;
// a tilt would tip the thrust with an error growing as t^4, and a rounding bound would say
// nothing there. What float can change, step by step:
//  - the stored p and v, u |p_k| and u |v_k| each step, and the increments added to them,
//    8u of each (the stages and the weighted sum). An error in v persists in p for the rest
//    of the flight; the wind drag only damps it.
//  - the acceleration, by at most e_a: the 12 roundings of forming m g, the thrust and their
//    sum with the disturbance, 12 u (m g + u_T + |f_e|) / m; the rotor speeds, which the lag
//    (time constant tau <= 25 ms) corrects at 1 - h/tau a step, so their per-step rounding
//    settles below u w tau / h = 25 u w, plus the command's and the rate's rounding, 27 u w
//    in all, 54 u of the thrust; the sinusoid's phase (time, frequency, product, sum: 4 u of
//    the phase, plus u for sin), times its amplitude; the wind drag's 6 roundings of c |r|^2.
// Then |p_f - p_d| <= sum_k u (|p_k| + 8|dp_k|) + sum_k u (|v_k| + 8|dv_k|)(T - t_k) + e_a T^2 / 2
// and |v_f - v_d| <= sum_k u (|v_k| + 8|dv_k|) + e_a T, at every instant up to T.
TEST(SimFloat, MatchesTheDoublePlant) {
  const model::QuadrotorParams v = model::plus_layout();
  const sim::SimParams sp = free_params(true);
  sim::QuadrotorSimF f = make_plant<float>(v, sp);
  sim::QuadrotorSim d = make_plant<double>(v, sp);
  const double w_h = hover_speed(v);
  state::RigidBodyState x0;
  x0.rotor_speed_radps.setConstant(w_h);
  f.reset(x0.cast<float>());
  d.reset(x0);
  // Rotors 0 and 2 (spin -1) faster than 1 and 3 (spin +1): 2 % more thrust than weight and
  // a yaw torque.
  const model::RotorVector cmd(1.04 * w_h, 0.98 * w_h, 1.04 * w_h, 0.98 * w_h);
  const model::RotorVectorT<float> cmd_f = cmd.cast<float>();

  sim::Disturbances dist;
  ParamError error;
  sim::DisturbanceTerm push;
  push.start_s = 0.5;
  push.force_N = Eigen::Vector3d(0.4, -0.3, 0.2);
  sim::DisturbanceTerm wave;
  wave.kind = sim::DisturbanceTerm::Kind::kSinusoid;
  wave.force_N = Eigen::Vector3d(0.3, 0.2, -0.1);
  wave.torque_Nm = Eigen::Vector3d(0.0, 0.0, 0.005);  // yaw only: no tilt
  wave.frequency_hz = 1.3;
  wave.phase_rad = 0.4;
  sim::DisturbanceTerm wind;
  wind.kind = sim::DisturbanceTerm::Kind::kWindDrag;
  wind.wind_mps = Eigen::Vector3d(3.0, -1.0, 0.0);
  wind.drag_coefficient_Ns2pm2 = 0.04;
  ASSERT_TRUE(dist.add(push, error) && dist.add(wave, error) && dist.add(wind, error)) << error.message;
  const sim::DisturbancesF dist_f = dist.cast<float>();

  const int N = 3000;
  const double T = N * kDt, m = v.mass_kg, W = m * v.gravity_mps2;
  double sum_p = 0.0, sum_v = 0.0, sum_v_weighted = 0.0, u_T_max = 0.0, f_e_max = 0.0, drag_max = 0.0;
  double dev_p = 0.0, dev_v = 0.0;
  for (int k = 0; k < N; ++k) {
    const state::RigidBodyState before = d.state();
    const double t = d.time_s();
    u_T_max = std::max(u_T_max, d.rotor_wrench(before.rotor_speed_radps)(3));
    f_e_max = std::max(f_e_max, dist(t, before).f_e_N.norm());
    const Eigen::Vector3d rel = wind.wind_mps - before.v;
    drag_max = std::max(drag_max, wind.drag_coefficient_Ns2pm2 * rel.squaredNorm());
    d.step(cmd, dist);
    f.step(cmd_f, dist_f);
    ASSERT_EQ(f.time_s(), d.time_s());  // one clock, kept in double by both
    const state::RigidBodyState& x = d.state();
    sum_p += u * (x.p.norm() + 8 * (x.p - before.p).norm());
    const double v_round = u * (x.v.norm() + 8 * (x.v - before.v).norm());
    sum_v += v_round;
    sum_v_weighted += v_round * (T - d.time_s());
    const state::RigidBodyState xf = f.state().cast<double>();
    dev_p = std::max(dev_p, (xf.p - x.p).norm());
    dev_v = std::max(dev_v, (xf.v - x.v).norm());
  }
  const double phase_max = 2.0 * math::kPi * wave.frequency_hz * T + wave.phase_rad;
  const double e_a = u / m *
                     (12 * (W + u_T_max + f_e_max) + 54 * u_T_max + (4 * phase_max + 1) * wave.force_N.norm() +
                      6 * drag_max);
  const double p_bound = sum_p + sum_v_weighted + 0.5 * e_a * T * T, v_bound = sum_v + e_a * T;
  EXPECT_LE(dev_p, p_bound);
  EXPECT_LE(dev_v, v_bound);
  // The flight does what the commands ask: it climbs, yaws and drifts with the wind.
  EXPECT_LT(d.state().p.z(), -0.05);
  EXPECT_GT(std::abs(d.state().omega.z()), 0.1);
  EXPECT_GT(d.state().p.head<2>().norm(), 0.1);
  std::printf("float vs double, 3 s: |dp| %.2e m (bound %.2e), |dv| %.2e m/s (bound %.2e)\n", dev_p, p_bound,
              dev_v, v_bound);
}

// A float disturbance term that cannot act is refused, not kept silently.
TEST(SimFloat, DisturbanceTermsMustSurviveRounding) {
  sim::DisturbancesF dist;
  ParamError error;
  sim::DisturbanceTerm t;
  t.start_s = 100.0;
  t.end_s = 100.0 + 1e-6;  // below float's resolution at 100 s (7.6e-6 s)
  EXPECT_FALSE(dist.add(t, error));
  EXPECT_STREQ(error.field, "end_s");
  t.end_s = INFINITY;
  t.force_N = Eigen::Vector3d(1e39, 0.0, 0.0);  // finite in double, Inf in float
  EXPECT_FALSE(dist.add(t, error));
  t.force_N.setZero();
  EXPECT_TRUE(dist.add(t, error));
  EXPECT_EQ(dist.size(), 1);
  sim::Disturbances dist_d;  // both are fine in double
  t.end_s = 100.0 + 1e-6;
  t.force_N = Eigen::Vector3d(1e39, 0.0, 0.0);
  EXPECT_TRUE(dist_d.add(t, error));
}

}  // namespace
}  // namespace geoflight
