#pragma once
// The SO(3) geometric controller of the paper, eqs. (8)-(13) (Lee, Leok, McClamroch 2010),
// in NED: the outer loop turns position/velocity errors into the thrust vector F_d (and so
// u_T and z_b,d), builds R_d from z_b,d and the desired heading, and differentiates R_d
// analytically for the feed-forward omega_d, omega_dot_d; the inner loop gives the torque.
//
// Paper symbols: F_d = -A where A = -K_p e_p - K_v e_v - m g e3 + m a_d (eqs. 11-12);
// u_T = F_d . R e3 (eq. 11); z_b,d = F_d / |F_d| (eq. 12). The paper's eq. (8) writes the
// first column of R_d as S(y_b,d) y_b,d, which is zero; the intended one is y_b,d x z_b,d.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "geoflight/control/controller_status.hpp"
#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/math/finite.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/inertia.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/state/wrench.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::control {

/// Diagonal gains; the vector entries are the x, y, z (or roll, pitch, yaw) axes.
/// Defaults are the paper's Table I.
struct GeometricGains {
  Eigen::Vector3d K_p{6.0, 6.0, 6.0};        ///< N/m
  Eigen::Vector3d K_v{4.7, 4.7, 4.7};        ///< N s/m
  Eigen::Vector3d K_R{2.0, 2.3, 0.15};       ///< N m
  Eigen::Vector3d K_omega{0.4, 0.52, 0.18};  ///< N m s
};

struct ControllerParams {
  GeometricGains gains;
  double outer_rate_hz = 1000.0;  ///< position loop (the paper's ROS: 100 Hz)
  double inner_rate_hz = 1000.0;  ///< attitude loop
  /// The position term is saturated so that a far set-point is approached at a bounded speed
  /// (RotorS's Lee controller flips the vehicle on 10 m steps without it): K_p e_p is replaced
  /// by K_v sat(K_v^-1 K_p e_p), with |sat(r)| <= this speed. Unsaturated, it is eq. (11).
  double max_approach_speed_mps = 4.0;
  /// Braking profile of the approach: the approach speed is also at most sqrt(2 a |e_p|), the
  /// speed from which a constant deceleration a stops at the set-point. 0 = from the vehicle.
  double max_approach_accel_mps2 = 0.0;
  double max_velocity_error_mps = 20.0;
  double max_tilt_rad = 1.0;  ///< largest angle between z_b,d and e3 (57 deg)
  /// Thrust limits of the command, N. Filled from the vehicle by default (0 = from rotors).
  /// thrust_max_N may be +infinity: an ideal-actuator plant (the wrench is applied as
  /// commanded, as in the paper's Simulink model), no thrust guard.
  double thrust_min_N = 0.0;
  double thrust_max_N = 0.0;
  /// Torque limits of the command (body x, y, z), N m. A 0 entry is filled from the rotors
  /// (the largest torque about that axis any rotor setting gives); +infinity means no clamp.
  Eigen::Vector3d torque_max_Nm = Eigen::Vector3d::Zero();

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"controller", field, message}; };
    auto positive = [](const Eigen::Vector3d& k) { return k.allFinite() && (k.array() > 0.0).all(); };
    const char* gain = "must be positive and finite";
    if (!positive(gains.K_p)) return fail("gains.K_p", gain);
    if (!positive(gains.K_v)) return fail("gains.K_v", gain);
    if (!positive(gains.K_R)) return fail("gains.K_R", gain);
    if (!positive(gains.K_omega)) return fail("gains.K_omega", gain);
    if (!(outer_rate_hz > 0.0 && std::isfinite(outer_rate_hz))) return fail("outer_rate_hz", "must be positive");
    if (!(inner_rate_hz > 0.0 && std::isfinite(inner_rate_hz))) return fail("inner_rate_hz", "must be positive");
    if (!(max_approach_speed_mps > 0.0)) return fail("max_approach_speed_mps", "must be positive");
    if (!(max_velocity_error_mps > 0.0)) return fail("max_velocity_error_mps", "must be positive");
    if (!(max_tilt_rad > 0.0 && max_tilt_rad < 0.5 * math::kPi)) return fail("max_tilt_rad", "must be in (0, pi/2)");
    if (!(thrust_min_N >= 0.0 && std::isfinite(thrust_min_N))) return fail("thrust_min_N", "must be finite and >= 0");
    if (!(thrust_max_N >= 0.0)) return fail("thrust_max_N", "must be >= 0 (+inf allowed)");
    if (!(torque_max_Nm.array() >= 0.0).all())  // false for a NaN
      return fail("torque_max_Nm", "entries must be >= 0 (0 = from the rotors, +inf = no clamp)");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// What one cycle computed, for logging and for the estimator, in the controller's scalar S.
template <class S>
struct ControllerOutputT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  state::WrenchT<S> wrench;                 ///< the command: u_T, tau (body)
  Vector3 e_p = Vector3::Zero();            ///< eq. (9), m (before saturation)
  Vector3 e_v = Vector3::Zero();            ///< eq. (9), m/s
  Vector3 e_R = Vector3::Zero();            ///< eq. (10)
  Vector3 e_omega = Vector3::Zero();        ///< eq. (10), rad/s
  Vector3 F_d = Vector3::Zero();            ///< desired thrust vector -A, world, N
  Matrix3 R_d = Matrix3::Identity();
  Vector3 omega_d = Vector3::Zero();        ///< in the R_d frame, rad/s
  Vector3 omega_dot_d = Vector3::Zero();    ///< in the R_d frame, rad/s^2
  std::uint32_t status = kStatusOk;

  /// The same output in scalar T (a float controller's output for a double log, say).
  template <class T>
  ControllerOutputT<T> cast() const noexcept {
    ControllerOutputT<T> o;
    o.wrench = wrench.template cast<T>();
    o.e_p = e_p.template cast<T>();
    o.e_v = e_v.template cast<T>();
    o.e_R = e_R.template cast<T>();
    o.e_omega = e_omega.template cast<T>();
    o.F_d = F_d.template cast<T>();
    o.R_d = R_d.template cast<T>();
    o.omega_d = omega_d.template cast<T>();
    o.omega_dot_d = omega_dot_d.template cast<T>();
    o.status = status;
    return o;
  }
};
using ControllerOutput = ControllerOutputT<double>;
using ControllerOutputF = ControllerOutputT<float>;

/// The controller in the scalar S of its per-cycle arithmetic: double (GeometricController),
/// or float (GeometricControllerF) for flight computers with a single-precision FPU. Its
/// parameters are double either way: they are checked and turned into gains once, in double,
/// and rounded to S at construction.
template <class S>
class GeometricControllerT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  using State = state::RigidBodyStateT<S>;
  using Reference = state::FlatReferenceT<S>;
  using Output = ControllerOutputT<S>;

  /// Empty when the controller can be built: nominal.check(), params.check(), and the limits
  /// filled from the rotors leave a thrust range and torque about every axis.
  static ParamError check(const model::QuadrotorParams& nominal, const ControllerParams& params) noexcept {
    if (const ParamError e = nominal.check()) return e;
    if (const ParamError e = params.check()) return e;
    const ControllerParams p = with_rotor_limits(nominal, params);
    if (!(p.thrust_max_N > p.thrust_min_N)) return {"controller", "thrust_max_N", "must exceed thrust_min_N"};
    if (!(p.torque_max_Nm.array() > 0.0).all())
      return {"controller", "torque_max_Nm", "must be set: the rotors give no torque about one axis"};
    return {};
  }
  /// No-throw construction: empty, with `error` set, when check(nominal, params) fails.
  static std::optional<GeometricControllerT> create(const model::QuadrotorParams& nominal,
                                                    const ControllerParams& params, ParamError& error) noexcept {
    error = check(nominal, params);
    if (error) return std::nullopt;
    return GeometricControllerT(unchecked, nominal, params);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// `nominal` is what the controller believes about the vehicle (mass, inertia, gravity).
  /// Throws std::invalid_argument when check(nominal, params) fails.
  GeometricControllerT(const model::QuadrotorParams& nominal, const ControllerParams& params)
      : GeometricControllerT(throw_if_error(check(nominal, params)), nominal, params) {}
#endif
  /// The arguments must pass check(nominal, params).
  /// Everything is worked out in double and then rounded to S.
  GeometricControllerT(Unchecked, const model::QuadrotorParams& nominal, const ControllerParams& params) noexcept
      : params_(with_rotor_limits(nominal, params)) {
    const double m = nominal.mass_kg, g = nominal.gravity_mps2;
    m_ = static_cast<S>(m);
    inv_m_ = static_cast<S>(1.0 / m);
    g_ = static_cast<S>(g);
    J_ = model::InertiaT<S>(nominal.inertia_kgm2);
    last_.wrench.u_T_N = static_cast<S>(std::clamp(m * g, params_.thrust_min_N, params_.thrust_max_N));
    achieved_u_T_ = last_.wrench.u_T_N;
    const double tan_max_tilt = std::tan(params_.max_tilt_rad);
    tan_max_tilt_ = static_cast<S>(tan_max_tilt);
    sin_max_tilt_ = static_cast<S>(std::sin(params_.max_tilt_rad));
    const GeometricGains& k = params_.gains;
    K_p_ = k.K_p.cast<S>(), K_v_ = k.K_v.cast<S>(), K_R_ = k.K_R.cast<S>(), K_omega_ = k.K_omega.cast<S>();
    kp_over_kv_ = k.K_p.cwiseQuotient(k.K_v).cast<S>();
    tau_max_ = params_.torque_max_Nm.cast<S>();
    thrust_min_N_ = static_cast<S>(params_.thrust_min_N);
    thrust_max_N_ = static_cast<S>(params_.thrust_max_N);
    max_approach_speed_mps_ = static_cast<S>(params_.max_approach_speed_mps);
    max_velocity_error_mps_ = static_cast<S>(params_.max_velocity_error_mps);
    if (params_.max_approach_accel_mps2 == 0.0) {
      const double T = params_.thrust_max_N, W = m * g;
      const double a_up = (T - W) / m;
      const double a_h = std::min(g * tan_max_tilt, std::sqrt(std::max(T * T - W * W, 0.0)) / m);
      params_.max_approach_accel_mps2 = std::min({a_up, a_h, 0.95 * g}) / 3.0;
    }
    const double a = params_.max_approach_accel_mps2;
    approach_accel_ = static_cast<S>(a);
    four_ab2_ = static_cast<S>(4.0 * a * a);
  }

  /// Disturbance compensation (beyond the paper). With m v' = m g e3 - F + f_e, the thrust
  /// vector F_d gains +f_e_hat (world) so that f_e cancels; tau loses tau_e_hat (body).
  void set_compensation(const Vector3& f_e_hat_N, const Vector3& tau_e_hat_Nm) noexcept {
    if (f_e_hat_N.allFinite() && tau_e_hat_Nm.allFinite()) {
      f_e_hat_ = f_e_hat_N;
      tau_e_hat_ = tau_e_hat_Nm;
    }
  }
  /// Mass adaptation: the mass used by eqs. (11)-(12) from now on.
  void set_mass(S mass_kg) noexcept {
    if (std::isfinite(mass_kg) && mass_kg > S(0)) {
      m_ = mass_kg;
      inv_m_ = S(1) / mass_kg;
    }
  }
  S mass_kg() const noexcept { return m_; }

  /// The thrust the actuators actually produce for the last command (for instance the
  /// allocator's AllocationResult::achieved.u_T_N), N: the outer loop's model of the
  /// acceleration (e_p'' in F_d') uses it instead of the commanded u_T. Each inner-loop cycle
  /// resets it to the command, so a loop that never calls this gets the command; non-finite
  /// values are ignored.
  void set_achieved_thrust(S u_T_N) noexcept {
    if (std::isfinite(u_T_N)) achieved_u_T_ = u_T_N;
  }
  S achieved_thrust_N() const noexcept { return achieved_u_T_; }

  /// Outer loop (eqs. 9, 11, 12, 8): thrust vector, R_d and its feed-forward rates.
  void update_outer(const State& x, const Reference& ref) noexcept {
    outer(x, ref, state_finite(x));
  }

  /// Inner loop (eqs. 10, 11, 13): u_T along the current attitude, and the torque.
  const Output& update_inner(const State& x) noexcept { return inner(x, state_finite(x)); }

  /// Attitude mode: the inner loop alone, tracking a given R_d(t) with its rates (in the R_d
  /// frame) and a thrust magnitude u_T along the current z_b.
  const Output& update_attitude(const State& x, const Matrix3& R_d, const Vector3& omega_d,
                                const Vector3& omega_dot_d, S u_T_N) noexcept {
    outer_status_ = kStatusOk;
    if (R_d.allFinite() && omega_d.allFinite() && omega_dot_d.allFinite() && std::isfinite(u_T_N)) {
      set_attitude_target(math::project_to_so3<S>(R_d), omega_d, omega_dot_d);
      last_.F_d = u_T_N * last_.R_d.col(2);
    } else {
      outer_status_ |= kStatusNonfiniteReference;
    }
    return update_inner(x);
  }

  /// Both loops in one call, for a controller run at a single rate.
  const Output& update(const State& x, const Reference& ref) noexcept {
    const bool valid = state_finite(x);
    outer(x, ref, valid);
    return inner(x, valid);
  }

  const Output& output() const noexcept { return last_; }
  const ControllerParams& params() const noexcept { return params_; }

 private:
  /// `params` with its 0 thrust and torque limits filled from the rotors.
  static ControllerParams with_rotor_limits(const model::QuadrotorParams& nominal, ControllerParams params) noexcept {
    double t_max = 0.0, t_min = 0.0;
    for (const auto& r : nominal.rotors) {
      t_max += r.c_T * r.speed_max_radps * r.speed_max_radps;
      t_min += r.c_T * r.speed_min_radps * r.speed_min_radps;
    }
    if (params.thrust_max_N == 0.0) params.thrust_max_N = t_max;
    if (params.thrust_min_N == 0.0) params.thrust_min_N = t_min;
    const Eigen::Matrix4d A = model::allocation_matrix(nominal);
    for (int k = 0; k < 3; ++k) {
      if (params.torque_max_Nm(k) == 0.0) {
        for (int i = 0; i < model::kRotors; ++i)
          params.torque_max_Nm(k) +=
              std::abs(A(k, i)) * nominal.rotors[i].speed_max_radps * nominal.rotors[i].speed_max_radps;
      }
    }
    return params;
  }

  void outer(const State& x, const Reference& ref_in, bool state_valid) noexcept {
    outer_status_ = kStatusOk;
    if (!state_valid) {
      outer_status_ |= kStatusNonfiniteState;
      return;  // keep the last F_d and R_d
    }
    const Reference& ref = checked_reference(x, ref_in);
    // The heading's cosine and sine first: the call to sincos clobbers every vector register,
    // and here nothing is live yet; after the thrust vector it spilled and reloaded F_d and
    // its derivatives (7 ns of a flight ring step, same results). Skipped when the heading
    // reference holds, as it mostly does.
    if (ref.yaw != psi_) {
      psi_ = ref.yaw;
      heading_.cos_psi = std::cos(psi_);
      heading_.sin_psi = std::sin(psi_);
    }

    Vector3 e_p = x.p - ref.p;
    Vector3 e_v = x.v - ref.v;
    last_.e_p = e_p;
    last_.e_v = e_v;
    // r = K_v^-1 K_p e_p: the speed at which the position term alone would fly home. Its
    // length is at most max_approach_speed_mps and sqrt(2 a |e_p|), the speed from which the
    // deceleration a stops at the set-point: without that braking profile, Table III gains on
    // the ArDrone reached the set-point at 4 m/s, could not turn to brake within the rotors'
    // torque and kept a limit cycle (docs/equations.md, "The controller at its limits").
    Vector3 r = kp_over_kv_.cwiseProduct(e_p);
    Vector3 dr = kp_over_kv_.cwiseProduct(e_v);
    const S r2 = r.squaredNorm(), ep2 = e_p.squaredNorm();
    const S v_max = max_approach_speed_mps_;
    if (r2 > v_max * v_max || r2 * r2 > four_ab2_ * ep2) {
      const S r_norm = std::sqrt(r2);
      const Vector3 n = r / r_norm;
      const S ep_norm = std::sqrt(ep2);
      const S v_brake = std::sqrt(S(2) * approach_accel_ * ep_norm);
      S speed = v_max, dspeed = S(0);
      if (v_brake < v_max) {
        speed = v_brake;
        dspeed = approach_accel_ * e_p.dot(e_v) / (ep_norm * v_brake);
      }
      const S scale = speed / r_norm;
      dr = scale * (dr - n * n.dot(dr)) + dspeed * n;
      r *= scale;
      outer_status_ |= kStatusPositionErrorSaturated;
    }
    if (e_v.squaredNorm() > max_velocity_error_mps_ * max_velocity_error_mps_) {
      e_v *= max_velocity_error_mps_ / e_v.norm();
      outer_status_ |= kStatusVelocityErrorSaturated;
    }
    // F_d = -A (eq. 11-12), with the estimated external force compensated.
    // The forces that do not depend on the errors: m g e3 - m a_d + f_e_hat.
    const Vector3 G = Vector3(f_e_hat_.x(), f_e_hat_.y(), f_e_hat_.z() + m_ * g_) - m_ * ref.a;
    Vector3 F = K_v_.cwiseProduct(r + e_v) + G;
    // Its derivatives for omega_d: the acceleration error comes from the model with the last
    // thrust command; the second derivative keeps the reference snap and the K_p term.
    if (!math::all_finite(F)) {  // overflow from an absurd (if finite) state or reference
      outer_status_ |= kStatusNonfiniteReference;
      return;
    }
    // e_p'' = v' - a_d with m v' = m g e3 - u_T R e3 + f_e_hat, u_T the thrust achieved last
    // cycle (the command when the loop did not report it).
    const Vector3 dde_p = (G - achieved_u_T_ * x.R.col(2)) * inv_m_;
    Vector3 dF = K_v_.cwiseProduct(dr + dde_p) - m_ * ref.j;
    Vector3 ddF = (outer_status_ & kStatusPositionErrorSaturated ? Vector3::Zero() : Vector3(K_p_.cwiseProduct(dde_p))) -
                  m_ * ref.s;

    // Tilt guard: z_b,d within max_tilt of e3 and never pointing the thrust downward. The
    // vertical part is kept (it holds altitude); the horizontal part is shortened.
    const S min_vertical = S(0.05) * m_ * g_;
    if (F.z() < min_vertical) {
      F.z() = min_vertical;
      outer_status_ |= kStatusTiltLimited;
    }
    const S max_horizontal = F.z() * tan_max_tilt_;
    const S horizontal2 = F.template head<2>().squaredNorm();
    if (horizontal2 > max_horizontal * max_horizontal) {
      F.template head<2>() *= max_horizontal / std::sqrt(horizontal2);
      outer_status_ |= kStatusTiltLimited;
    }
    if (outer_status_ & kStatusTiltLimited) {
      dF.setZero();
      ddF.setZero();
    }
    // Thrust guard: |F_d| <= thrust_max_N, shared out in this order:
    //   1. the vertical part up to the weight-holding share min(F_z, G_z) (G_z: gravity, the
    //      reference acceleration and the estimated force, without the error terms): the
    //      vehicle does not fall;
    //   2. the horizontal part (braking, steering), at most T sin(max_tilt) so that the tilt
    //      guard above still holds;
    //   3. what is left to the vertical part beyond the weight share (climbing).
    // Keeping the whole vertical demand first would give up horizontal braking exactly when it
    // is needed (a vehicle that has sunk asks for a large vertical part and would fly on into
    // an obstacle); keeping the horizontal part before the weight share would trade altitude
    // for it without bound. With thrust_max_N = +inf the test is false and nothing is done.
    const S T = thrust_max_N_;
    if (F.squaredNorm() > T * T) {
      const S hold = std::min(std::min(F.z(), std::max(G.z(), min_vertical)), T);
      const S h_room = std::min(std::sqrt(T * T - hold * hold), T * sin_max_tilt_);
      const S h2 = F.template head<2>().squaredNorm();
      S h = std::sqrt(h2);
      if (h > h_room) {
        F.template head<2>() *= h_room / h;
        h = h_room;
      }
      F.z() = std::min(F.z(), std::sqrt(std::max(T * T - h * h, S(0))));
      dF.setZero();
      ddF.setZero();
      outer_status_ |= kStatusThrustClamped;
    }
    last_.F_d = F;

    // R_d (eq. 8) with its feed-forward rates; the previous R_d's heading is the fallback.
    heading_.rate_radps = ref.yaw_rate;
    heading_.acc_radps2 = ref.yaw_acc;
    DesiredAttitudeT<S> att = desired_attitude<S>(F, dF, ddF, heading_, Vector3(last_.R_d.col(0)));
    if (!att.finite) {
      // Only the rates can overflow (from absurd F_d', F_d''): F_d is finite, points up and is
      // at most thrust_max_N long, so R_d without its feed-forward is still a good target.
      outer_status_ |= kStatusNonfiniteReference;
      const HeadingT<S> still{heading_.cos_psi, heading_.sin_psi, S(0), S(0)};
      att = desired_attitude<S>(F, Vector3::Zero(), Vector3::Zero(), still, Vector3(last_.R_d.col(0)));
      if (!att.finite) return;  // keep the last R_d (not reached with the guards above)
    }
    if (att.heading_singular) outer_status_ |= kStatusHeadingSingular;
    set_attitude_target(att.R_d, att.omega_d, att.omega_dot_d);
  }

  /// The inner loop's target: R_d with its rates (R_d frame), and the rates in the world
  /// frame, which is how the inner loop reads them.
  void set_attitude_target(const Matrix3& R_d, const Vector3& omega_d, const Vector3& omega_dot_d) noexcept {
    // Column by column, as desired_attitude() wrote R_d and as the inner loop reads it: a
    // whole-matrix copy moves 16-byte packets that straddle the 24-byte columns, and each such
    // load of a just-stored column waits for the store buffer (store-to-load forwarding fails).
    for (int k = 0; k < 3; ++k) last_.R_d.col(k) = R_d.col(k);
    last_.omega_d = omega_d;
    last_.omega_dot_d = omega_dot_d;
    omega_d_world_ = R_d * omega_d;
    omega_dot_d_world_ = R_d * omega_dot_d;
  }

  const Output& inner(const State& x, bool state_valid) noexcept {
    std::uint32_t status = outer_status_;
    if (!state_valid) {
      last_.status = status | kStatusNonfiniteState;
      return last_;  // hold the last finite command
    }
    const Matrix3& R = x.R;
    const Matrix3& Rd = last_.R_d;
    // e_R = (R_d^T R - R^T R_d)^vee / 2 needs only the off-diagonal products r_i . d_j of the
    // columns of R and R_d, and R^T R_d omega_d = R^T (R_d omega_d) with R_d omega_d (world) from
    // the outer loop: R^T R_d itself is never formed (storing it and reading it back as packets
    // stalled the store buffer).
    const auto r0 = R.col(0), r1 = R.col(1), r2 = R.col(2), d0 = Rd.col(0), d1 = Rd.col(1), d2 = Rd.col(2);
    const Vector3 e_R = S(0.5) * Vector3(r1.dot(d2) - r2.dot(d1), r2.dot(d0) - r0.dot(d2), r0.dot(d1) - r1.dot(d0));
    const Vector3 omega_d_body = R.transpose() * omega_d_world_;
    const Vector3 e_omega = x.omega - omega_d_body;
    // Eq. (13): -K_R e_R - K_omega e_omega + omega x J omega - J (S(omega) R^T R_d omega_d -
    // R^T R_d omega_dot_d).
    const Vector3 ff = x.omega.cross(omega_d_body) - R.transpose() * omega_dot_d_world_;
    Vector3 tau = -K_R_.cwiseProduct(e_R) - K_omega_.cwiseProduct(e_omega) + x.omega.cross(J_.times(x.omega)) -
                  J_.times(ff) - tau_e_hat_;
    S u_T = last_.F_d.dot(R.col(2));
    if (!(u_T >= thrust_min_N_ && u_T <= thrust_max_N_)) {
      u_T = std::clamp(std::isfinite(u_T) ? u_T : thrust_min_N_, thrust_min_N_, thrust_max_N_);
      status |= kStatusThrustClamped;
    }
    if (!math::all_finite(tau)) {
      tau.setZero();
      status |= kStatusNonfiniteState;
    }
    tau = limit_torque(tau);
    last_.e_R = e_R;
    last_.e_omega = e_omega;
    last_.wrench.u_T_N = u_T;
    achieved_u_T_ = u_T;  // until the loop reports what the actuators gave
    last_.wrench.tau_Nm = tau;
    last_.status = status;
    return last_;
  }
  /// Finite, and R a rotation: anything else is a corrupted state, not a flight condition.
  static bool state_finite(const State& x) noexcept {
    if (!math::all_finite(((x.p + x.v) + (x.R.col(0) + x.R.col(1))) + (x.R.col(2) + x.omega))) return false;
    // R is a rotation when c0 and c1 are orthonormal and c2 = c0 x c1 (which also rules out a
    // reflection). Near SO(3), ||R^T R - I||_F^2 is at most ~17 times the sum of the squared
    // residuals (6.2 at worst over 1e6 random perturbations), so below 1e-8 ||R^T R - I||_F <
    // 4e-4; this is cheaper than the six Gram products.
    const auto c0 = x.R.col(0), c1 = x.R.col(1), c2 = x.R.col(2);
    const S d0 = c0.squaredNorm() - S(1), d1 = c1.squaredNorm() - S(1), o01 = c0.dot(c1);
    const S e2 = (d0 * d0 + d1 * d1) + (S(2) * o01 * o01 + (c0.cross(c1) - c2).squaredNorm());
    return e2 < S(1e-8);
  }

  static bool reference_finite(const Reference& r) noexcept {
    return math::all_finite(((r.p + r.v) + (r.a + r.j)) + (r.s + Vector3(r.yaw, r.yaw_rate, r.yaw_acc)));
  }

  /// The reference to use this cycle: the given one when finite, else a position hold at the
  /// last finite reference position and heading (or, before any, at the current ones). A hold,
  /// not the last reference itself: its velocity and acceleration no longer belong to any path.
  const Reference& checked_reference(const State& x, const Reference& ref) noexcept {
    if (reference_finite(ref)) {
      hold_.p = ref.p;
      hold_.yaw = ref.yaw;
      have_hold_ = true;
      return ref;
    }
    outer_status_ |= kStatusNonfiniteReference;
    if (!have_hold_) {
      hold_.p = x.p;
      hold_.yaw = math::yaw_of(x.R);
      have_hold_ = true;
    }
    return hold_;
  }

  /// Roll/pitch torque scaled along its own direction into the box |tau_x| <= tau_max_x,
  /// |tau_y| <= tau_max_y (a per-axis clamp would turn it: a demand that mostly rolls would
  /// come out as a diagonal); yaw clamped on its own. +inf limits leave tau as it is.
  Vector3 limit_torque(const Vector3& tau) const noexcept {
    const S ax = std::abs(tau.x()), ay = std::abs(tau.y());
    S s = S(1);
    if (ax > tau_max_.x()) s = tau_max_.x() / ax;
    if (ay * s > tau_max_.y()) s = tau_max_.y() / ay;
    return Vector3(s * tau.x(), s * tau.y(), std::clamp(tau.z(), -tau_max_.z(), tau_max_.z()));
  }

  ControllerParams params_;  ///< in double, with the limits filled from the rotors
  // The parameters the cycle reads, in S.
  Vector3 K_p_ = Vector3::Ones(), K_v_ = Vector3::Ones(), K_R_ = Vector3::Ones(), K_omega_ = Vector3::Ones();
  S thrust_min_N_ = S(0), thrust_max_N_ = S(0), max_approach_speed_mps_ = S(1), max_velocity_error_mps_ = S(1);
  S m_ = S(1), inv_m_ = S(1), g_ = S(9.81);
  model::InertiaT<S> J_;
  Vector3 f_e_hat_ = Vector3::Zero();
  Vector3 tau_e_hat_ = Vector3::Zero();
  Vector3 tau_max_ = Vector3::Zero();
  S tan_max_tilt_ = S(1), sin_max_tilt_ = S(0.8);
  S approach_accel_ = S(1), four_ab2_ = S(4);
  S achieved_u_T_ = S(0);  ///< the thrust the actuators gave for the last command, N
  Vector3 kp_over_kv_ = Vector3::Ones();  ///< K_v^-1 K_p, for the approach-speed saturation
  Output last_;
  Vector3 omega_d_world_ = Vector3::Zero();      ///< R_d omega_d, set with last_.R_d
  Vector3 omega_dot_d_world_ = Vector3::Zero();  ///< R_d omega_dot_d, likewise
  Reference hold_{};  ///< only p and yaw are ever set: the rest stays zero
  bool have_hold_ = false;
  S psi_ = S(0);  ///< the heading whose cosine and sine heading_ holds
  HeadingT<S> heading_{};
  std::uint32_t outer_status_ = kStatusOk;
};

using GeometricController = GeometricControllerT<double>;
using GeometricControllerF = GeometricControllerT<float>;

}  // namespace geoflight::control
