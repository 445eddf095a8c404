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
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_norm = 0.0, max_norm = 0.0;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero(), best_center = Eigen::Vector3d::Zero();
  const double reach2 = reach * reach;
  for (const Eigen::Vector3d& c : centers_) {
    if (c.z() > ground_z) continue;  // ground is never an obstacle
    // The voxel is the cube around its centre: distance and direction to its nearest point.
    const Eigen::Vector3d on_cube = q.cwiseMax((c.array() - half).matrix()).cwiseMin((c.array() + half).matrix());
    const double dist2 = (q - on_cube).squaredNorm();
    if (dist2 > reach2) continue;  // beyond eta_0 (or only in the walk's margin)
    ++r.voxels_in_range;
    const double dist = std::sqrt(dist2);
    if (dist < best) {
      best = dist;
      best_point = on_cube;
      best_center = c;
    }
    if (p_.mode == OnlineRepulsionMode::kNearest) continue;
    double fn = 0.0;
    const Eigen::Vector3d f = dist > 0.0
                                  ? point_force(q, on_cube, dist, dist - p_.vehicle_radius_m, on_cube.z() - q.z(), p_, fn)
                                  : point_force(q, c, (q - c).norm(), -p_.vehicle_radius_m, 0.0, p_, fn);
    sum += f;
    sum_norm += fn;
    max_norm = std::max(max_norm, fn);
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
