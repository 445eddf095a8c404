// Code-size probe: the allocator's per-cycle call in one translation unit, in the scalar
// GEOFLIGHT_PROBE_SCALAR (CMakeLists.txt builds it once in float, once in double).
#include "geoflight/model/allocation.hpp"

namespace gf = geoflight;
using S = GEOFLIGHT_PROBE_SCALAR;
gf::model::AllocationResultT<S> size_probe_allocator(const gf::model::AllocatorT<S>& a, const gf::state::WrenchT<S>& w) {
  return a.allocate(w);
}
