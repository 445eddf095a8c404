#pragma once

#include <cstdint>

namespace geoflight::control {

/// Why the controller's output differs from the plain eqs. (8)-(13). A bit set, one per guard.
enum ControllerStatus : std::uint32_t {
  kStatusOk = 0,
  kStatusNonfiniteState = 1u << 0,      ///< NaN/Inf in the state, or R off SO(3): last good command held
  kStatusNonfiniteReference = 1u << 1,  ///< reference had NaN/Inf: the last good one is used
  kStatusHeadingSingular = 1u << 2,     ///< heading direction parallel to z_b,d (eq. 8)
  kStatusThrustClamped = 1u << 3,       ///< u_T demand outside [u_T_min, u_T_max]
  kStatusTiltLimited = 1u << 4,         ///< thrust vector tilted past max_tilt_rad (or downward)
  kStatusPositionErrorSaturated = 1u << 5,
  kStatusVelocityErrorSaturated = 1u << 6,
};

}  // namespace geoflight::control
