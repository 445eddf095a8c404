#include "onboard_estimation.hpp"

namespace geoflight::sim::detail {

OnboardEstimation::OnboardEstimation(const scenario::Scenario& sc, double dt_s)
    : settings_(sc.estimator), dt_s_(dt_s), wrench_(wrench_params(sc, dt_s)), mass_(mass_params(sc)) {
  wrench_.reset(sc.start.v, sc.start.omega);
}

void OnboardEstimation::on_ground(const state::RigidBodyState& x, control::GeometricController& ctrl) {
  wrench_.reset(x.v, x.omega, x.R);
  mass_.reset();
  ctrl.set_compensation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void OnboardEstimation::update(estimation::WrenchEstimatorInput& in, const state::Wrench& produced,
                               control::GeometricController& ctrl) {
  in.thrust_N = produced.u_T_N;
  in.torque_body_Nm = produced.tau_Nm;
  wrench_.step(in, dt_s_);
  mass_.update(wrench_.force_world_N(), dt_s_);
  if (settings_.compensate) ctrl.set_compensation(wrench_.force_world_N(), wrench_.torque_body_Nm());
  if (settings_.adapt_mass && mass_.converged()) ctrl.set_mass(mass_.mass_kg());
}

estimation::WrenchEstimatorParams OnboardEstimation::wrench_params(const scenario::Scenario& sc, double dt_s) {
  estimation::WrenchEstimatorParams ep;
  ep.mass_kg = sc.vehicle.mass_kg;
  ep.inertia_kgm2 = sc.vehicle.inertia_kgm2;
  ep.gravity_mps2 = sc.vehicle.gravity_mps2;
  ep.order = sc.estimator.order;
  ep.cutoff_radps = sc.estimator.cutoff_radps;
  ep.nominal_dt_s = dt_s;
  return ep;
}

estimation::MassEstimatorParams OnboardEstimation::mass_params(const scenario::Scenario& sc) {
  estimation::MassEstimatorParams mp;
  mp.nominal_mass_kg = sc.vehicle.mass_kg;
  mp.gravity_mps2 = sc.vehicle.gravity_mps2;
  return mp;
}

}  // namespace geoflight::sim::detail
