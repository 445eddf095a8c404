#pragma once
// r-order momentum-based estimator of the external wrench w_e = [f_e; tau_e] (paper eqs.
// 23-26), written on the coordinate-free momentum q = [m v; I_b omega] instead of the
// paper's Euler-angle form (its C, Q of eq. 24 are singular at 90 deg pitch).
// Derivation, units and the discretisation are in docs/estimator.md.
//
//   dq/dt = beta + w_e,  beta = [m g e3 - u_T R e3 ; -omega x I_b omega + tau]   (eq. 5)
//   gamma_1 = K_1 (q - q(0) - int (beta + w_hat) dt)                              (eq. 24)
//   gamma_i = K_i int (-w_hat + gamma_{i-1}) dt,  i = 2..r,  w_hat = gamma_r      (eq. 23)
//
// so w_hat = G(s) w_e with G(s) = c_0 / (s^r + ... + c_0), c_j = prod_{i>j} K_i (25-26).
// Each step advances the chain by the exact discretisation of that linear system for a
// wrench held constant over the step (zero-order hold), driven by the step's momentum
// balance; the discrete response therefore samples the continuous G(s).
//
// Scalar: WrenchEstimatorT<S> runs its per-step arithmetic in S (double or float); the
// parameters stay double and are converted once, at construction, after the set-up
// (Butterworth gains, the discretisation for nominal_dt_s) has been computed in double.
// WrenchEstimator / WrenchEstimatorInput are the double instantiation, ...F the float one.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "geoflight/estimation/butterworth.hpp"

namespace geoflight::estimation {

template <class S>
using Vector6 = Eigen::Matrix<S, 6, 1>;
using Vector6d = Vector6<double>;
using Vector6f = Vector6<float>;

/// Configuration, checked once when the estimator is built.
struct WrenchEstimatorParams {
  double mass_kg = 0.0;                                    ///< nominal m (kg)
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  ///< I_b, body frame (kg m^2)
  double gravity_mps2 = 9.81;                              ///< g (m/s^2), along +z (NED)
  int order = 1;                                           ///< r, 1..kMaxEstimatorOrder
  /// > 0: Butterworth gains of this cut-off (rad/s, eqs. 25-26). 0: use `gains` instead.
  double cutoff_radps = 0.0;
  /// Explicit K_1..K_r (1/s) at index 0..r-1, used only when cutoff_radps == 0; they must
  /// make the polynomial of eq. (26) Hurwitz.
  EstimatorGains gains{};
  /// Optional sample time (s) to discretise for at construction; 0 = on the first step.
  double nominal_dt_s = 0.0;

  /// Empty when valid, otherwise the first offending field (where "WrenchEstimatorParams").
  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"WrenchEstimatorParams", field, message}; };
    if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) return fail("mass_kg", "must be finite and > 0");
    if (!inertia_kgm2.allFinite()) return fail("inertia_kgm2", "must be finite");
    if ((inertia_kgm2 - inertia_kgm2.transpose()).norm() > 1e-9 * inertia_kgm2.norm()) {
      return fail("inertia_kgm2", "must be symmetric");
    }
    if (Eigen::LLT<Eigen::Matrix3d>(inertia_kgm2).info() != Eigen::Success) {
      return fail("inertia_kgm2", "must be positive definite");
    }
    if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) return fail("gravity_mps2", "must be finite and > 0");
    static_assert(kMaxEstimatorOrder == 8, "the order message spells out kMaxEstimatorOrder");
    if (order < 1 || order > kMaxEstimatorOrder) return fail("order", "must be in [1, 8]");
    if (!(std::isfinite(nominal_dt_s) && nominal_dt_s >= 0.0)) return fail("nominal_dt_s", "must be finite and >= 0");
    if (!std::isfinite(cutoff_radps) || cutoff_radps < 0.0) return fail("cutoff_radps", "must be finite and >= 0");
    bool any_gain = false;
    for (int i = 0; i < kMaxEstimatorOrder; ++i) any_gain = any_gain || gains[i] != 0.0;
    if (cutoff_radps > 0.0) {
      if (any_gain) return fail("gains", "must be zero when cutoff_radps is given (give either, not both)");
      return {};
    }
    for (int i = 0; i < order; ++i) {
      if (!(std::isfinite(gains[i]) && gains[i] > 0.0)) {
        return fail("gains", "K_1..K_r must be finite and > 0 (or set cutoff_radps)");
      }
    }
    for (int i = order; i < kMaxEstimatorOrder; ++i) {
      if (gains[i] != 0.0) return fail("gains", "beyond K_r must be zero");
    }
    if (!is_hurwitz(order, detail::coefficients_from_gains(order, gains))) {
      return fail("gains", "give an unstable estimator (eq. 26 denominator not Hurwitz)");
    }
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// One sample: the measured state at the end of the step and the command applied over it.
template <class S>
struct WrenchEstimatorInputT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  Vector3 velocity_world_mps = Vector3::Zero();  ///< v, world NED
  Vector3 omega_body_radps = Vector3::Zero();    ///< omega, body FRD
  Matrix3 R_body_to_world = Matrix3::Identity();  ///< R
  /// u_T (N) and tau (N m, body): the command held over the step that ends at this
  /// sample (zero-order hold), i.e. the one computed in the previous control cycle.
  S thrust_N = S(0);
  Vector3 torque_body_Nm = Vector3::Zero();
};
using WrenchEstimatorInput = WrenchEstimatorInputT<double>;
using WrenchEstimatorInputF = WrenchEstimatorInputT<float>;

enum class EstimatorStatus : std::uint8_t {
  kNotStarted,     ///< no sample yet: the next valid one anchors q(0)
  kOk,             ///< last sample accepted
  kInputRejected,  ///< last sample had a non-finite value or dt <= 0: estimate held
  kResultRejected  ///< last update would have been non-finite (overflow): estimate held
};

namespace detail {
/// exp(M) by scaling and squaring of a degree-16 Taylor series. Fixed size, no heap; the
/// scaled norm is <= 1/4, where the truncation error is below 1e-26 (far below float's
/// rounding too, for T = float).
template <int N, class T>
Eigen::Matrix<T, N, N> expm(const Eigen::Matrix<T, N, N>& M) noexcept {
  using Mat = Eigen::Matrix<T, N, N>;
  const T norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > T(0.25)) squarings = static_cast<int>(std::ceil(std::log2(norm / T(0.25))));
  const Mat A = M / std::ldexp(T(1), squarings);
  Mat E = Mat::Identity();
  for (int k = 16; k >= 1; --k) E = Mat::Identity() + (A * E) / static_cast<T>(k);
  for (int i = 0; i < squarings; ++i) E = (E * E).eval();
  return E;
}
}  // namespace detail

template <class S>
class WrenchEstimatorT {
 public:
  using Scalar = S;
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;
  using Vector6 = estimation::Vector6<S>;
  using Input = WrenchEstimatorInputT<S>;

  /// Empty when `params` pass their check() and, with a cut-off, give Butterworth gains.
  /// The same for every S: the parameters and the set-up are double.
  static ParamError check(const WrenchEstimatorParams& params) noexcept {
    if (const ParamError e = params.check()) return e;
    ParamError error;
    if (params.cutoff_radps > 0.0) butterworth_gains(params.order, params.cutoff_radps, error);
    return error;
  }
  /// No-throw construction: empty, with `error` set, when check(params) fails.
  static std::optional<WrenchEstimatorT> create(const WrenchEstimatorParams& params, ParamError& error) noexcept {
    error = check(params);
    if (error) return std::nullopt;
    return WrenchEstimatorT(unchecked, params);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(params) fails.
  explicit WrenchEstimatorT(const WrenchEstimatorParams& params)
      : WrenchEstimatorT(throw_if_error(check(params)), params) {}
#endif
  /// `params` must pass check(params). The gains and (with nominal_dt_s) the discretised
  /// chain are computed in double, then converted to S.
  WrenchEstimatorT(Unchecked, const WrenchEstimatorParams& params) noexcept
      : p_(params),
        mass_(static_cast<S>(params.mass_kg)),
        mg_(static_cast<S>(params.mass_kg * params.gravity_mps2)),
        inertia_(params.inertia_kgm2.cast<S>()) {
    r_ = params.order;
    K_ = params.cutoff_radps > 0.0
             ? detail::gains_from_coefficients(r_, detail::butterworth_coefficients(r_, params.cutoff_radps))
             : params.gains;
    if (params.nominal_dt_s > 0.0) discretise<double>(params.nominal_dt_s);
    clear_chain();
  }

  /// Start from a measured state: q(0) = [m v; I_b omega], estimate zero. The attitude of
  /// this instant is taken from the next sample.
  void reset(const Vector3& v_world_mps, const Vector3& omega_body_radps) noexcept {
    reset(v_world_mps, omega_body_radps, Matrix3::Constant(std::numeric_limits<S>::quiet_NaN()));
  }
  /// As above, with the attitude R at that instant too.
  void reset(const Vector3& v_world_mps, const Vector3& omega_body_radps, const Matrix3& R_body_to_world) noexcept {
    clear_chain();
    if (!(v_world_mps.allFinite() && omega_body_radps.allFinite())) {
      anchored_ = false;  // nothing usable: anchor on the next valid sample instead
      return;
    }
    q_prev_ = momentum(v_world_mps, omega_body_radps);
    gyro_prev_ = gyroscopic(omega_body_radps);
    have_Re3_prev_ = R_body_to_world.allFinite();
    if (have_Re3_prev_) Re3_prev_ = R_body_to_world.col(2);
    anchored_ = true;
    status_ = EstimatorStatus::kOk;
  }

  /// One estimator step of length dt_s (s). Returns the new estimate; on a rejected sample
  /// the previous estimate is kept, status() says why, and the next valid sample re-anchors.
  /// A dt_s other than the last one (or nominal_dt_s) re-discretises, in S.
  void update(const Input& in, S dt_s) noexcept {
    if (!(std::isfinite(dt_s) && dt_s > S(0) && in.velocity_world_mps.allFinite() &&
          in.omega_body_radps.allFinite() && in.R_body_to_world.allFinite() &&
          std::isfinite(in.thrust_N) && in.torque_body_Nm.allFinite())) {
      reject(EstimatorStatus::kInputRejected);
      return;
    }
    const Vector6 q = momentum(in.velocity_world_mps, in.omega_body_radps);
    const Vector3 Re3 = in.R_body_to_world.col(2);
    const Vector3 gyro = gyroscopic(in.omega_body_radps);
    if (!anchored_) {  // first sample (or first after a rejection): it defines q(0)
      anchor(q, Re3, gyro);
      return;
    }
    if (!have_Re3_prev_) Re3_prev_ = Re3;
    if (dt_s != dt_cached_) discretise<S>(dt_s);

    // Mean external wrench over the step: (q_k - q_{k-1} - int beta dt) / dt. Gravity and
    // the held u_T, tau integrate exactly; R e3 and -omega x I_b omega by the trapezoid rule.
    Vector6 w_bar;
    w_bar.template head<3>() = (q.template head<3>() - q_prev_.template head<3>()) * inv_dt_ -
                               (mg_ * Vector3::UnitZ() - (S(0.5) * in.thrust_N) * (Re3 + Re3_prev_));
    w_bar.template tail<3>() = (q.template tail<3>() - q_prev_.template tail<3>()) * inv_dt_ -
                               (S(0.5) * (gyro + gyro_prev_) + in.torque_body_Nm);

    if (!advance_chain(w_bar)) {  // finite but absurd inputs overflowed
      reject(EstimatorStatus::kResultRejected);
      return;
    }
    w_hat_ = gamma_[r_ - 1];
    q_prev_ = q;
    Re3_prev_ = Re3;
    have_Re3_prev_ = true;
    gyro_prev_ = gyro;
    status_ = EstimatorStatus::kOk;
  }

  /// Convenience: update and return the estimate.
  const Vector6& step(const Input& in, S dt_s) noexcept {
    update(in, dt_s);
    return wrench();
  }

  /// w_hat = gamma_r = [f_e_hat (world, N); tau_e_hat (body, N m)].
  const Vector6& wrench() const noexcept { return w_hat_; }
  Vector3 force_world_N() const noexcept { return w_hat_.template head<3>(); }
  Vector3 torque_body_Nm() const noexcept { return w_hat_.template tail<3>(); }
  /// gamma_i, i = 1..r (internal states of eq. 23, unit of a wrench).
  const Vector6& gamma(int i) const noexcept { return gamma_[i - 1]; }

  EstimatorStatus status() const noexcept { return status_; }
  /// Samples rejected since construction (input or result), for health monitoring.
  std::uint64_t rejected_samples() const noexcept { return rejected_; }
  int order() const noexcept { return r_; }
  /// K_1..K_r as computed at construction (double, the configuration).
  const EstimatorGains& gains() const noexcept { return K_; }
  const WrenchEstimatorParams& params() const noexcept { return p_; }

 private:
  static constexpr int kN = kMaxEstimatorOrder;
  using ChainMatrix = Eigen::Matrix<S, kN, kN>;
  using ChainVector = Eigen::Matrix<S, kN, 1>;

  /// gamma <- Ad gamma + Bd w_bar (exact ZOH discretisation of eqs. 23-24). Dispatching on
  /// r to a fixed-size product lets the compiler unroll it; false (and no change) if the
  /// result would not be finite.
  template <int R>
  bool advance_fixed(const Vector6& w_bar) noexcept {
    std::array<Vector6, R> next;
    S checksum = S(0);
    for (int i = 0; i < R; ++i) {
      next[i] = Bd_(i) * w_bar;
      for (int j = 0; j < R; ++j) next[i] += Ad_(i, j) * gamma_[j];
      checksum += next[i].sum();
    }
    if (!std::isfinite(checksum)) return false;
    for (int i = 0; i < R; ++i) gamma_[i] = next[i];
    return true;
  }
  bool advance_chain(const Vector6& w_bar) noexcept {
    static_assert(kN == 8, "advance_chain dispatches orders 1..8");
    switch (r_) {
      case 1: return advance_fixed<1>(w_bar);
      case 2: return advance_fixed<2>(w_bar);
      case 3: return advance_fixed<3>(w_bar);
      case 4: return advance_fixed<4>(w_bar);
      case 5: return advance_fixed<5>(w_bar);
      case 6: return advance_fixed<6>(w_bar);
      case 7: return advance_fixed<7>(w_bar);
      default: return advance_fixed<8>(w_bar);
    }
  }

  Vector6 momentum(const Vector3& v, const Vector3& omega) const noexcept {
    Vector6 q;
    q.template head<3>() = mass_ * v;
    q.template tail<3>() = inertia_ * omega;
    return q;
  }
  Vector3 gyroscopic(const Vector3& omega) const noexcept { return -omega.cross(inertia_ * omega); }
  void anchor(const Vector6& q, const Vector3& Re3, const Vector3& gyro) noexcept {
    q_prev_ = q;
    Re3_prev_ = Re3;
    gyro_prev_ = gyro;
    have_Re3_prev_ = true;
    anchored_ = true;
    status_ = EstimatorStatus::kOk;
  }
  void reject(EstimatorStatus why) noexcept {
    status_ = why;
    ++rejected_;
    anchored_ = false;  // the momentum balance across the gap is unknown: restart it
  }
  void clear_chain() noexcept {
    for (auto& g : gamma_) g.setZero();
    w_hat_.setZero();
    anchored_ = false;
    status_ = EstimatorStatus::kNotStarted;
  }
  /// Ad = exp(A dt), Bd = int_0^dt exp(A s) ds B, from one exponential of the augmented
  /// matrix [[A, B], [0, 0]] dt, computed in T (double at construction, S on a dt change)
  /// and stored in S. Only when dt changes; a fixed-rate loop pays it once. The continuous
  /// chain x' = A x + B w_e, x = [gamma_1 .. gamma_r] (one column per channel), is
  ///   gamma_1' = K_1 (w_e - gamma_r),  gamma_i' = K_i (gamma_{i-1} - gamma_r);
  /// its entries are +-K_i, so building it in T from K_i rounded to T is exact.
  template <class T>
  void discretise(T dt) noexcept {
    Eigen::Matrix<T, kN, kN> A = Eigen::Matrix<T, kN, kN>::Zero();
    Eigen::Matrix<T, kN, 1> B = Eigen::Matrix<T, kN, 1>::Zero();
    A(0, r_ - 1) -= static_cast<T>(K_[0]);
    B(0) = static_cast<T>(K_[0]);
    for (int i = 1; i < r_; ++i) {
      A(i, i - 1) += static_cast<T>(K_[i]);
      A(i, r_ - 1) -= static_cast<T>(K_[i]);
    }
    using Augmented = Eigen::Matrix<T, kN + 1, kN + 1>;
    Augmented M = Augmented::Zero();
    M.topLeftCorner(r_, r_) = A.topLeftCorner(r_, r_) * dt;
    M.block(0, r_, r_, 1) = B.head(r_) * dt;
    const Augmented E = detail::expm(M);
    Ad_.setZero();
    Bd_.setZero();
    Ad_.topLeftCorner(r_, r_) = E.topLeftCorner(r_, r_).template cast<S>();
    Bd_.head(r_) = E.block(0, r_, r_, 1).template cast<S>();
    dt_cached_ = static_cast<S>(dt);
    inv_dt_ = static_cast<S>(T(1) / dt);
  }

  WrenchEstimatorParams p_;
  S mass_;     ///< m
  S mg_;       ///< m g, rounded once from the double product
  Matrix3 inertia_;  ///< I_b
  int r_ = 1;
  EstimatorGains K_{};
  ChainMatrix Ad_;
  ChainVector Bd_;
  S dt_cached_ = S(-1), inv_dt_ = S(0);
  std::array<Vector6, kN> gamma_;
  Vector6 w_hat_;
  Vector6 q_prev_ = Vector6::Zero();
  Vector3 Re3_prev_ = Vector3::UnitZ();
  Vector3 gyro_prev_ = Vector3::Zero();
  bool have_Re3_prev_ = false;
  bool anchored_ = false;
  EstimatorStatus status_ = EstimatorStatus::kNotStarted;
  std::uint64_t rejected_ = 0;
};

using WrenchEstimator = WrenchEstimatorT<double>;
using WrenchEstimatorF = WrenchEstimatorT<float>;

}  // namespace geoflight::estimation
