#pragma once
// The control command every layer passes on: the controller computes it, the allocation turns
// it into rotor speeds, the plant (or an ideal actuator) applies it.

#include <Eigen/Core>

namespace geoflight::state {

/// The control inputs of eq. (5): total thrust u_T along -z_b and torque tau in the body frame.
struct Wrench {
  double u_T_N = 0.0;
  Eigen::Vector3d tau_Nm = Eigen::Vector3d::Zero();  ///< body frame (FRD)
};

}  // namespace geoflight::state
