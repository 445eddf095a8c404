#pragma once
// The vehicle's state and the external wrench on it: what the plant integrates, the controller
// and the estimator read, and the planners start from.

#include <Eigen/Core>

#include "geoflight/model/quadrotor.hpp"

namespace geoflight::state {

/// Full plant state. World frame NED for p and v; R is body(FRD)-to-world; omega in body.
struct RigidBodyState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  ///< rad/s, body
  model::RotorVector rotor_speed_radps = model::RotorVector::Zero();

  bool all_finite() const noexcept {
    return p.allFinite() && v.allFinite() && R.allFinite() && omega.allFinite() &&
           rotor_speed_radps.allFinite();
  }
};

/// External force (world frame) and torque (body frame): the f_e, tau_e of eq. (5).
struct ExternalWrench {
  Eigen::Vector3d f_e_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_e_Nm = Eigen::Vector3d::Zero();
};

}  // namespace geoflight::state
