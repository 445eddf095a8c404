#pragma once

#include <Eigen/Core>

namespace geoflight::model {

/// The control inputs of eq. (5): total thrust u_T along -z_b and torque tau in the body frame.
struct Wrench {
  double u_T_N = 0.0;
  Eigen::Vector3d tau_Nm = Eigen::Vector3d::Zero();  ///< body frame (FRD)
};

}  // namespace geoflight::model
