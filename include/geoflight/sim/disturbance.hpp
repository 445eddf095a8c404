#pragma once
// External wrenches acting on the plant (the f_e, tau_e of eq. 5), evaluated at every RK4
// stage from time and state: constant or stepped force and torque, sinusoidal gusts, and wind
// as a velocity-dependent drag. Fixed capacity: no allocation in the loop.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "geoflight/core/param_error.hpp"

#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight::sim {

using state::ExternalWrench;
using state::RigidBodyState;

/// One term, in double (like every parameter struct): a plant in float rounds it once, when
/// it is added to DisturbancesT<float>.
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

namespace detail {
/// A DisturbanceTerm as the evaluation reads it, in the plant's scalar S.
template <class S>
struct RoundedTerm {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  DisturbanceTerm::Kind kind = DisturbanceTerm::Kind::kConstant;
  S start_s = S(0), end_s = S(0);
  Vector3 force_N = Vector3::Zero(), torque_Nm = Vector3::Zero();
  S omega_radps = S(0);  ///< 2 pi frequency_hz
  S phase_rad = S(0);
  Vector3 wind_mps = Vector3::Zero();
  S drag = S(0);  ///< drag_coefficient_Ns2pm2

  template <class T>
  RoundedTerm<T> cast() const noexcept {
    return {kind, static_cast<T>(start_s), static_cast<T>(end_s), force_N.template cast<T>(),
            torque_Nm.template cast<T>(), static_cast<T>(omega_radps), static_cast<T>(phase_rad),
            wind_mps.template cast<T>(), static_cast<T>(drag)};
  }
};
}  // namespace detail

/// The terms in the scalar S of the plant that evaluates them (double: Disturbances, float:
/// DisturbancesF). Each term is checked in double by add() and rounded to S there, so that
/// the per-stage evaluation reads only S.
template <class S>
class DisturbancesT {
 public:
  static constexpr int kMaxTerms = 16;
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  /// Adds `term`; false, with `error` set, when it fails its check() or all kMaxTerms are
  /// taken, or (float only) when it does not survive rounding to S.
  bool add(const DisturbanceTerm& term, ParamError& error) noexcept {
    static_assert(kMaxTerms == 16, "the message below spells out kMaxTerms");
    error = n_ == kMaxTerms ? ParamError{"disturbances", "terms", "may be at most 16"} : term.check();
    if (error) return false;
    const Term t = rounded(term);
    // Both hold for every checked term in double. In float, a window shorter than the
    // resolution of its start would never act, and a value beyond float's range is an Inf.
    if (!(t.end_s > t.start_s)) error = {"disturbances", "end_s", "must exceed start_s in the plant's precision"};
    else if (!fits(term, t)) error = {"disturbances", "terms", "must be within the range of the plant's precision"};
    if (error) return false;
    terms_[n_++] = t;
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
  /// The last time a term starts or (finitely) ends, s; 0 without terms.
  double last_change_s() const noexcept {
    double t = 0.0;
    for (int i = 0; i < n_; ++i) {
      t = std::max(t, static_cast<double>(terms_[i].start_s));
      if (std::isfinite(terms_[i].end_s)) t = std::max(t, static_cast<double>(terms_[i].end_s));
    }
    return t;
  }

  /// The same terms in the scalar T (a double scenario's disturbances for a float plant).
  /// Rounding double terms to float here gives what add() would have stored, less its checks.
  template <class T>
  DisturbancesT<T> cast() const noexcept {
    DisturbancesT<T> out;
    for (int i = 0; i < n_; ++i) out.terms_[i] = terms_[i].template cast<T>();
    out.n_ = n_;
    return out;
  }

  state::ExternalWrenchT<S> operator()(S t, const state::RigidBodyStateT<S>& x) const noexcept {
    state::ExternalWrenchT<S> w;
    for (int i = 0; i < n_; ++i) {
      const Term& d = terms_[i];
      if (t < d.start_s || t >= d.end_s) continue;
      switch (d.kind) {
        case DisturbanceTerm::Kind::kConstant:
          w.f_e_N += d.force_N;
          w.tau_e_Nm += d.torque_Nm;
          break;
        case DisturbanceTerm::Kind::kSinusoid: {
          const S s = std::sin(d.omega_radps * (t - d.start_s) + d.phase_rad);
          w.f_e_N += s * d.force_N;
          w.tau_e_Nm += s * d.torque_Nm;
          break;
        }
        case DisturbanceTerm::Kind::kWindDrag: {
          const Vector3 rel = d.wind_mps - x.v;
          w.f_e_N += d.drag * rel.norm() * rel;
          break;
        }
      }
    }
    return w;
  }

 private:
  template <class>
  friend class DisturbancesT;
  using Term = detail::RoundedTerm<S>;

  /// 2 pi f formed as the evaluation always has, ((2 pi) f) (t - start): the double terms
  /// give the same bits as when the product was formed at every stage.
  static double omega_of(const DisturbanceTerm& d) noexcept { return 2.0 * 3.14159265358979323846 * d.frequency_hz; }

  static Term rounded(const DisturbanceTerm& d) noexcept {
    return Term{d.kind,
                static_cast<S>(d.start_s),
                static_cast<S>(d.end_s),
                d.force_N.cast<S>(),
                d.torque_Nm.cast<S>(),
                static_cast<S>(omega_of(d)),
                static_cast<S>(d.phase_rad),
                d.wind_mps.cast<S>(),
                static_cast<S>(d.drag_coefficient_Ns2pm2)};
  }

  /// Every value of `d` that is finite is finite in `t` (always so in double).
  static bool fits(const DisturbanceTerm& d, const Term& t) noexcept {
    auto kept = [](double a, S b) { return !std::isfinite(a) || std::isfinite(b); };
    return t.force_N.allFinite() && t.torque_Nm.allFinite() && t.wind_mps.allFinite() && kept(omega_of(d), t.omega_radps) &&
           kept(d.phase_rad, t.phase_rad) && kept(d.drag_coefficient_Ns2pm2, t.drag);
  }

  std::array<Term, kMaxTerms> terms_{};
  int n_ = 0;
};

using Disturbances = DisturbancesT<double>;
using DisturbancesF = DisturbancesT<float>;

}  // namespace geoflight::sim
