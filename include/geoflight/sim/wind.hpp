#pragma once
// Wind fields for the plant's aerodynamics (aerodynamics.hpp): a mean wind (optionally with
// the MIL-F-8785C logarithmic profile over height), 1-cosine gusts, and Dryden turbulence
// (MIL-F-8785C low-altitude model, light/moderate/severe), seeded and deterministic.
// docs/aerodynamics.md gives the equations, units and sources.
//
// The turbulence is a frozen field carried past the vehicle at the convection speed V
// (Taylor's hypothesis): the spatial spectra of the specification become temporal ones with
// Omega = omega / V, so the shaping filters are linear and time-invariant. Each filter is
// discretised exactly (the sampled process has the continuous one's covariance at every
// lag; no Euler or Tustin error) and started in its stationary distribution, so the variance
// is the specification's from the first sample. One sample per plant step, held over its four
// RK4 stages: every stage of a step sees the same turbulence.
//
// Everything per step is noexcept, allocation-free and deterministic: the generator is
// xoshiro256++ (seeded by splitmix64) with Marsaglia's polar method for normals, the same bits
// on every standard library (std::normal_distribution is not).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"

namespace geoflight::sim {

/// xoshiro256++ (Blackman and Vigna, 2018), seeded through splitmix64: 32 bytes of state.
class Xoshiro256pp {
 public:
  explicit Xoshiro256pp(std::uint64_t seed = 1) noexcept {
    for (std::uint64_t& s : s_) {  // splitmix64: distinct, well-mixed words from any seed
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform on [-1, 1), 53 bits.
  double uniform_pm1() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

/// Standard normal numbers by Marsaglia's polar method (pairs; the second is kept). The
/// arithmetic is double whatever the plant's scalar: one draw per step, and the same numbers
/// for a float and a double plant of the same seed.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed = 1) noexcept : rng_(seed) {}
  double operator()() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {  // accepted with probability pi/4; finite in practice (the generator is not degenerate)
      u = rng_.uniform_pm1();
      v = rng_.uniform_pm1();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double k = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * k;
    has_spare_ = true;
    return u * k;
  }

 private:
  Xoshiro256pp rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// One 1-cosine gust: v(t) = A/2 (1 - cos(2 pi (t - t0)/d)) for t0 <= t <= t0 + d, else 0.
struct GustParams {
  double start_s = 0.0;
  double duration_s = 1.0;
  Eigen::Vector3d amplitude_mps = Eigen::Vector3d::Zero();  ///< peak wind, world NED
};

/// The standard intensities of MIL-F-8785C (3.7.2.3, fig. 10): the wind speed at 20 ft.
enum class TurbulenceIntensity { kLight, kModerate, kSevere };
/// W20 of the intensity, m/s: 15, 30, 45 kt.
inline double w20_mps(TurbulenceIntensity i) noexcept {
  constexpr double kt = 1852.0 / 3600.0;
  return (i == TurbulenceIntensity::kLight ? 15.0 : i == TurbulenceIntensity::kModerate ? 30.0 : 45.0) * kt;
}

/// Dryden turbulence, MIL-F-8785C low-altitude model (altitude 10-1000 ft).
struct DrydenParams {
  bool enabled = false;
  TurbulenceIntensity intensity = TurbulenceIntensity::kModerate;
  double altitude_m = 10.0;     ///< h of the scale lengths and intensities (3.048-304.8 m)
  double airspeed_mps = 5.0;    ///< V: the speed the frozen field passes the vehicle at
  std::uint64_t seed = 1;
};

/// Scale lengths (m) and intensities (m/s) of the low-altitude model at altitude h:
/// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
/// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in ft in the formulas).
struct DrydenScales {
  double L_u_m, L_v_m, L_w_m;
  double sigma_u_mps, sigma_v_mps, sigma_w_mps;
};
inline DrydenScales dryden_scales(const DrydenParams& p) noexcept {
  constexpr double ft = 0.3048;
  const double h_ft = p.altitude_m / ft;
  const double c = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w20_mps(p.intensity);
  const double L_uv = h_ft / std::pow(c, 1.2) * ft;
  const double sigma_uv = sigma_w / std::pow(c, 0.4);
  return {L_uv, L_uv, p.altitude_m, sigma_uv, sigma_uv, sigma_w};
}

/// The specification's one-sided PSDs over temporal frequency omega (rad/s), (m/s)^2/(rad/s),
/// each integrating to sigma^2 over [0, inf):
/// Phi_u = sigma_u^2 2 L_u/(pi V) / (1 + (L_u omega/V)^2),
/// Phi_v,w = sigma^2 L/(pi V) (1 + 3 (L omega/V)^2) / (1 + (L omega/V)^2)^2.
inline double dryden_psd(int axis, double omega_radps, const DrydenParams& p) noexcept {
  const DrydenScales s = dryden_scales(p);
  const double V = p.airspeed_mps;
  const double L = axis == 0 ? s.L_u_m : axis == 1 ? s.L_v_m : s.L_w_m;
  const double sigma = axis == 0 ? s.sigma_u_mps : axis == 1 ? s.sigma_v_mps : s.sigma_w_mps;
  const double x2 = (L * omega_radps / V) * (L * omega_radps / V);
  if (axis == 0) return sigma * sigma * 2.0 * L / (math::kPi * V) / (1.0 + x2);
  return sigma * sigma * L / (math::kPi * V) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
}

struct WindParams {
  /// Mean wind, world NED, m/s (the air's velocity: [5, 0, 0] blows towards north).
  Eigen::Vector3d mean_mps = Eigen::Vector3d::Zero();
  /// > 0: the mean wind is the wind at this height and varies with height h = -z as
  /// ln(h / z0) / ln(h_ref / z0) (MIL-F-8785C's profile; 0 below h = z0).
  double profile_reference_height_m = 0.0;
  double roughness_length_m = 0.0457;  ///< z0; MIL-F-8785C: 0.15 ft
  static constexpr int kMaxGusts = 8;
  std::array<GustParams, kMaxGusts> gusts{};
  int gust_count = 0;
  DrydenParams dryden;
  /// The rate of the wind's slow parts (0 or above the plant's rate: every step): a new
  /// turbulence sample (exact for its period, held in between), the mean's profile factor
  /// (held), and the nodes the gusts are interpolated linearly between. 100 Hz keeps the
  /// generator, the logarithm and the cosines off the 1 kHz step; above its 50 Hz Nyquist
  /// frequency the moderate spectrum at 10 m and 5 m/s holds 0.15 % of the w variance, and a
  /// 1 s gust's interpolation error is 2.5e-4 of its amplitude.
  double update_rate_hz = 100.0;

  bool enabled() const noexcept { return !mean_mps.isZero() || gust_count > 0 || dryden.enabled; }

  ParamError check() const noexcept {
    auto fail = [](const char* field, const char* message) { return ParamError{"wind", field, message}; };
    if (!mean_mps.allFinite() || !(mean_mps.norm() <= 100.0)) return fail("mean_mps", "must be finite, at most 100 m/s");
    if (!(profile_reference_height_m >= 0.0 && profile_reference_height_m <= 1e4))
      return fail("profile_reference_height_m", "must be in [0, 1e4] m");
    if (!(roughness_length_m > 0.0 && roughness_length_m <= 10.0)) return fail("roughness_length_m", "must be in (0, 10] m");
    if (profile_reference_height_m > 0.0 && !(profile_reference_height_m > roughness_length_m))
      return fail("profile_reference_height_m", "must be above roughness_length_m");
    if (gust_count < 0 || gust_count > kMaxGusts) return fail("gusts", "may be at most 8");
    for (int i = 0; i < gust_count; ++i) {
      const GustParams& g = gusts[static_cast<std::size_t>(i)];
      if (!(std::isfinite(g.start_s) && g.start_s >= 0.0)) return fail("gusts[].start_s", "must be finite and >= 0");
      if (!(std::isfinite(g.duration_s) && g.duration_s > 0.0)) return fail("gusts[].duration_s", "must be finite and > 0");
      if (!g.amplitude_mps.allFinite() || !(g.amplitude_mps.norm() <= 100.0))
        return fail("gusts[].amplitude_mps", "must be finite, at most 100 m/s");
    }
    if (dryden.enabled) {
      if (!(dryden.altitude_m >= 3.048 && dryden.altitude_m <= 304.8))
        return fail("turbulence.altitude_m", "must be in [3.048, 304.8] m (10-1000 ft, the low-altitude model)");
      if (!(dryden.airspeed_mps >= 0.1 && dryden.airspeed_mps <= 100.0))
        return fail("turbulence.airspeed_mps", "must be in [0.1, 100] m/s");
    }
    if (!(update_rate_hz >= 0.0 && std::isfinite(update_rate_hz))) return fail("update_rate_hz", "must be finite and >= 0");
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// The three Dryden shaping filters, discretised exactly for a sample period T.
///
/// u: x' = -a x + n, y = sigma sqrt(2a) x (a = V/L_u, n unit white noise): |H|^2 gives Phi_u.
/// v, w: x1' = -a x1 + n, x2' = -a x2 + x1, y = g (x1 + a (1/sqrt3 - 1) x2), g = sigma sqrt(3a):
/// y = g (s + a/sqrt3)/(s + a)^2 n, whose PSD is Phi_v,w. Stationary covariance P (the
/// Lyapunov equation A P + P A' + B B' = 0) is P = [[1/(2a), 1/(4a^2)], [1/(4a^2), 1/(4a^3)]];
/// the exact discrete model is x_k+1 = Phi x_k + w_k with Phi = e^(AT) = e^(-aT) [[1, 0], [T, 1]]
/// and cov(w) = P - Phi P Phi' (stationarity), drawn through its Cholesky factor.
/// Internally double (one update per step); the output is rounded to the plant's scalar.
class DrydenTurbulence {
 public:
  DrydenTurbulence() noexcept = default;
  /// `p` must pass WindParams::check(); T > 0 is the sample period, s.
  DrydenTurbulence(const DrydenParams& p, double T) noexcept : normal_(p.seed) {
    const DrydenScales s = dryden_scales(p);
    const double V = p.airspeed_mps;
    // u: first order.
    {
      const double a = V / s.L_u_m;
      phi_u_ = std::exp(-a * T);
      q_u_ = std::sqrt(1.0 / (2.0 * a) * (1.0 - phi_u_ * phi_u_));
      g_u_ = s.sigma_u_mps * std::sqrt(2.0 * a);
      x_u_ = std::sqrt(1.0 / (2.0 * a)) * normal_();  // stationary start
    }
    second_order(V / s.L_v_m, s.sigma_v_mps, T, v_);
    second_order(V / s.L_w_m, s.sigma_w_mps, T, w_);
    output();
  }

  /// Advances one sample period; the new (u, v, w) velocity, m/s.
  const Eigen::Vector3d& step() noexcept {
    x_u_ = phi_u_ * x_u_ + q_u_ * normal_();
    v_.advance(normal_(), normal_());
    w_.advance(normal_(), normal_());
    output();
    return uvw_;
  }
  /// The current (u, v, w), m/s: along the mean wind, across it (horizontal), down.
  const Eigen::Vector3d& uvw() const noexcept { return uvw_; }

 private:
  struct SecondOrder {
    double phi = 0.0, phiT = 0.0;  ///< e^(-aT) and T e^(-aT)
    double l11 = 0.0, l21 = 0.0, l22 = 0.0;  ///< Cholesky factor of cov(w)
    double c1 = 0.0, c2 = 0.0;  ///< output row
    double x1 = 0.0, x2 = 0.0;
    void advance(double n1, double n2) noexcept {
      const double y1 = phi * x1 + l11 * n1;
      const double y2 = phiT * x1 + phi * x2 + l21 * n1 + l22 * n2;
      x1 = y1;
      x2 = y2;
    }
    double y() const noexcept { return c1 * x1 + c2 * x2; }
  };

  void second_order(double a, double sigma, double T, SecondOrder& f) noexcept {
    const double p11 = 1.0 / (2.0 * a), p12 = 1.0 / (4.0 * a * a), p22 = 1.0 / (4.0 * a * a * a);
    const double e = std::exp(-a * T);
    f.phi = e;
    f.phiT = T * e;
    // Phi P Phi', Phi = [[e, 0], [T e, e]].
    const double m11 = e * e * p11;
    const double m12 = e * e * (T * p11 + p12);
    const double m22 = e * e * (T * T * p11 + 2.0 * T * p12 + p22);
    const double q11 = p11 - m11, q12 = p12 - m12, q22 = p22 - m22;
    f.l11 = std::sqrt(q11);
    f.l21 = q12 / f.l11;
    f.l22 = std::sqrt(std::max(0.0, q22 - f.l21 * f.l21));
    const double g = sigma * std::sqrt(3.0 * a);
    f.c1 = g;
    f.c2 = g * a * (1.0 / std::sqrt(3.0) - 1.0);
    // Stationary start: x ~ N(0, P) through P's Cholesky factor.
    const double s11 = std::sqrt(p11), s21 = p12 / s11, s22 = std::sqrt(std::max(0.0, p22 - s21 * s21));
    const double n1 = normal_(), n2 = normal_();
    f.x1 = s11 * n1;
    f.x2 = s21 * n1 + s22 * n2;
  }

  void output() noexcept { uvw_ = Eigen::Vector3d(g_u_ * x_u_, v_.y(), w_.y()); }

  NormalSource normal_;
  double phi_u_ = 0.0, q_u_ = 0.0, g_u_ = 0.0, x_u_ = 0.0;
  SecondOrder v_, w_;
  Eigen::Vector3d uvw_ = Eigen::Vector3d::Zero();
};

/// The wind at the vehicle, in the plant's scalar S. advance(t, p) once per plant step, before
/// its RK4 stages, gives the wind of the step that starts at time t at position p; current()
/// is that wind, held over the four stages, so that they see one consistent air (a 1-cosine
/// gust of 1 s changes by at most pi A dt / d = 0.3 % of its amplitude over a 1 ms step). Every
/// update_rate_hz period the slow parts are renewed: a turbulence sample, the mean's profile
/// factor at p, and the gusts at the period's two ends, between which each step interpolates.
template <class S>
class WindFieldT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  WindFieldT() noexcept = default;
  /// `p` must pass check(); dt_s is the plant's step.
  WindFieldT(const WindParams& p, double dt_s) noexcept
      : mean_(p.mean_mps.cast<S>()), profile_(p.profile_reference_height_m > 0.0), gust_count_(p.gust_count) {
    if (profile_) {
      z0_ = static_cast<S>(p.roughness_length_m);
      inv_log_ref_ = static_cast<S>(1.0 / std::log(p.profile_reference_height_m / p.roughness_length_m));
    }
    for (int i = 0; i < gust_count_; ++i) {
      const GustParams& g = p.gusts[static_cast<std::size_t>(i)];
      gusts_[static_cast<std::size_t>(i)] = {static_cast<S>(g.start_s), static_cast<S>(g.start_s + g.duration_s),
                                             static_cast<S>(2.0 * math::kPi / g.duration_s),
                                             (0.5 * g.amplitude_mps).cast<S>()};
    }
    const double rate = p.update_rate_hz > 0.0 ? std::min(p.update_rate_hz, 1.0 / dt_s) : 1.0 / dt_s;
    steps_per_sample_ = std::max(1, static_cast<int>(std::lround(1.0 / (rate * dt_s))));
    period_s_ = static_cast<S>(steps_per_sample_ * dt_s);
    inv_steps_ = static_cast<S>(1.0 / steps_per_sample_);
    turbulent_ = p.dryden.enabled;
    if (turbulent_) {
      turbulence_ = DrydenTurbulence(p.dryden, steps_per_sample_ * dt_s);
      // Turbulence axes: u along the horizontal mean wind (north without one), v to its
      // right (horizontal), w down.
      Eigen::Vector3d u(p.mean_mps.x(), p.mean_mps.y(), 0.0);
      u = u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : Eigen::Vector3d::UnitX();
      Eigen::Matrix3d axes;
      axes.col(0) = u;
      axes.col(1) = Eigen::Vector3d::UnitZ().cross(u);
      axes.col(2) = Eigen::Vector3d::UnitZ();
      axes_ = axes.cast<S>();
      hold_ = (axes * turbulence_.uvw()).cast<S>();
    }
  }

  bool turbulent() const noexcept { return turbulent_; }

  /// The step that starts at time t at position p: a new turbulence sample (every
  /// steps_per_sample steps) and the wind of the step.
  void advance(S t, const Vector3& p) noexcept {
    if (step_count_ == 0) {  // a new period: its slow parts
      if (turbulent_) hold_ = axes_ * turbulence_.step().cast<S>();
      mean_here_ = profile_ ? Vector3(mean_ * profile_factor(p)) : mean_;
      if (gust_count_ > 0) {
        gust0_ = gusts_at(t);
        gust1_ = gusts_at(t + period_s_);
      }
    }
    current_ = mean_here_ + hold_;
    if (gust_count_ > 0) current_ += gust0_ + (static_cast<S>(step_count_) * inv_steps_) * (gust1_ - gust0_);
    if (++step_count_ == steps_per_sample_) step_count_ = 0;
  }
  /// The wind of the current step, world NED, m/s.
  const Vector3& current() const noexcept { return current_; }

  /// The wind velocity (world NED, m/s) at time t and position p, with the current
  /// turbulence sample.
  Vector3 at(S t, const Vector3& p) const noexcept {
    return (profile_ ? Vector3(mean_ * profile_factor(p)) : mean_) + gusts_at(t) + hold_;
  }

 private:
  S profile_factor(const Vector3& p) const noexcept {
    const S h = -p.z();
    return h > z0_ ? std::log(h / z0_) * inv_log_ref_ : S(0);
  }
  Vector3 gusts_at(S t) const noexcept {
    Vector3 w = Vector3::Zero();
    for (int i = 0; i < gust_count_; ++i) {
      const Gust& g = gusts_[static_cast<std::size_t>(i)];
      if (t >= g.start && t <= g.end) w += (S(1) - std::cos(g.omega * (t - g.start))) * g.half_amplitude;
    }
    return w;
  }

  struct Gust {
    S start = S(0), end = S(0), omega = S(0);
    Vector3 half_amplitude = Vector3::Zero();
  };
  Vector3 mean_ = Vector3::Zero();
  bool profile_ = false;
  S z0_ = S(1), inv_log_ref_ = S(0);
  std::array<Gust, WindParams::kMaxGusts> gusts_{};
  int gust_count_ = 0;
  bool turbulent_ = false;
  DrydenTurbulence turbulence_;
  Eigen::Matrix<S, 3, 3> axes_ = Eigen::Matrix<S, 3, 3>::Identity();
  Vector3 hold_ = Vector3::Zero();  ///< the turbulence of this step, world
  Vector3 current_ = Vector3::Zero();
  Vector3 mean_here_ = Vector3::Zero(), gust0_ = Vector3::Zero(), gust1_ = Vector3::Zero();
  int steps_per_sample_ = 1, step_count_ = 0;
  S period_s_ = S(0), inv_steps_ = S(1);
};

using WindField = WindFieldT<double>;
using WindFieldF = WindFieldT<float>;

}  // namespace geoflight::sim
