#pragma once
// The loop's clock: the plant's fixed step dt, every rate a whole number of steps, and where
// step k stands in each task (the runner owns time; components are given dt).

#include <algorithm>
#include <cmath>

namespace geoflight::sim::detail {

/// Steps between two runs of a task at rate_hz (at least 1).
inline int steps_per(double rate_hz, double dt_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt_s))));
}

/// Where step k stands in a task run every n steps, i.e. k % n, counted rather than divided
/// (perf put 7 % of the loop's own time on one of its 64-bit divisions).
class StepPhase {
 public:
  explicit StepPhase(long long n) : n_(n) {}
  bool first() const noexcept { return phase_ == 0; }     ///< k % n == 0
  long long index() const noexcept { return phase_; }       ///< k % n
  bool last() const noexcept { return phase_ == n_ - 1; }  ///< (k + 1) % n == 0
  void advance() noexcept { phase_ = phase_ + 1 == n_ ? 0 : phase_ + 1; }

 private:
  long long n_, phase_ = 0;
};

}  // namespace geoflight::sim::detail
