// Code-size probe: the wrench and mass estimators' per-sample calls in one translation unit.
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"

namespace est = geoflight::estimation;
void size_probe_estimator(est::WrenchEstimator& w, est::MassEstimator& m, const est::WrenchEstimatorInput& in,
                          double dt_s) {
  w.update(in, dt_s);
  m.update(w.force_world_N(), dt_s);
}
