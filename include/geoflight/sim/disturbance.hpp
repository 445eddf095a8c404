#pragma once
// External wrenches acting on the plant (the f_e, tau_e of eq. 5), evaluated at every RK4
// stage from time and state: constant or stepped force and torque, sinusoidal gusts, and wind
// as a velocity-dependent drag. Fixed capacity: no allocation in the loop.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "geoflight/core/param_error.hpp"

#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight::sim {

using state::ExternalWrench;
using state::RigidBodyState;

struct DisturbanceTerm {
  enum class Kind { kConstant, kSinusoid, kWindDrag };
  Kind kind = Kind::kConstant;
  double start_s = 0.0;     ///< active from this time ...
  double end_s = INFINITY;  ///< ... until this one (a step when start_s > 0)
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();    ///< world; amplitude for a sinusoid
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();  ///< body; amplitude for a sinusoid
  double frequency_hz = 0.0;                            ///< sinusoid
  double phase_rad = 0.0;                               ///< sinusoid
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();   ///< wind drag: air velocity, world
  double drag_coefficient_Ns2pm2 = 0.0;                 ///< f = c |w - v| (w - v)

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"disturbances", field, message}; };
    if (!(end_s > start_s)) return fail("end_s", "must be > start_s");
    if (!force_N.allFinite()) return fail("force_N", "must be finite");
    if (!torque_Nm.allFinite()) return fail("torque_Nm", "must be finite");
    if (!wind_mps.allFinite()) return fail("wind_mps", "must be finite");
    if (!std::isfinite(frequency_hz)) return fail("frequency_hz", "must be finite");
    if (!(drag_coefficient_Ns2pm2 >= 0.0)) return fail("drag_coefficient_Ns2pm2", "must be >= 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

class Disturbances {
 public:
  static constexpr int kMaxTerms = 16;

  /// Adds `term`; false, with `error` set, when it fails its check() or all kMaxTerms are taken.
  bool add(const DisturbanceTerm& term, ParamError& error) noexcept {
    static_assert(kMaxTerms == 16, "the message below spells out kMaxTerms");
    error = n_ == kMaxTerms ? ParamError{"disturbances", "terms", "may be at most 16"} : term.check();
    if (error) return false;
    terms_[n_++] = term;
    return true;
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// As above; throws std::invalid_argument instead.
  void add(const DisturbanceTerm& term) {
    ParamError error;
    add(term, error);
    throw_if_error(error);
  }
#endif
  int size() const noexcept { return n_; }

  ExternalWrench operator()(double t, const RigidBodyState& x) const noexcept {
    ExternalWrench w;
    for (int i = 0; i < n_; ++i) {
      const DisturbanceTerm& d = terms_[i];
      if (t < d.start_s || t >= d.end_s) continue;
      switch (d.kind) {
        case DisturbanceTerm::Kind::kConstant:
          w.f_e_N += d.force_N;
          w.tau_e_Nm += d.torque_Nm;
          break;
        case DisturbanceTerm::Kind::kSinusoid: {
          const double s = std::sin(2.0 * 3.14159265358979323846 * d.frequency_hz * (t - d.start_s) + d.phase_rad);
          w.f_e_N += s * d.force_N;
          w.tau_e_Nm += s * d.torque_Nm;
          break;
        }
        case DisturbanceTerm::Kind::kWindDrag: {
          const Eigen::Vector3d rel = d.wind_mps - x.v;
          w.f_e_N += d.drag_coefficient_Ns2pm2 * rel.norm() * rel;
          break;
        }
      }
    }
    return w;
  }

 private:
  std::array<DisturbanceTerm, kMaxTerms> terms_{};
  int n_ = 0;
};

}  // namespace geoflight::sim
