#pragma once
// The vehicle's state and the external wrench on it: what the plant integrates, the controller
// and the estimator read, and the planners start from.

#include <Eigen/Core>

#include "geoflight/model/quadrotor.hpp"

namespace geoflight::state {

/// Full plant state. World frame NED for p and v; R is body(FRD)-to-world; omega in body. S
/// is the scalar: the plant integrates in double, a single-precision controller reads a
/// float copy (cast<float>()).
template <class S>
struct RigidBodyStateT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  Vector3 p = Vector3::Zero();      ///< m
  Vector3 v = Vector3::Zero();      ///< m/s
  Matrix3 R = Matrix3::Identity();
  Vector3 omega = Vector3::Zero();  ///< rad/s, body
  model::RotorVectorT<S> rotor_speed_radps = model::RotorVectorT<S>::Zero();

  bool all_finite() const noexcept {
    return p.allFinite() && v.allFinite() && R.allFinite() && omega.allFinite() &&
           rotor_speed_radps.allFinite();
  }

  template <class T>
  RigidBodyStateT<T> cast() const noexcept {
    return {p.template cast<T>(), v.template cast<T>(), R.template cast<T>(), omega.template cast<T>(),
            rotor_speed_radps.template cast<T>()};
  }
};

using RigidBodyState = RigidBodyStateT<double>;
using RigidBodyStateF = RigidBodyStateT<float>;

/// External force (world frame) and torque (body frame): the f_e, tau_e of eq. (5).
struct ExternalWrench {
  Eigen::Vector3d f_e_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_e_Nm = Eigen::Vector3d::Zero();
};

}  // namespace geoflight::state
