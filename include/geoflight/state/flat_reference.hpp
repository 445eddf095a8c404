#pragma once
// The reference every planner hands the controller.

#include <Eigen/Core>

namespace geoflight::state {

/// A flat-output reference for the controller: world NED, SI units. S is the scalar of the
/// controller that reads it (double, or float in a single-precision flight build).
template <class S>
struct FlatReferenceT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  Vector3 p = Vector3::Zero();  ///< m
  Vector3 v = Vector3::Zero();  ///< m/s
  Vector3 a = Vector3::Zero();  ///< m/s^2
  Vector3 j = Vector3::Zero();  ///< m/s^3 (jerk)
  Vector3 s = Vector3::Zero();  ///< m/s^4 (snap)
  S yaw = S(0);       ///< rad
  S yaw_rate = S(0);  ///< rad/s
  S yaw_acc = S(0);   ///< rad/s^2

  /// The same reference in another scalar (a double planner feeding a float controller).
  template <class T>
  FlatReferenceT<T> cast() const noexcept {
    return {p.template cast<T>(), v.template cast<T>(), a.template cast<T>(), j.template cast<T>(),
            s.template cast<T>(), static_cast<T>(yaw), static_cast<T>(yaw_rate), static_cast<T>(yaw_acc)};
  }
};

using FlatReference = FlatReferenceT<double>;
using FlatReferenceF = FlatReferenceT<float>;

}  // namespace geoflight::state
