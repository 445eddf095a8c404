#pragma once
// The vehicle's aerodynamics in the plant (quadrotor_sim.hpp evaluates it at every RK4
// stage): rotor drag, parasitic body drag and ground effect on thrust, all from the
// air-relative velocity v_a = v - w(t, p) of the wind field (wind.hpp). Off by default;
// docs/aerodynamics.md gives the equations, units and sources.
//
//   rotor drag (per rotor i, body): H_i = -K_d |Omega_i| P (R'(v - w) + omega x r_i),
//       P = diag(1, 1, 0) (the rotor plane), moment r_i x H_i (RotorPy's H force, RotorS's
//       rotor_drag_coefficient)
//   body drag (body): D = -|v_a| diag(c_x, c_y, c_z) v_a, v_a = R'(v - w)
//   ground effect (Cheeseman-Bennett): T_IGE / T_OGE = 1 / (1 - (r / (4 h))^2), h = max(-z, h_min),
//       scaling the rotors' thrust and its roll and pitch moments

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "geoflight/core/param_error.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/wind.hpp"

namespace geoflight::sim {

struct AeroParams {
  /// K_d of the rotor drag: N per (m/s of in-plane airspeed) per (rad/s of rotor speed).
  double rotor_drag_Ns_per_m_rad = 0.0;
  /// c_x, c_y, c_z of the quadratic body drag along the body axes, N s^2/m^2.
  Eigen::Vector3d body_drag_Ns2pm2 = Eigen::Vector3d::Zero();
  /// Rotor radius r of the ground effect, m; 0: no ground effect.
  double ground_effect_rotor_radius_m = 0.0;
  /// The height below which the ground effect is held (h_min, in rotor radii; > 1/4, where
  /// the formula is infinite). 0.5 r caps the ratio at 4/3.
  double ground_effect_min_height_radii = 0.5;

  bool enabled() const noexcept {
    return rotor_drag_Ns_per_m_rad > 0.0 || !body_drag_Ns2pm2.isZero() || ground_effect_rotor_radius_m > 0.0;
  }
  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"aerodynamics", field, message}; };
    if (!(rotor_drag_Ns_per_m_rad >= 0.0 && rotor_drag_Ns_per_m_rad <= 1.0))
      return fail("rotor_drag_Ns_per_m_rad", "must be in [0, 1]");
    if (!body_drag_Ns2pm2.allFinite() || !(body_drag_Ns2pm2.minCoeff() >= 0.0) || !(body_drag_Ns2pm2.maxCoeff() <= 100.0))
      return fail("body_drag_Ns2pm2", "must be in [0, 100] per axis");
    if (!(ground_effect_rotor_radius_m >= 0.0 && ground_effect_rotor_radius_m <= 10.0))
      return fail("ground_effect_rotor_radius_m", "must be in [0, 10] m");
    if (!(ground_effect_min_height_radii > 0.25 && ground_effect_min_height_radii <= 100.0))
      return fail("ground_effect_min_height_radii", "must be in (0.25, 100] (the ratio is infinite at 1/4)");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// T_IGE / T_OGE of Cheeseman and Bennett (1955) at rotor height h_m above the ground, with
/// h held at h_min_m below it.
template <class S>
S ground_effect_ratio(S h_m, S radius_m, S h_min_m) noexcept {
  const S h4 = S(4) * std::max(h_m, h_min_m);  // 1 / (1 - (r / 4h)^2) = (4h)^2 / ((4h)^2 - r^2): one division
  return h4 * h4 / (h4 * h4 - radius_m * radius_m);
}

/// What the aerodynamics adds at one state: the wind there, the force (world) and torque
/// (body) of the drags, and the thrust ratio of the ground effect (1 without).
template <class S>
struct AeroTermsT {
  Eigen::Matrix<S, 3, 1> wind_mps = Eigen::Matrix<S, 3, 1>::Zero();
  Eigen::Matrix<S, 3, 1> drag_force_N = Eigen::Matrix<S, 3, 1>::Zero();    ///< world
  Eigen::Matrix<S, 3, 1> drag_torque_Nm = Eigen::Matrix<S, 3, 1>::Zero();  ///< body
  S thrust_ratio = S(1);
};

/// The models of AeroParams and the wind field, in the plant's scalar S.
template <class S>
class AerodynamicsT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Vector4 = Eigen::Matrix<S, 4, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;

  AerodynamicsT() noexcept = default;
  /// `aero` and `wind` must pass their check(); dt_s is the plant's step.
  AerodynamicsT(const model::QuadrotorParams& plant, const AeroParams& aero, const WindParams& wind, double dt_s) noexcept
      : wind_(wind, dt_s),
        c_body_(aero.body_drag_Ns2pm2.cast<S>()),
        drag_(aero.rotor_drag_Ns_per_m_rad > 0.0 || !aero.body_drag_Ns2pm2.isZero()),
        ground_effect_(aero.ground_effect_rotor_radius_m > 0.0),
        radius_(static_cast<S>(aero.ground_effect_rotor_radius_m)),
        h_min_(static_cast<S>(aero.ground_effect_min_height_radii * aero.ground_effect_rotor_radius_m)) {
    const double k_d = aero.rotor_drag_Ns_per_m_rad;
    for (int i = 0; i < model::kRotors; ++i) {
      const model::Rotor& r = plant.rotors[static_cast<std::size_t>(i)];
      const Eigen::Vector3d l = r.position_m();
      kd_moments_.col(i) = (k_d * Eigen::Vector4d(1.0, l.x(), l.y(), r.arm_length_m * r.arm_length_m)).cast<S>();
    }
  }

  /// Once per plant step, before its stages: the wind of the step that starts at time t at p.
  void advance(S t, const Vector3& p) noexcept { wind_.advance(t, p); }
  const WindFieldT<S>& wind() const noexcept { return wind_; }

  /// The terms at one stage's state, in the wind of the current step.
  [[gnu::always_inline]] AeroTermsT<S> terms(const Vector3& p, const Vector3& v, const Matrix3& R, const Vector3& omega,
                      const model::RotorVectorT<S>& rotor_speed_radps) const noexcept {
    AeroTermsT<S> a;
    a.wind_mps = wind_.current();
    if (drag_) {
      // Both drags in one pass, branch-free (a drag that is off has zero coefficients). In the
      // body frame, with K_d W = sum_i K_d |Omega_i|, K_d m = sum_i K_d |Omega_i| r_i and
      // K_d I = sum_i K_d |Omega_i| |r_i|^2 (one 4x4 product, kd_moments_):
      //   sum_i H_i - |v_a| C v_a = -diag(K_d W + |v_a| c_x, K_d W + |v_a| c_y, |v_a| c_z) v_a
      //                             - K_d omega_z (-m_y, m_x, 0),
      // because P (omega x r_i) = omega_z (-r_iy, r_ix, 0) for r_i in the body x-y plane, and
      //   sum_i r_i x H_i = -K_d (m x P v_a + (0, 0, omega_z I)) = -K_d (0, 0, m_x v_ay - m_y v_ax + omega_z I):
      // forces in the plane of the centre of mass have a yaw moment only.
      const Vector3 va_world = v - a.wind_mps;
      const S speed = va_world.norm();  // from the world vector: the root need not wait for R'
      const Vector3 va = R.transpose() * va_world;
      const Vector4 g = kd_moments_ * rotor_speed_radps.cwiseAbs();  // K_d (W, m_x, m_y, I)
      const S wz = omega.z();
      const Vector3 d = speed * c_body_ + Vector3(g(0), g(0), S(0));
      const Vector3 f = Vector3(wz * g(2), -wz * g(1), S(0)) - d.cwiseProduct(va);
      a.drag_force_N = R * f;
      a.drag_torque_Nm = Vector3(S(0), S(0), g(2) * va.x() - g(1) * va.y() - wz * g(3));
    }
    if (ground_effect_) a.thrust_ratio = ground_effect_ratio<S>(-p.z(), radius_, h_min_);
    return a;
  }

 private:
  WindFieldT<S> wind_;
  Vector3 c_body_ = Vector3::Zero();
  bool drag_ = false, ground_effect_ = false;
  S radius_ = S(0), h_min_ = S(0);
  /// Column i: K_d (1, r_ix, r_iy, |r_i|^2), r_i rotor i's position in the body x-y plane.
  Eigen::Matrix<S, 4, model::kRotors> kd_moments_ = Eigen::Matrix<S, 4, model::kRotors>::Zero();
};

using Aerodynamics = AerodynamicsT<double>;
using AerodynamicsF = AerodynamicsT<float>;
using AeroTerms = AeroTermsT<double>;

}  // namespace geoflight::sim
