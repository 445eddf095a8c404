// Mass estimation from the estimated external force (paper eq. 27) on a hovering vehicle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"

namespace ge = geoflight::estimation;

namespace {

constexpr double kG = 9.81;
constexpr double kNominal = 1.52;  // what the controller is told (paper, section VI)
const Eigen::Matrix3d kInertia = Eigen::Vector3d(0.0347563, 0.0458929, 0.0977).asDiagonal();

struct MassRun {
  double estimate_kg = 0.0;
  bool converged = false;
  bool converged_early = false;  // during the take-off transient
};

// Take-off to 1 m altitude and hover, under an altitude PD controller that believes the
// vehicle weighs the nominal 1.52 kg. The plant integrates exactly (the thrust is held over
// each control period, so the acceleration is constant across it).
MassRun fly(double m_true, int order, double gain_or_cutoff, double dt, double duration) {
  ge::WrenchEstimatorParams wp;
  wp.mass_kg = kNominal;
  wp.inertia_kgm2 = kInertia;
  wp.gravity_mps2 = kG;
  wp.order = order;
  if (order == 1) {
    wp.gains[0] = gain_or_cutoff;  // the authors' K_1
  } else {
    wp.cutoff_radps = gain_or_cutoff;
  }
  ge::WrenchEstimator est(wp);
  ge::MassEstimatorParams mp;
  mp.nominal_mass_kg = kNominal;
  mp.gravity_mps2 = kG;
  mp.window_s = 1.0;
  mp.tolerance_kg = 1e-3;
  ge::MassEstimator mass(mp);

  double z = 0.0, vz = 0.0;  // NED: altitude 1 m is z = -1
  const double z_ref = -1.0, kp = 6.0, kd = 4.7;  // Table I's K_P, K_V
  est.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  double thrust = kNominal * kG;
  MassRun run;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 1; k <= n; ++k) {
    const double a = kG - thrust / m_true;  // true vehicle, thrust held over the step
    z += vz * dt + 0.5 * a * dt * dt;
    vz += a * dt;
    ge::WrenchEstimatorInput in;
    in.velocity_world_mps = Eigen::Vector3d(0.0, 0.0, vz);
    in.thrust_N = thrust;
    est.update(in, dt);
    mass.update(est.force_world_N(), dt);
    if (k * dt < 1.5 && mass.converged()) run.converged_early = true;
    thrust = kNominal * (kG + kp * (z - z_ref) + kd * vz);  // next period's command
  }
  run.estimate_kg = mass.mass_kg();
  run.converged = mass.converged();
  return run;
}

}  // namespace

// The paper's numbers: a 1.6335 kg vehicle flown as 1.52 kg is identified within 0.1 %.
TEST(EstimationMass, IdentifiesTheHeavierGazeboVehicle) {
  const double m_true = 1.6335;
  struct Case {
    int order;
    double k;
    double dt;
  };
  // The authors' r = 1, K_1 = 8 at 100 Hz; and higher orders at the 1 kHz inner-loop rate.
  for (const Case c : {Case{1, 8.0, 0.01}, Case{1, 8.0, 0.001}, Case{2, 8.0, 0.001},
                       Case{4, 8.0, 0.001}}) {
    const MassRun run = fly(m_true, c.order, c.k, c.dt, 15.0);
    EXPECT_TRUE(run.converged) << "r = " << c.order << ", dt = " << c.dt;
    EXPECT_FALSE(run.converged_early) << "must not report during the take-off transient";
    EXPECT_NEAR(run.estimate_kg, m_true, 1e-3 * m_true) << "r = " << c.order << ", dt = " << c.dt;
  }
}

// Sign check of eq. (27) in NED: lighter than nominal reads below nominal, and an exact
// nominal vehicle reads the nominal mass.
TEST(EstimationMass, SignOfTheCorrectionFollowsTheTrueMass) {
  for (double m_true : {1.2, 1.52, 2.0}) {
    const MassRun run = fly(m_true, 2, 8.0, 0.001, 15.0);
    EXPECT_TRUE(run.converged);
    EXPECT_NEAR(run.estimate_kg, m_true, 1e-3 * m_true) << m_true;
  }
}

// The settling test: a changing input keeps converged() false; a constant one sets it after
// one full window, and a later jump clears it until the value settles again.
TEST(EstimationMass, SettlingCriterion) {
  ge::MassEstimatorParams mp;
  mp.nominal_mass_kg = kNominal;
  mp.window_s = 0.5;
  mp.tolerance_kg = 1e-3;
  ge::MassEstimator mass(mp);
  const double dt = 1.0 / 64.0;  // binary-exact: a window is exactly 32 samples
  EXPECT_DOUBLE_EQ(mass.mass_kg(), kNominal);
  EXPECT_FALSE(mass.has_estimate());
  // A ramp of 0.1 kg/s spreads 0.05 kg per window: never settled.
  for (int k = 0; k < 320; ++k) {
    mass.update(Eigen::Vector3d(0.0, 0.0, 0.1 * k * dt * kG), dt);
    EXPECT_FALSE(mass.converged());
  }
  EXPECT_DOUBLE_EQ(mass.mass_kg(), kNominal) << "unsettled values are not reported";
  EXPECT_NEAR(mass.raw_mass_kg(), kNominal + 0.1 * 319 * dt, 1e-12);
  // Constant f_ez = 0.5 g: settles at nominal + 0.5 after one window.
  for (int k = 0; k < 32; ++k) mass.update(Eigen::Vector3d(0.0, 0.0, 0.5 * kG), dt);
  EXPECT_TRUE(mass.converged());
  EXPECT_TRUE(mass.has_estimate());
  EXPECT_NEAR(mass.mass_kg(), kNominal + 0.5, 1e-12);
  // A payload drop mid-window: that window spreads, converged() clears, the old value is held.
  for (int k = 0; k < 32; ++k) mass.update(Eigen::Vector3d(0.0, 0.0, (k < 16 ? 0.5 : 0.2) * kG), dt);
  EXPECT_FALSE(mass.converged());
  EXPECT_NEAR(mass.mass_kg(), kNominal + 0.5, 1e-12);
  for (int k = 0; k < 32; ++k) mass.update(Eigen::Vector3d(0.0, 0.0, 0.2 * kG), dt);
  EXPECT_TRUE(mass.converged());
  EXPECT_NEAR(mass.mass_kg(), kNominal + 0.2, 1e-12);
  // Non-finite samples are ignored.
  mass.update(Eigen::Vector3d(0.0, 0.0, std::numeric_limits<double>::quiet_NaN()), dt);
  mass.update(Eigen::Vector3d(0.0, 0.0, 1.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(mass.raw_mass_kg()));
  EXPECT_NEAR(mass.mass_kg(), kNominal + 0.2, 1e-12);
}

TEST(EstimationMass, ConstructionValidatesParameters) {
  ge::MassEstimatorParams mp;
  EXPECT_THROW(ge::MassEstimator{mp}, std::invalid_argument);  // no nominal mass
  mp.nominal_mass_kg = kNominal;
  EXPECT_NO_THROW(ge::MassEstimator{mp});
  mp.window_s = 0.0;
  EXPECT_THROW(ge::MassEstimator{mp}, std::invalid_argument);
  mp.window_s = 1.0;
  mp.tolerance_kg = -1.0;
  EXPECT_THROW(ge::MassEstimator{mp}, std::invalid_argument);
}
