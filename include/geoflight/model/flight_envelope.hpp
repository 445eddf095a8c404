#pragma once
// What a reference may ask of the vehicle: the bounds the planners keep their references
// within so that the controller has authority left for feedback. Derived once from the
// vehicle's rotors (set-up time); plain numbers afterwards.
//
//  - thrust: the feed-forward thrust m |g e3 - a_d| stays below thrust_fraction of the
//    rotors' total thrust T_max;
//  - acceleration: |a_d| <= a_max, the acceleration the vehicle can give in every direction
//    with that thrust: straight up it needs m (g + a) <= thrust_fraction T_max, so
//    a_max = thrust_fraction T_max / m - g (never below kMinAcceleration_mps2);
//  - tilt: the angle of g e3 - a_d from e3 stays within the controller's max_tilt_rad;
//  - snap: the body's angular acceleration is |omega_dot_d| ~ |s_perp| / |g e3 - a_d|, and
//    the roll/pitch torque the rotors can add at hover thrust, alpha_max = tau_avail / J,
//    gives s_max = torque_fraction alpha_max (g - a_max) (the smallest |g e3 - a_d|);
//  - jerk: j_max = sqrt(s_max a_max), the jerk that the snap bound builds in the time the
//    jerk bound takes to build a_max (neither phase of a rest-to-rest manoeuvre dominates).
// Any of the three derivative bounds can be given instead (> 0 overrides the derived one).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "geoflight/model/quadrotor.hpp"

namespace geoflight::model {

/// The floor of the derived acceleration bound, m/s^2: a vehicle that can barely hover within
/// thrust_fraction still gets a reference that moves.
inline constexpr double kMinAcceleration_mps2 = 0.5;

struct FlightEnvelopeParams {
  double thrust_fraction = 0.8;      ///< of the rotors' total thrust, for the feed-forward
  double torque_fraction = 0.5;      ///< of the roll/pitch torque left at hover thrust
  double max_tilt_rad = 1.0;         ///< the controller's tilt limit (ControllerParams)
  double max_acceleration_mps2 = 0;  ///< > 0: given; 0: derived
  double max_jerk_mps3 = 0;          ///< > 0: given; 0: derived
  double max_snap_mps4 = 0;          ///< > 0: given; 0: derived

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"flight envelope", field, message}; };
    if (!(thrust_fraction > 0.0 && thrust_fraction <= 1.0)) return fail("thrust_fraction", "must be in (0, 1]");
    if (!(torque_fraction > 0.0 && torque_fraction <= 1.0)) return fail("torque_fraction", "must be in (0, 1]");
    if (!(max_tilt_rad > 0.0 && max_tilt_rad < 0.5 * math::kPi)) return fail("max_tilt_rad", "must be in (0, pi/2)");
    const char* derivative = "must be >= 0 (0: from the vehicle)";
    if (!(max_acceleration_mps2 >= 0.0)) return fail("max_acceleration_mps2", derivative);  // false for NaN
    if (!(max_jerk_mps3 >= 0.0)) return fail("max_jerk_mps3", derivative);
    if (!(max_snap_mps4 >= 0.0)) return fail("max_snap_mps4", derivative);
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// The bounds themselves, SI units; +inf where nothing limits.
struct FlightEnvelope {
  double mass_kg = 1.0;
  double gravity_mps2 = 9.81;
  double thrust_max_N = INFINITY;        ///< thrust_fraction of the rotors' total thrust
  double max_tilt_rad = 1.0;
  double max_acceleration_mps2 = INFINITY;
  double max_jerk_mps3 = INFINITY;
  double max_snap_mps4 = INFINITY;
  double max_angular_acceleration_radps2 = INFINITY;  ///< roll/pitch, torque_fraction of the rotors'
  double torque_fraction = 1.0;  ///< share of the torque room a feed-forward may use
  /// Roll/pitch/yaw torque the rotors can add at hover thrust without changing it, N m.
  Eigen::Vector3d torque_available_Nm = Eigen::Vector3d::Constant(INFINITY);

  /// A reference acceleration the feed-forward thrust and the tilt limit allow.
  bool acceleration_feasible(const Eigen::Vector3d& a_mps2) const noexcept {
    const Eigen::Vector3d f(-a_mps2.x(), -a_mps2.y(), gravity_mps2 - a_mps2.z());  // g e3 - a
    if (!(f.z() > 0.0)) return false;
    if (mass_kg * f.norm() > thrust_max_N) return false;
    return f.head<2>().norm() <= f.z() * std::tan(max_tilt_rad);
  }
};

/// The envelope of `vehicle` (what the controller believes: nominal mass, inertia, rotors).
/// Empty, with `error` set, for an invalid vehicle or `p`, or rotors that leave no roll/pitch
/// torque at hover thrust.
inline std::optional<FlightEnvelope> flight_envelope(const QuadrotorParams& vehicle, const FlightEnvelopeParams& p,
                                                     ParamError& error) noexcept {
  error = vehicle.check();
  if (!error) error = p.check();
  if (error) return std::nullopt;
  FlightEnvelope e;
  e.mass_kg = vehicle.mass_kg;
  e.gravity_mps2 = vehicle.gravity_mps2;
  e.max_tilt_rad = p.max_tilt_rad;
  e.torque_fraction = p.torque_fraction;
  const Eigen::Matrix4d A = allocation_matrix(vehicle);  // rows tau_x, tau_y, tau_z, u_T
  double t_max = 0.0;
  RotorVector w2_min, w2_max;
  for (int i = 0; i < kRotors; ++i) {
    w2_min(i) = vehicle.rotors[i].speed_min_radps * vehicle.rotors[i].speed_min_radps;
    w2_max(i) = vehicle.rotors[i].speed_max_radps * vehicle.rotors[i].speed_max_radps;
    t_max += vehicle.rotors[i].c_T * w2_max(i);
  }
  e.thrust_max_N = p.thrust_fraction * t_max;
  const double hover_N = vehicle.mass_kg * vehicle.gravity_mps2;
  const double a_derived = std::max(kMinAcceleration_mps2, e.thrust_max_N / vehicle.mass_kg - vehicle.gravity_mps2);
  e.max_acceleration_mps2 = p.max_acceleration_mps2 > 0.0 ? p.max_acceleration_mps2 : a_derived;

  // Torque about each axis the rotors can add to the hover wrench: w^2 = B [tau; u_T] must stay
  // in [w2_min, w2_max] for every rotor.
  const Eigen::Matrix4d B = A.inverse();
  const RotorVector w2_hover = B.col(3) * hover_N;
  for (int k = 0; k < 3; ++k) {
    double room = INFINITY;
    for (int i = 0; i < kRotors; ++i) {
      const double b = std::abs(B(i, k));
      if (b > 0.0) room = std::min(room, std::min(w2_max(i) - w2_hover(i), w2_hover(i) - w2_min(i)) / b);
    }
    e.torque_available_Nm(k) = std::max(0.0, room);
  }
  const Eigen::Vector3d J = vehicle.inertia_kgm2.diagonal();
  e.max_angular_acceleration_radps2 =
      p.torque_fraction * std::min(e.torque_available_Nm.x() / J.x(), e.torque_available_Nm.y() / J.y());
  const double a_T_min = std::max(0.1 * vehicle.gravity_mps2, vehicle.gravity_mps2 - e.max_acceleration_mps2);
  const double s_derived = e.max_angular_acceleration_radps2 * a_T_min;
  e.max_snap_mps4 = p.max_snap_mps4 > 0.0 ? p.max_snap_mps4 : s_derived;
  e.max_jerk_mps3 = p.max_jerk_mps3 > 0.0 ? p.max_jerk_mps3 : std::sqrt(e.max_snap_mps4 * e.max_acceleration_mps2);
  if (!(e.max_snap_mps4 > 0.0 && std::isfinite(e.max_snap_mps4))) {
    error = {"flight envelope", "rotors", "leave no roll/pitch torque at hover thrust"};
    return std::nullopt;
  }
  return e;
}

#if GEOFLIGHT_HAS_EXCEPTIONS
/// As above; throws std::invalid_argument instead.
inline FlightEnvelope flight_envelope(const QuadrotorParams& vehicle, const FlightEnvelopeParams& p) {
  ParamError error;
  const std::optional<FlightEnvelope> e = flight_envelope(vehicle, p, error);
  throw_if_error(error);
  return *e;
}
#endif

}  // namespace geoflight::model
