// The wind field and the aerodynamics against their analytic forms: rotor and body drag
// linear/quadratic in airspeed with the set coefficients, the 1-cosine gust's shape, the
// Dryden generator's variance and spectrum against MIL-F-8785C, the ground-effect ratio of
// Cheeseman and Bennett, determinism by seed, and the plant with every model on (double and
// float) against the same plant with the models off plus the models as an external wrench.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "geoflight/math/so3.hpp"
#include "geoflight/sim/aerodynamics.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/sim/wind.hpp"

#include "fixtures.hpp"

using namespace geoflight;

namespace {

sim::DrydenParams moderate_at_10m() {
  sim::DrydenParams d;
  d.enabled = true;
  d.intensity = sim::TurbulenceIntensity::kModerate;
  d.altitude_m = 10.0;
  d.airspeed_mps = 5.0;
  d.seed = 42;
  return d;
}

}  // namespace

TEST(RotorDrag, ForceIsLinearInAirspeedWithTheSetCoefficient) {
  const model::QuadrotorParams v = model::ardrone();
  sim::AeroParams a;
  a.rotor_drag_Ns_per_m_rad = 8.06428e-5;
  sim::WindParams w;
  const sim::Aerodynamics aero(v, a, w, 1e-3);
  const model::RotorVector speeds(600.0, 640.0, 660.0, 620.0);
  const Eigen::Matrix3d R = math::exp_so3(Eigen::Vector3d(0.1, -0.2, 0.7));
  for (double speed : {0.5, 1.0, 2.0, 4.0}) {
    const Eigen::Vector3d vb = speed * Eigen::Vector3d(0.6, -0.8, 0.0);  // in the rotor plane
    const sim::AeroTerms t = aero.terms(Eigen::Vector3d(0, 0, -5), R * vb, R, Eigen::Vector3d::Zero(), speeds);
    const Eigen::Vector3d expected = -a.rotor_drag_Ns_per_m_rad * speeds.sum() * (R * vb);
    EXPECT_LT((t.drag_force_N - expected).norm(), 1e-12 * (1.0 + expected.norm())) << speed;
    EXPECT_DOUBLE_EQ(t.thrust_ratio, 1.0);
  }
  // Along the rotor axis the rotor drag is zero.
  const sim::AeroTerms axial = aero.terms(Eigen::Vector3d(0, 0, -5), R * Eigen::Vector3d(0, 0, 3), R,
                                          Eigen::Vector3d::Zero(), speeds);
  EXPECT_LT(axial.drag_force_N.norm(), 1e-15);
  // Its moment is r_i x H_i: with unequal rotor speeds a lateral airspeed gives a (yaw) torque.
  const Eigen::Vector3d vb(2.0, 0.0, 0.0);
  const sim::AeroTerms t = aero.terms(Eigen::Vector3d(0, 0, -5), vb, Eigen::Matrix3d::Identity(),
                                      Eigen::Vector3d::Zero(), speeds);
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const auto& r = v.rotors[i];
    const Eigen::Vector3d ri(r.arm_length_m * std::cos(r.angle_rad), r.arm_length_m * std::sin(r.angle_rad), 0.0);
    tau += ri.cross(-a.rotor_drag_Ns_per_m_rad * speeds(i) * vb);
  }
  EXPECT_LT((t.drag_torque_Nm - tau).norm(), 1e-15);
  EXPECT_GT(t.drag_torque_Nm.norm(), 1e-7);
}

TEST(RotorDrag, WindActsThroughTheAirRelativeVelocity) {
  const model::QuadrotorParams v = model::ardrone();
  sim::AeroParams a;
  a.rotor_drag_Ns_per_m_rad = 1e-4;
  a.body_drag_Ns2pm2 = Eigen::Vector3d(0.1, 0.2, 0.3);
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(3.0, -1.0, 0.5);
  sim::Aerodynamics windy(v, a, w, 1e-3);
  const sim::Aerodynamics calm(v, a, sim::WindParams{}, 1e-3);
  windy.advance(0.0, Eigen::Vector3d(0, 0, -2));
  const model::RotorVector speeds = model::RotorVector::Constant(650.0);
  const Eigen::Vector3d vel(1.0, 2.0, -0.5);
  const sim::AeroTerms a1 = windy.terms(Eigen::Vector3d(0, 0, -2), vel, Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d::Zero(), speeds);
  const sim::AeroTerms a2 = calm.terms(Eigen::Vector3d(0, 0, -2), vel - w.mean_mps, Eigen::Matrix3d::Identity(),
                                       Eigen::Vector3d::Zero(), speeds);
  EXPECT_LT((a1.drag_force_N - a2.drag_force_N).norm(), 1e-14);
  EXPECT_EQ(a1.wind_mps, w.mean_mps);
}

TEST(BodyDrag, ForceIsQuadraticPerBodyAxis) {
  const model::QuadrotorParams v = model::ardrone();
  sim::AeroParams a;
  a.body_drag_Ns2pm2 = Eigen::Vector3d(0.05, 0.07, 0.1);
  const sim::Aerodynamics aero(v, a, sim::WindParams{}, 1e-3);
  const Eigen::Matrix3d R = math::exp_so3(Eigen::Vector3d(0.3, 0.1, -1.0));
  const Eigen::Vector3d vb(3.0, -2.0, 1.0);
  const sim::AeroTerms t = aero.terms(Eigen::Vector3d(0, 0, -5), R * vb, R, Eigen::Vector3d::Zero(),
                                      model::RotorVector::Constant(600.0));
  const Eigen::Vector3d expected = R * (-vb.norm() * a.body_drag_Ns2pm2.cwiseProduct(vb));
  EXPECT_LT((t.drag_force_N - expected).norm(), 1e-13);
  // Doubling the airspeed quadruples the force.
  const sim::AeroTerms t2 = aero.terms(Eigen::Vector3d(0, 0, -5), 2.0 * R * vb, R, Eigen::Vector3d::Zero(),
                                       model::RotorVector::Constant(600.0));
  EXPECT_LT((t2.drag_force_N - 4.0 * t.drag_force_N).norm(), 1e-12);
}

TEST(GroundEffect, RatioAtHalfOneAndTwoRotorRadiiIsCheesemanBennett) {
  const double r = 0.1;
  sim::AeroParams a;
  a.ground_effect_rotor_radius_m = r;
  a.ground_effect_min_height_radii = 0.3;
  const sim::Aerodynamics aero(model::ardrone(), a, sim::WindParams{}, 1e-3);
  const struct {
    double radii, ratio;
  } cases[] = {{0.5, 4.0 / 3.0}, {1.0, 16.0 / 15.0}, {2.0, 64.0 / 63.0}};
  for (const auto& c : cases) {
    const sim::AeroTerms t = aero.terms(Eigen::Vector3d(0, 0, -c.radii * r), Eigen::Vector3d::Zero(),
                                        Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), model::RotorVector::Zero());
    EXPECT_NEAR(t.thrust_ratio, c.ratio, 1e-14) << c.radii;
    EXPECT_NEAR(t.thrust_ratio, 1.0 / (1.0 - std::pow(1.0 / (4.0 * c.radii), 2)), 1e-14);
  }
  // Below the clamp the ratio is held, and finite on the ground.
  const double held = 1.0 / (1.0 - std::pow(1.0 / (4.0 * 0.3), 2));
  for (double z : {-0.02, 0.0}) {
    const sim::AeroTerms t = aero.terms(Eigen::Vector3d(0, 0, z), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d::Zero(), model::RotorVector::Zero());
    EXPECT_DOUBLE_EQ(t.thrust_ratio, held);
  }
  a.ground_effect_min_height_radii = 0.25;
  EXPECT_TRUE(a.check());
}

TEST(GroundEffect, HoveringPlantCarriesMoreWeightNearTheGround) {
  // Rotor speeds that just hold the vehicle out of ground effect accelerate it up at g/3 at
  // (and below) 0.5 r.
  model::QuadrotorParams v = model::ardrone();
  sim::SimParams sp;
  sp.ground_enabled = false;
  sp.motor_dynamics = false;
  sim::QuadrotorSim plant(v, sp);
  sim::AeroParams a;
  a.ground_effect_rotor_radius_m = 0.1;
  ASSERT_FALSE(plant.set_aerodynamics(a, sim::WindParams{}));
  state::RigidBodyState x;
  x.p.z() = -0.03;  // below the clamp at 0.5 r = 0.05 m: the ratio is 4/3 over the whole step
  const double w_hover = std::sqrt(v.mass_kg * v.gravity_mps2 / (4.0 * v.rotors[0].c_T));
  x.rotor_speed_radps.setConstant(w_hover);
  plant.reset(x);
  plant.step(model::RotorVector::Constant(w_hover));
  const double a_up = -plant.state().v.z() / sp.dt_s;
  EXPECT_NEAR(a_up, v.gravity_mps2 * (4.0 / 3.0 - 1.0), 1e-6);
  EXPECT_NEAR(plant.aerodynamics().force_N.z(), -v.mass_kg * v.gravity_mps2 / 3.0, 1e-2);
}

TEST(Gust, OneMinusCosineShape) {
  sim::WindParams w;
  w.gust_count = 1;
  w.gusts[0].start_s = 2.0;
  w.gusts[0].duration_s = 4.0;
  w.gusts[0].amplitude_mps = Eigen::Vector3d(6.0, -3.0, 1.0);
  ASSERT_FALSE(w.check());
  const sim::WindField f(w, 1e-3);
  const Eigen::Vector3d p(0, 0, -10);
  EXPECT_EQ(f.at(1.999, p), Eigen::Vector3d::Zero());
  EXPECT_EQ(f.at(6.001, p), Eigen::Vector3d::Zero());
  for (double t : {2.0, 2.5, 3.0, 4.0, 5.0, 5.9}) {
    const Eigen::Vector3d expected = 0.5 * w.gusts[0].amplitude_mps * (1.0 - std::cos(2.0 * M_PI * (t - 2.0) / 4.0));
    EXPECT_LT((f.at(t, p) - expected).norm(), 1e-14) << t;
  }
  EXPECT_LT((f.at(4.0, p) - w.gusts[0].amplitude_mps).norm(), 1e-14);  // the peak at mid-gust
}

TEST(Wind, LogarithmicProfileScalesTheMeanWithHeight) {
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(5.0, 0.0, 0.0);
  w.profile_reference_height_m = 6.096;  // 20 ft
  const sim::WindField f(w, 1e-3);
  EXPECT_NEAR(f.at(0.0, Eigen::Vector3d(0, 0, -6.096)).x(), 5.0, 1e-12);
  const double z0 = w.roughness_length_m;
  EXPECT_NEAR(f.at(0.0, Eigen::Vector3d(0, 0, -30.0)).x(), 5.0 * std::log(30.0 / z0) / std::log(6.096 / z0), 1e-12);
  EXPECT_EQ(f.at(0.0, Eigen::Vector3d(0, 0, -0.01)).x(), 0.0);
}

TEST(Dryden, ScalesAreTheLowAltitudeModel) {
  const sim::DrydenScales s = sim::dryden_scales(moderate_at_10m());
  const double h_ft = 10.0 / 0.3048, c = 0.177 + 0.000823 * h_ft;
  EXPECT_NEAR(s.sigma_w_mps, 0.1 * 30.0 * 1852.0 / 3600.0, 1e-12);  // 0.1 W20, W20 = 30 kt
  EXPECT_NEAR(s.sigma_u_mps, s.sigma_w_mps / std::pow(c, 0.4), 1e-12);
  EXPECT_NEAR(s.L_u_m, h_ft / std::pow(c, 1.2) * 0.3048, 1e-9);
  EXPECT_DOUBLE_EQ(s.L_w_m, 10.0);
  EXPECT_NEAR(s.sigma_u_mps, 2.914, 2e-3);
  EXPECT_NEAR(s.L_u_m, 67.3, 0.1);
}

// Welch's method (Hann window, 50 % overlap) against the one-sided PSD of the specification.
// The sample is long against the slowest filter (L_u/V = 13.5 s): 2^22 samples at 10 Hz, 117 h.
// (The exact discretisation makes the sample rate free; 10 Hz buys a long record.)
TEST(Dryden, VarianceAndSpectrumMatchTheSpecification) {
  sim::DrydenParams p = moderate_at_10m();
  const double fs = 10.0, T = 1.0 / fs;
  sim::DrydenTurbulence turb(p, T);
  const int n = 1 << 22;
  std::vector<double> u(n), v(n), w(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d s = turb.step();
    u[k] = s.x(), v[k] = s.y(), w[k] = s.z();
  }
  const sim::DrydenScales sc = sim::dryden_scales(p);
  auto var = [&](const std::vector<double>& x) {
    double m = 0.0, q = 0.0;
    for (double e : x) m += e, q += e * e;
    m /= n;
    return q / n - m * m;
  };
  // Relative standard error of a variance over a record of n T of a process with correlation
  // time tau = L/V: about sqrt(4 tau / (n T)), 1.1 % for u and v, 0.4 % for w; the bounds are
  // 3.5 and 4.5 of them.
  EXPECT_NEAR(var(u) / (sc.sigma_u_mps * sc.sigma_u_mps), 1.0, 0.04);
  EXPECT_NEAR(var(v) / (sc.sigma_v_mps * sc.sigma_v_mps), 1.0, 0.04);
  EXPECT_NEAR(var(w) / (sc.sigma_w_mps * sc.sigma_w_mps), 1.0, 0.02);

  // Welch PSD at segment length 4096 (0.0024 Hz resolution), averaged over 2047 segments.
  const int m = 4096;
  std::vector<double> hann(m);
  double wss = 0.0;
  for (int i = 0; i < m; ++i) hann[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / m), wss += hann[i] * hann[i];
  auto welch_at = [&](const std::vector<double>& x, int bin) {  // one-sided, per rad/s
    double acc = 0.0;
    int segments = 0;
    const std::complex<double> step = std::polar(1.0, -2.0 * M_PI * bin / m);
    for (int s0 = 0; s0 + m <= n; s0 += m / 2, ++segments) {
      std::complex<double> sum = 0.0, e = 1.0;
      for (int i = 0; i < m; ++i, e *= step) sum += hann[i] * x[s0 + i] * e;
      acc += std::norm(sum);
    }
    // |X|^2 / (fs sum w^2) is the two-sided density per Hz; one-sided per rad/s: * 2 / (2 pi).
    return acc / segments / (fs * wss) * 2.0 / (2.0 * M_PI);
  };
  const std::vector<double>* axes[3] = {&u, &v, &w};
  for (int axis = 0; axis < 3; ++axis) {
    // 0.12, 0.49, 1.96, 3.9 rad/s: around both corners (0.074 and 0.5 rad/s) and in the tails,
    // where the aliasing of the 10 Hz samples stays below 1 %.
    for (int bin : {8, 32, 128, 256}) {
      const double omega = 2.0 * M_PI * bin * fs / m;
      const double est = welch_at(*axes[axis], bin);
      const double spec = sim::dryden_psd(axis, omega, p);
      // 2047 half-overlapping Hann segments: relative standard error about 1/sqrt(2047 / 1.9) = 3 %;
      // 12 % is four of them (the lowest bin of u also carries a little window leakage).
      EXPECT_NEAR(est / spec, 1.0, 0.12) << "axis " << axis << " omega " << omega;
    }
  }
}

TEST(Dryden, SameSeedSameTurbulenceOtherSeedOther) {
  sim::DrydenParams p = moderate_at_10m();
  sim::DrydenTurbulence a(p, 1e-3), b(p, 1e-3);
  p.seed = 43;
  sim::DrydenTurbulence c(p, 1e-3);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d sa = a.step(), sb = b.step(), sc = c.step();
    EXPECT_EQ(sa, sb);
    differs = differs || sa != sc;
  }
  EXPECT_TRUE(differs);
}

TEST(Dryden, NormalSourceIsStandardNormal) {
  // Polar-method normals: mean 0, variance 1 and the normal's fourth moment 3 over 1e6 draws.
  sim::NormalSource n(7);
  double s = 0.0, q = 0.0, k = 0.0;
  const int count = 1000000;
  for (int i = 0; i < count; ++i) {
    const double x = n();
    s += x, q += x * x, k += x * x * x * x;
  }
  EXPECT_NEAR(s / count, 0.0, 5e-3);  // standard error 1e-3
  EXPECT_NEAR(q / count, 1.0, 7e-3);  // 1.4e-3
  EXPECT_NEAR(k / count, 3.0, 0.05);  // 1e-2
}

// Every model on in the plant equals the plant with them off and their wrench, evaluated the
// same way (the wind once per step, the drags at every stage), handed in as the external
// disturbance. (Ground effect is not a wrench: GroundEffect.* checks it.)
TEST(AeroPlant, EveryModelOnIsTheirWrenchAtEveryStage) {
  const model::QuadrotorParams v = model::ardrone();
  sim::SimParams sp;
  sp.ground_enabled = false;
  sim::AeroParams a = test::every_aero_model();
  a.ground_effect_rotor_radius_m = 0.0;  // not a wrench: GroundEffect.* checks it
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(4.0, 1.0, 0.0);
  w.gust_count = 1;
  w.gusts[0] = {0.01, 0.05, Eigen::Vector3d(2.0, 0.0, 0.0)};
  sim::QuadrotorSim on(v, sp), off(v, sp);
  ASSERT_FALSE(on.set_aerodynamics(a, w));
  sim::Aerodynamics model(v, a, w, sp.dt_s);
  state::RigidBodyState x;
  x.p.z() = -3.0;
  x.rotor_speed_radps.setConstant(650.0);
  on.reset(x);
  off.reset(x);
  const model::RotorVector cmd(655.0, 662.0, 658.0, 661.0);
  for (int k = 0; k < 100; ++k) {
    on.step(cmd);
    model.advance(off.time_s(), off.state().p);  // the wind of the step, as the plant takes it
    off.step(cmd, [&](double, const state::RigidBodyState& s) noexcept {
      const sim::AeroTerms t_ = model.terms(s.p, s.v, s.R, s.omega, s.rotor_speed_radps);
      return state::ExternalWrench{t_.drag_force_N, t_.drag_torque_Nm};
    });
  }
  EXPECT_LT((on.state().p - off.state().p).norm(), 1e-12);
  EXPECT_LT((on.state().omega - off.state().omega).norm(), 1e-10);
  // The wind pushes the vehicle downwind: its velocity's north component grows.
  EXPECT_GT(on.state().v.x(), 0.0);
}

TEST(AeroPlant, FloatPlantFollowsTheDoublePlant) {
  const model::QuadrotorParams v = model::ardrone();
  sim::SimParams sp;
  sp.ground_enabled = false;
  const sim::AeroParams a = test::every_aero_model();
  sim::WindParams w;
  w.mean_mps = Eigen::Vector3d(4.0, 1.0, 0.0);
  w.dryden = moderate_at_10m();
  sim::QuadrotorSim d(v, sp);
  sim::QuadrotorSimF f(v, sp);
  ASSERT_FALSE(d.set_aerodynamics(a, w));
  ASSERT_FALSE(f.set_aerodynamics(a, w));
  state::RigidBodyState x;
  x.p.z() = -0.2;
  x.rotor_speed_radps.setConstant(650.0);
  d.reset(x);
  f.reset(x.cast<float>());
  const model::RotorVector cmd(655.0, 662.0, 658.0, 661.0);
  for (int k = 0; k < 200; ++k) {
    d.step(cmd);
    f.step(cmd.cast<float>());
  }
  EXPECT_LT((d.state().p - f.state().p.cast<double>()).norm(), 1e-4);
  EXPECT_LT((d.aerodynamics().wind_mps - f.aerodynamics().wind_mps.cast<double>()).norm(), 1e-5);
  EXPECT_GT(d.aerodynamics().wind_mps.norm(), 0.0);
}

TEST(AeroParams, ChecksRefuseNonsense) {
  sim::AeroParams a;
  EXPECT_FALSE(a.check());
  EXPECT_FALSE(a.enabled());
  a.rotor_drag_Ns_per_m_rad = -1.0;
  EXPECT_STREQ(a.check().field, "rotor_drag_Ns_per_m_rad");
  sim::WindParams w;
  EXPECT_FALSE(w.enabled());
  w.dryden.enabled = true;
  w.dryden.altitude_m = 1.0;
  EXPECT_STREQ(w.check().field, "turbulence.altitude_m");
  sim::QuadrotorSim plant(model::ardrone(), sim::SimParams{});
  EXPECT_TRUE(plant.set_aerodynamics(sim::AeroParams{}, w));
  EXPECT_FALSE(plant.aerodynamics_enabled());
}
