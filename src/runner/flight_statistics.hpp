#pragma once
// The statistics of a flight, accumulated once a step or a control cycle (squares and
// cosines, no square root or arc cosine in the loop) and read out at the end for summary.json.

#include <algorithm>
#include <cmath>
#include <vector>

#include "geoflight/model/allocation.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::sim::detail {

class FlightStatistics {
 public:
  /// At most n_steps of dt; the steady state is the last 2 s flown, however the flight ends
  /// (a ring of the last 2 s of samples). The reference's jerk is its own where it has one,
  /// else the change of a_d over dt_ref, the period at which it changes (a held, differenced
  /// a_d steps once a planner cycle).
  FlightStatistics(long long n_steps, double dt_s, double dt_ref_s)
      : tail_(static_cast<std::size_t>(std::max(1LL, std::min(n_steps, std::llround(2.0 / dt_s))))),
        dt_ref_s_(dt_ref_s) {}

  /// The reference of step k, `a_prev` the previous step's a_d.
  void add_reference(long long k, const state::FlatReference& ref, const Eigen::Vector3d& a_prev) noexcept {
    max_ad_sq_ = std::max(max_ad_sq_, ref.a.squaredNorm());
    if (k > 0)
      max_jerk_sq_ = std::max({max_jerk_sq_, ref.j.squaredNorm(), (ref.a - a_prev).squaredNorm() / (dt_ref_s_ * dt_ref_s_)});
  }
  /// One control cycle: the commanded thrust and what the allocation could not give.
  template <class S>
  void add_control_cycle(double u_T_N, const model::AllocationResultT<S>& cmd) noexcept {
    ++control_cycles_;
    saturated_cycles_ += cmd.saturated();
    thrust_saturated_cycles_ += cmd.thrust_limited;
    torque_saturated_cycles_ += cmd.roll_pitch_limited || cmd.yaw_limited;
    max_thrust_N_ = std::max(max_thrust_N_, u_T_N);
  }
  /// The wall time of one (sampled) control cycle.
  void add_control_time(double s) noexcept {
    control_time_s_ += s;
    ++timed_cycles_;
  }
  /// Step k's tracking: e_p2 = |p - p_d|^2 for the state the reference was meant for, and the
  /// attitude error from R_d and the new R.
  void add_tracking(double e_p2, const Eigen::Matrix3d& R_d, const Eigen::Matrix3d& R) noexcept {
    err_sq_sum_ += e_p2;
    tail_[tail_next_] = e_p2;
    if (++tail_next_ == tail_.size()) tail_next_ = 0;  // (not a % a step: a 64-bit division)
    ++err_samples_;
    max_err_sq_ = std::max(max_err_sq_, e_p2);
    min_attitude_cos_ = std::min(min_attitude_cos_, 0.5 * (R_d.cwiseProduct(R).sum() - 1.0));  // tr(R_d^T R)
  }

  long long control_cycles() const noexcept { return control_cycles_; }
  double rms_position_error_m() const { return err_samples_ ? std::sqrt(err_sq_sum_ / err_samples_) : 0.0; }
  double steady_state_position_error_m() const {
    // Summed oldest first, as the samples came.
    const long long n = static_cast<long long>(tail_.size());
    const long long first = std::max(0LL, err_samples_ - n);
    double sum = 0.0;
    for (long long i = first; i < err_samples_; ++i) sum += tail_[static_cast<std::size_t>(i % n)];
    return err_samples_ > first ? std::sqrt(sum / static_cast<double>(err_samples_ - first)) : 0.0;
  }
  double max_position_error_m() const { return std::sqrt(max_err_sq_); }
  double max_attitude_error_rad() const { return std::acos(std::clamp(min_attitude_cos_, -1.0, 1.0)); }
  double max_thrust_N() const noexcept { return max_thrust_N_; }
  double max_desired_acceleration_mps2() const { return std::sqrt(max_ad_sq_); }
  double max_desired_jerk_mps3() const { return std::sqrt(max_jerk_sq_); }
  double saturated_fraction() const noexcept { return fraction(saturated_cycles_); }
  double thrust_saturated_fraction() const noexcept { return fraction(thrust_saturated_cycles_); }
  double torque_saturated_fraction() const noexcept { return fraction(torque_saturated_cycles_); }
  double control_step_us() const noexcept { return timed_cycles_ ? 1e6 * control_time_s_ / timed_cycles_ : 0.0; }

 private:
  double fraction(long long cycles) const noexcept {
    return control_cycles_ ? static_cast<double>(cycles) / control_cycles_ : 0.0;
  }

  std::vector<double> tail_;  ///< e_p2 of the last 2 s, a ring: sample i at i % size
  std::size_t tail_next_ = 0;  ///< err_samples_ % tail_.size()
  double dt_ref_s_;
  double err_sq_sum_ = 0.0, max_err_sq_ = 0.0;
  long long err_samples_ = 0;
  double min_attitude_cos_ = 1.0;  ///< cos of the largest attitude error, read as an angle at the end
  double max_ad_sq_ = 0.0, max_jerk_sq_ = 0.0, max_thrust_N_ = 0.0;
  long long control_cycles_ = 0, saturated_cycles_ = 0, thrust_saturated_cycles_ = 0, torque_saturated_cycles_ = 0;
  long long timed_cycles_ = 0;
  double control_time_s_ = 0.0;
};

}  // namespace geoflight::sim::detail
