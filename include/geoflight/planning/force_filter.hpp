#pragma once
// The moving-average force filter of eq. (30), F_f(k) = (1 - alpha) F_f(k-1) + alpha F(k),
// with the time-varying alpha the paper leaves unspecified. Starting from F_f = 0 with a
// small alpha that grows with time ramps the commanded velocity up from rest, which removes
// the initial peak of velocity and acceleration the authors saw (section VI-A, fig. 10 vs 13).
//
// Scalar: ForceFilterT<S> filters in S (float for a single-precision flight build); the
// schedule stays double (checked once) and is rounded to S at construction (AlphaLawT<S>).
// ForceFilter is ForceFilterT<double>, operation for operation the double filter.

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

  /// alpha at t_s (AlphaLawT<double>, the law every scalar evaluates).
  double alpha(double t_s) const noexcept;
};

/// AlphaSchedule rounded once to S, for the filter in S. Only copies: the law's products are
/// formed per call in S, in the order of the double law.
template <class S>
struct AlphaLawT {
  AlphaSchedule::Mode mode;
  S alpha0;
  S rate_per_s;
  S alpha_min;
  S alpha_max;

  AlphaLawT() noexcept : AlphaLawT(AlphaSchedule{}) {}
  /// `s` should pass s.check().
  explicit AlphaLawT(const AlphaSchedule& s) noexcept
      : mode(s.mode),
        alpha0(static_cast<S>(s.alpha0)),
        rate_per_s(static_cast<S>(s.rate_per_s)),
        alpha_min(static_cast<S>(s.alpha_min)),
        alpha_max(static_cast<S>(s.alpha_max)) {}

  S alpha(S t_s) const noexcept {
    switch (mode) {
      case AlphaSchedule::Mode::off:
        return S(1);
      case AlphaSchedule::Mode::constant:
        return alpha_max;
      case AlphaSchedule::Mode::quadratic:
      default: {
        const S x = rate_per_s * t_s;
        return std::clamp(alpha0 * x * x, alpha_min, alpha_max);
      }
    }
  }
};

inline double AlphaSchedule::alpha(double t_s) const noexcept { return AlphaLawT<double>(*this).alpha(t_s); }

/// Eq. (30) on a 3-vector, in S. Time is given by the caller, never read from a clock.
template <class S>
class ForceFilterT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  static ParamError check(const AlphaSchedule& schedule) noexcept { return schedule.check(); }
  /// No-throw construction: empty, with `error` set, when check(schedule) fails.
  static std::optional<ForceFilterT> create(const AlphaSchedule& schedule, ParamError& error) noexcept {
    error = check(schedule);
    if (error) return std::nullopt;
    return ForceFilterT(unchecked, schedule);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(schedule) fails.
  explicit ForceFilterT(const AlphaSchedule& schedule = AlphaSchedule{})
      : ForceFilterT(throw_if_error(check(schedule)), schedule) {}
#endif
  /// `schedule` must pass check(schedule).
  ForceFilterT(Unchecked, const AlphaSchedule& schedule) noexcept : schedule_(schedule), law_(schedule) {}

  /// F_f(0) before the first update; zero by default so the output starts from rest.
  void reset(const Vector3& initial = Vector3::Zero()) noexcept { filtered_ = initial; }

  /// One step at time t_s: returns F_f(k).
  const Vector3& update(const Vector3& force, S t_s) noexcept {
    const S a = law_.alpha(t_s);
    filtered_ = (S(1) - a) * filtered_ + a * force;
    return filtered_;
  }

  const Vector3& value() const noexcept { return filtered_; }
  const AlphaSchedule& schedule() const noexcept { return schedule_; }

 private:
  AlphaSchedule schedule_;
  AlphaLawT<S> law_;
  Vector3 filtered_ = Vector3::Zero();
};
using ForceFilter = ForceFilterT<double>;
using ForceFilterF = ForceFilterT<float>;

}  // namespace geoflight::planning
