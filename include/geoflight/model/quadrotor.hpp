#pragma once
// Vehicle parameters: rigid body, rotors, and the allocation matrix of eq. (4) built from the
// rotor list. Frames: world NED, body FRD (x forward, y right, z down).

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"

namespace geoflight::model {

inline constexpr int kRotors = 4;
template <class S>
using RotorVectorT = Eigen::Matrix<S, kRotors, 1>;
using RotorVector = RotorVectorT<double>;

/// One rotor. Its thrust T = c_T w^2 acts along -z_b at the arm tip; its drag torque
/// Q = c_Q w^2 acts about z_b with the sign of spin_direction.
struct Rotor {
  /// Arm direction in the body x-y plane, measured from x_b towards y_b (clockwise seen from
  /// above, since z_b points down), rad. The "+" layout of eq. (4) is 0, 90, 180, 270 deg.
  double angle_rad = 0.0;
  double arm_length_m = 0.09;
  /// +1: the rotor's drag torque on the body is +c_Q w^2 about z_b (yaws the nose right);
  /// -1: the opposite. Eq. (4)'s "+" layout is -1, +1, -1, +1.
  int spin_direction = 1;
  double c_T = 8.54858e-6;         ///< thrust coefficient, N / (rad/s)^2
  double c_Q_over_c_T_m = 0.016;   ///< moment/force ratio c_Q / c_T, m
  double speed_min_radps = 0.0;
  double speed_max_radps = 838.0;
  double spin_up_time_constant_s = 0.0125;    ///< first-order lag when accelerating
  double spin_down_time_constant_s = 0.025;   ///< first-order lag when decelerating

  double c_Q() const noexcept { return c_T * c_Q_over_c_T_m; }
  /// The rotor hub in the body frame, m: l (cos a, sin a, 0).
  Eigen::Vector3d position_m() const noexcept {
    return {arm_length_m * std::cos(angle_rad), arm_length_m * std::sin(angle_rad), 0.0};
  }
};

struct QuadrotorParams {
  double mass_kg = 1.52;
  Eigen::Matrix3d inertia_kgm2 = Eigen::Vector3d(0.0347563, 0.0458929, 0.0977).asDiagonal();
  double gravity_mps2 = 9.81;
  std::array<Rotor, kRotors> rotors{};

  /// The first offending field (where "vehicle"), or none.
  ParamError check() const noexcept;
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument naming the first offending field.
  void validate() const { throw_if_error(check()); }
#endif
};

/// The ArDrone of the paper (REFERENCE.md section 1): X layout. RotorS gives the rotor angles
/// -45, 135, 45, -135 deg counter-clockwise in its FLU body frame; in FRD they are
/// 45, -135, -45, 135 deg, with spin directions +1, +1, -1, -1.
inline QuadrotorParams ardrone() {
  QuadrotorParams p;
  const double deg = math::kPi / 180.0;
  const double angles[kRotors] = {45.0 * deg, -135.0 * deg, -45.0 * deg, 135.0 * deg};
  const int spins[kRotors] = {+1, +1, -1, -1};
  for (int i = 0; i < kRotors; ++i) {
    p.rotors[i].angle_rad = angles[i];
    p.rotors[i].spin_direction = spins[i];
  }
  return p;
}

/// The "+" layout of eq. (4): rotor 1 forward, 2 right, 3 back, 4 left.
inline QuadrotorParams plus_layout(const QuadrotorParams& base = ardrone()) {
  QuadrotorParams p = base;
  const int spins[kRotors] = {-1, +1, -1, +1};
  for (int i = 0; i < kRotors; ++i) {
    p.rotors[i].angle_rad = i * 0.5 * math::kPi;
    p.rotors[i].spin_direction = spins[i];
  }
  return p;
}

/// Eq. (4): [tau_x, tau_y, tau_z, u_T]^T = A [w_1^2 .. w_4^2]^T. Column i is rotor i's
/// contribution: the moment of its thrust -T e3 at arm position l (cos a, sin a, 0) gives
/// tau_x = -l sin(a) c_T, tau_y = l cos(a) c_T; its drag gives tau_z = s c_Q.
inline Eigen::Matrix4d allocation_matrix(const QuadrotorParams& p) noexcept {
  Eigen::Matrix4d A;
  for (int i = 0; i < kRotors; ++i) {
    const Rotor& r = p.rotors[i];
    const Eigen::Vector3d l = r.position_m();
    A(0, i) = -l.y() * r.c_T;
    A(1, i) = l.x() * r.c_T;
    A(2, i) = r.spin_direction * r.c_Q();
    A(3, i) = r.c_T;
  }
  return A;
}

namespace detail {
// The rotor fields as static text, one literal per rotor index.
static_assert(kRotors == 4, "rotor_field lists one name per rotor");
#define GEOFLIGHT_ROTOR_FIELD(name) \
  { "rotors[0]." name, "rotors[1]." name, "rotors[2]." name, "rotors[3]." name }
struct RotorFields {
  const char* angle_rad[kRotors] = GEOFLIGHT_ROTOR_FIELD("angle_rad");
  const char* arm_length_m[kRotors] = GEOFLIGHT_ROTOR_FIELD("arm_length_m");
  const char* spin_direction[kRotors] = GEOFLIGHT_ROTOR_FIELD("spin_direction");
  const char* c_T[kRotors] = GEOFLIGHT_ROTOR_FIELD("c_T");
  const char* c_Q_over_c_T_m[kRotors] = GEOFLIGHT_ROTOR_FIELD("c_Q_over_c_T_m");
  const char* speed_min_radps[kRotors] = GEOFLIGHT_ROTOR_FIELD("speed_min_radps");
  const char* speed_max_radps[kRotors] = GEOFLIGHT_ROTOR_FIELD("speed_max_radps");
  const char* spin_up_time_constant_s[kRotors] = GEOFLIGHT_ROTOR_FIELD("spin_up_time_constant_s");
  const char* spin_down_time_constant_s[kRotors] = GEOFLIGHT_ROTOR_FIELD("spin_down_time_constant_s");
};
#undef GEOFLIGHT_ROTOR_FIELD
}  // namespace detail

inline ParamError QuadrotorParams::check() const noexcept {
  auto fail = [](const char* field, const char* message) { return ParamError{"vehicle", field, message}; };
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) return fail("mass_kg", "must be a positive number");
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) return fail("gravity_mps2", "must be positive");
  if (!inertia_kgm2.allFinite() || !inertia_kgm2.isApprox(inertia_kgm2.transpose(), 1e-12))
    return fail("inertia_kgm2", "must be a finite symmetric matrix");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia_kgm2, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 0.0)) return fail("inertia_kgm2", "must be positive definite");
  const detail::RotorFields n;
  for (int i = 0; i < kRotors; ++i) {
    const Rotor& r = rotors[i];
    if (!std::isfinite(r.angle_rad)) return fail(n.angle_rad[i], "must be finite");
    if (!(r.arm_length_m > 0.0 && std::isfinite(r.arm_length_m))) return fail(n.arm_length_m[i], "must be positive");
    if (r.spin_direction != 1 && r.spin_direction != -1) return fail(n.spin_direction[i], "must be +1 or -1");
    if (!(r.c_T > 0.0 && std::isfinite(r.c_T))) return fail(n.c_T[i], "must be positive");
    if (!(r.c_Q_over_c_T_m > 0.0 && std::isfinite(r.c_Q_over_c_T_m))) return fail(n.c_Q_over_c_T_m[i], "must be positive");
    if (!(r.speed_min_radps >= 0.0)) return fail(n.speed_min_radps[i], "must be >= 0");
    if (!(r.speed_max_radps > r.speed_min_radps && std::isfinite(r.speed_max_radps)))
      return fail(n.speed_max_radps[i], "must be finite and above speed_min_radps");
    if (!(r.spin_up_time_constant_s >= 0.0 && std::isfinite(r.spin_up_time_constant_s)))
      return fail(n.spin_up_time_constant_s[i], "must be finite and >= 0");
    if (!(r.spin_down_time_constant_s >= 0.0 && std::isfinite(r.spin_down_time_constant_s)))
      return fail(n.spin_down_time_constant_s[i], "must be finite and >= 0");
  }
  const Eigen::Matrix4d A = allocation_matrix(*this);
  if (std::abs(A.determinant()) < 1e-30 * std::pow(A.norm(), 4))
    return fail("rotors", "must not give a singular allocation matrix (eq. 4)");
  return {};
}

}  // namespace geoflight::model
