// The r-order momentum-based wrench estimator (paper eqs. 23-26) against exact solutions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/math/so3.hpp"

namespace ge = geoflight::estimation;
namespace gm = geoflight::math;

namespace {

constexpr double kMass = 1.52;  // paper, section VI
constexpr double kG = 9.81;
const Eigen::Matrix3d kInertia = Eigen::Vector3d(0.0347563, 0.0458929, 0.0977).asDiagonal();  // eq. 28

ge::WrenchEstimatorParams butterworth_params(int r, double wc) {
  ge::WrenchEstimatorParams p;
  p.mass_kg = kMass;
  p.inertia_kgm2 = kInertia;
  p.gravity_mps2 = kG;
  p.order = r;
  p.cutoff_radps = wc;
  return p;
}

// Exact unit-step response of G(s) = c_0 / (s^r + ... + c_0), independent of the estimator:
// controllable companion form augmented with the constant input, through Eigen's expm.
class StepResponse {
 public:
  StepResponse(int r, const ge::PolyCoefficients& c) : r_(r), M_(Eigen::MatrixXd::Zero(r + 1, r + 1)), c0_(c[0]) {
    for (int i = 0; i + 1 < r; ++i) M_(i, i + 1) = 1.0;
    for (int j = 0; j < r; ++j) M_(r - 1, j) = -c[j];
    M_(r - 1, r) = 1.0;  // input u = 1 held in the last state
  }
  double operator()(double t) const {
    if (t <= 0.0) return 0.0;
    const Eigen::MatrixXd E = (M_ * t).exp();
    return c0_ * E(0, r_);  // y = c_0 x_1, from x(0) = 0, u = 1
  }

 private:
  int r_;
  Eigen::MatrixXd M_;
  double c0_;
};

// A vehicle turning at a constant body rate omega0 (tau = omega0 x I omega0 cancels the
// gyroscopic term) under constant thrust, with a force step F at t_step: R(t) and v(t) in
// closed form, so the estimator is fed exact states.
struct SpinningVehicle {
  Eigen::Vector3d omega0{0.3, -0.2, 1.5};
  Eigen::Matrix3d R0 = gm::rotation_from_euler(0.2, -0.1, 0.7);
  Eigen::Vector3d v0{1.0, -0.5, 0.3};
  double thrust_N = 15.0;
  Eigen::Vector3d F{1.0, -2.0, 0.5};
  double t_step = 0.2;

  Eigen::Matrix3d R(double t) const { return R0 * gm::exp_so3(omega0 * t); }
  Eigen::Vector3d v(double t) const {
    // int_0^t exp(S(w) s) ds = t I + (1 - cos wt)/w^2 S + (t/w^2 - sin wt / w^3) S^2.
    const double w = omega0.norm();
    const Eigen::Matrix3d S = gm::hat(omega0);
    const Eigen::Matrix3d integral = t * Eigen::Matrix3d::Identity() +
                                     (1.0 - std::cos(w * t)) / (w * w) * S +
                                     (t / (w * w) - std::sin(w * t) / (w * w * w)) * S * S;
    Eigen::Vector3d out = v0 + kG * t * Eigen::Vector3d::UnitZ() -
                          (thrust_N / kMass) * R0 * integral * Eigen::Vector3d::UnitZ();
    if (t > t_step) out += F / kMass * (t - t_step);
    return out;
  }
  ge::WrenchEstimatorInput input(double t) const {
    ge::WrenchEstimatorInput in;
    in.velocity_world_mps = v(t);
    in.omega_body_radps = omega0;
    in.R_body_to_world = R(t);
    in.thrust_N = thrust_N;
    in.torque_body_Nm = omega0.cross(kInertia * omega0);
    return in;
  }
};

struct Deviation {
  double force = 0.0;   // max |f_hat - F y(t - t_step)|_inf / |F|_inf
  double torque = 0.0;  // max |tau_hat|_inf (N m), truth is zero
};

Deviation step_deviation(const ge::WrenchEstimatorParams& p, const SpinningVehicle& veh, double dt,
                         double duration) {
  ge::WrenchEstimator est(p);
  const StepResponse y(p.order, ge::coefficients_from_gains(p.order, est.gains()));
  est.update(veh.input(0.0), dt);  // anchors q(0)
  Deviation d;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    est.update(veh.input(t), dt);
    EXPECT_EQ(est.status(), ge::EstimatorStatus::kOk);
    const Eigen::Vector3d expected = veh.F * y(t - veh.t_step);
    d.force = std::max(d.force, (est.force_world_N() - expected).lpNorm<Eigen::Infinity>() /
                                    veh.F.lpNorm<Eigen::Infinity>());
    d.torque = std::max(d.torque, est.torque_body_Nm().lpNorm<Eigen::Infinity>());
  }
  return d;
}

}  // namespace

// The estimate follows the continuous order-r Butterworth step response within 1 % of the
// step at 1 kHz, and the deviation falls (second order) as dt halves. The step falls a third
// of the way into a 1 ms interval, and R(t) keeps turning, so neither is trivially exact.
TEST(EstimationWrench, TracksButterworthStepResponseAndConvergesInDt) {
  for (int r = 1; r <= 4; ++r) {
    SpinningVehicle veh;
    veh.t_step = 0.2 + 1e-3 / 3.0;
    const auto p = butterworth_params(r, 10.0);
    double previous = 0.0;
    for (double dt : {1e-3, 5e-4, 2.5e-4}) {
      const Deviation d = step_deviation(p, veh, dt, 1.5);
      if (dt == 1e-3) {
        EXPECT_LT(d.force, 0.01) << "r = " << r;
      }
      if (previous > 0.0) {
        EXPECT_LT(d.force, 0.5 * previous) << "r = " << r << ", dt = " << dt;
      }
      EXPECT_GT(d.force, 1e-9) << "deviation should be discretisation error, not round-off";
      EXPECT_LT(d.torque, 1e-8) << "no external torque: none may be reported";
      previous = d.force;
    }
  }
}

// Orders past 4, up to the storage limit, are stable and equally accurate.
TEST(EstimationWrench, HigherOrdersTrackTheirStepResponse) {
  for (int r = 5; r <= ge::kMaxEstimatorOrder; ++r) {
    SpinningVehicle veh;
    veh.t_step = 0.2 + 1e-3 / 3.0;
    const Deviation d = step_deviation(butterworth_params(r, 10.0), veh, 1e-3, 2.5);
    EXPECT_LT(d.force, 0.01) << "r = " << r;
  }
}

// Explicit (non-Butterworth) gains: the estimator realises eq. (26) with c_j from eq. (25).
TEST(EstimationWrench, ExplicitGainsRealiseTheirTransferFunction) {
  for (int r : {2, 3}) {
    auto p = butterworth_params(r, 0.0);
    p.gains = {};
    if (r == 2) {
      p.gains[0] = 4.0, p.gains[1] = 6.0;
    } else {
      p.gains[0] = 2.0, p.gains[1] = 3.0, p.gains[2] = 5.0;
    }
    SpinningVehicle veh;
    veh.t_step = 0.2 + 1e-3 / 3.0;
    const Deviation d = step_deviation(p, veh, 1e-3, 6.0);
    EXPECT_LT(d.force, 0.01) << "r = " << r;
  }
}

// With constant beta and a step on a sample instant, the zero-order-hold discretisation is
// exact: only round-off separates it from the continuous response.
TEST(EstimationWrench, ExactForSampleAlignedStepUnderConstantBeta) {
  for (int r = 1; r <= 4; ++r) {
    SpinningVehicle veh;
    veh.omega0 = Eigen::Vector3d(0.0, 0.0, 1e-9);  // R constant to 1e-9 rad over the run
    veh.t_step = 0.2;
    ge::WrenchEstimator est(butterworth_params(r, 10.0));
    const StepResponse y(r, ge::butterworth_coefficients(r, 10.0));
    const double dt = 1e-3;
    est.update(veh.input(0.0), dt);
    double worst = 0.0;
    for (int k = 1; k <= 1500; ++k) {
      est.update(veh.input(k * dt), dt);
      worst = std::max(worst, (est.force_world_N() - veh.F * y(k * dt - veh.t_step)).norm());
    }
    EXPECT_LT(worst, 1e-7) << "r = " << r;
  }
}

namespace {

// Rigid body (eq. 5) by RK4 with fine sub-steps; the commands are held over each estimator
// step as a digital controller would (zero-order hold).
struct RigidBody {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();

  void advance(double thrust, const Eigen::Vector3d& tau, const Eigen::Vector3d& f_e,
               const Eigen::Vector3d& tau_e, double dt, int substeps) {
    const Eigen::Matrix3d I_inv = kInertia.inverse();
    struct D {
      Eigen::Vector3d dv;
      Eigen::Matrix3d dR;
      Eigen::Vector3d dw;
    };
    auto f = [&](const Eigen::Vector3d&, const Eigen::Matrix3d& Rs, const Eigen::Vector3d& w) {
      return D{kG * Eigen::Vector3d::UnitZ() - thrust / kMass * Rs.col(2) + f_e / kMass,
               Rs * gm::hat(w), I_inv * (-w.cross(kInertia * w) + tau + tau_e)};
    };
    const double h = dt / substeps;
    for (int s = 0; s < substeps; ++s) {
      const D k1 = f(v, R, omega);
      const D k2 = f(v + 0.5 * h * k1.dv, R + 0.5 * h * k1.dR, omega + 0.5 * h * k1.dw);
      const D k3 = f(v + 0.5 * h * k2.dv, R + 0.5 * h * k2.dR, omega + 0.5 * h * k2.dw);
      const D k4 = f(v + h * k3.dv, R + h * k3.dR, omega + h * k3.dw);
      v += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
      R += h / 6.0 * (k1.dR + 2.0 * k2.dR + 2.0 * k3.dR + k4.dR);
      omega += h / 6.0 * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
      R = gm::project_to_so3(R);
    }
  }
};

}  // namespace

// Constant external torque on each body axis while the body spins at several rad/s about a
// non-principal axis, so the gyroscopic term -omega x I_b omega is ten times the disturbance:
// the estimate must still settle within 1 % of the truth.
TEST(EstimationWrench, ConstantTorqueOnEachAxisWhileSpinning) {
  const Eigen::Vector3d omega_ref(1.0, -1.5, 3.0);
  const Eigen::Vector3d f_e(0.4, -0.3, 0.6);
  const double dt = 1e-3;
  for (int r : {1, 2, 4}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d tau_e = 0.03 * Eigen::Vector3d::Unit(axis);
      ge::WrenchEstimator est(butterworth_params(r, 10.0));
      RigidBody body;
      body.R = gm::rotation_from_euler(0.1, 0.2, -0.4);
      body.omega = omega_ref;
      body.v = Eigen::Vector3d(0.5, 0.0, -0.2);
      est.reset(body.v, body.omega, body.R);
      Eigen::Vector3d tau_cmd = Eigen::Vector3d::Zero();
      const double thrust = kMass * kG;
      double min_gyro = 1e9;
      for (int k = 1; k <= 4000; ++k) {
        body.advance(thrust, tau_cmd, f_e, tau_e, dt, 10);
        ge::WrenchEstimatorInput in;
        in.velocity_world_mps = body.v;
        in.omega_body_radps = body.omega;
        in.R_body_to_world = body.R;
        in.thrust_N = thrust;
        in.torque_body_Nm = tau_cmd;  // the command that was held over this step
        est.update(in, dt);
        ASSERT_EQ(est.status(), ge::EstimatorStatus::kOk);
        if (k * dt > 2.0) {  // settled: 20 time constants of the 10 rad/s filter
          EXPECT_LT((est.torque_body_Nm() - tau_e).norm(), 0.01 * tau_e.norm())
              << "r = " << r << ", axis " << axis << ", t = " << k * dt;
          EXPECT_LT((est.force_world_N() - f_e).norm(), 0.01 * f_e.norm());
          min_gyro = std::min(min_gyro, body.omega.cross(kInertia * body.omega).norm());
        }
        // Rate loop toward omega_ref, without gyroscopic compensation; held for the next step.
        tau_cmd = -kInertia * (5.0 * (body.omega - omega_ref));
      }
      EXPECT_GT(min_gyro, 5.0 * tau_e.norm()) << "the test must exercise the gyroscopic term";
    }
  }
}

// reset() from a moving, turning state gives no spurious transient; so does anchoring on
// the first sample of a fresh estimator.
TEST(EstimationWrench, ResetStartsFromMeasuredStateWithoutTransient) {
  SpinningVehicle veh;
  veh.F.setZero();
  veh.v0 = Eigen::Vector3d(3.0, -1.0, 2.0);
  const double dt = 1e-3;
  for (int mode = 0; mode < 3; ++mode) {
    ge::WrenchEstimator est(butterworth_params(3, 10.0));
    if (mode == 0) est.reset(veh.v(0.0), veh.omega0, veh.R(0.0));
    if (mode == 1) est.reset(veh.v(0.0), veh.omega0);
    if (mode == 2) {
      EXPECT_EQ(est.status(), ge::EstimatorStatus::kNotStarted);
      est.update(veh.input(0.0), dt);
    }
    double worst = 0.0;
    for (int k = 1; k <= 1000; ++k) {
      est.update(veh.input(k * dt), dt);
      worst = std::max(worst, est.wrench().norm());
    }
    // Trapezoid error only (O(dt^2)); without R at reset the first step is a rectangle.
    EXPECT_LT(worst, mode == 1 ? 1e-4 : 2e-6) << "mode " << mode;
  }
  // A reset really discards the previous estimate and state.
  ge::WrenchEstimator est(butterworth_params(2, 10.0));
  SpinningVehicle pushed;
  est.update(pushed.input(0.0), dt);
  for (int k = 1; k <= 1000; ++k) est.update(pushed.input(k * dt), dt);
  EXPECT_GT(est.force_world_N().norm(), 1.0);
  est.reset(pushed.v(1.0), pushed.omega0, pushed.R(1.0));
  EXPECT_EQ(est.wrench().norm(), 0.0);
}

// Random states, commands and step sizes, with NaN and Inf injected into every field and
// into dt: the estimate is always finite, is held on a bad sample, and the flag is raised.
TEST(EstimationWrench, NonFiniteOrAbsurdInputsNeverGiveNonFiniteOutput) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 19);
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  for (int r : {1, 4, 6, 8}) {
    ge::WrenchEstimator est(butterworth_params(r, 20.0));
    std::uint64_t expected_rejections = 0;
    for (int k = 0; k < 20000; ++k) {
      ge::WrenchEstimatorInput in;
      const double scale = (k % 1000 == 999) ? 1e300 : 50.0;  // sometimes absurd magnitudes
      in.velocity_world_mps = scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
      in.omega_body_radps = scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
      in.R_body_to_world = gm::exp_so3(3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      in.thrust_N = 30.0 * (u(rng) + 1.0);
      in.torque_body_Nm = Eigen::Vector3d(u(rng), u(rng), u(rng));
      double dt = 1e-4 + 0.05 * (u(rng) + 1.0);
      const bool inject = k % 7 == 3;
      if (inject) {
        const double bad = bad_values[k % 3];
        const int field = pick(rng);
        if (field < 3) in.velocity_world_mps(field) = bad;
        else if (field < 6) in.omega_body_radps(field - 3) = bad;
        else if (field < 15) in.R_body_to_world(field - 6) = bad;
        else if (field == 15) in.thrust_N = bad;
        else if (field < 19) in.torque_body_Nm(field - 16) = bad;
        else dt = (k % 2) ? bad : -dt * (k % 3);  // non-finite, negative or zero dt
      }
      const ge::Vector6d before = est.wrench();
      est.update(in, dt);
      ASSERT_TRUE(est.wrench().allFinite()) << "r = " << r << ", k = " << k;
      if (inject) {
        ++expected_rejections;
        EXPECT_EQ(est.status(), ge::EstimatorStatus::kInputRejected);
        EXPECT_EQ(est.wrench(), before);
      } else if (est.status() == ge::EstimatorStatus::kResultRejected) {
        ++expected_rejections;
        EXPECT_EQ(est.wrench(), before);
      } else {
        EXPECT_EQ(est.status(), ge::EstimatorStatus::kOk);
      }
    }
    EXPECT_EQ(est.rejected_samples(), expected_rejections);
  }
}

// After a bad sample the estimator re-anchors and keeps estimating correctly.
TEST(EstimationWrench, RecoversAfterRejectedSamples) {
  SpinningVehicle veh;
  veh.t_step = 0.0;  // force present from the start
  const double dt = 1e-3;
  ge::WrenchEstimator est(butterworth_params(2, 10.0));
  est.update(veh.input(0.0), dt);
  for (int k = 1; k <= 3000; ++k) {
    ge::WrenchEstimatorInput in = veh.input(k * dt);
    if (k % 100 == 50) in.velocity_world_mps.x() = std::numeric_limits<double>::quiet_NaN();
    est.update(in, dt);
  }
  EXPECT_EQ(est.rejected_samples(), 30u);
  EXPECT_LT((est.force_world_N() - veh.F).norm(), 0.01 * veh.F.norm());
}

TEST(EstimationWrench, ConstructionValidatesParameters) {
  EXPECT_NO_THROW(ge::WrenchEstimator(butterworth_params(4, 8.0)));
  auto bad = [](auto edit) {
    auto p = butterworth_params(2, 8.0);
    edit(p);
    return p;
  };
  using P = ge::WrenchEstimatorParams;
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.mass_kg = 0.0; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.inertia_kgm2(0, 1) = 0.01; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.inertia_kgm2(2, 2) = -1.0; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.order = 0; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.order = ge::kMaxEstimatorOrder + 1; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.cutoff_radps = 0.0; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.gains[0] = 3.0; })), std::invalid_argument);
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) { p.gravity_mps2 = std::nan(""); })), std::invalid_argument);
  // Positive but unstable gains (r = 3 needs K_3 > K_1).
  EXPECT_THROW(ge::WrenchEstimator(bad([](P& p) {
                 p.order = 3, p.cutoff_radps = 0.0, p.gains[0] = 10.0, p.gains[1] = 1.0, p.gains[2] = 1.0;
               })),
               std::invalid_argument);
  try {
    ge::WrenchEstimator e(bad([](P& p) { p.mass_kg = -1.0; }));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos);
  }
}

// The order-1 estimator is the authors' K_1 = 8 design: a first-order lag of 8 rad/s.
TEST(EstimationWrench, OrderOneIsFirstOrderLag) {
  SpinningVehicle veh;
  veh.t_step = 0.0;
  ge::WrenchEstimator est(butterworth_params(1, 8.0));
  const double dt = 1e-3;
  est.update(veh.input(0.0), dt);
  for (int k = 1; k <= 125; ++k) est.update(veh.input(k * dt), dt);  // t = 1/K_1
  EXPECT_NEAR(est.force_world_N().y() / veh.F.y(), 1.0 - std::exp(-1.0), 1e-6);
}
