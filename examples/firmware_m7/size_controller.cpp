// Code-size probe: the geometric controller's per-cycle calls in one translation unit, in the
// scalar GEOFLIGHT_PROBE_SCALAR (CMakeLists.txt builds it once in float, once in double).
#include "geoflight/control/geometric_controller.hpp"

namespace gf = geoflight;
using S = GEOFLIGHT_PROBE_SCALAR;
const gf::control::ControllerOutputT<S>& size_probe_controller(gf::control::GeometricControllerT<S>& c,
                                                              const gf::state::RigidBodyStateT<S>& x,
                                                              const gf::state::FlatReferenceT<S>& ref, bool outer) {
  if (outer) c.update_outer(x, ref);
  return c.update_inner(x);
}
