#pragma once
// Artificial potential field force laws (paper, section IV): the attractive force with the
// switch of eq. (18), the per-obstacle repulsive force of eqs. (19)-(21) and the total force
// of eq. (22). Pure functions, header-only, allocation-free; geometry lives elsewhere: an
// obstacle is seen only through its distance eta_i and its nearest point q_obs.
//
// Scalar: every law is a template on the scalar S of its arithmetic, deduced from its vector
// (or eta) arguments, so that a single-precision flight build evaluates the forces in float.
// The parameter structs stay double (checked once); a float caller rounds them once into the
// *LawT<S> copies below and passes those, so that no double is read per call. The double
// overloads taking the parameter structs are the laws in S = double, operation for operation.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "geoflight/core/param_error.hpp"
#include "geoflight/math/constants.hpp"

namespace geoflight::planning {

/// Attractive gain k_a (eqs. 14-18) and the error norm at which f_a hands over to f_b.
struct AttractiveParams {
  double k_a = 0.8;
  double switch_distance_m = 1.0;  ///< |e| where eq. (18) switches; the paper uses 1 m

  ParamError check() const noexcept {
    if (!(k_a > 0.0) || !std::isfinite(k_a)) return {"AttractiveParams", "k_a", "must be finite and > 0"};
    if (!(switch_distance_m > 0.0) || !std::isfinite(switch_distance_m))
      return {"AttractiveParams", "switch_distance_m", "must be finite and > 0"};
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// Per-obstacle repulsion: k_r_i, range of influence eta_0_i and exponent gamma (eq. 19).
struct RepulsiveParams {
  double k_r = 0.8;
  double eta0_m = 2.5;
  int gamma = 3;  ///< the paper allows 2 or 3; the authors flew 3

  ParamError check() const noexcept {
    if (!(k_r > 0.0) || !std::isfinite(k_r)) return {"RepulsiveParams", "k_r", "must be finite and > 0"};
    if (!(eta0_m > 0.0) || !std::isfinite(eta0_m)) return {"RepulsiveParams", "eta0_m", "must be finite and > 0"};
    if (gamma != 2 && gamma != 3) return {"RepulsiveParams", "gamma", "must be 2 or 3"};
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// Smallest eta used in eq. (20). The law grows like 1/eta^(gamma+1) and is infinite on
/// contact; below eta_min_m the magnitude is held at its value at eta_min_m so that the force
/// (a velocity command) stays finite when the vehicle touches or enters an obstacle.
inline constexpr double kDefaultEtaMin_m = 0.05;

/// AttractiveParams rounded once to S, for the laws in S. Only copies: a derived constant
/// (such as k_a d) would round differently from the double law's product.
template <class S>
struct AttractiveLawT {
  S k_a;
  S switch_distance_m;

  AttractiveLawT() noexcept : AttractiveLawT(AttractiveParams{}) {}
  /// `p` should pass p.check().
  explicit AttractiveLawT(const AttractiveParams& p) noexcept
      : k_a(static_cast<S>(p.k_a)), switch_distance_m(static_cast<S>(p.switch_distance_m)) {}
};

/// RepulsiveParams rounded once to S.
template <class S>
struct RepulsiveLawT {
  S k_r;
  S eta0_m;
  int gamma;

  RepulsiveLawT() noexcept : RepulsiveLawT(RepulsiveParams{}) {}
  /// `p` should pass p.check().
  explicit RepulsiveLawT(const RepulsiveParams& p) noexcept
      : k_r(static_cast<S>(p.k_r)), eta0_m(static_cast<S>(p.eta0_m)), gamma(p.gamma) {}
};

/// What the planner needs to know about one obstacle in range (filled by a geometry source).
template <class S>
struct ObstacleInfluenceT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  /// In double the checked RepulsiveParams themselves (sources fill and edit its fields);
  /// in another scalar their copy rounded once, so that a float source carries no double.
  using Params = std::conditional_t<std::is_same_v<S, double>, RepulsiveParams, RepulsiveLawT<S>>;
  S eta_m = S(0);                        ///< eta_i: clearance from the vehicle to the obstacle, m
  Vector3 nearest_m = Vector3::Zero();   ///< q_obs: nearest point on the obstacle, world frame
  bool inside = false;                   ///< the vehicle's centre is inside the obstacle
  Params params{};
};
using ObstacleInfluence = ObstacleInfluenceT<double>;
using ObstacleInfluenceF = ObstacleInfluenceT<float>;

// ---- attractive (eqs. 14-18) -------------------------------------------------------------

/// U_a = 1/2 k_a |e|^2, eq. (14), with e = q_g - q.
template <class S>
S attractive_potential_quadratic(const Eigen::Matrix<S, 3, 1>& q, const Eigen::Matrix<S, 3, 1>& q_goal,
                                 S k_a) noexcept {
  return S(0.5) * k_a * (q_goal - q).squaredNorm();
}
inline double attractive_potential_quadratic(const Eigen::Vector3d& q, const Eigen::Vector3d& q_goal,
                                             double k_a) noexcept {
  return attractive_potential_quadratic<double>(q, q_goal, k_a);
}

/// U_b = k_a |e|, eq. (16).
template <class S>
S attractive_potential_conic(const Eigen::Matrix<S, 3, 1>& q, const Eigen::Matrix<S, 3, 1>& q_goal, S k_a) noexcept {
  return k_a * (q_goal - q).norm();
}
inline double attractive_potential_conic(const Eigen::Vector3d& q, const Eigen::Vector3d& q_goal,
                                         double k_a) noexcept {
  return attractive_potential_conic<double>(q, q_goal, k_a);
}

/// The potential whose negative gradient is eq. (18): eq. (14) inside the switch distance d,
/// d * eq. (16) minus a constant outside, chosen so that U is continuous (and C^1) at |e| = d.
/// With the paper's d = 1 it is k_a (|e| - 1/2) outside.
template <class S>
S attractive_potential(const Eigen::Matrix<S, 3, 1>& q, const Eigen::Matrix<S, 3, 1>& q_goal,
                       const AttractiveLawT<S>& p) noexcept {
  const S n = (q_goal - q).norm();
  const S d = p.switch_distance_m;
  return n < d ? S(0.5) * p.k_a * n * n : p.k_a * d * (n - S(0.5) * d);
}
inline double attractive_potential(const Eigen::Vector3d& q, const Eigen::Vector3d& q_goal,
                                   const AttractiveParams& p) noexcept {
  return attractive_potential<double>(q, q_goal, AttractiveLawT<double>(p));
}

/// Eq. (18): f_a = k_a e for |e| < d (eq. 15), f_b = k_a d e/|e| for |e| >= d (eq. 17). The
/// factor d makes the switch continuous for any d; for the paper's d = 1 it is exactly eq. (17).
template <class S>
Eigen::Matrix<S, 3, 1> attractive_force(const Eigen::Matrix<S, 3, 1>& q, const Eigen::Matrix<S, 3, 1>& q_goal,
                                        const AttractiveLawT<S>& p) noexcept {
  const Eigen::Matrix<S, 3, 1> e = q_goal - q;
  const S n = e.norm();
  if (n < p.switch_distance_m) return p.k_a * e;
  return (p.k_a * p.switch_distance_m / n) * e;
}
inline Eigen::Vector3d attractive_force(const Eigen::Vector3d& q, const Eigen::Vector3d& q_goal,
                                        const AttractiveParams& p) noexcept {
  return attractive_force<double>(q, q_goal, AttractiveLawT<double>(p));
}

// ---- repulsive (eqs. 19-21) --------------------------------------------------------------

/// (1/eta - 1/eta_0)^k for the two exponents that occur (k = gamma or gamma - 1, both in 1..3).
/// Spelled out rather than a loop over k: the online repulsion calls this once per voxel in
/// range, and the loop's branch cost about 5 % of an online query (the products, and so the
/// rounding, are the loop's).
template <class S>
S apf_ipow(S x, int k) noexcept {
  switch (k) {
    case 0: return S(1);
    case 1: return x;
    case 2: return x * x;
    case 3: return x * x * x;
    default: {
      S r = S(1);
      for (int i = 0; i < k; ++i) r *= x;
      return r;
    }
  }
}

namespace detail {
// One body for RepulsiveParams (S = double) and RepulsiveLawT<S>: both name k_r, eta0_m, gamma.
template <class S, class P>
S repulsive_potential(S eta_m, const P& p) noexcept {
  if (eta_m > p.eta0_m) return S(0);
  if (eta_m <= S(0)) return std::numeric_limits<S>::infinity();
  return p.k_r / static_cast<S>(p.gamma) * apf_ipow<S>(S(1) / eta_m - S(1) / p.eta0_m, p.gamma);
}
template <class S, class P>
S repulsive_magnitude(S eta_m, const P& p, S eta_min_m) noexcept {
  if (eta_m > p.eta0_m) return S(0);
  const S eta = eta_m < eta_min_m ? eta_min_m : eta_m;
  const S s = S(1) / eta - S(1) / p.eta0_m;
  return s > S(0) ? p.k_r / (eta * eta) * apf_ipow<S>(s, p.gamma - 1) : S(0);
}
}  // namespace detail

/// U_r_i, eq. (19); zero beyond eta_0_i. Not clamped: this is the paper's potential.
template <class S>
S repulsive_potential(S eta_m, const RepulsiveLawT<S>& p) noexcept {
  return detail::repulsive_potential<S>(eta_m, p);
}
inline double repulsive_potential(double eta_m, const RepulsiveParams& p) noexcept {
  return detail::repulsive_potential<double>(eta_m, p);
}

/// |f_r_i| = -dU_r_i/deta = k_r / eta^2 (1/eta - 1/eta_0)^(gamma-1), eq. (20), with eta
/// clamped from below at eta_min_m (see kDefaultEtaMin_m); zero beyond eta_0_i.
template <class S>
S repulsive_magnitude(S eta_m, const RepulsiveLawT<S>& p, S eta_min_m = static_cast<S>(kDefaultEtaMin_m)) noexcept {
  return detail::repulsive_magnitude<S>(eta_m, p, eta_min_m);
}
inline double repulsive_magnitude(double eta_m, const RepulsiveParams& p,
                                  double eta_min_m = kDefaultEtaMin_m) noexcept {
  return detail::repulsive_magnitude<double>(eta_m, p, eta_min_m);
}

/// f_r_i = -grad U_r_i, eq. (20), for a vehicle at q with clearance eta_m to the obstacle
/// whose nearest point is q_obs.
///
/// Sign fix: the paper's eq. (21) writes grad eta = (q_obs - q)/eta, which points toward the
/// obstacle, so eq. (20) as printed would pull the vehicle in. The distance grows away from
/// the obstacle, so grad eta = (q - q_obs)/|q - q_obs| and f = -grad U pushes away. (For a
/// point vehicle |q - q_obs| = eta and this is (q - q_obs)/eta.) When the centre is inside
/// the obstacle the nearest surface point lies on the way out, so the direction flips.
template <class S>
Eigen::Matrix<S, 3, 1> repulsive_force(const Eigen::Matrix<S, 3, 1>& q, const ObstacleInfluenceT<S>& o,
                                       S eta_min_m = static_cast<S>(kDefaultEtaMin_m)) noexcept {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  const S mag = detail::repulsive_magnitude<S>(o.eta_m, o.params, eta_min_m);
  if (mag == S(0)) return Vector3::Zero();
  const Vector3 d = o.inside ? Vector3(o.nearest_m - q) : Vector3(q - o.nearest_m);
  const S n = d.norm();
  // On the surface itself the direction is undefined; no safe choice exists without the
  // surface normal, so the obstacle contributes nothing rather than a wrong direction.
  if (!(n > S(1e-12))) return Vector3::Zero();
  return (mag / n) * d;
}
inline Eigen::Vector3d repulsive_force(const Eigen::Vector3d& q, const ObstacleInfluence& o,
                                       double eta_min_m = kDefaultEtaMin_m) noexcept {
  return repulsive_force<double>(q, o, eta_min_m);
}

// ---- total force (eq. 22) ----------------------------------------------------------------

/// Gains shared by every planner: attraction, the default repulsion for obstacles that carry
/// none, and the eta clamp of eq. (20).
struct ApfParams {
  AttractiveParams attractive{};
  RepulsiveParams repulsive{};  ///< default k_r, eta_0, gamma
  double eta_min_m = kDefaultEtaMin_m;

  /// The first error of attractive, repulsive (their own `where`), then eta_min_m.
  ParamError check() const noexcept {
    if (const ParamError e = attractive.check()) return e;
    if (const ParamError e = repulsive.check()) return e;
    if (!(eta_min_m > 0.0) || !(eta_min_m < repulsive.eta0_m))
      return {"ApfParams", "eta_min_m", "must be in (0, repulsive.eta0_m)"};
    return {};
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  void validate() const { throw_if_error(check()); }
#endif
};

/// ApfParams rounded once to S, for total_force in S.
template <class S>
struct ApfLawT {
  AttractiveLawT<S> attractive;
  RepulsiveLawT<S> repulsive;  ///< default repulsion, for sources that fill ObstacleInfluenceT
  S eta_min_m;

  ApfLawT() noexcept : ApfLawT(ApfParams{}) {}
  /// `p` should pass p.check().
  explicit ApfLawT(const ApfParams& p) noexcept
      : attractive(p.attractive), repulsive(p.repulsive), eta_min_m(static_cast<S>(p.eta_min_m)) {}
};
using ApfLaw = ApfLawT<double>;
using ApfLawF = ApfLawT<float>;

/// Sums eq. (20) over the obstacles a geometry source reports (the sum of eq. 22) without
/// storing them, so any number of obstacles or surface points costs no memory.
template <class S>
class RepulsionAccumulatorT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  RepulsionAccumulatorT(const Vector3& q, S eta_min_m) noexcept : q_(q), eta_min_m_(eta_min_m) {}

  void add(const ObstacleInfluenceT<S>& o) noexcept {
    const Vector3 f = repulsive_force<S>(q_, o, eta_min_m_);
    force_ += f;
    const S n = f.norm();
    if (n > max_single_) max_single_ = n;
    if (o.eta_m < min_eta_m_) min_eta_m_ = o.eta_m;
    if (o.inside) inside_ = true;
    ++count_;
  }

  /// A force that is no obstacle's eq. (20): the escape's vortex, or a repulsion a source has
  /// computed itself (the occupancy map's). Added to force() as given; count(), min_eta_m()
  /// and inside() stay the obstacles'.
  void add_force(const Vector3& f) noexcept {
    if (!f.allFinite()) return;
    force_ += f;
    const S n = f.norm();
    if (n > max_single_) max_single_ = n;
  }

  /// An obstacle's clearance without its force, for a source that adds the force itself
  /// (add_force): min_eta_m(), inside() and count() as add() records them.
  void report_clearance(S eta_m, bool inside) noexcept {
    if (eta_m < min_eta_m_) min_eta_m_ = eta_m;
    if (inside) inside_ = true;
    ++count_;
  }

  const Vector3& query_point() const noexcept { return q_; }
  const Vector3& force() const noexcept { return force_; }
  S max_single_force() const noexcept { return max_single_; }  ///< largest |f_r_i|
  S min_eta_m() const noexcept { return min_eta_m_; }           ///< +inf if none in range
  bool inside() const noexcept { return inside_; }
  int count() const noexcept { return count_; }

 private:
  Vector3 q_;
  S eta_min_m_;
  Vector3 force_ = Vector3::Zero();
  S max_single_ = S(0);
  S min_eta_m_ = std::numeric_limits<S>::infinity();
  bool inside_ = false;
  int count_ = 0;
};
using RepulsionAccumulator = RepulsionAccumulatorT<double>;
using RepulsionAccumulatorF = RepulsionAccumulatorT<float>;

template <class S>
struct ApfForceT {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  Vector3 attractive = Vector3::Zero();
  Vector3 repulsive = Vector3::Zero();  ///< sum over i of f_r_i
  Vector3 total = Vector3::Zero();      ///< F_total, eq. (22)
  S min_eta_m = std::numeric_limits<S>::infinity();
  bool inside = false;
  int obstacles_in_range = 0;
};
using ApfForce = ApfForceT<double>;
using ApfForceF = ApfForceT<float>;

/// F_total = f_a + sum_i f_r_i, eq. (22). `source(q, acc)` must call acc.add(...) once per
/// obstacle (or surface point) within its range of influence and must not throw.
template <class S, class Source>
ApfForceT<S> total_force(const Eigen::Matrix<S, 3, 1>& q, const Eigen::Matrix<S, 3, 1>& q_goal,
                         const ApfLawT<S>& p, Source&& source) noexcept {
  RepulsionAccumulatorT<S> acc(q, p.eta_min_m);
  source(q, acc);
  ApfForceT<S> out;
  out.attractive = attractive_force<S>(q, q_goal, p.attractive);
  out.repulsive = acc.force();
  out.total = out.attractive + out.repulsive;
  out.min_eta_m = acc.min_eta_m();
  out.inside = acc.inside();
  out.obstacles_in_range = acc.count();
  return out;
}
template <class Source>
ApfForce total_force(const Eigen::Vector3d& q, const Eigen::Vector3d& q_goal, const ApfParams& p,
                     Source&& source) noexcept {
  return total_force<double>(q, q_goal, ApfLaw(p), std::forward<Source>(source));
}

// ---- second repulsion mode: the paper's discretised surface points ----------------------

/// The authors' obstacle model (section VI-A; 9 angles x 50 heights in MATLAB): obstacles
/// sampled into surface points, each point within eta_0 treated as an obstacle of its own in
/// eq. (22). Kept for comparison with the one-nearest-point-per-obstacle mode: the sum over
/// many points is stronger and smoother, and scales with the sampling density.
class SurfacePointSource {
 public:
  static ParamError check(const RepulsiveParams& params, double vehicle_radius_m = 0.0) noexcept {
    if (const ParamError e = params.check()) return e;
    if (!(vehicle_radius_m >= 0.0)) return {"SurfacePointSource", "vehicle_radius_m", "must be >= 0"};
    return {};
  }
  /// No-throw construction: empty, with `error` set, when check(params, vehicle_radius_m) fails.
  static std::optional<SurfacePointSource> create(std::vector<Eigen::Vector3d> points, const RepulsiveParams& params,
                                                  double vehicle_radius_m, ParamError& error) noexcept {
    error = check(params, vehicle_radius_m);
    if (error) return std::nullopt;
    return SurfacePointSource(unchecked, std::move(points), params, vehicle_radius_m);
  }
#if GEOFLIGHT_HAS_EXCEPTIONS
  /// Throws std::invalid_argument when check(params, vehicle_radius_m) fails.
  SurfacePointSource(std::vector<Eigen::Vector3d> points, const RepulsiveParams& params,
                     double vehicle_radius_m = 0.0)
      : SurfacePointSource(throw_if_error(check(params, vehicle_radius_m)), std::move(points), params,
                           vehicle_radius_m) {}
#endif
  /// The arguments must pass check(params, vehicle_radius_m).
  SurfacePointSource(Unchecked, std::vector<Eigen::Vector3d>&& points, const RepulsiveParams& params,
                     double vehicle_radius_m) noexcept
      : points_(std::move(points)), params_(params), radius_m_(vehicle_radius_m) {}

  void operator()(const Eigen::Vector3d& q, RepulsionAccumulator& acc) const noexcept {
    const double reach = params_.eta0_m + radius_m_;
    for (const Eigen::Vector3d& p : points_) {
      const double d2 = (q - p).squaredNorm();
      if (d2 > reach * reach) continue;
      ObstacleInfluence o;
      o.eta_m = std::sqrt(d2) - radius_m_;
      o.nearest_m = p;
      o.params = params_;
      acc.add(o);
    }
  }

  const std::vector<Eigen::Vector3d>& points() const noexcept { return points_; }

 private:
  std::vector<Eigen::Vector3d> points_;
  RepulsiveParams params_;
  double radius_m_;
};

/// Surface points of a vertical cylinder standing at (x, y) with its top at z = base_z - h
/// (NED): n_angles around x n_heights from base to top, as the authors sampled theirs.
/// Empty, with `error` set, unless n_angles >= 1 and n_heights >= 2.
inline std::vector<Eigen::Vector3d> discretise_cylinder_surface(double x_m, double y_m, double radius_m,
                                                                double height_m, int n_angles, int n_heights,
                                                                double base_z_m, ParamError& error) {
  error = {};
  if (n_angles < 1) error = {"discretise_cylinder_surface", "n_angles", "must be >= 1"};
  else if (n_heights < 2) error = {"discretise_cylinder_surface", "n_heights", "must be >= 2"};
  if (error) return {};
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(n_angles) * static_cast<std::size_t>(n_heights));
  for (int j = 0; j < n_heights; ++j) {
    const double z = base_z_m - height_m * j / (n_heights - 1);
    for (int i = 0; i < n_angles; ++i) {
      const double a = math::kTwoPi * i / n_angles;
      pts.emplace_back(x_m + radius_m * std::cos(a), y_m + radius_m * std::sin(a), z);
    }
  }
  return pts;
}

#if GEOFLIGHT_HAS_EXCEPTIONS
/// As above; throws std::invalid_argument instead.
inline std::vector<Eigen::Vector3d> discretise_cylinder_surface(double x_m, double y_m, double radius_m,
                                                                double height_m, int n_angles, int n_heights,
                                                                double base_z_m = 0.0) {
  ParamError error;
  std::vector<Eigen::Vector3d> pts =
      discretise_cylinder_surface(x_m, y_m, radius_m, height_m, n_angles, n_heights, base_z_m, error);
  throw_if_error(error);
  return pts;
}
#endif

}  // namespace geoflight::planning
