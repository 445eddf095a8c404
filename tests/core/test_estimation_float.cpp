// The estimators in single precision (issue #16): WrenchEstimatorF and MassEstimatorF fed the
// same flight as their double instantiations must give the same estimate up to float's
// rounding, and must be buildable through create() alone (the no-exceptions path).
//
// The flight (double, closed loop, 1 kHz, 20 s): the ArDrone hovers 2 m up under the
// geometric controller, which, like the estimators, believes the nominal 1.52 kg; the plant
// carries a 0.3 kg payload. From t = 4 s a horizontal force step and a body torque step act,
// from t = 8 s a horizontal sinusoidal force and torque on top. The recorded estimator inputs
// are fed to the double estimator as they are and to the float one rounded to float.
//
// Everything is built with create(), so the file also compiles without exceptions, as
// firmware would build it (GoogleTest supports that); from the source tree, for instance:
//   g++ -std=c++17 -O2 -fno-exceptions -fno-rtti -DGTEST_HAS_RTTI=0 -Iinclude -isystem /usr/include/eigen3
//       tests/core/test_estimation_float.cpp -lgtest -lgtest_main -pthread -o /tmp/float_noexc
// and run /tmp/float_noexc (the first test prints which way it was built).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"

using namespace geoflight;
namespace ge = geoflight::estimation;

namespace {

constexpr double kDt = 1e-3;
constexpr float kDtF = 1e-3f;
constexpr int kSteps = 20'000;  // 20 s
constexpr double kPayloadKg = 0.3;
constexpr double kEpsF = std::numeric_limits<float>::epsilon();  // 1.19e-7

struct Flight {
  std::vector<ge::WrenchEstimatorInput> inputs;  // one per step, after the plant's step
  ge::WrenchEstimatorInput start;                // the state the estimators are reset to
  double max_speed_mps = 0.0, max_rate_radps = 0.0;
  // Magnitudes of the momentum balance's terms (inf-norms), for the bound below:
  double max_momentum_Ns = 0.0;          // |m v|
  double max_angular_momentum_Nms = 0.0; // |I omega|
  double max_torque_terms_Nm = 0.0;      // |tau| + |omega x I omega|
};

const Flight& flight() {
  static const Flight f = [] {
    Flight out;
    const model::QuadrotorParams vehicle = model::ardrone();
    model::QuadrotorParams plant_vehicle = vehicle;
    plant_vehicle.mass_kg += kPayloadKg;
    sim::SimParams sp;
    sp.dt_s = kDt;
    sp.ground_enabled = false;
    sp.motor_dynamics = false;  // the estimator is told the wrench the rotors produce
    ParamError error;
    std::optional<control::GeometricController> controller =
        control::GeometricController::create(vehicle, control::ControllerParams{}, error);
    const std::optional<model::Allocator> allocator = model::Allocator::create(vehicle, error);
    std::optional<sim::QuadrotorSim> plant = sim::QuadrotorSim::create(plant_vehicle, sp, error);
    if (!(controller && allocator && plant)) return out;  // FlightIsAPerturbedHover reports it

    sim::Disturbances push;
    sim::DisturbanceTerm step;  // horizontal: eq. (27) reads the payload from f_ez alone
    step.start_s = 4.0;
    step.force_N = Eigen::Vector3d(0.8, -0.5, 0.0);
    step.torque_Nm = Eigen::Vector3d(0.01, -0.008, 0.004);
    if (!push.add(step, error)) return out;
    sim::DisturbanceTerm wave;
    wave.kind = sim::DisturbanceTerm::Kind::kSinusoid;
    wave.start_s = 8.0;
    wave.force_N = Eigen::Vector3d(0.4, 0.3, 0.0);
    wave.torque_Nm = Eigen::Vector3d(0.005, 0.004, -0.002);
    wave.frequency_hz = 0.5;
    if (!push.add(wave, error)) return out;

    state::FlatReference ref;
    ref.p = Eigen::Vector3d(0.0, 0.0, -2.0);
    state::RigidBodyState x0;
    x0.p = ref.p;
    plant->reset(x0);
    out.start.velocity_world_mps = x0.v;
    out.start.omega_body_radps = x0.omega;
    out.start.R_body_to_world = x0.R;
    out.inputs.reserve(kSteps);
    for (int k = 0; k < kSteps; ++k) {
      const control::ControllerOutput& c = controller->update(plant->state(), ref);
      const model::AllocationResult a = allocator->allocate(c.wrench);
      plant->step(a.speed_radps, push);
      const state::RigidBodyState& y = plant->state();
      ge::WrenchEstimatorInput in;
      in.velocity_world_mps = y.v;
      in.omega_body_radps = y.omega;
      in.R_body_to_world = y.R;
      in.thrust_N = a.achieved.u_T_N;
      in.torque_body_Nm = a.achieved.tau_Nm;
      out.inputs.push_back(in);
      out.max_speed_mps = std::max(out.max_speed_mps, y.v.norm());
      out.max_rate_radps = std::max(out.max_rate_radps, y.omega.norm());
      const Eigen::Vector3d I_omega = vehicle.inertia_kgm2 * y.omega;
      out.max_momentum_Ns = std::max(out.max_momentum_Ns, (vehicle.mass_kg * y.v).lpNorm<Eigen::Infinity>());
      out.max_angular_momentum_Nms = std::max(out.max_angular_momentum_Nms, I_omega.lpNorm<Eigen::Infinity>());
      out.max_torque_terms_Nm =
          std::max(out.max_torque_terms_Nm, a.achieved.tau_Nm.lpNorm<Eigen::Infinity>() +
                                                y.omega.cross(I_omega).lpNorm<Eigen::Infinity>());
    }
    return out;
  }();
  return f;
}

ge::WrenchEstimatorInputF to_float(const ge::WrenchEstimatorInput& in) {
  ge::WrenchEstimatorInputF f;
  f.velocity_world_mps = in.velocity_world_mps.cast<float>();
  f.omega_body_radps = in.omega_body_radps.cast<float>();
  f.R_body_to_world = in.R_body_to_world.cast<float>();
  f.thrust_N = static_cast<float>(in.thrust_N);
  f.torque_body_Nm = in.torque_body_Nm.cast<float>();
  return f;
}

ge::WrenchEstimatorParams estimator_params(int order, double cutoff_radps, double nominal_dt_s) {
  const model::QuadrotorParams vehicle = model::ardrone();
  ge::WrenchEstimatorParams p;
  p.mass_kg = vehicle.mass_kg;
  p.inertia_kgm2 = vehicle.inertia_kgm2;
  p.gravity_mps2 = vehicle.gravity_mps2;
  p.order = order;
  p.cutoff_radps = cutoff_radps;
  p.nominal_dt_s = nominal_dt_s;
  return p;
}

ge::MassEstimatorParams mass_params() {
  ge::MassEstimatorParams p;
  p.nominal_mass_kg = model::ardrone().mass_kg;
  p.gravity_mps2 = model::ardrone().gravity_mps2;
  p.window_s = 1.0;
  p.tolerance_kg = 1e-3;
  return p;
}

struct Comparison {
  double max_force_diff_N = 0.0;     // max_k |f_hat_float - f_hat_double|_inf
  double max_torque_diff_Nm = 0.0;   // max_k |tau_hat_float - tau_hat_double|_inf
  double max_force_N = 0.0;          // max_k |f_hat_double|_inf
  double max_torque_Nm = 0.0;        // max_k |tau_hat_double|_inf
  double final_force_diff_N = 0.0;
  double mass_double_kg = 0.0, mass_float_kg = 0.0;
  double max_mass_diff_kg = 0.0;     // over the steps where both have a settled estimate
  bool both_have_mass = false;
  bool all_ok = true;
};

Comparison compare(const ge::WrenchEstimatorParams& p) {
  const Flight& f = flight();
  ParamError error;
  std::optional<ge::WrenchEstimator> d = ge::WrenchEstimator::create(p, error);
  std::optional<ge::WrenchEstimatorF> s = ge::WrenchEstimatorF::create(p, error);
  std::optional<ge::MassEstimator> md = ge::MassEstimator::create(mass_params(), error);
  std::optional<ge::MassEstimatorF> ms = ge::MassEstimatorF::create(mass_params(), error);
  Comparison c;
  if (!(d && s && md && ms)) {
    ADD_FAILURE() << "create() refused valid parameters: " << error.where << ": " << error.field << " "
                  << error.message;
    c.all_ok = false;
    return c;
  }
  const ge::WrenchEstimatorInputF start = to_float(f.start);
  d->reset(f.start.velocity_world_mps, f.start.omega_body_radps, f.start.R_body_to_world);
  s->reset(start.velocity_world_mps, start.omega_body_radps, start.R_body_to_world);
  for (const ge::WrenchEstimatorInput& in : f.inputs) {
    d->update(in, kDt);
    s->update(to_float(in), kDtF);
    md->update(d->force_world_N(), kDt);
    ms->update(s->force_world_N(), kDtF);
    c.all_ok = c.all_ok && d->status() == ge::EstimatorStatus::kOk && s->status() == ge::EstimatorStatus::kOk;
    const ge::Vector6d diff = s->wrench().cast<double>() - d->wrench();
    c.max_force_diff_N = std::max(c.max_force_diff_N, diff.head<3>().lpNorm<Eigen::Infinity>());
    c.max_torque_diff_Nm = std::max(c.max_torque_diff_Nm, diff.tail<3>().lpNorm<Eigen::Infinity>());
    c.max_force_N = std::max(c.max_force_N, d->wrench().head<3>().lpNorm<Eigen::Infinity>());
    c.max_torque_Nm = std::max(c.max_torque_Nm, d->wrench().tail<3>().lpNorm<Eigen::Infinity>());
    c.final_force_diff_N = diff.head<3>().lpNorm<Eigen::Infinity>();
    if (md->has_estimate() && ms->has_estimate()) {
      c.both_have_mass = true;
      c.max_mass_diff_kg = std::max(c.max_mass_diff_kg, std::abs(static_cast<double>(ms->mass_kg()) - md->mass_kg()));
    }
  }
  c.mass_double_kg = md->mass_kg();
  c.mass_float_kg = static_cast<double>(ms->mass_kg());
  return c;
}

// The bound on |w_hat_float - w_hat_double|, per channel (force in N, torque in N m).
//
// Float rounding (eps = 1.19e-7, unit round-off eps / 2) reaches the estimate in four ways:
//  1. The momentum balance w_bar: its largest terms (m g and u_T ~ 15 N for the force, tau
//     and omega x I omega for the torque, M in all) cancel down to w_e; a few roundings of
//     that size, <= 4 eps M, pass the filter with its DC gain 1.
//  2. The momentum q (the input rounded to float, then m v or I omega rounded: <= eps |q|)
//     enters as a difference (e_k - e_{k-1}) / dt, which the low-pass attenuates to at most
//     eps |q| times the total variation of its impulse response, <= 2 K_max: 2 K_max eps Q.
//  3. The chain state: gamma_i's update rounds by (r + 1) eps / 2 |gamma_i| per step, and a
//     persistent error delta per step in gamma_i acts like an input delta / (K_i dt); with
//     |gamma_i| <= W (W = max |w_hat| on the channel) that is (r + 1) / 2 eps W sum_i 1 / (K_i dt).
//  4. Ad, Bd rounded to float (entries ~1, against I - Ad ~ K dt) move the DC gain by
//     eps / 2 sum_i 1 / (K_i dt) at most: W times that.
// So |diff| <= eps (4 M + 2 K_max Q + (r + 2) / 2 W sum_i 1 / (K_i dt)); the test allows twice
// that. The last term dominates: 1 / (K dt) ~ 100 steps of accumulation at 10 rad/s, 1 kHz.
// For r = 4, omega_c = 10 rad/s (K = 3.8, 7.7, 13, 26 /s), W = 3.9 N, M = 15 N: ~1.4e-3 N.
// A float estimator with a real defect (a gain, dt or m g off by 1e-3, a dropped term, a
// double->float mix-up in the discretisation) misses it by far; the measured values are
// printed.
double bound(const ge::WrenchEstimator& est, double M, double Q, double W) {
  double k_max = 0.0, sum_inv_k_dt = 0.0;
  for (int i = 0; i < est.order(); ++i) {
    k_max = std::max(k_max, est.gains()[i]);
    sum_inv_k_dt += 1.0 / (est.gains()[i] * kDt);
  }
  const double r = est.order();
  return 2.0 * kEpsF * (4.0 * M + 2.0 * k_max * Q + (r + 2.0) / 2.0 * W * sum_inv_k_dt);
}

}  // namespace

// The flight really is what the comparison needs: a hovering vehicle, moving a little.
TEST(EstimationFloat, FlightIsAPerturbedHover) {
  std::printf("built %s exceptions\n", GEOFLIGHT_HAS_EXCEPTIONS ? "with" : "without");
  const Flight& f = flight();
  ASSERT_EQ(f.inputs.size(), static_cast<std::size_t>(kSteps)) << "create() refused the flight's set-up";
  EXPECT_GT(f.max_speed_mps, 0.05);
  EXPECT_LT(f.max_speed_mps, 2.0);
  EXPECT_GT(f.max_rate_radps, 0.01);
  EXPECT_NEAR(f.inputs.back().thrust_N, (1.52 + kPayloadKg) * 9.81, 1.0);
}

// Orders 1, 2 and 4, discretised once in double at construction (nominal_dt_s) or, for
// order 2, on the first step in float (nominal_dt_s = 0): the float estimate follows the
// double one within the bound above, and the mass estimates agree within 1 g.
TEST(EstimationFloat, TracksTheDoubleEstimatorWithinFloatRounding) {
  struct Case {
    int order;
    double cutoff_radps;
    double nominal_dt_s;
  };
  const model::QuadrotorParams vehicle = model::ardrone();
  const double mg = vehicle.mass_kg * vehicle.gravity_mps2;
  for (const Case& k : {Case{1, 8.0, kDt}, Case{2, 10.0, kDt}, Case{2, 10.0, 0.0}, Case{4, 10.0, kDt}}) {
    const ge::WrenchEstimatorParams p = estimator_params(k.order, k.cutoff_radps, k.nominal_dt_s);
    const ge::WrenchEstimator reference(unchecked, p);
    const Comparison c = compare(p);
    EXPECT_TRUE(c.all_ok);
    const Flight& f = flight();
    const double force_bound = bound(reference, mg, f.max_momentum_Ns, c.max_force_N);
    const double torque_bound = bound(reference, f.max_torque_terms_Nm, f.max_angular_momentum_Nms, c.max_torque_Nm);
    std::printf("r = %d, omega_c = %.0f rad/s, nominal_dt %.0e s: max |f diff| %.3e N (bound %.3e, |f| <= %.2f N), "
                "max |tau diff| %.3e N m (bound %.3e, |tau| <= %.3f N m); mass %.6f (double) vs %.6f (float) kg, "
                "max diff %.3e kg\n",
                k.order, k.cutoff_radps, k.nominal_dt_s, c.max_force_diff_N, force_bound, c.max_force_N,
                c.max_torque_diff_Nm, torque_bound, c.max_torque_Nm, c.mass_double_kg, c.mass_float_kg,
                c.max_mass_diff_kg);
    EXPECT_GT(c.max_force_N, 2.5) << "the payload (2.9 N) and the step should show in f_hat";
    EXPECT_LT(c.max_force_diff_N, force_bound) << "order " << k.order;
    EXPECT_LT(c.max_torque_diff_Nm, torque_bound) << "order " << k.order;
    EXPECT_GT(c.max_force_diff_N, 0.0) << "the float run should not be bit-identical to the double one";
    // Mass: both windows close on the same sample (the window ends within half a step of
    // window_s, however the float sum of dt rounds), so the float mean differs from the
    // double one by the force difference, |f_z diff| / g, plus the rounding of the window's
    // sum: 1000 additions, each off by at most u = 2^-24 of a partial sum of at most
    // (m + payload) x 1 s.
    const double u = std::ldexp(1.0, -24);
    const double mass_bound = force_bound / vehicle.gravity_mps2 + 1000.0 * u * (vehicle.mass_kg + kPayloadKg);
    ASSERT_TRUE(c.both_have_mass) << "order " << k.order;
    EXPECT_LT(c.max_mass_diff_kg, mass_bound) << "order " << k.order;
    EXPECT_NEAR(c.mass_double_kg, vehicle.mass_kg + kPayloadKg, 5e-3);
  }
}

// create() is the only way a float estimator is made here (the firmware's path, which has
// no throwing constructors): it refuses what the double one refuses, with the same error.
TEST(EstimationFloat, CreateRefusesWhatTheDoubleOneRefuses) {
  ge::WrenchEstimatorParams bad = estimator_params(2, 10.0, kDt);
  bad.mass_kg = -1.0;
  ParamError error_d, error_f;
  EXPECT_FALSE(ge::WrenchEstimator::create(bad, error_d));
  EXPECT_FALSE(ge::WrenchEstimatorF::create(bad, error_f));
  ASSERT_TRUE(error_f);
  EXPECT_STREQ(error_f.field, error_d.field);
  EXPECT_STREQ(error_f.field, "mass_kg");

  ge::MassEstimatorParams bad_mass = mass_params();
  bad_mass.window_s = 0.0;
  EXPECT_FALSE(ge::MassEstimatorF::create(bad_mass, error_f));
  ASSERT_TRUE(error_f);
  EXPECT_STREQ(error_f.field, "window_s");

  // Valid: an estimator that, anchored at rest, reads a 1 N push (within 1e-3 N: the
  // velocity ramp's rounding, eps |v| / dt ~ 2e-4 N per sample, is filtered, not removed).
  std::optional<ge::WrenchEstimatorF> est = ge::WrenchEstimatorF::create(estimator_params(2, 10.0, kDt), error_f);
  ASSERT_TRUE(est) << error_f.field;
  EXPECT_FALSE(error_f);
  const float m = 1.52f, g = 9.81f;
  ge::WrenchEstimatorInputF in;
  in.thrust_N = m * g;
  est->update(in, kDtF);  // anchors q(0)
  for (int k = 1; k <= 3000; ++k) {
    in.velocity_world_mps.x() = (1.0f / m) * static_cast<float>(k) * kDtF;  // a = 1 N / m along x
    est->update(in, kDtF);
  }
  EXPECT_EQ(est->status(), ge::EstimatorStatus::kOk);
  EXPECT_NEAR(est->force_world_N().x(), 1.0f, 1e-3f);
  EXPECT_NEAR(est->force_world_N().z(), 0.0f, 1e-4f);
  // Rejects a non-finite sample and holds, as the double one does.
  in.thrust_N = std::numeric_limits<float>::quiet_NaN();
  const ge::Vector6f held = est->wrench();
  est->update(in, kDtF);
  EXPECT_EQ(est->status(), ge::EstimatorStatus::kInputRejected);
  EXPECT_EQ(est->wrench(), held);
}
