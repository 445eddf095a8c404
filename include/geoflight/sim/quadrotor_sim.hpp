#pragma once
// The plant: rigid body of eq. (5) in NED with first-order motor lag, integrated by classical
// fixed-step RK4. Every force and torque (rotor thrust and drag from the rotor speeds, which
// are part of the state, and the external wrench) is re-evaluated at each of the four stages.
//
// R is integrated in the 9-dimensional embedding R' = R S(omega) and projected back onto SO(3)
// after every step (Bjorck iteration, math::project_to_so3). The RK4 drift off SO(3) per step
// is O(dt^5), so the projection does not change the order of the method.
//
// Ideal actuators (step_wrench): the wrench (u_T, tau) is applied as commanded, held over the
// step, without rotor limits or motor lag, as the paper's Simulink model did (its plant had no
// saturation block). The rotor speeds of the state are then those the inverse of eq. (4) gives
// for the wrench (zero where it asks a negative w^2), for the log only.
//
// Ground: the plane z = 0 (NED, so z > 0 is below ground). Contact is inelastic with full
// sliding friction: a step that ends below ground puts the vehicle back on z = 0 and removes
// its downward and horizontal velocity, so it rests until its thrust lifts it off. Rotation is
// left free: a ground that also locked the attitude would let a controller that asks for a
// tilt on the ground saturate its rotors there for ever.
//
// Aerodynamics (set_aerodynamics, aerodynamics.hpp; off by default): rotor and body drag from
// the air-relative velocity in a wind field, and ground effect on the thrust, re-evaluated at
// every stage like the other forces. The wind is evaluated once per step, before the stages (a
// new turbulence sample, the gusts at the step's start time, the mean's profile at its start
// position), and held over them: the four stages see one air. Off, the step's arithmetic is exactly what it was without them.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "geoflight/math/so3.hpp"
#include "geoflight/model/inertia.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/aerodynamics.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/wrench.hpp"

namespace geoflight::sim {

using state::ExternalWrench;
using state::RigidBodyState;

struct SimParams {
  double dt_s = 1e-3;           ///< fixed RK4 step
  bool ground_enabled = true;   ///< the plane z = 0
  bool motor_dynamics = true;   ///< first-order lag; off: rotor speed = command
  ParamError check() const noexcept {
    if (!(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 0.1)) return {"simulator", "dt_s", "must be in (0, 0.1] s"};
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// A disturbance that is the same at every stage, in the plant's scalar S.
template <class S>
struct ConstantWrenchT {
  state::ExternalWrenchT<S> w;
  state::ExternalWrenchT<S> operator()(S /*t*/, const state::RigidBodyStateT<S>& /*x*/) const noexcept { return w; }
};
using ConstantWrench = ConstantWrenchT<double>;
using ConstantWrenchF = ConstantWrenchT<float>;

/// The plant in the scalar S of its integration: double (QuadrotorSim) or float
/// (QuadrotorSimF, a plant that runs where only a single-precision FPU is). The vehicle and
/// the simulator parameters stay double: they are checked once and rounded to S here.
///
/// Time is kept in double in both: it is the one quantity that grows with the flight. A float
/// clock t += 1e-3 is 0.097 s ahead after 150 s (at 150 s a float step is 2^-16 s, so every
/// addition rounds h by up to 7.6e-6 s, always the same way). The float plant hands its
/// disturbance the double time rounded once to float (off by at most 2^-24 t, 9e-6 s at 150 s,
/// never accumulating); its step-to-step arithmetic on time is three double additions, no
/// float is widened. The double path is unchanged, so its logs are too.
template <class S>
class QuadrotorSimT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Vector4 = Eigen::Matrix<S, 4, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  using Matrix4 = Eigen::Matrix<S, 4, 4>;
  using RotorVector = model::RotorVectorT<S>;
  using State = state::RigidBodyStateT<S>;
  using Wrench = state::WrenchT<S>;
  using ExternalWrench = state::ExternalWrenchT<S>;

  static ParamError check(const model::QuadrotorParams& plant, const SimParams& params) noexcept {
    if (const ParamError e = plant.check()) return e;
    return params.check();
  }
  /// No-throw construction: empty, with `error` set, when check(plant, params) fails.
  static std::optional<QuadrotorSimT> create(const model::QuadrotorParams& plant, const SimParams& params,
                                             ParamError& error) noexcept {
    error = check(plant, params);
    if (error) return std::nullopt;
    return QuadrotorSimT(unchecked, plant, params);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(plant, params) fails.
  QuadrotorSimT(const model::QuadrotorParams& plant, const SimParams& params)
      : QuadrotorSimT(throw_if_error(check(plant, params)), plant, params) {}
#endif
  /// The arguments must pass check(plant, params).
  /// The matrices and rates are worked out in double and then rounded to S.
  QuadrotorSimT(Unchecked, const model::QuadrotorParams& plant, const SimParams& params) noexcept
      : plant_(plant), params_(params) {
    const Eigen::Matrix4d A = model::allocation_matrix(plant_);
    A_ = A.cast<S>();
    A_eff_ = A_;
    A_inv_ = A.inverse().cast<S>();
    inv_m_ = static_cast<S>(1.0 / plant_.mass_kg);
    mass_kg_ = static_cast<S>(plant_.mass_kg);
    gravity_mps2_ = static_cast<S>(plant_.gravity_mps2);
    h_ = static_cast<S>(params_.dt_s);
    J_ = model::InertiaT<S>(plant_.inertia_kgm2);
    for (int i = 0; i < model::kRotors; ++i) {
      const auto& r = plant_.rotors[i];
      rate_up_(i) = static_cast<S>(r.spin_up_time_constant_s > 0.0 ? 1.0 / r.spin_up_time_constant_s : 0.0);
      rate_down_(i) = static_cast<S>(r.spin_down_time_constant_s > 0.0 ? 1.0 / r.spin_down_time_constant_s : 0.0);
      speed_min_(i) = static_cast<S>(r.speed_min_radps);
      speed_max_(i) = static_cast<S>(r.speed_max_radps);
    }
  }

  /// Turns the aerodynamics on (or, with both disabled, off); an error, leaving them as they
  /// were, when a check fails. The turbulence restarts from its seed.
  ParamError set_aerodynamics(const AeroParams& aero, const WindParams& wind) noexcept {
    if (const ParamError e = aero.check()) return e;
    if (const ParamError e = wind.check()) return e;
    aero_on_ = aero.enabled() || wind.enabled();
    aero_ = aero_on_ ? AerodynamicsT<S>(plant_, aero, wind, params_.dt_s) : AerodynamicsT<S>();
    return {};
  }
  bool aerodynamics_enabled() const noexcept { return aero_on_; }

  /// The aerodynamics at the current state, for the log: the wind of the step that ended here
  /// (world, m/s), the whole
  /// aerodynamic force (world, N: the drags and the ground effect's extra thrust) and torque
  /// (body, N m). Zero when they are off.
  struct AeroReadout {
    Vector3 wind_mps = Vector3::Zero();
    Vector3 force_N = Vector3::Zero();
    Vector3 torque_Nm = Vector3::Zero();
  };
  AeroReadout aerodynamics() const noexcept {
    AeroReadout r;
    if (!aero_on_) return r;
    const AeroTermsT<S> a = aero_.terms(x_.p, x_.v, x_.R, x_.omega, x_.rotor_speed_radps);
    const Vector4 w = applied_wrench(x_);
    const S extra = a.thrust_ratio - S(1);
    r.wind_mps = a.wind_mps;
    r.force_N = a.drag_force_N - extra * w(3) * x_.R.col(2);
    r.torque_Nm = a.drag_torque_Nm + Vector3(extra * w(0), extra * w(1), S(0));
    return r;
  }

  void reset(const State& x, double t_s = 0.0) noexcept {
    x_ = x;
    t_ = t_s;
    in_contact_ = false;
  }

  /// One RK4 step of dt_s with rotor speed commands (rad/s) and a disturbance callable
  /// `ExternalWrenchT<S> disturbance(S t, const RigidBodyStateT<S>& x) noexcept`.
  template <class Disturbance>
  void step(const RotorVector& speed_cmd_radps, const Disturbance& disturbance) noexcept {
    RotorVector cmd = speed_cmd_radps.cwiseMax(speed_min_).cwiseMin(speed_max_);
    for (int i = 0; i < model::kRotors; ++i)
      if (!std::isfinite(speed_cmd_radps(i))) cmd(i) = x_.rotor_speed_radps(i);
    cmd_ = cmd;
    if (!params_.motor_dynamics) x_.rotor_speed_radps = cmd;
    for (int i = 0; i < model::kRotors; ++i) {  // a zero time constant is an ideal motor
      const S rate = cmd(i) > x_.rotor_speed_radps(i) ? rate_up_(i) : rate_down_(i);
      if (rate == S(0)) x_.rotor_speed_radps(i) = cmd(i);
    }

    wrench_applied_ = false;
    integrate(disturbance);
  }

  /// One RK4 step of dt_s with the wrench applied as commanded (ideal actuators), held over
  /// the step: u_T (N) along -z_b and tau (N m, body). Non-finite components keep their
  /// previous value.
  template <class Disturbance>
  void step_wrench(const Wrench& w, const Disturbance& disturbance) noexcept {
    const Vector4 u(w.tau_Nm.x(), w.tau_Nm.y(), w.tau_Nm.z(), w.u_T_N);
    for (int i = 0; i < 4; ++i)
      if (std::isfinite(u(i))) wrench_(i) = u(i);
    wrench_applied_ = true;
    x_.rotor_speed_radps = (A_inv_ * wrench_).cwiseMax(S(0)).cwiseSqrt();
    cmd_ = x_.rotor_speed_radps;
    integrate(disturbance);
  }

  void step_wrench(const Wrench& w, const ExternalWrench& ext = {}) noexcept {
    step_wrench(w, ConstantWrenchT<S>{ext});
  }

  void step(const RotorVector& speed_cmd_radps, const ExternalWrench& w = {}) noexcept {
    step(speed_cmd_radps, ConstantWrenchT<S>{w});
  }

  const State& state() const noexcept { return x_; }
  double time_s() const noexcept { return t_; }
  bool in_ground_contact() const noexcept { return in_contact_; }
  const model::QuadrotorParams& plant() const noexcept { return plant_; }
  const SimParams& params() const noexcept { return params_; }

  /// Total thrust (N) and body torque (N m) that rotor speeds w produce: eq. (4).
  Vector4 rotor_wrench(const RotorVector& w) const noexcept {
    return A_eff_ * w.cwiseAbs2();
  }

  /// Fault injection: rotor i gives effectiveness(i) of its nominal thrust and drag (1 healthy,
  /// 0 stopped or lost). Values are clamped to [0, 1]; non-finite ones are ignored.
  void set_rotor_effectiveness(const RotorVector& effectiveness) noexcept {
    for (int i = 0; i < model::kRotors; ++i)
      if (std::isfinite(effectiveness(i))) effectiveness_(i) = std::clamp(effectiveness(i), S(0), S(1));
    A_eff_ = A_ * effectiveness_.asDiagonal();
  }
  const RotorVector& rotor_effectiveness() const noexcept { return effectiveness_; }

 private:
  template <class Disturbance>
  void integrate(const Disturbance& disturbance) noexcept {
    if (aero_on_) aero_.advance(static_cast<S>(t_), x_.p);
    const S h = h_;
    const double h_t = params_.dt_s;  // time advances in double (see the class comment)
    const Derivative k1 = derivative(static_cast<S>(t_), x_, disturbance);
    const Derivative k2 = derivative(static_cast<S>(t_ + 0.5 * h_t), advance(x_, k1, S(0.5) * h), disturbance);
    const Derivative k3 = derivative(static_cast<S>(t_ + 0.5 * h_t), advance(x_, k2, S(0.5) * h), disturbance);
    const Derivative k4 = derivative(static_cast<S>(t_ + h_t), advance(x_, k3, h), disturbance);
    const S w = h / S(6);
    x_.p += w * (k1.p + S(2) * k2.p + S(2) * k3.p + k4.p);
    x_.v += w * (k1.v + S(2) * k2.v + S(2) * k3.v + k4.v);
    x_.R += w * (k1.R + S(2) * k2.R + S(2) * k3.R + k4.R);
    x_.omega += w * (k1.omega + S(2) * k2.omega + S(2) * k3.omega + k4.omega);
    x_.rotor_speed_radps += w * (k1.rotor + S(2) * k2.rotor + S(2) * k3.rotor + k4.rotor);
    x_.R = math::project_to_so3<S>(x_.R, 1);  // R starts each step on SO(3): one iteration squares an O(dt^5) defect
    t_ += h_t;
    apply_ground();
  }

  struct Derivative {
    Vector3 p, v;
    Matrix3 R;
    Vector3 omega;
    RotorVector rotor;
  };

  static State advance(const State& x, const Derivative& k, S h) noexcept {
    State y;
    y.p = x.p + h * k.p;
    y.v = x.v + h * k.v;
    y.R = x.R + h * k.R;
    y.omega = x.omega + h * k.omega;
    y.rotor_speed_radps = x.rotor_speed_radps + h * k.rotor;
    return y;
  }

  template <class Disturbance>
  Derivative derivative(S t, const State& x, const Disturbance& disturbance) const noexcept {
    const ExternalWrench ext = disturbance(t, x);
    Vector4 w = applied_wrench(x);
    Vector3 f(ext.f_e_N.x(), ext.f_e_N.y(), ext.f_e_N.z() + mass_kg_ * gravity_mps2_);
    Vector3 tau_ext = ext.tau_e_Nm;
    if (aero_on_) {
      const AeroTermsT<S> a = aero_.terms(x.p, x.v, x.R, x.omega, x.rotor_speed_radps);
      if (a.thrust_ratio != S(1)) {  // ground effect: the thrust and its moments, not the drag torque
        w(0) *= a.thrust_ratio;
        w(1) *= a.thrust_ratio;
        w(3) *= a.thrust_ratio;
      }
      f += a.drag_force_N;
      tau_ext += a.drag_torque_Nm;
    }
    const S u_T = w(3);
    Derivative d;
    d.p = x.v;
    d.v = (f - u_T * x.R.col(2)) * inv_m_;
    // R S(omega), column by column: S(omega) e_i = omega x e_i.
    const Vector3& om = x.omega;
    d.R.col(0) = om.z() * x.R.col(1) - om.y() * x.R.col(2);
    d.R.col(1) = om.x() * x.R.col(2) - om.z() * x.R.col(0);
    d.R.col(2) = om.y() * x.R.col(0) - om.x() * x.R.col(1);
    d.omega = J_.inverse_times(w.template head<3>() + tau_ext - om.cross(J_.times(om)));  // Euler's equation
    const RotorVector e = cmd_ - x.rotor_speed_radps;
    d.rotor = (e.array() > S(0)).select(rate_up_, rate_down_).cwiseProduct(e);
    return d;
  }

  /// [tau; u_T] at state x: eq. (4), with each rotor's thrust and drag scaled by its
  /// effectiveness, or the wrench of step_wrench.
  Vector4 applied_wrench(const State& x) const noexcept {
    return wrench_applied_ ? wrench_ : Vector4(A_eff_ * x.rotor_speed_radps.cwiseAbs2());
  }

  void apply_ground() noexcept {
    if (!params_.ground_enabled) return;
    in_contact_ = x_.p.z() >= S(0);
    if (!in_contact_) return;
    x_.p.z() = S(0);
    x_.v.z() = std::min(x_.v.z(), S(0));
    if (x_.v.z() == S(0)) {  // resting (not lifting off): friction holds it in place
      x_.v.x() = S(0);
      x_.v.y() = S(0);
    }
  }

  model::QuadrotorParams plant_;  ///< in double, as given
  SimParams params_;
  Matrix4 A_;
  Matrix4 A_eff_;  ///< A_ with each rotor's column scaled by its effectiveness
  Matrix4 A_inv_;
  Vector4 wrench_ = Vector4::Zero();  ///< [tau; u_T] of step_wrench
  bool wrench_applied_ = false;  ///< this step applies wrench_ (ideal actuators)
  S inv_m_ = S(1);
  // m and g apart (not their product): the double weight is formed at each stage as it always was.
  S mass_kg_ = S(1), gravity_mps2_ = S(9.81);
  S h_ = S(0.001);  ///< dt_s in S, for the state's integration
  model::InertiaT<S> J_;
  RotorVector rate_up_, rate_down_, speed_min_, speed_max_;
  RotorVector cmd_ = RotorVector::Zero();
  RotorVector effectiveness_ = RotorVector::Ones();
  AerodynamicsT<S> aero_;
  bool aero_on_ = false;
  State x_;
  double t_ = 0.0;
  bool in_contact_ = false;
};

using QuadrotorSim = QuadrotorSimT<double>;
using QuadrotorSimF = QuadrotorSimT<float>;

}  // namespace geoflight::sim
