#include "onboard_estimation.hpp"

namespace geoflight::sim::detail {

estimation::WrenchEstimatorParams onboard_wrench_params(const scenario::Scenario& sc, double dt_s) {
  estimation::WrenchEstimatorParams ep;
  ep.mass_kg = sc.vehicle.mass_kg;
  ep.inertia_kgm2 = sc.vehicle.inertia_kgm2;
  ep.gravity_mps2 = sc.vehicle.gravity_mps2;
  ep.order = sc.estimator.order;
  ep.cutoff_radps = sc.estimator.cutoff_radps;
  ep.nominal_dt_s = dt_s;
  return ep;
}

estimation::MassEstimatorParams onboard_mass_params(const scenario::Scenario& sc) {
  estimation::MassEstimatorParams mp;
  mp.nominal_mass_kg = sc.vehicle.mass_kg;
  mp.gravity_mps2 = sc.vehicle.gravity_mps2;
  return mp;
}

}  // namespace geoflight::sim::detail
