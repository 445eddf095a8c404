// log: the log.csv settings.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {

double read_log_rate(const Section& l, double base_hz) { return l.number_or("rate_hz", base_hz, 1e-3, 1e5); }

}  // namespace geoflight::scenario::detail
