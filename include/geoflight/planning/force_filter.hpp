#pragma once
// The moving-average force filter of eq. (30), F_f(k) = (1 - alpha) F_f(k-1) + alpha F(k),
// with the time-varying alpha the paper leaves unspecified. Starting from F_f = 0 with a
// small alpha that grows with time ramps the commanded velocity up from rest, which removes
// the initial peak of velocity and acceleration the authors saw (section VI-A, fig. 10 vs 13).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

  void validate() const {
    if (mode == Mode::off) return;
    if (!(alpha_min > 0.0) || !(alpha_max <= 1.0) || !(alpha_min <= alpha_max))
      throw std::invalid_argument("AlphaSchedule: need 0 < alpha_min <= alpha_max <= 1");
    if (mode == Mode::quadratic && (!(alpha0 > 0.0) || !(rate_per_s > 0.0) || !std::isfinite(alpha0 * rate_per_s)))
      throw std::invalid_argument("AlphaSchedule: quadratic mode needs alpha0 > 0 and rate_per_s > 0");
  }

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
  explicit ForceFilter(const AlphaSchedule& schedule = AlphaSchedule{}) : schedule_(schedule) { schedule_.validate(); }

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
