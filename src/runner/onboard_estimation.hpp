#pragma once
// The on-board estimators in the loop: the external-wrench estimator (eqs. 23-24) and the
// eq. (27) mass, fed the measured state and the wrench the rotors actually produced, and
// their optional feedback into the controller (estimator.compensate, estimator.adapt_mass).
// The ground-contact policy: on the ground the contact force would read as a disturbance, so
// the estimators restart from each landed state and compensation waits for lift-off (a
// landing detector's job on a vehicle).
//
// S is the on-board scalar (controller.precision): the estimators and the controller they
// feed run in S and read an S copy of the double measurement, as flight firmware would.

#include <Eigen/Core>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/state/wrench.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight::sim::detail {

/// What the log and the summary read of the estimators, in double whatever their scalar.
struct EstimatorReadout {
  Eigen::Vector3d f_e_hat_N = Eigen::Vector3d::Zero();     ///< world
  Eigen::Vector3d tau_e_hat_Nm = Eigen::Vector3d::Zero();  ///< body
  double raw_mass_kg = 0.0;  ///< eq. (27) on the latest sample
  double mass_kg = 0.0;      ///< the settled estimate (the nominal until one settles)
  bool has_estimate = false;
};

estimation::WrenchEstimatorParams onboard_wrench_params(const scenario::Scenario& sc, double dt_s);
estimation::MassEstimatorParams onboard_mass_params(const scenario::Scenario& sc);

template <class S>
class OnboardEstimation {
 public:
  using Controller = control::GeometricControllerT<S>;

  /// Estimators for a cycle of dt_s (the inner loop's period), started from sc.start.
  OnboardEstimation(const scenario::Scenario& sc, double dt_s)
      : settings_(sc.estimator),
        dt_s_(static_cast<S>(dt_s)),
        wrench_(onboard_wrench_params(sc, dt_s)),
        mass_(onboard_mass_params(sc)) {
    wrench_.reset(sc.start.v.template cast<S>(), sc.start.omega.template cast<S>());
  }

  /// In ground contact at state x: restart, and no compensation.
  void on_ground(const state::RigidBodyState& x, Controller& ctrl) {
    wrench_.reset(x.v.template cast<S>(), x.omega.template cast<S>(), x.R.template cast<S>());
    mass_.reset();
    ctrl.set_compensation(Vector3::Zero(), Vector3::Zero());
  }
  /// One cycle on the measurement `in` (v, omega, R) with the wrench the rotors produced, fed
  /// back into `ctrl` as the scenario asks.
  void update(const estimation::WrenchEstimatorInput& measured, const state::WrenchT<S>& produced, Controller& ctrl) {
    estimation::WrenchEstimatorInputT<S> in;
    in.velocity_world_mps = measured.velocity_world_mps.template cast<S>();
    in.omega_body_radps = measured.omega_body_radps.template cast<S>();
    in.R_body_to_world = measured.R_body_to_world.template cast<S>();
    in.thrust_N = produced.u_T_N;
    in.torque_body_Nm = produced.tau_Nm;
    wrench_.step(in, dt_s_);
    mass_.update(wrench_.force_world_N(), dt_s_);
    if (settings_.compensate) ctrl.set_compensation(wrench_.force_world_N(), wrench_.torque_body_Nm());
    if (settings_.adapt_mass && mass_.converged()) ctrl.set_mass(mass_.mass_kg());
  }

  /// The mass estimate has converged (the mission waits for it, and with adapt_mass the
  /// controller flies the converged mass from then on).
  bool settled() const noexcept { return mass_.has_estimate(); }

  EstimatorReadout readout() const {
    EstimatorReadout r;
    r.f_e_hat_N = wrench_.force_world_N().template cast<double>();
    r.tau_e_hat_Nm = wrench_.torque_body_Nm().template cast<double>();
    r.raw_mass_kg = static_cast<double>(mass_.raw_mass_kg());
    r.mass_kg = static_cast<double>(mass_.mass_kg());
    r.has_estimate = mass_.has_estimate();
    return r;
  }

 private:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  scenario::EstimatorSettings settings_;
  S dt_s_;
  estimation::WrenchEstimatorT<S> wrench_;
  estimation::MassEstimatorT<S> mass_;
};

}  // namespace geoflight::sim::detail
