#pragma once
// The moving-average force filter of eq. (30), F_f(k) = (1 - alpha) F_f(k-1) + alpha F(k),
// with the time-varying alpha the paper leaves unspecified. Starting from F_f = 0 with a
// small alpha that grows with time ramps the commanded velocity up from rest, which removes
// the initial peak of velocity and acceleration the authors saw (section VI-A, fig. 10 vs 13).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "geoflight/core/param_error.hpp"

namespace geoflight::planning {

/// alpha(t) of eq. (30). `quadratic` is the authors' schedule
/// alpha(t) = clamp(alpha0 * (rate * t)^2, alpha_min, alpha_max); `off` is alpha = 1
/// (no filtering); `constant` is alpha = alpha_max for all t.
struct AlphaSchedule {
  enum class Mode { off, quadratic, constant };
  Mode mode = Mode::quadratic;
  double alpha0 = 5e-7;
  double rate_per_s = 500.0;
  double alpha_min = 5e-7;
  double alpha_max = 0.5;

  /// The authors' waypoint-planner schedule (REFERENCE.md section 2).
  static AlphaSchedule authors_waypoint() noexcept { return AlphaSchedule{}; }
  /// The authors' 1 kHz variant: rate 50 1/s, alpha_max 0.005.
  static AlphaSchedule authors_1khz() noexcept { return AlphaSchedule{Mode::quadratic, 5e-7, 50.0, 5e-7, 0.005}; }
  static AlphaSchedule off() noexcept { return AlphaSchedule{Mode::off, 1.0, 0.0, 1.0, 1.0}; }
  static AlphaSchedule constant(double alpha) noexcept { return AlphaSchedule{Mode::constant, alpha, 0.0, alpha, alpha}; }

  ParamError check() const noexcept {
    if (mode == Mode::off) return {};
    const char* range = "must satisfy 0 < alpha_min <= alpha_max <= 1";
    if (!(alpha_min > 0.0)) return {"AlphaSchedule", "alpha_min", range};
    if (!(alpha_max <= 1.0) || !(alpha_min <= alpha_max)) return {"AlphaSchedule", "alpha_max", range};
    if (mode == Mode::quadratic) {
      const char* quadratic = "must be > 0 in quadratic mode (and alpha0 * rate_per_s finite)";
      if (!(alpha0 > 0.0)) return {"AlphaSchedule", "alpha0", quadratic};
      if (!(rate_per_s > 0.0) || !std::isfinite(alpha0 * rate_per_s)) return {"AlphaSchedule", "rate_per_s", quadratic};
    }
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif

  double alpha(double t_s) const noexcept {
    switch (mode) {
      case Mode::off:
        return 1.0;
      case Mode::constant:
        return alpha_max;
      case Mode::quadratic:
      default: {
        const double x = rate_per_s * t_s;
        return std::clamp(alpha0 * x * x, alpha_min, alpha_max);
      }
    }
  }
};

/// Eq. (30) on a 3-vector. Time is given by the caller, never read from a clock.
class ForceFilter {
 public:
  static ParamError check(const AlphaSchedule& schedule) noexcept { return schedule.check(); }
  /// No-throw construction: empty, with `error` set, when check(schedule) fails.
  static std::optional<ForceFilter> create(const AlphaSchedule& schedule, ParamError& error) noexcept {
    error = check(schedule);
    if (error) return std::nullopt;
    return ForceFilter(unchecked, schedule);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(schedule) fails.
  explicit ForceFilter(const AlphaSchedule& schedule = AlphaSchedule{})
      : ForceFilter(throw_if_error(check(schedule)), schedule) {}
#endif
  /// `schedule` must pass check(schedule).
  ForceFilter(Unchecked, const AlphaSchedule& schedule) noexcept : schedule_(schedule) {}

  /// F_f(0) before the first update; zero by default so the output starts from rest.
  void reset(const Eigen::Vector3d& initial = Eigen::Vector3d::Zero()) noexcept { filtered_ = initial; }

  /// One step at time t_s: returns F_f(k).
  const Eigen::Vector3d& update(const Eigen::Vector3d& force, double t_s) noexcept {
    const double a = schedule_.alpha(t_s);
    filtered_ = (1.0 - a) * filtered_ + a * force;
    return filtered_;
  }

  const Eigen::Vector3d& value() const noexcept { return filtered_; }
  const AlphaSchedule& schedule() const noexcept { return schedule_; }

 private:
  AlphaSchedule schedule_;
  Eigen::Vector3d filtered_ = Eigen::Vector3d::Zero();
};

}  // namespace geoflight::planning
