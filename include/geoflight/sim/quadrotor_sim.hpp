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

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "geoflight/math/so3.hpp"
#include "geoflight/model/inertia.hpp"
#include "geoflight/model/quadrotor.hpp"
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

/// A disturbance that is the same at every stage.
struct ConstantWrench {
  ExternalWrench w;
  ExternalWrench operator()(double /*t*/, const RigidBodyState& /*x*/) const noexcept { return w; }
};

class QuadrotorSim {
 public:
  static ParamError check(const model::QuadrotorParams& plant, const SimParams& params) noexcept {
    if (const ParamError e = plant.check()) return e;
    return params.check();
  }
  /// No-throw construction: empty, with `error` set, when check(plant, params) fails.
  static std::optional<QuadrotorSim> create(const model::QuadrotorParams& plant, const SimParams& params,
                                            ParamError& error) noexcept {
    error = check(plant, params);
    if (error) return std::nullopt;
    return QuadrotorSim(unchecked, plant, params);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(plant, params) fails.
  QuadrotorSim(const model::QuadrotorParams& plant, const SimParams& params)
      : QuadrotorSim(throw_if_error(check(plant, params)), plant, params) {}
#endif
  /// The arguments must pass check(plant, params).
  QuadrotorSim(Unchecked, const model::QuadrotorParams& plant, const SimParams& params) noexcept
      : plant_(plant), params_(params) {
    A_ = model::allocation_matrix(plant_);
    A_eff_ = A_;
    A_inv_ = A_.inverse();
    inv_m_ = 1.0 / plant_.mass_kg;
    J_ = model::Inertia(plant_.inertia_kgm2);
    for (int i = 0; i < model::kRotors; ++i) {
      const auto& r = plant_.rotors[i];
      rate_up_(i) = r.spin_up_time_constant_s > 0.0 ? 1.0 / r.spin_up_time_constant_s : 0.0;
      rate_down_(i) = r.spin_down_time_constant_s > 0.0 ? 1.0 / r.spin_down_time_constant_s : 0.0;
      speed_min_(i) = r.speed_min_radps;
      speed_max_(i) = r.speed_max_radps;
    }
  }

  void reset(const RigidBodyState& x, double t_s = 0.0) noexcept {
    x_ = x;
    t_ = t_s;
    in_contact_ = false;
  }

  /// One RK4 step of dt_s with rotor speed commands (rad/s) and a disturbance callable
  /// `ExternalWrench disturbance(double t, const RigidBodyState& x) noexcept`.
  template <class Disturbance>
  void step(const model::RotorVector& speed_cmd_radps, const Disturbance& disturbance) noexcept {
    model::RotorVector cmd = speed_cmd_radps.cwiseMax(speed_min_).cwiseMin(speed_max_);
    for (int i = 0; i < model::kRotors; ++i)
      if (!std::isfinite(speed_cmd_radps(i))) cmd(i) = x_.rotor_speed_radps(i);
    cmd_ = cmd;
    if (!params_.motor_dynamics) x_.rotor_speed_radps = cmd;
    for (int i = 0; i < model::kRotors; ++i) {  // a zero time constant is an ideal motor
      const double rate = cmd(i) > x_.rotor_speed_radps(i) ? rate_up_(i) : rate_down_(i);
      if (rate == 0.0) x_.rotor_speed_radps(i) = cmd(i);
    }

    wrench_applied_ = false;
    integrate(disturbance);
  }

  /// One RK4 step of dt_s with the wrench applied as commanded (ideal actuators), held over
  /// the step: u_T (N) along -z_b and tau (N m, body). Non-finite components keep their
  /// previous value.
  template <class Disturbance>
  void step_wrench(const state::Wrench& w, const Disturbance& disturbance) noexcept {
    const Eigen::Vector4d u(w.tau_Nm.x(), w.tau_Nm.y(), w.tau_Nm.z(), w.u_T_N);
    for (int i = 0; i < 4; ++i)
      if (std::isfinite(u(i))) wrench_(i) = u(i);
    wrench_applied_ = true;
    x_.rotor_speed_radps = (A_inv_ * wrench_).cwiseMax(0.0).cwiseSqrt();
    cmd_ = x_.rotor_speed_radps;
    integrate(disturbance);
  }

  void step_wrench(const state::Wrench& w, const ExternalWrench& ext = {}) noexcept {
    step_wrench(w, ConstantWrench{ext});
  }

  void step(const model::RotorVector& speed_cmd_radps, const ExternalWrench& w = {}) noexcept {
    step(speed_cmd_radps, ConstantWrench{w});
  }

  const RigidBodyState& state() const noexcept { return x_; }
  double time_s() const noexcept { return t_; }
  bool in_ground_contact() const noexcept { return in_contact_; }
  const model::QuadrotorParams& plant() const noexcept { return plant_; }
  const SimParams& params() const noexcept { return params_; }

  /// Total thrust (N) and body torque (N m) that rotor speeds w produce: eq. (4).
  Eigen::Vector4d rotor_wrench(const model::RotorVector& w) const noexcept {
    return A_eff_ * w.cwiseAbs2();
  }

  /// Fault injection: rotor i gives effectiveness(i) of its nominal thrust and drag (1 healthy,
  /// 0 stopped or lost). Values are clamped to [0, 1]; non-finite ones are ignored.
  void set_rotor_effectiveness(const model::RotorVector& effectiveness) noexcept {
    for (int i = 0; i < model::kRotors; ++i)
      if (std::isfinite(effectiveness(i))) effectiveness_(i) = std::clamp(effectiveness(i), 0.0, 1.0);
    A_eff_ = A_ * effectiveness_.asDiagonal();
  }
  const model::RotorVector& rotor_effectiveness() const noexcept { return effectiveness_; }

 private:
  template <class Disturbance>
  void integrate(const Disturbance& disturbance) noexcept {
    const double h = params_.dt_s;
    const Derivative k1 = derivative(t_, x_, disturbance);
    const Derivative k2 = derivative(t_ + 0.5 * h, advance(x_, k1, 0.5 * h), disturbance);
    const Derivative k3 = derivative(t_ + 0.5 * h, advance(x_, k2, 0.5 * h), disturbance);
    const Derivative k4 = derivative(t_ + h, advance(x_, k3, h), disturbance);
    const double w = h / 6.0;
    x_.p += w * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    x_.v += w * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    x_.R += w * (k1.R + 2.0 * k2.R + 2.0 * k3.R + k4.R);
    x_.omega += w * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega);
    x_.rotor_speed_radps += w * (k1.rotor + 2.0 * k2.rotor + 2.0 * k3.rotor + k4.rotor);
    x_.R = math::project_to_so3(x_.R, 1);  // R starts each step on SO(3): one iteration squares an O(dt^5) defect
    t_ += h;
    apply_ground();
  }

  struct Derivative {
    Eigen::Vector3d p, v;
    Eigen::Matrix3d R;
    Eigen::Vector3d omega;
    model::RotorVector rotor;
  };

  static RigidBodyState advance(const RigidBodyState& x, const Derivative& k, double h) noexcept {
    RigidBodyState y;
    y.p = x.p + h * k.p;
    y.v = x.v + h * k.v;
    y.R = x.R + h * k.R;
    y.omega = x.omega + h * k.omega;
    y.rotor_speed_radps = x.rotor_speed_radps + h * k.rotor;
    return y;
  }

  template <class Disturbance>
  Derivative derivative(double t, const RigidBodyState& x, const Disturbance& disturbance) const noexcept {
    const ExternalWrench ext = disturbance(t, x);
    // [tau; u_T], eq. (4), with each rotor's thrust and drag scaled by its effectiveness.
    const Eigen::Vector4d w = wrench_applied_ ? wrench_ : Eigen::Vector4d(A_eff_ * x.rotor_speed_radps.cwiseAbs2());
    const double u_T = w(3);
    Derivative d;
    d.p = x.v;
    const Eigen::Vector3d f(ext.f_e_N.x(), ext.f_e_N.y(), ext.f_e_N.z() + plant_.mass_kg * plant_.gravity_mps2);
    d.v = (f - u_T * x.R.col(2)) * inv_m_;
    // R S(omega), column by column: S(omega) e_i = omega x e_i.
    const Eigen::Vector3d& om = x.omega;
    d.R.col(0) = om.z() * x.R.col(1) - om.y() * x.R.col(2);
    d.R.col(1) = om.x() * x.R.col(2) - om.z() * x.R.col(0);
    d.R.col(2) = om.y() * x.R.col(0) - om.x() * x.R.col(1);
    d.omega = J_.inverse_times(w.head<3>() + ext.tau_e_Nm - om.cross(J_.times(om)));  // Euler's equation
    const model::RotorVector e = cmd_ - x.rotor_speed_radps;
    d.rotor = (e.array() > 0.0).select(rate_up_, rate_down_).cwiseProduct(e);
    return d;
  }

  void apply_ground() noexcept {
    if (!params_.ground_enabled) return;
    in_contact_ = x_.p.z() >= 0.0;
    if (!in_contact_) return;
    x_.p.z() = 0.0;
    x_.v.z() = std::min(x_.v.z(), 0.0);
    if (x_.v.z() == 0.0) {  // resting (not lifting off): friction holds it in place
      x_.v.x() = 0.0;
      x_.v.y() = 0.0;
    }
  }

  model::QuadrotorParams plant_;
  SimParams params_;
  Eigen::Matrix4d A_;
  Eigen::Matrix4d A_eff_;  ///< A_ with each rotor's column scaled by its effectiveness
  Eigen::Matrix4d A_inv_;
  Eigen::Vector4d wrench_ = Eigen::Vector4d::Zero();  ///< [tau; u_T] of step_wrench
  bool wrench_applied_ = false;  ///< this step applies wrench_ (ideal actuators)
  double inv_m_ = 1.0;
  model::Inertia J_;
  model::RotorVector rate_up_, rate_down_, speed_min_, speed_max_;
  model::RotorVector cmd_ = model::RotorVector::Zero();
  model::RotorVector effectiveness_ = model::RotorVector::Ones();
  RigidBodyState x_;
  double t_ = 0.0;
  bool in_contact_ = false;
};

}  // namespace geoflight::sim
