// Code-size probe: the allocator's per-cycle call in one translation unit.
#include "geoflight/model/allocation.hpp"

namespace gf = geoflight;
gf::model::AllocationResult size_probe_allocator(const gf::model::Allocator& a, const gf::state::Wrench& w) {
  return a.allocate(w);
}
