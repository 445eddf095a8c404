#pragma once
// Re-timing a minimum-jerk trajectory so that the vehicle can fly it: the same waypoints
// (positions and yaws), with the times stretched where the reference would ask more than the
// flight envelope allows. Set-up code (allocates; an invalid input is reported); the result is an ordinary
// MinJerkTrajectory whose evaluate() stays allocation-free.
//
// What is checked, on the fitted trajectory at equally spaced samples of every segment,
// max(kTimingSamplesPerSegment, h / kTimingMaxSampleSpacing_s) intervals of it (16, and at
// most 20 ms apart; both ends included, interior knots once, at the ends of the trajectory
// the one-sided values):
//   - |a_d| <= max_acceleration_mps2 and |j_d| <= max_jerk_mps3;
//   - the feed-forward thrust m |g e3 - a_d| <= thrust_max_N and the tilt of g e3 - a_d
//     within max_tilt_rad (FlightEnvelope::acceleration_feasible);
//   - the torque: R_d, omega_d, omega_dot_d from control::desired_attitude with F_d = m (g e3
//     - a), F_d' = -m j, F_d'' = -m s and the trajectory's yaw and yaw rates (NED), tau = J
//     omega_dot_d + omega_d x J omega_d, and the inverse allocation of [tau / torque_fraction;
//     u_T = |F_d|] must put every rotor's w^2 within [w_min^2, w_max^2]. Equivalently the
//     torque share, max over rotors of (the torque's part of w^2) / (the room the thrust
//     leaves that rotor on that side), is at most torque_fraction.
// Bounds that are +infinity are not checked.
//
// Sampling: a segment is a quintic, so a_d is a cubic, j a quadratic and s linear in it
// (the snap, which dominates the torque, peaks at the samples at the segment's ends). Between
// samples Delta apart a smooth f exceeds its sampled peak by at most Delta^2 max|f''| / 8; for
// |a| that is |s| + |j|^2 / |a| <= 2 j_max^2 / a_max near the bound, 88 m/s^4 for the ArDrone,
// so at Delta = 20 ms at most 0.0044 m/s^2 (0.16 % of a_max). The re-timing aims at the
// bounds times kTimingMargin (1 % inside), so that the result meets the bounds at any
// sampling, not only at its own (over 60 random seeds sampled at 0.2 ms: |a| 0.990, |j| 0.948,
// thrust 0.985 of their bounds, the rotors 0.3 % of w_max^2 inside); the feasibility of the
// input is judged on the bounds themselves.
//
// How the times are stretched. Under a uniform time scaling t -> t_0 + lambda (t - t_0) the
// fit through the same points is exactly the time-scaled curve (the minimum-jerk problem is
// scale-covariant), so a, j, s scale by lambda^-2, -3, -4 and the yaw rate and acceleration
// by lambda^-1, -2. That gives, at each sample, the least lambda >= 1 that would make it
// feasible: closed forms for |a| and |j|, the root of a quadratic in mu = lambda^-2 for the
// thrust and a linear bound in mu for the tilt, and bisection on the torque share (which
// falls like lambda^-4 for roll/pitch, lambda^-2 for yaw, while the thrust's room changes).
//  1. Fit the input; if every sample meets the bounds, return it unchanged (same times).
//  2. The uniform scaling lambda_U = max over samples of that least lambda is the fallback:
//     it always succeeds when the envelope admits hover (as lambda -> infinity the reference
//     tends to hover: a, j, s, yaw rates -> 0, thrust -> m g, tilt and torque -> 0), which
//     needs thrust_max_N > m g; an envelope that cannot hover admits no reference and is
//     rejected (ParamError, or std::invalid_argument), as is one whose rotors leave no torque at hover.
//  3. Segment-wise (at most kTimingMaxIterations times): each segment's need is the largest
//     least-lambda of its samples; a segment that needs lambda > 1 has its duration multiplied
//     by min(lambda, kTimingMaxStep) and each neighbour by the square root of that (the fit
//     couples a segment to its neighbours through the knot velocities and accelerations: the
//     knot between a stretched and an unstretched segment moves its demand to the latter); a
//     segment not violating and not next to one keeps its duration; refit. Stop when every
//     sample meets the (margin) bounds, or when the total duration reaches lambda_U's.
//  4. Return the segment-wise result when it is feasible and no longer than lambda_U's;
//     otherwise the uniform one (verified by a refit; should round-off or a non-monotone
//     torque share fail it, lambda grows by 2 % a try, at most 50 tries, and else the report
//     says infeasible).
// Without the neighbours' stretch the durations come out about the same (-2 % .. +7 %) but
// random waypoints took up to 28 refits instead of 10.
// Deterministic: no randomness, a fixed order of operations. Cost: a fit is O(n), under 1 us
// a segment; a check evaluates every sample (evaluate(), desired_attitude(), a 4x4 product,
// ~0.1-0.2 us), and the torque bisection runs only for samples outside the bounds. Measured
// (Release, a shared 2-core machine, so noisy): a 60-segment paper-like trajectory (17 m in
// 3 s from rest, then a 27 s hold) takes 4 refits and 1.3-3 ms; 15 random waypoints 6-10
// refits and 1.4-6 ms.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace geoflight::trajectory {

inline constexpr int kTimingSamplesPerSegment = 16;  ///< intervals per segment checked, at least
inline constexpr double kTimingMaxSampleSpacing_s = 0.02;  ///< and at most this far apart
inline constexpr double kTimingMargin = 0.99;        ///< re-timed references aim at bounds x this
inline constexpr int kTimingMaxIterations = 60;      ///< segment-wise refits before the fallback
inline constexpr double kTimingMaxStep = 2.0;        ///< largest stretch of a segment per refit
inline constexpr double kTimingMinStep = 1.005;      ///< smallest stretch of a violating segment

struct TimingReport {
  int iterations = 0;                ///< segment-wise refits (0: the input was feasible)
  double duration_before_s = 0.0;    ///< t_end - t_0 of the input
  double duration_after_s = 0.0;     ///< ... of the result
  double uniform_scale = 1.0;        ///< the uniform stretch lambda_U that would have been needed
  bool uniform = false;              ///< the result is the uniform stretch (the fallback)
  bool changed = false;              ///< the times differ from the input's
  // Peaks of the result over its samples.
  double max_acceleration_mps2 = 0.0;
  double max_jerk_mps3 = 0.0;
  double max_thrust_N = 0.0;         ///< m |g e3 - a_d|
  double max_tilt_rad = 0.0;         ///< of g e3 - a_d from e3
  double max_torque_share = 0.0;     ///< of the rotors' room at the thrust; feasible <= torque_fraction
  bool feasible = false;             ///< every sample of the result meets every bound
};

namespace detail {

/// The envelope and the vehicle as the checks use them.
struct TimingLimits {
  double m = 1.0, g = 9.81;
  double a_max = INFINITY, j_max = INFINITY, thrust_max = INFINITY, tilt_max = 1.0;
  double torque_fraction = 1.0;
  bool check_thrust = false;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  Eigen::Matrix4d B = Eigen::Matrix4d::Identity();  ///< inverse allocation, columns tau_x, tau_y, tau_z, u_T
  model::RotorVector w2_min = model::RotorVector::Zero(), w2_max = model::RotorVector::Zero();
};

/// Fills `L`; the error when `vehicle` or `e` admits no reference.
inline ParamError timing_limits(const model::QuadrotorParams& vehicle, const model::FlightEnvelope& e,
                                TimingLimits& L) noexcept {
  if (const ParamError err = vehicle.check()) return err;
  auto fail = [](const char* field, const char* message) { return ParamError{"fit_within_envelope", field, message}; };
  auto positive = [](double x) { return x > 0.0; };  // false for NaN; +inf allowed
  if (!(positive(e.mass_kg) && std::isfinite(e.mass_kg))) return fail("envelope.mass_kg", "must be a positive number");
  if (!(positive(e.gravity_mps2) && std::isfinite(e.gravity_mps2)))
    return fail("envelope.gravity_mps2", "must be a positive number");
  const char* bound = "must be > 0 (+inf: not checked)";
  if (!positive(e.max_acceleration_mps2)) return fail("envelope.max_acceleration_mps2", bound);
  if (!positive(e.max_jerk_mps3)) return fail("envelope.max_jerk_mps3", bound);
  if (!positive(e.thrust_max_N)) return fail("envelope.thrust_max_N", bound);
  if (!(e.max_tilt_rad > 0.0 && e.max_tilt_rad < 0.5 * math::kPi)) return fail("envelope.max_tilt_rad", "must be in (0, pi/2)");
  if (!(e.torque_fraction > 0.0 && e.torque_fraction <= 1.0)) return fail("envelope.torque_fraction", "must be in (0, 1]");
  // Hover must be admitted (with the margin the re-timing aims at), or no stretch helps.
  if (!(e.mass_kg * e.gravity_mps2 < kTimingMargin * e.thrust_max_N))
    return fail("envelope.thrust_max_N",
                "leaves no margin over the hover thrust m g; no timing of any trajectory is feasible");
  L = TimingLimits{};
  L.m = e.mass_kg;
  L.g = e.gravity_mps2;
  L.a_max = e.max_acceleration_mps2;
  L.j_max = e.max_jerk_mps3;
  L.thrust_max = e.thrust_max_N;
  L.check_thrust = std::isfinite(e.thrust_max_N);
  L.tilt_max = e.max_tilt_rad;
  L.torque_fraction = e.torque_fraction;
  L.J = vehicle.inertia_kgm2;
  L.B = model::allocation_matrix(vehicle).inverse();
  for (int i = 0; i < model::kRotors; ++i) {
    L.w2_min(i) = vehicle.rotors[i].speed_min_radps * vehicle.rotors[i].speed_min_radps;
    L.w2_max(i) = vehicle.rotors[i].speed_max_radps * vehicle.rotors[i].speed_max_radps;
  }
  // The hover wrench must leave every rotor room on both sides (else no torque at hover).
  const model::RotorVector w2_hover = L.B.col(3) * (L.m * L.g);
  if (!((w2_hover - L.w2_min).minCoeff() > 0.0 && (L.w2_max - w2_hover).minCoeff() > 0.0))
    return fail("vehicle.rotors", "leave no torque at the hover thrust");
  return {};
}

/// One sample of the reference: what the checks need.
struct TimingSample {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), j = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Zero();
  double yaw = 0.0, yaw_rate = 0.0, yaw_acc = 0.0;
};

/// The reference's demand at one sample.
struct TimingDemand {
  double acc = 0.0, jerk = 0.0, thrust = 0.0, tilt = 0.0, torque_share = 0.0;
};

/// The torque share of the sample with its derivatives scaled as by a time stretch lambda.
inline double torque_share(const TimingSample& x, double lambda, const TimingLimits& L, double* thrust = nullptr) {
  const double l1 = 1.0 / lambda, l2 = l1 * l1, l3 = l2 * l1, l4 = l2 * l2;
  const Eigen::Vector3d F = L.m * (Eigen::Vector3d(0.0, 0.0, L.g) - l2 * x.a);
  const Eigen::Vector3d dF = -L.m * l3 * x.j, ddF = -L.m * l4 * x.s;
  const double c = std::cos(x.yaw), s = std::sin(x.yaw);
  const control::DesiredAttitude att =
      control::desired_attitude(F, dF, ddF, control::Heading{c, s, l1 * x.yaw_rate, l2 * x.yaw_acc},
                                Eigen::Vector3d(c, s, 0.0));
  const double u_T = F.norm();
  if (thrust) *thrust = u_T;
  if (!att.finite || !(F.z() > 0.0)) return INFINITY;
  const Eigen::Vector3d tau = L.J * att.omega_dot_d + att.omega_d.cross(L.J * att.omega_d);
  const model::RotorVector w2_T = L.B.col(3) * u_T;
  const model::RotorVector w2_tau = L.B.leftCols<3>() * tau;
  double share = 0.0;
  for (int i = 0; i < model::kRotors; ++i) {
    const double d = w2_tau(i);
    if (d == 0.0) continue;
    const double room = d > 0.0 ? L.w2_max(i) - w2_T(i) : w2_T(i) - L.w2_min(i);
    share = std::max(share, room > 0.0 ? std::abs(d) / room : std::numeric_limits<double>::infinity());
  }
  return share;
}

inline TimingDemand demand(const TimingSample& x, const TimingLimits& L) {
  TimingDemand d;
  d.acc = x.a.norm();
  d.jerk = x.j.norm();
  d.torque_share = torque_share(x, 1.0, L, &d.thrust);
  const double fz = L.g - x.a.z(), fh = x.a.head<2>().norm();
  d.tilt = std::atan2(fh, fz);
  return d;
}

/// Every bound times `scale` met.
inline bool meets(const TimingDemand& d, const TimingLimits& L, double scale) {
  return d.acc <= scale * L.a_max && d.jerk <= scale * L.j_max && (!L.check_thrust || d.thrust <= scale * L.thrust_max) &&
         d.tilt <= scale * L.tilt_max && d.torque_share <= scale * L.torque_fraction;
}

/// The least lambda >= `floor` such that the sample stretched by lambda meets every bound times
/// `scale` (assuming each check, once met, stays met for larger lambda: true for |a|, |j|,
/// thrust and tilt; the torque share is verified by the caller's refit). +inf if none.
inline double least_stretch(const TimingSample& x, const TimingLimits& L, double scale, double floor = 1.0) {
  double lambda = floor;
  const double a = x.a.norm();
  if (a > scale * L.a_max) lambda = std::max(lambda, std::sqrt(a / (scale * L.a_max)));
  const double j = x.j.norm();
  if (j > scale * L.j_max) lambda = std::max(lambda, std::cbrt(j / (scale * L.j_max)));
  // Thrust and tilt in mu = lambda^-2: f = g e3 - mu a.
  //   |f|^2 = g^2 - 2 mu g a_z + mu^2 |a|^2 <= c^2 (c = scale T / m > g): mu <= the larger root;
  //   |mu a_xy| <= (g - mu a_z) tan(theta): mu (|a_xy| + a_z tan(theta)) <= g tan(theta).
  double mu = 1.0;
  if (L.check_thrust && a > 0.0) {
    const double c = scale * L.thrust_max / L.m;
    const double disc = L.g * L.g * x.a.z() * x.a.z() + a * a * (c * c - L.g * L.g);  // > 0 since c > g
    mu = std::min(mu, (L.g * x.a.z() + std::sqrt(disc)) / (a * a));
  }
  const double tan_t = std::tan(scale * L.tilt_max);
  const double k = x.a.head<2>().norm() + x.a.z() * tan_t;
  if (k > 0.0) mu = std::min(mu, L.g * tan_t / k);
  if (mu < 1.0) lambda = std::max(lambda, 1.0 / std::sqrt(mu));
  // Torque: bisection on lambda (the share tends to 0 as lambda grows).
  const double bound = scale * L.torque_fraction;
  if (!(torque_share(x, lambda, L) > bound)) return lambda;
  double lo = lambda, hi = 2.0 * lambda;
  for (int k2 = 0; torque_share(x, hi, L) > bound; ++k2) {
    if (k2 == 60) return INFINITY;
    lo = hi;
    hi *= 2.0;
  }
  while (hi - lo > 1e-4 * lo) {
    const double mid = 0.5 * (lo + hi);
    (torque_share(x, mid, L) > bound ? lo : hi) = mid;
  }
  return hi;
}

inline TimingSample sample(const MinJerkTrajectory& traj, double t) {
  const FlatReference r = traj.evaluate(t);
  return TimingSample{r.a, r.j, r.s, r.yaw, r.yaw_rate, r.yaw_acc};
}

/// Intervals checked in a segment of duration h.
inline int timing_samples(double h) {
  return std::max(kTimingSamplesPerSegment, static_cast<int>(std::min(1e6, std::ceil(h / kTimingMaxSampleSpacing_s))));
}

/// The samples of each segment i: timing_samples(h_i) equally spaced points from its start
/// (its end belongs to the next segment or, for the last, is added).
template <class F>
void for_each_sample(const MinJerkTrajectory& traj, F&& f) {
  const std::vector<double>& t = traj.times();
  const std::size_t n = t.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double h = t[i + 1] - t[i];
    const int K = timing_samples(h);
    for (int k = 0; k < K; ++k) f(i, sample(traj, t[i] + h * (static_cast<double>(k) / K)));
  }
  f(n - 1, sample(traj, t[n]));
}

/// The trajectory's demand over its samples: its peaks, whether every sample meets the
/// bounds and whether it meets them times kTimingMargin; with `need`, each segment's largest
/// least stretch (1 where every sample meets the margin bounds).
struct TimingAssessment {
  TimingDemand peak;
  bool meets = true, meets_margin = true;
};

inline TimingAssessment assess(const MinJerkTrajectory& traj, const TimingLimits& L, std::vector<double>* need) {
  TimingAssessment out;
  if (need) need->assign(traj.num_waypoints() - 1, 1.0);
  for_each_sample(traj, [&](std::size_t i, const TimingSample& x) {
    const TimingDemand d = demand(x, L);
    out.peak.acc = std::max(out.peak.acc, d.acc);
    out.peak.jerk = std::max(out.peak.jerk, d.jerk);
    out.peak.thrust = std::max(out.peak.thrust, d.thrust);
    out.peak.tilt = std::max(out.peak.tilt, d.tilt);
    out.peak.torque_share = std::max(out.peak.torque_share, d.torque_share);
    if (meets(d, L, kTimingMargin)) return;
    out.meets_margin = false;
    out.meets = out.meets && meets(d, L, 1.0);
    if (need) (*need)[i] = least_stretch(x, L, kTimingMargin, (*need)[i]);
  });
  return out;
}

inline void write_peaks(const TimingAssessment& a, TimingReport& r) {
  r.max_acceleration_mps2 = a.peak.acc;
  r.max_jerk_mps3 = a.peak.jerk;
  r.max_thrust_N = a.peak.thrust;
  r.max_tilt_rad = a.peak.tilt;
  r.max_torque_share = a.peak.torque_share;
  r.feasible = a.meets;
}

/// t_0 + lambda (t - t_0).
inline std::vector<double> scaled_times(const std::vector<double>& t, double lambda) {
  std::vector<double> out(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) out[k] = t[0] + lambda * (t[k] - t[0]);
  return out;
}

}  // namespace detail

/// Fits a MinJerkTrajectory through the same positions and yaws, stretching the times where
/// the reference would ask more than the envelope allows (see the top of this file). A
/// feasible input comes back with its times unchanged. Set-up code: allocates. Empty, with
/// `error` set, for inconsistent waypoints (MinJerkTrajectory::check), an invalid vehicle, or
/// an envelope that admits no reference (bounds <= 0 or NaN, thrust_max_N not above
/// m g / kTimingMargin, no torque at hover).
inline std::optional<MinJerkTrajectory> fit_within_envelope(std::vector<double> times_s,
                                                            const std::vector<Eigen::Vector3d>& positions_m,
                                                            const std::vector<double>& yaw_rad,
                                                            const model::QuadrotorParams& vehicle,
                                                            const model::FlightEnvelope& envelope, ParamError& error,
                                                            TimingReport* report = nullptr) {
  detail::TimingLimits L;
  error = detail::timing_limits(vehicle, envelope, L);
  if (error) return std::nullopt;
  TimingReport local;
  TimingReport& rep = report ? *report : local;
  rep = TimingReport{};
  std::optional<MinJerkTrajectory> fit = MinJerkTrajectory::create(times_s, positions_m, yaw_rad, error);
  if (!fit) return std::nullopt;
  const MinJerkTrajectory& input = *fit;
  rep.duration_before_s = rep.duration_after_s = input.end_time() - input.start_time();
  const std::size_t n_seg = times_s.size() - 1;
  // Each segment's need: the largest least stretch of its samples that miss the (margin)
  // bounds. On the input, their maximum is the fallback's lambda_U.
  std::vector<double> need;
  const detail::TimingAssessment first = detail::assess(input, L, &need);
  detail::write_peaks(first, rep);
  if (first.meets) return fit;
  const double lambda_U = *std::max_element(need.begin(), need.end());
  rep.uniform_scale = lambda_U;
  const double duration_U = lambda_U * rep.duration_before_s;
  rep.changed = true;

  // Segment-wise stretching.
  std::vector<double> h(n_seg), factor(n_seg);
  for (std::size_t i = 0; i < n_seg; ++i) h[i] = times_s[i + 1] - times_s[i];
  std::vector<double> t = times_s;
  for (int it = 0; it < kTimingMaxIterations && std::isfinite(lambda_U); ++it) {
    std::fill(factor.begin(), factor.end(), 1.0);
    for (std::size_t i = 0; i < n_seg; ++i) {
      if (!(need[i] > 1.0)) continue;
      // At least kTimingMinStep: a sample just outside the bounds must not creep towards them.
      const double f = std::min(std::max(need[i], kTimingMinStep), kTimingMaxStep), fn = std::sqrt(f);
      factor[i] = std::max(factor[i], f);
      if (i > 0) factor[i - 1] = std::max(factor[i - 1], fn);
      if (i + 1 < n_seg) factor[i + 1] = std::max(factor[i + 1], fn);
    }
    for (std::size_t i = 0; i < n_seg; ++i) {
      h[i] *= factor[i];
      t[i + 1] = t[i] + h[i];
    }
    rep.iterations = it + 1;
    if (t.back() - t.front() > duration_U) break;  // no shorter than the uniform stretch
    // Re-checked: the stretched times stay increasing unless round-off says otherwise.
    fit = MinJerkTrajectory::create(t, positions_m, yaw_rad, error);
    if (!fit) return std::nullopt;
    const MinJerkTrajectory& traj = *fit;
    const detail::TimingAssessment a = detail::assess(traj, L, &need);
    if (a.meets_margin) {
      detail::write_peaks(a, rep);
      rep.duration_after_s = traj.end_time() - traj.start_time();
      return fit;
    }
  }

  // The uniform stretch, verified.
  rep.uniform = true;
  double lambda = std::isfinite(lambda_U) ? lambda_U : 1.0;
  for (int k = 0;; ++k, lambda *= 1.02) {
    fit = MinJerkTrajectory::create(detail::scaled_times(times_s, lambda), positions_m, yaw_rad, error);
    if (!fit) return std::nullopt;
    const MinJerkTrajectory& traj = *fit;
    const detail::TimingAssessment a = detail::assess(traj, L, nullptr);
    if (a.meets || k == 49) {
      detail::write_peaks(a, rep);
      rep.duration_after_s = traj.end_time() - traj.start_time();
      return fit;
    }
  }
}

#if GEOFLIGHT_HAS_EXCEPTIONS
/// As above; throws std::invalid_argument instead.
inline MinJerkTrajectory fit_within_envelope(std::vector<double> times_s, const std::vector<Eigen::Vector3d>& positions_m,
                                             const std::vector<double>& yaw_rad, const model::QuadrotorParams& vehicle,
                                             const model::FlightEnvelope& envelope, TimingReport* report = nullptr) {
  ParamError error;
  std::optional<MinJerkTrajectory> traj =
      fit_within_envelope(std::move(times_s), positions_m, yaw_rad, vehicle, envelope, error, report);
  throw_if_error(error);
  return std::move(*traj);
}
#endif

}  // namespace geoflight::trajectory
