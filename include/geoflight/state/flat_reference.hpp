#pragma once
// The reference every planner hands the controller.

#include <Eigen/Core>

namespace geoflight::state {

/// A flat-output reference for the controller: world NED, SI units.
struct FlatReference {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< m/s^2
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  ///< m/s^3 (jerk)
  Eigen::Vector3d s = Eigen::Vector3d::Zero();  ///< m/s^4 (snap)
  double yaw = 0.0;       ///< rad
  double yaw_rate = 0.0;  ///< rad/s
  double yaw_acc = 0.0;   ///< rad/s^2
};

}  // namespace geoflight::state
