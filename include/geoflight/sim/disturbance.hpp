#pragma once
// External wrenches acting on the plant (the f_e, tau_e of eq. 5), evaluated at every RK4
// stage from time and state: constant or stepped force and torque, sinusoidal gusts, and wind
// as a velocity-dependent drag. Fixed capacity: no allocation in the loop.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>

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
};

class Disturbances {
 public:
  static constexpr int kMaxTerms = 16;

  void add(const DisturbanceTerm& term) {
    if (n_ == kMaxTerms) throw std::invalid_argument("disturbances: at most 16 terms");
    if (!(term.end_s > term.start_s) || !term.force_N.allFinite() || !term.torque_Nm.allFinite() ||
        !term.wind_mps.allFinite() || !std::isfinite(term.frequency_hz) || !(term.drag_coefficient_Ns2pm2 >= 0.0))
      throw std::invalid_argument("disturbances: a term needs end_s > start_s and finite values");
    terms_[n_++] = term;
  }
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
