// Code-size probe: the wrench and mass estimators' per-sample calls in one translation unit,
// in the scalar GEOFLIGHT_PROBE_SCALAR (CMakeLists.txt builds it once in float, once in double).
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"

namespace est = geoflight::estimation;
using S = GEOFLIGHT_PROBE_SCALAR;
void size_probe_estimator(est::WrenchEstimatorT<S>& w, est::MassEstimatorT<S>& m, const est::WrenchEstimatorInputT<S>& in,
                          S dt_s) {
  w.update(in, dt_s);
  m.update(w.force_world_N(), dt_s);
}
