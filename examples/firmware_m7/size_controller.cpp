// Code-size probe: the geometric controller's per-cycle calls in one translation unit.
#include "geoflight/control/geometric_controller.hpp"

namespace gf = geoflight;
const gf::control::ControllerOutput& size_probe_controller(gf::control::GeometricController& c,
                                                          const gf::state::RigidBodyState& x,
                                                          const gf::state::FlatReference& ref, bool outer) {
  if (outer) c.update_outer(x, ref);
  return c.update_inner(x);
}
