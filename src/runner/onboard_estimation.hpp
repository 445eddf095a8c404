#pragma once
// The on-board estimators in the loop: the external-wrench estimator (eqs. 23-24) and the
// eq. (27) mass, fed the measured state and the wrench the rotors actually produced, and
// their optional feedback into the controller (estimator.compensate, estimator.adapt_mass).
// The ground-contact policy: on the ground the contact force would read as a disturbance, so
// the estimators restart from each landed state and compensation waits for lift-off (a
// landing detector's job on a vehicle).

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/state/wrench.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight::sim::detail {

class OnboardEstimation {
 public:
  /// Estimators for a cycle of dt_s (the inner loop's period), started from sc.start.
  OnboardEstimation(const scenario::Scenario& sc, double dt_s);

  /// In ground contact at state x: restart, and no compensation.
  void on_ground(const state::RigidBodyState& x, control::GeometricController& ctrl);
  /// One cycle on the measurement `in` (v, omega, R) with the wrench the rotors produced, fed
  /// back into `ctrl` as the scenario asks.
  void update(estimation::WrenchEstimatorInput& in, const state::Wrench& produced, control::GeometricController& ctrl);

  const estimation::WrenchEstimator& wrench() const noexcept { return wrench_; }
  const estimation::MassEstimator& mass() const noexcept { return mass_; }

 private:
  static estimation::WrenchEstimatorParams wrench_params(const scenario::Scenario& sc, double dt_s);
  static estimation::MassEstimatorParams mass_params(const scenario::Scenario& sc);

  scenario::EstimatorSettings settings_;
  double dt_s_;
  estimation::WrenchEstimator wrench_;
  estimation::MassEstimator mass_;
};

}  // namespace geoflight::sim::detail
