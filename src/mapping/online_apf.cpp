#include "geoflight/mapping/online_apf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geoflight/planning/apf.hpp"

namespace geoflight::mapping {

const char* to_string(OnlineRepulsionMode m) noexcept {
  switch (m) {
    case OnlineRepulsionMode::kPointSum: return "point_sum";
    case OnlineRepulsionMode::kAreaWeighted: return "area_weighted";
    case OnlineRepulsionMode::kNormalisedSum: return "normalised_sum";
    case OnlineRepulsionMode::kNearest: return "nearest";
  }
  return "unknown";
}

void OnlineApfParams::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("OnlineApfParams: " + what); };
  repulsive.validate();
  if (!(vehicle_radius_m >= 0.0) || !std::isfinite(vehicle_radius_m)) fail("vehicle_radius_m must be >= 0");
  if (!(reference_area_m2 > 0.0) || !std::isfinite(reference_area_m2)) fail("reference_area_m2 must be > 0");
  if (!(eta_min_m > 0.0) || !(eta_min_m < repulsive.eta0_m)) fail("eta_min_m must lie in (0, eta0_m)");
  if (!(ground_clearance_m >= 0.0) || !std::isfinite(ground_clearance_m)) fail("ground_clearance_m must be >= 0");
  if (!(below_start_m >= 0.0) || !(below_end_m > below_start_m)) fail("need 0 <= below_start_m < below_end_m");
  if (!(smoothing_time_constant_s >= 0.0) || !std::isfinite(smoothing_time_constant_s))
    fail("smoothing_time_constant_s must be >= 0");
  if (!(max_rate_per_s > 0.0)) fail("max_rate_per_s must be > 0 (infinity: off)");
  if (!(max_force > 0.0)) fail("max_force must be > 0 (infinity: off)");
  if (!(walk_margin_m >= 0.0) || !std::isfinite(walk_margin_m)) fail("walk_margin_m must be >= 0");
}

namespace {

// 1 at x <= 0, 0 at x >= 1, C^1 in between.
double fade(double x) noexcept {
  if (x <= 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

// Eq. (20) for one obstacle point `from` at distance n from q (n > 0) with clearance eta, its
// horizontal part faded for points dz_below under the vehicle's centre (see the header).
// Returns |f| through `norm` (one square root per point, the distance's).
Eigen::Vector3d point_force(const Eigen::Vector3d& q, const Eigen::Vector3d& from, double n, double eta,
                            double dz_below, const OnlineApfParams& p, double& norm) noexcept {
  norm = 0.0;
  if (!(n > 1e-12)) return Eigen::Vector3d::Zero();
  const double mag = planning::repulsive_magnitude(eta, p.repulsive, p.eta_min_m);  // eq. (20)
  if (mag == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d d = q - from;
  Eigen::Vector3d f = (mag / n) * d;
  norm = mag;
  if (dz_below > p.below_start_m && std::isfinite(p.below_end_m)) {
    const double h = fade((dz_below - p.below_start_m) / (p.below_end_m - p.below_start_m));
    f.x() *= h;
    f.y() *= h;
    norm = mag / n * std::sqrt(h * h * (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z());
  }
  return f;
}

}  // namespace

// point_force() for the voxels of the columns (q - on_cube = (dx, dy, dz) at distance n > 0,
// clearance n - radius), with the same operations in the same order, element-wise.
void OnlineApfSource::point_forces(const Eigen::Map<Eigen::ArrayXd>& n, const Eigen::Map<Eigen::ArrayXd>& dx,
                                  const Eigen::Map<Eigen::ArrayXd>& dy, const Eigen::Map<Eigen::ArrayXd>& dz,
                                  Eigen::Map<Eigen::ArrayXd>& fx, Eigen::Map<Eigen::ArrayXd>& fy,
                                  Eigen::Map<Eigen::ArrayXd>& fz, Eigen::Map<Eigen::ArrayXd>& fn) const noexcept {
  const double eta0 = p_.repulsive.eta0_m, k_r = p_.repulsive.k_r, eta_min = p_.eta_min_m;
  const double inv_eta0 = 1.0 / eta0;
  // planning::repulsive_magnitude (eq. 20), then point_force's zero cases: n <= 1e-12.
  // fn holds the clamped clearance e, then 1/e - 1/eta0, then the magnitude.
  fn = (n - p_.vehicle_radius_m < eta_min).select(eta_min, n - p_.vehicle_radius_m);
  fx = 1.0 / fn - inv_eta0;  // s
  if (p_.repulsive.gamma == 3)
    fy = k_r / (fn * fn) * (fx * fx);
  else
    fy = k_r / (fn * fn) * fx;
  fn = (n - p_.vehicle_radius_m > eta0 || fx <= 0.0 || n <= 1e-12).select(0.0, fy);  // mag
  fz = fn / n;  // mag / n
  fx = fz * dx;
  fy = fz * dy;
  // The horizontal part faded for voxels below the vehicle (point_force), dz_below = -dz.
  if (std::isfinite(p_.below_end_m)) {
    const double start = p_.below_start_m, span = p_.below_end_m - p_.below_start_m;
    for (Eigen::Index i = 0; i < n.size(); ++i) {
      const double dz_below = -dz(i);
      if (!(dz_below > start) || fn(i) == 0.0) continue;
      const double h = fade((dz_below - start) / span);
      fx(i) *= h;
      fy(i) *= h;
      fn(i) = fn(i) / n(i) * std::sqrt(h * h * (dx(i) * dx(i) + dy(i) * dy(i)) + dz(i) * dz(i));
    }
  }
  fz = fz * dz;
}

OnlineApfSource::OnlineApfSource(const mapping::OccupancyMap& map, const OnlineApfParams& params)
    : map_(&map), p_(params) {
  p_.validate();
  centers_.reserve(p_.reserve_voxels);
  orders_.reserve(p_.reserve_voxels);
}

OnlineRepulsion OnlineApfSource::query(const Eigen::Vector3d& q) const noexcept {
  OnlineRepulsion r;
  if (!q.allFinite()) return r;
  const double res = map_->params().resolution_m;
  const double half = 0.5 * res;
  const double reach = p_.repulsive.eta0_m + p_.vehicle_radius_m;
  const double ground_z = -p_.ground_clearance_m;

  if (p_.mode == OnlineRepulsionMode::kNearest) {
    const mapping::NearestOccupied n = map_->nearest_occupied(q, reach + half);
    if (n.found && n.center_m.z() <= ground_z) {
      r.voxels_in_range = r.voxels_used = 1;
      r.min_eta_m = n.distance_m - p_.vehicle_radius_m;
      r.nearest_m = n.point_m;
      r.inside = n.distance_m == 0.0;
      // Inside a cube the nearest point is q itself: leave away from the voxel's centre.
      const Eigen::Vector3d from = r.inside ? n.center_m : n.point_m;
      double norm = 0.0;
      r.raw = point_force(q, from, (q - from).norm(), r.min_eta_m, n.point_m.z() - q.z(), p_, norm);
      r.filtered = r.raw;
      return r;
    }
    if (!n.found) return r;
    // The nearest voxel is ground (a map built without ground rejection): fall through to the
    // scan below and keep only its nearest non-ground cube.
  }

  // The neighbourhood walk, reused while the map is unchanged and q stays within the margin
  // it was taken with (the planner runs faster than the lidar: most cycles skip the walk).
  const std::size_t changes = map_->occupancy_changes();
  // A voxel cube within reach of q has its centre within reach + half sqrt(3) (the cube's
  // circumradius): the walk lists voxels by centre.
  const double walk_radius = reach + half * std::sqrt(3.0) + p_.walk_margin_m;
  bool walk = p_.walk_margin_m == 0.0 || !has_walk_ || !((q - walk_q_).norm() <= p_.walk_margin_m);
  if (!walk && synced_changes_ != changes) walk = !patch_walk(changes, walk_radius);
  if (walk) {
    map_->occupied_within(q, walk_radius, centers_);
    orders_.clear();
    for (const Eigen::Vector3d& c : centers_) orders_.push_back(map_->voxel_order(c));
    walk_q_ = q;
    has_walk_ = true;
    synced_changes_ = changes;
    ++walks_;
  }
  // The voxels in reach, in walk order, as columns (d2, q - on_cube) of the scratch: their
  // forces are then worked out column-wise, two at a time in SIMD registers (the per-voxel
  // law is four divisions and two square roots), and summed in the walk's order, so that
  // the sum is the one point_force() gives voxel by voxel, bit for bit.
  const double reach2 = reach * reach;
  const std::size_t cap = centers_.size();
  if (scratch_.size() < kScratchColumns * cap) scratch_.resize(std::max(kScratchColumns * cap, 2 * scratch_.size()));
  if (in_reach_.size() < cap) in_reach_.resize(std::max(cap, 2 * in_reach_.size()));
  double* const col = scratch_.data();
  const auto column = [&](int j) { return col + static_cast<std::size_t>(j) * cap; };
  double *d2 = column(0), *dx = column(1), *dy = column(2), *dz = column(3);
  std::size_t m = 0;
  for (std::size_t k = 0; k < cap; ++k) {
    const Eigen::Vector3d& c = centers_[k];
    if (c.z() > ground_z) continue;  // ground is never an obstacle
    // The voxel is the cube around its centre: distance and direction to its nearest point.
    const Eigen::Vector3d on_cube = nearest_on_voxel(q, c, half);
    const Eigen::Vector3d d = q - on_cube;
    const double dist2 = d.squaredNorm();
    if (dist2 > reach2) continue;  // beyond eta_0 (or only in the walk's margin)
    in_reach_[m] = static_cast<std::uint32_t>(k);
    d2[m] = dist2, dx[m] = d.x(), dy[m] = d.y(), dz[m] = d.z();
    ++m;
  }
  r.voxels_in_range = m;
  if (m == 0) return r;
  using Column = Eigen::Map<Eigen::ArrayXd>;
  const Eigen::Index n_m = static_cast<Eigen::Index>(m);
  Column D2(d2, n_m), DX(dx, n_m), DY(dy, n_m), DZ(dz, n_m), N(column(4), n_m);
  N = D2.sqrt();
  // The nearest voxel: the first of the smallest distance, as a scan in walk order finds it.
  std::size_t nearest = 0;
  for (std::size_t k = 1; k < m; ++k)
    if (N(static_cast<Eigen::Index>(k)) < N(static_cast<Eigen::Index>(nearest))) nearest = k;
  const double best = N(static_cast<Eigen::Index>(nearest));
  const Eigen::Vector3d best_center = centers_[in_reach_[nearest]];
  const Eigen::Vector3d best_point = nearest_on_voxel(q, best_center, half);

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_norm = 0.0, max_norm = 0.0;
  if (p_.mode != OnlineRepulsionMode::kNearest) {
    Column FX(column(5), n_m), FY(column(6), n_m), FZ(column(7), n_m), FN(column(8), n_m);
    point_forces(N, DX, DY, DZ, FX, FY, FZ, FN);
    for (std::size_t k = 0; k < m; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      Eigen::Vector3d f(FX(i), FY(i), FZ(i));
      double fn = FN(i);
      if (!(D2(i) > 0.0)) {  // q inside the cube: away from its centre
        const Eigen::Vector3d& c = centers_[in_reach_[k]];
        f = point_force(q, c, (q - c).norm(), -p_.vehicle_radius_m, 0.0, p_, fn);
      }
      sum += f;
      sum_norm += fn;
      max_norm = std::max(max_norm, fn);
    }
  }
  r.voxels_used = r.voxels_in_range;
  if (r.voxels_used == 0) return r;
  r.min_eta_m = best - p_.vehicle_radius_m;
  r.nearest_m = best_point;
  r.inside = best == 0.0;

  switch (p_.mode) {
    case OnlineRepulsionMode::kPointSum:
      r.raw = sum;
      break;
    case OnlineRepulsionMode::kAreaWeighted:
      r.raw = (res * res / p_.reference_area_m2) * sum;
      break;
    case OnlineRepulsionMode::kNormalisedSum:
      r.raw = sum_norm > 0.0 ? Eigen::Vector3d((max_norm / sum_norm) * sum) : Eigen::Vector3d::Zero();
      break;
    case OnlineRepulsionMode::kNearest: {
      const Eigen::Vector3d from = best > 0.0 ? best_point : best_center;
      double norm = 0.0;
      r.raw = point_force(q, from, (q - from).norm(), r.min_eta_m, best_point.z() - q.z(), p_, norm);
      break;
    }
  }
  r.filtered = r.raw;
  return r;
}

// Applies the map's changes since the walk to it: what a fresh walk from walk_q_ would list.
// False if the map no longer remembers them all.
bool OnlineApfSource::patch_walk(std::size_t changes, double walk_radius_m) const noexcept {
  const double r2 = walk_radius_m * walk_radius_m;  // occupied_within()'s own test
  for (std::size_t i = synced_changes_; i != changes; ++i) {
    const OccupancyChange* c = map_->occupancy_change(i);
    if (!c) return false;
    if (!((c->center_m - walk_q_).squaredNorm() <= r2)) continue;
    const auto at = std::lower_bound(orders_.begin(), orders_.end(), c->order);
    const bool listed = at != orders_.end() && *at == c->order;
    const auto k = at - orders_.begin();
    if (c->occupied && !listed) {
      centers_.insert(centers_.begin() + k, c->center_m);
      orders_.insert(at, c->order);
    } else if (!c->occupied && listed) {
      centers_.erase(centers_.begin() + k);
      orders_.erase(at);
    }
  }
  synced_changes_ = changes;
  return true;
}

const OnlineRepulsion& OnlineApfSource::update(const Eigen::Vector3d& q, double dt_s) noexcept {
  const Eigen::Vector3d previous = last_.filtered;
  const bool had_state = has_filter_state_;
  last_ = query(q);  // filtered = raw: the first cycle starts from the raw value, not from zero
  last_q_ = q;
  has_filter_state_ = true;
  if (had_state && !(dt_s > 0.0)) {
    last_.filtered = previous;
  } else if (had_state) {
    Eigen::Vector3d f = last_.raw;
    if (p_.smoothing_time_constant_s > 0.0)
      f = previous + (1.0 - std::exp(-dt_s / p_.smoothing_time_constant_s)) * (last_.raw - previous);
    Eigen::Vector3d step = f - previous;
    const double max_step = p_.max_rate_per_s * dt_s;
    const double sn = step.norm();
    if (sn > max_step) step *= max_step / sn;
    last_.filtered = previous + step;
  }
  const double n = last_.filtered.norm();
  if (n > p_.max_force) last_.filtered *= p_.max_force / n;
  // With no voxel in range the low-pass decays geometrically toward zero and would reach
  // subnormal numbers (1e-310 after ~70 s): slow arithmetic in the loop and unreadable to most
  // CSV readers. A force below 1e-12 is no force.
  if (n < 1e-12) last_.filtered.setZero();
  return last_;
}

void OnlineApfSource::reset() noexcept {
  has_walk_ = false;
  last_ = OnlineRepulsion{};
  last_q_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  has_filter_state_ = false;
}

void OnlineApfSource::emit(const OnlineRepulsion& r, const Eigen::Vector3d& f, RepulsionAccumulator& acc) const noexcept {
  if (std::isfinite(r.min_eta_m)) acc.report_clearance(r.min_eta_m, r.inside);  // the map as one obstacle
  acc.add_force(f);
}

void OnlineApfSource::operator()(const Eigen::Vector3d& q, RepulsionAccumulator& acc) const noexcept {
  if (has_filter_state_ && q == last_q_) {
    emit(last_, last_.filtered, acc);
    return;
  }
  const OnlineRepulsion r = query(q);
  emit(r, r.raw, acc);
}

}  // namespace geoflight::mapping
