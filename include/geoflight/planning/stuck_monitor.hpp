#pragma once
// Local-minimum detection for the APF planners: no force for a while, or no progress toward
// the goal over a window. Shared by the offline chart, the dynamic APF and the escape of
// local_minimum.hpp. Header-only, allocation-free.
//
// Scalar: StuckMonitorT<S> judges in S (float for a single-precision flight build); the
// parameters stay double and are rounded to S at construction. StuckMonitor is
// StuckMonitorT<double>, comparison for comparison.

#include <algorithm>

#include "geoflight/core/param_error.hpp"

namespace geoflight::planning {

enum class ApfStatus { running, reached, stuck, max_iterations, max_time };

inline const char* to_string(ApfStatus s) noexcept {
  switch (s) {
    case ApfStatus::running: return "running";
    case ApfStatus::reached: return "reached";
    case ApfStatus::stuck: return "stuck";
    case ApfStatus::max_iterations: return "max_iterations";
    case ApfStatus::max_time: return "max_time";
  }
  return "unknown";
}

/// Local-minimum detection. It fires, away from the goal only, when the raw APF force stays
/// below min_force for force_hold_s (an equilibrium of eq. 22), or when the best distance to
/// the goal has improved by less than min_progress_m over window_s (an orbit or oscillation).
struct StuckParams {
  double min_force = 1e-3;         ///< |F_total| treated as zero, m/s
  double force_hold_s = 0.5;
  double window_s = 10.0;
  double min_progress_m = 0.05;
  double active_beyond_m = 1.0;    ///< only judged while |q - q_goal| exceeds this

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"StuckParams", field, message}; };
    if (!(min_force >= 0.0)) return fail("min_force", "must be >= 0");
    if (!(force_hold_s >= 0.0)) return fail("force_hold_s", "must be >= 0");
    if (!(window_s > 0.0)) return fail("window_s", "must be > 0");
    if (!(min_progress_m >= 0.0)) return fail("min_progress_m", "must be >= 0");
    if (!(active_beyond_m >= 0.0)) return fail("active_beyond_m", "must be >= 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// The stuck test of StuckParams as a small state machine; no memory beyond a few scalars.
template <class S>
class StuckMonitorT {
 public:
  /// `p` should pass p.check().
  explicit StuckMonitorT(const StuckParams& p = StuckParams{}) noexcept
      : min_force_(static_cast<S>(p.min_force)),
        force_hold_s_(static_cast<S>(p.force_hold_s)),
        window_s_(static_cast<S>(p.window_s)),
        min_progress_m_(static_cast<S>(p.min_progress_m)),
        active_beyond_m_(static_cast<S>(p.active_beyond_m)) {}

  void reset(S t_s, S distance_m) noexcept {
    window_start_s_ = t_s;
    window_best_m_ = distance_m;
    best_m_ = distance_m;
    low_force_since_s_ = S(-1);
  }

  /// Returns true when stuck. distance_m = |q - q_goal|, force = |F_total| (unfiltered).
  bool update(S t_s, S distance_m, S force) noexcept {
    best_m_ = std::min(best_m_, distance_m);
    if (distance_m <= active_beyond_m_) {
      reset(t_s, distance_m);
      return false;
    }
    if (force < min_force_) {
      if (low_force_since_s_ < S(0)) low_force_since_s_ = t_s;
      if (t_s - low_force_since_s_ >= force_hold_s_) return true;
    } else {
      low_force_since_s_ = S(-1);
    }
    if (t_s - window_start_s_ >= window_s_) {
      if (window_best_m_ - best_m_ < min_progress_m_) return true;
      window_start_s_ = t_s;
      window_best_m_ = best_m_;
    }
    return false;
  }

 private:
  S min_force_;
  S force_hold_s_;
  S window_s_;
  S min_progress_m_;
  S active_beyond_m_;
  S window_start_s_ = S(0);
  S window_best_m_ = S(0);
  S best_m_ = S(0);
  S low_force_since_s_ = S(-1);
};
using StuckMonitor = StuckMonitorT<double>;
using StuckMonitorF = StuckMonitorT<float>;

}  // namespace geoflight::planning
