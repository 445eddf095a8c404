#pragma once
// The control command every layer passes on: the controller computes it, the allocation turns
// it into rotor speeds, the plant (or an ideal actuator) applies it.

#include <Eigen/Core>

namespace geoflight::state {

/// u_T (N) and tau (N m, body FRD) in the scalar S of whoever computed them.
template <class S>
struct WrenchT {
  S u_T_N = S(0);
  Eigen::Matrix<S, 3, 1> tau_Nm = Eigen::Matrix<S, 3, 1>::Zero();  ///< body frame (FRD)

  template <class T>
  WrenchT<T> cast() const noexcept {
    return {static_cast<T>(u_T_N), tau_Nm.template cast<T>()};
  }
};

using Wrench = WrenchT<double>;
using WrenchF = WrenchT<float>;

}  // namespace geoflight::state
