// estimator: the momentum-based wrench estimator (eqs. 23-27) and what it feeds back.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {

/// Given at all, the estimator is on unless it says `enabled: false`.
EstimatorSettings read_estimator(const Section& e) {
  EstimatorSettings s;
  s.enabled = e.boolean_or("enabled", true);
  s.order = e.integer_or("order", s.order, 1, 6);
  s.cutoff_radps = e.number_or("cutoff_radps", s.cutoff_radps, 1e-3, 1e4);
  s.compensate = e.boolean_or("compensate", false);
  s.adapt_mass = e.boolean_or("adapt_mass", false);
  if (s.compensate && s.adapt_mass)  // both would correct the weight twice
    e.fail("adapt_mass", "false when compensate is true (the force estimate already carries the mass error)");
  return s;
}

}  // namespace geoflight::scenario::detail
