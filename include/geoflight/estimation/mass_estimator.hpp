#pragma once
// Online mass estimate from the estimated external force (paper eq. 27):
//   m_real = m + f_ez / g.
// Sign (NED, z down): with the model m dv/dt = m g e3 - u_T R e3 + f_e built on the nominal
// m, a heavier true vehicle m' in hover needs u_T = m' g, so the estimator sees
// f_e = m dv/dt - m g e3 + u_T R e3 = (m' - m) g e3: f_ez > 0 for a heavier vehicle.
// Eq. (27) assumes the vertical acceleration averages to zero (hover or steady flight);
// during manoeuvres f_ez also contains (m' - m)(-a_z), which is why the value is only
// reported once it has settled.
//
// Settling: time is cut into windows of window_s; a window whose samples all lie within
// tolerance_kg of each other makes the estimate "converged" and reports the window's mean.
// A later window that spreads more clears converged() until the value settles again.
//
// Scalar: MassEstimatorT<S> updates in S (double or float); the parameters stay double and
// are converted to S once, at construction. MassEstimator is the double instantiation,
// MassEstimatorF the float one. The window closes on the sample whose summed dt comes
// within half a step of window_s: the sum rounds either way (0.001f summed 1000 times is
// 0.99999, in double it is just above 1), and a test against window_s itself would give a
// float window of 1 s at 1 kHz 1001 samples against double's 1000.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "geoflight/core/param_error.hpp"

namespace geoflight::estimation {

struct MassEstimatorParams {
  double nominal_mass_kg = 0.0;  ///< m, the mass the estimator and controller assume (kg)
  double gravity_mps2 = 9.81;    ///< g (m/s^2)
  double window_s = 1.0;         ///< settling window length (s)
  double tolerance_kg = 1e-3;    ///< max spread of eq. (27) within a window to call it settled

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"MassEstimatorParams", field, message}; };
    if (!(std::isfinite(nominal_mass_kg) && nominal_mass_kg > 0.0)) return fail("nominal_mass_kg", "must be finite and > 0");
    if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) return fail("gravity_mps2", "must be finite and > 0");
    if (!(std::isfinite(window_s) && window_s > 0.0)) return fail("window_s", "must be finite and > 0");
    if (!(std::isfinite(tolerance_kg) && tolerance_kg > 0.0)) return fail("tolerance_kg", "must be finite and > 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

template <class S>
class MassEstimatorT {
 public:
  using Scalar = S;
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  static ParamError check(const MassEstimatorParams& params) noexcept { return params.check(); }
  /// No-throw construction: empty, with `error` set, when check(params) fails.
  static std::optional<MassEstimatorT> create(const MassEstimatorParams& params, ParamError& error) noexcept {
    error = check(params);
    if (error) return std::nullopt;
    return MassEstimatorT(unchecked, params);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(params) fails.
  explicit MassEstimatorT(const MassEstimatorParams& params) : MassEstimatorT(throw_if_error(check(params)), params) {}
#endif
  /// `params` must pass check(params).
  MassEstimatorT(Unchecked, const MassEstimatorParams& params) noexcept
      : nominal_kg_(static_cast<S>(params.nominal_mass_kg)),
        gravity_(static_cast<S>(params.gravity_mps2)),
        window_s_(static_cast<S>(params.window_s)),
        tolerance_kg_(static_cast<S>(params.tolerance_kg)) {
    reset();
  }

  void reset() noexcept {
    raw_kg_ = nominal_kg_;
    estimate_kg_ = nominal_kg_;
    converged_ = false;
    ever_converged_ = false;
    start_window();
  }

  /// Feed the estimated external force (world NED, N) of a step of dt_s seconds.
  /// Non-finite samples are ignored.
  void update(const Vector3& f_e_hat_world_N, S dt_s) noexcept {
    if (!(f_e_hat_world_N.allFinite() && std::isfinite(dt_s) && dt_s > S(0))) return;
    raw_kg_ = nominal_kg_ + f_e_hat_world_N.z() / gravity_;  // eq. (27)
    window_min_ = std::min(window_min_, raw_kg_);
    window_max_ = std::max(window_max_, raw_kg_);
    window_sum_ += raw_kg_ * dt_s;
    window_time_ += dt_s;
    if (window_time_ >= window_s_ - S(0.5) * dt_s) {
      converged_ = window_max_ - window_min_ <= tolerance_kg_;
      if (converged_) {
        estimate_kg_ = window_sum_ / window_time_;
        ever_converged_ = true;
      }
      start_window();
    }
  }

  /// The last settled value (kg); the nominal mass until the first window settles.
  S mass_kg() const noexcept { return estimate_kg_; }
  /// Eq. (27) on the latest sample, unfiltered by the settling test (kg).
  S raw_mass_kg() const noexcept { return raw_kg_; }
  /// True when the last complete window met the settling criterion.
  bool converged() const noexcept { return converged_; }
  /// True once any window has settled (mass_kg() is then an estimate, not the nominal).
  bool has_estimate() const noexcept { return ever_converged_; }

 private:
  void start_window() noexcept {
    window_min_ = std::numeric_limits<S>::infinity();
    window_max_ = -std::numeric_limits<S>::infinity();
    window_sum_ = S(0);
    window_time_ = S(0);
  }

  S nominal_kg_, gravity_, window_s_, tolerance_kg_;  ///< the parameters, in S
  S raw_kg_ = S(0), estimate_kg_ = S(0);
  bool converged_ = false, ever_converged_ = false;
  S window_min_ = S(0), window_max_ = S(0), window_sum_ = S(0), window_time_ = S(0);
};

using MassEstimator = MassEstimatorT<double>;
using MassEstimatorF = MassEstimatorT<float>;

}  // namespace geoflight::estimation
