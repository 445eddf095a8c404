#pragma once
// The vehicle's state and the external wrench on it: what the plant integrates, the controller
// and the estimator read, and the planners start from.

#include <Eigen/Core>

#include "geoflight/model/quadrotor.hpp"

namespace geoflight::state {

/// Full plant state. World frame NED for p and v; R is body(FRD)-to-world; omega in body. S
/// is the scalar: the double plant integrates in double and a single-precision controller
/// reads a float copy (cast<float>()); the float plant (sim::QuadrotorSimF) integrates it in float.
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

/// External force (world frame) and torque (body frame): the f_e, tau_e of eq. (5), in the
/// scalar S of the plant that applies them.
template <class S>
struct ExternalWrenchT {
  Eigen::Matrix<S, 3, 1> f_e_N = Eigen::Matrix<S, 3, 1>::Zero();
  Eigen::Matrix<S, 3, 1> tau_e_Nm = Eigen::Matrix<S, 3, 1>::Zero();

  template <class T>
  ExternalWrenchT<T> cast() const noexcept {
    return {f_e_N.template cast<T>(), tau_e_Nm.template cast<T>()};
  }
};

using ExternalWrench = ExternalWrenchT<double>;
using ExternalWrenchF = ExternalWrenchT<float>;

}  // namespace geoflight::state
