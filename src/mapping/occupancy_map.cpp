#include "geoflight/mapping/occupancy_map.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "log_odds_bricks.hpp"

namespace geoflight::mapping {

namespace {

void validate(const OccupancyMapParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("OccupancyMapParams: " + what); };
  auto finite_positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!finite_positive(p.resolution_m)) fail("resolution_m must be positive");
  if (!finite_positive(p.insert_max_range_m)) fail("insert_max_range_m must be positive");
  if (!(p.clear_range_m >= 0.0) || !std::isfinite(p.clear_range_m)) fail("clear_range_m must be >= 0");
  if (p.clear_every_n_scans < 0) fail("clear_every_n_scans must be >= 0 (0: never clear)");
  if (!(p.clear_stop_short_m >= 0.0) || !std::isfinite(p.clear_stop_short_m)) fail("clear_stop_short_m must be >= 0");
  if (!(p.ground_clearance_m >= 0.0) || !std::isfinite(p.ground_clearance_m)) fail("ground_clearance_m must be >= 0");
  if (!(p.prob_hit > 0.5 && p.prob_hit < 1.0)) fail("prob_hit must lie in (0.5, 1)");
  if (!(p.prob_miss > 0.0 && p.prob_miss < 0.5)) fail("prob_miss must lie in (0, 0.5)");
  if (!(p.clamp_min > 0.0 && p.clamp_min < p.occupancy_threshold && p.occupancy_threshold < p.clamp_max &&
        p.clamp_max < 1.0))
    fail("need 0 < clamp_min < occupancy_threshold < clamp_max < 1");
}

octomap::point3d to_point3d(const Eigen::Vector3d& v) noexcept {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

constexpr int kDepth = 16;                    // octomap's fixed tree depth
constexpr std::int64_t kCenterKey = 1 << 15;  // key of the voxel whose lower corner is 0

// The voxel's position in a depth-first walk of the octree: at depth d the child index is
// bit (15 - d) of x, y and z as bits 0, 1 and 2 (octomap's computeChildIdx), so sorting by
// this code orders voxels as the tree nests them.
std::uint64_t morton(const octomap::OcTreeKey& k) noexcept { return detail::morton3(k[0], k[1], k[2]); }

// The voxels a clearing ray crosses, the origin's included and the end point's excluded:
// the 3D DDA of Amanatides and Woo in exactly octomap's arithmetic (OcTreeBaseImpl::
// computeRayKeys: float end points and direction, double crossings), so that the map clears
// the voxels octomap would (test_map_octree.cpp compares the trees), without filling a KeyRay.
// Nothing is visited if an end leaves the map or both lie in one voxel.
template <class Visit>
void trace_ray(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end, Visit&& visit) {
  octomap::OcTreeKey key, key_end;
  if (!tree.coordToKeyChecked(origin, key) || !tree.coordToKeyChecked(end, key_end) || key == key_end) return;
  visit(std::uint32_t{key[0]}, std::uint32_t{key[1]}, std::uint32_t{key[2]});
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double res = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(key[i]);  // the voxel's face the ray leaves through
      border += static_cast<float>(step[i] * res * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = res / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The crossing loop in scalars (an indexed t_max[dim] or key[dim] goes through memory every
  // step); the same comparisons, additions and stops as above, axis by axis. (A branchless
  // axis choice, masks instead of the if/else, was slower: 236 against 167 us for the fastest
  // of six gazebo_online runs each, 2026-12-17, over 887e090's map: the three conditional
  // additions lengthen the chain from one crossing to the next.)
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const std::uint32_t ex = key_end[0], ey = key_end[1], ez = key_end[2];
  std::uint32_t kx = key[0], ky = key[1], kz = key[2];
  for (;;) {
    if (tx < ty && tx < tz) {
      kx = (kx + static_cast<std::uint32_t>(step[0])) & 0xFFFFu;  // key_type arithmetic
      tx += t_delta[0];
    } else if (!(tx < ty) && ty < tz) {
      ky = (ky + static_cast<std::uint32_t>(step[1])) & 0xFFFFu;
      ty += t_delta[1];
    } else {
      kz = (kz + static_cast<std::uint32_t>(step[2])) & 0xFFFFu;
      tz += t_delta[2];
    }
    if (kx == ex && ky == ey && kz == ez) return;
    // Past the end without meeting its voxel (rounding): stop, as octomap does.
    if (std::min(std::min(tx, ty), tz) > length) return;
    visit(kx, ky, kz);
  }
}

// A voxel's centre from its key: the one formula of the occupied walk and the change log, so
// that a patched walk holds the very centres a fresh one lists.
Eigen::Vector3d key_center(std::int64_t x, std::int64_t y, std::int64_t z, double res) noexcept {
  return Eigen::Vector3d(static_cast<double>(x - kCenterKey) + 0.5, static_cast<double>(y - kCenterKey) + 0.5,
                         static_cast<double>(z - kCenterKey) + 0.5) *
         res;
}

// One voxel whose log-odds changed since the octree was last written, with its value now.
struct VoxelChange {
  std::uint64_t order;  // morton(key)
  octomap::OcTreeKey key;
  float log_odds;
};

// Writes sorted changes [first, last) under `node` at `depth` the way octomap's non-lazy
// updateNode writes them one by one (creating children, expanding pruned nodes, pruning and
// taking the maximum of the children on the way back up), visiting each inner node once.
// The leaves end with the same values and the tree with the same shape as after the
// sequence of single updates: each voxel changes once, and pruning only depends on the
// final values under a node.
void write_changes(octomap::OcTree& tree, octomap::OcTreeNode* node, bool just_created, int depth,
                   const VoxelChange* first, const VoxelChange* last) {
  if (depth == kDepth) {
    node->setLogOdds(first->log_odds);
    return;
  }
  const int shift = 3 * (kDepth - 1 - depth);
  while (first != last) {
    const unsigned pos = static_cast<unsigned>((first->order >> shift) & 7u);
    const VoxelChange* end = first;
    while (end != last && ((end->order >> shift) & 7u) == pos) ++end;
    bool created = false;
    if (!tree.nodeChildExists(node, pos)) {
      if (!tree.nodeHasChildren(node) && !just_created) {
        tree.expandNode(node);  // a pruned block: its eight children take its value
      } else {
        tree.createNodeChild(node, pos);
        created = true;
      }
    }
    write_changes(tree, tree.getNodeChild(node, pos), created, depth + 1, first, end);
    first = end;
  }
  if (!tree.pruneNode(node)) node->updateOccupancyChildren();
}

// Depth-first walk over the occupied voxels whose cube meets the ball (q, radius). Inner
// node occupancy is the maximum of the children's (the map updates with lazy_eval off),
// so a node that is not occupied has no occupied voxel under it. `radius` may shrink
// while walking (branch and bound). Pruned leaves are expanded into their voxels.
template <class Visit>
class OccupiedWalker {
 public:
  OccupiedWalker(const octomap::OcTree& tree, const Eigen::Vector3d& q, double& radius, Visit& visit)
      : tree_(tree), res_(tree.getResolution()), q_(q), radius_(radius), visit_(visit) {}

  void run() {
    const octomap::OcTreeNode* root = tree_.getRoot();
    if (root) recurse(root, 0, 0, 0, std::int64_t{1} << kDepth);
  }

 private:
  // Squared distance from q to the key box [b, b + size) in each axis.
  double box_distance2(std::int64_t bx, std::int64_t by, std::int64_t bz, std::int64_t size) const {
    const std::int64_t b[3] = {bx, by, bz};
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double lo = static_cast<double>(b[k] - kCenterKey) * res_;
      const double hi = lo + static_cast<double>(size) * res_;
      const double e = q_[k] < lo ? lo - q_[k] : (q_[k] > hi ? q_[k] - hi : 0.0);
      d2 += e * e;
    }
    return d2;
  }

  void recurse(const octomap::OcTreeNode* node, std::int64_t bx, std::int64_t by, std::int64_t bz, std::int64_t size) {
    if (!tree_.isNodeOccupied(node)) return;
    if (box_distance2(bx, by, bz, size) > radius_ * radius_) return;
    if (!tree_.nodeHasChildren(node)) {
      block(bx, by, bz, size);
      return;
    }
    const std::int64_t half = size / 2;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree_.nodeChildExists(node, i)) continue;
      // octomap's child index: bit 0 is x, bit 1 is y, bit 2 is z.
      recurse(tree_.getNodeChild(node, i), bx + ((i & 1u) ? half : 0), by + ((i & 2u) ? half : 0),
              bz + ((i & 4u) ? half : 0), half);
    }
  }

  // A leaf of `size` voxels a side, all occupied (a pruned block when size > 1): its voxels
  // near the ball, in the order the unpruned tree would give them, so that a walk's order
  // does not depend on pruning (OnlineApfSource patches a walk by that order).
  void block(std::int64_t bx, std::int64_t by, std::int64_t bz, std::int64_t size) {
    if (box_distance2(bx, by, bz, size) > radius_ * radius_) return;
    if (size == 1) {
      visit_(center(bx, by, bz));
      return;
    }
    const std::int64_t half = size / 2;
    for (unsigned i = 0; i < 8; ++i)
      block(bx + ((i & 1u) ? half : 0), by + ((i & 2u) ? half : 0), bz + ((i & 4u) ? half : 0), half);
  }

  Eigen::Vector3d center(std::int64_t x, std::int64_t y, std::int64_t z) const { return key_center(x, y, z, res_); }

  const octomap::OcTree& tree_;
  const double res_;
  const Eigen::Vector3d q_;
  double& radius_;
  Visit& visit_;
};

template <class Visit>
void walk_occupied(const octomap::OcTree& tree, const Eigen::Vector3d& q, double& radius, Visit visit) {
  OccupiedWalker<Visit>(tree, q, radius, visit).run();
}

}  // namespace

// The octree is written lazily: a scan updates the bricks and lists the voxels it changed,
// and the octree receives their values when it is next read (a query, octree(), the end of
// a flight). The result is the octree that writing each scan at once gives, because with
// lazy_eval off and pruning after every update, octomap's tree is a function of the known
// voxels and their values alone (every collapsible node collapsed, every inner node the
// maximum of its children). The planner reads the octree only when it walks a new
// neighbourhood (online_apf.cpp: about once a metre flown), so a voxel that a few scans in
// a row clear is written once, not once a scan: on gazebo_online.yaml the map update a scan
// fell from 316-343 us to 138-187 us (docs/performance.md, 2026-12-17 22:08 UTC).
struct OccupancyMap::Impl {
  OccupancyMapParams params;
  std::shared_ptr<octomap::OcTree> tree;  // shared with fcl::OcTree
  detail::LogOddsBricks cells;     // every known voxel's log-odds; the tree's once `changes` is written
  std::vector<VoxelChange> changes;  // the pending voxels in Morton order, while the tree is written
  std::mutex write_mutex;            // concurrent queries of a map: one writes, the others wait
  float hit_log = 0.f, miss_log = 0.f, clamp_min_log = 0.f, clamp_max_log = 0.f, occupied_log = 0.f;
  // The last kRememberedChanges changes of the occupied set, a ring indexed by change number.
  static constexpr std::size_t kRememberedChanges = std::size_t{1} << 16;
  std::vector<OccupancyChange> occupancy_log = std::vector<OccupancyChange>(kRememberedChanges);
  std::size_t occupancy_changes = 0;
  std::size_t scans = 0;     // lidar scans: the clearing schedule counts these
  std::size_t revision = 0;  // every change, for caches of the map's contents

  void configure() {
    tree->setProbHit(params.prob_hit);
    tree->setProbMiss(params.prob_miss);
    tree->setClampingThresMin(params.clamp_min);
    tree->setClampingThresMax(params.clamp_max);
    tree->setOccupancyThres(params.occupancy_threshold);
    hit_log = tree->getProbHitLog();
    miss_log = tree->getProbMissLog();
    clamp_min_log = tree->getClampingThresMinLog();
    clamp_max_log = tree->getClampingThresMaxLog();
    occupied_log = tree->getOccupancyThresLog();
  }

  // One update of voxel k by this scan, once per scan: the first visit wins (hits are
  // visited before the clearing rays, so a voxel hit in a scan is never cleared by it).
  // octomap's arithmetic (OccupancyOcTreeBase::updateNodeLogOdds) in float: add, then clamp.
  void visit_voxel(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool hit) {
    detail::LogOddsBricks::Cell c;
    if (cells.first_visit(x, y, z, hit, c))
      update_voxel(c, octomap::OcTreeKey(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                         static_cast<octomap::key_type>(z)), hit);
  }
  void update_voxel(const detail::LogOddsBricks::Cell& c, const octomap::OcTreeKey& k, bool hit) {
    const float now = *c.log_odds;
    const float old = std::isnan(now) ? 0.f : now;  // a new node starts at 0
    float v = old + (hit ? hit_log : miss_log);
    if (v < clamp_min_log) v = clamp_min_log;
    if (v > clamp_max_log) v = clamp_max_log;
    c.set_clamped_free(v == clamp_min_log);
    if (v == now) return;  // at its clamp: octomap's early abort, nothing changes
    record_change(c, k, v);
  }
  __attribute__((noinline)) void record_change(const detail::LogOddsBricks::Cell& c, const octomap::OcTreeKey& k,
                                               float v) {
    float& log_odds = *c.log_odds;
    const bool was_occupied = !std::isnan(log_odds) && log_odds >= occupied_log;  // isNodeOccupied
    log_odds = v;
    cells.mark_pending(c);
    if ((v >= occupied_log) != was_occupied)
      occupancy_log[occupancy_changes++ % kRememberedChanges] =
          OccupancyChange{key_center(k[0], k[1], k[2], tree->getResolution()), morton(k), !was_occupied};
  }

  // Writes the voxels changed since the last write into the octree in one depth-first pass,
  // with each voxel's value as the bricks hold it now. Every read of the tree calls this first.
  void write_changes_to_tree() noexcept {
    const std::lock_guard<std::mutex> lock(write_mutex);
    if (!cells.has_pending()) return;
    changes.clear();
    cells.take_pending([this](std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint64_t order, float v) {
      changes.push_back(VoxelChange{order,
                                    octomap::OcTreeKey(static_cast<octomap::key_type>(x),
                                                       static_cast<octomap::key_type>(y),
                                                       static_cast<octomap::key_type>(z)),
                                    v});
    });
    if (!tree->getRoot()) tree->setNodeValue(changes.front().key, changes.front().log_odds, false);  // creates the root
    write_changes(*tree, tree->getRoot(), false, 0, changes.data(), changes.data() + changes.size());
  }
  const octomap::OcTree& written_tree() noexcept {
    write_changes_to_tree();
    return *tree;
  }

  void add_ray(const Eigen::Vector3d& o, const Eigen::Vector3d& end) {
    trace_ray(*tree, to_point3d(o), to_point3d(end),
              [this](std::uint32_t x, std::uint32_t y, std::uint32_t z) { visit_voxel(x, y, z, false); });
  }
};

OccupancyMap::OccupancyMap(const OccupancyMapParams& params) : impl_(std::make_unique<Impl>()) {
  validate(params);
  impl_->params = params;
  impl_->tree = std::make_shared<octomap::OcTree>(params.resolution_m);
  impl_->configure();
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

const OccupancyMapParams& OccupancyMap::params() const noexcept { return impl_->params; }
const octomap::OcTree& OccupancyMap::octree() const noexcept { return impl_->written_tree(); }
std::size_t OccupancyMap::scans_inserted() const noexcept { return impl_->scans; }
std::size_t OccupancyMap::revision() const noexcept { return impl_->revision; }

std::size_t OccupancyMap::occupancy_changes() const noexcept { return impl_->occupancy_changes; }

const OccupancyChange* OccupancyMap::occupancy_change(std::size_t i) const noexcept {
  const Impl& m = *impl_;
  if (i >= m.occupancy_changes || m.occupancy_changes - i > Impl::kRememberedChanges) return nullptr;
  return &m.occupancy_log[i % Impl::kRememberedChanges];
}

std::uint64_t OccupancyMap::voxel_order(const Eigen::Vector3d& p) const noexcept {
  octomap::OcTreeKey k;
  return p.allFinite() && impl_->tree->coordToKeyChecked(p.x(), p.y(), p.z(), k) ? morton(k) : 0;
}

void OccupancyMap::clear() noexcept {
  // Every occupied voxel becomes unknown: beyond what the change log can tell.
  impl_->occupancy_changes += Impl::kRememberedChanges + 1;
  impl_->tree->clear();
  impl_->cells.clear();
  impl_->scans = 0;
  ++impl_->revision;
}

void OccupancyMap::insert_scan(const sensors::Scan& scan) noexcept {
  const std::size_t index = impl_->scans++;
  const OccupancyMapParams& p = impl_->params;
  const bool clearing = p.clear_every_n_scans > 0 && p.clear_range_m > 0.0 && index % p.clear_every_n_scans == 0;
  integrate(scan, clearing, clearing && p.clear_along_no_returns);
}

void OccupancyMap::insert_returns(const sensors::Scan& scan) noexcept {
  // A short-range sensor's no-return says nothing beyond its own range: only its returns clear.
  integrate(scan, impl_->params.clear_range_m > 0.0, false);
}

void OccupancyMap::integrate(const sensors::Scan& scan, bool clearing, bool clear_no_returns) noexcept {
  Impl& m = *impl_;
  const OccupancyMapParams& p = m.params;
  ++m.revision;
  const Eigen::Vector3d& o = scan.origin_world_m;
  if (!o.allFinite()) return;
  m.cells.begin_visit();
  const std::size_t n = std::min({scan.is_return.size(), scan.range_m.size(), scan.point_world_m.size(),
                                  scan.direction_world.size()});
  // Hits first: a voxel hit in this scan is never cleared by it (as octomap does).
  octomap::OcTreeKey key;
  for (std::size_t i = 0; i < n; ++i) {
    if (!scan.is_return[i]) continue;
    const Eigen::Vector3d& pt = scan.point_world_m[i];
    if (!std::isfinite(scan.range_m[i]) || !pt.allFinite()) continue;
    const bool ground = p.reject_ground && pt.z() > -p.ground_clearance_m;
    if (!ground && scan.range_m[i] <= p.insert_max_range_m && m.tree->coordToKeyChecked(to_point3d(pt), key))
      m.visit_voxel(key[0], key[1], key[2], true);
  }
  if (clearing) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& d = scan.direction_world[i];
      if (!scan.is_return[i]) {
        if (clear_no_returns && d.allFinite()) m.add_ray(o, o + p.clear_range_m * d);
        continue;
      }
      const double r = scan.range_m[i];
      if (!std::isfinite(r) || !scan.point_world_m[i].allFinite()) continue;
      const double t = std::min(p.clear_range_m, r - p.clear_stop_short_m);
      if (t > 0.0) m.add_ray(o, o + t * d);
    }
  }
}

std::size_t OccupancyMap::occupied_within(const Eigen::Vector3d& q, double radius_m,
                                          std::vector<Eigen::Vector3d>& centers) const noexcept {
  centers.clear();
  if (!q.allFinite() || !(radius_m >= 0.0) || !std::isfinite(radius_m)) return 0;
  double r = radius_m;
  const double r2 = radius_m * radius_m;
  walk_occupied(impl_->written_tree(), q, r, [&](const Eigen::Vector3d& c) {
    if ((c - q).squaredNorm() <= r2) centers.push_back(c);
  });
  return centers.size();
}

NearestOccupied OccupancyMap::nearest_occupied(const Eigen::Vector3d& q, double search_radius_m) const noexcept {
  NearestOccupied best;
  best.distance_m = std::isfinite(search_radius_m) && search_radius_m > 0.0 ? search_radius_m : 0.0;
  if (!q.allFinite() || !(search_radius_m > 0.0) || !std::isfinite(search_radius_m)) return best;
  const double h = 0.5 * impl_->params.resolution_m;
  double r = search_radius_m;
  walk_occupied(impl_->written_tree(), q, r, [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d on_cube = nearest_on_voxel(q, c, h);
    const double d = (on_cube - q).norm();
    if (d <= r && (!best.found || d < best.distance_m)) {
      best = NearestOccupied{true, d, on_cube, c};
      r = d;  // only closer voxels are of interest from now on
    }
  });
  return best;
}

Clearance OccupancyMap::fcl_clearance(const Eigen::Vector3d& q, double radius_m) const noexcept {
  Clearance out;
  out.distance_m = std::numeric_limits<double>::max();
  const octomap::OcTree& tree = impl_->written_tree();
  // FCL walks from the root and does not guard against an empty tree.
  if (!q.allFinite() || !(radius_m >= 0.0) || !tree.getRoot() || !tree.isNodeOccupied(tree.getRoot())) return out;
  try {
    auto octree = std::make_shared<fcl::OcTree<double>>(std::shared_ptr<const octomap::OcTree>(impl_->tree));
    auto sphere = std::make_shared<fcl::Sphere<double>>(radius_m);
    fcl::CollisionObject<double> map_object(octree);  // identity pose: voxels in the world frame
    fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
    tf.translation() = q;
    fcl::CollisionObject<double> sphere_object(sphere, tf);
    fcl::DistanceRequest<double> request;
    request.enable_nearest_points = true;
    request.gjk_solver_type = fcl::GST_INDEP;  // exact sphere-box distance
    fcl::DistanceResult<double> result;
    fcl::distance(&sphere_object, &map_object, request, result);
    if (result.min_distance == std::numeric_limits<double>::max()) return out;
    out.found = true;
    // FCL reports -1 for a sphere overlapping a voxel.
    out.collision = result.min_distance <= 0.0;
    out.distance_m = std::max(0.0, result.min_distance);
    // The octree is always object 1 of the result, whatever the argument order; its voxel
    // boxes are posed in the world frame, so its nearest point is a world point.
    const int k = result.o1 == octree.get() ? 0 : 1;
    out.nearest_map_point_m = result.nearest_points[k];
  } catch (...) {
    // Never throw from a query: report "no information" instead.
    out = Clearance{};
    out.distance_m = std::numeric_limits<double>::max();
  }
  return out;
}

VoxelState OccupancyMap::state(const Eigen::Vector3d& p) const noexcept {
  if (!p.allFinite()) return VoxelState::kUnknown;
  const octomap::OcTree& tree = impl_->written_tree();
  const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
  if (!node) return VoxelState::kUnknown;
  return tree.isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
}

std::size_t OccupancyMap::occupied_voxels() const noexcept {
  std::size_t n = 0;
  double r = std::numeric_limits<double>::infinity();
  walk_occupied(impl_->written_tree(), Eigen::Vector3d::Zero(), r, [&](const Eigen::Vector3d&) { ++n; });
  return n;
}

void OccupancyMap::occupied_voxel_centers(std::vector<Eigen::Vector3d>& centers) const noexcept {
  centers.clear();
  double r = std::numeric_limits<double>::infinity();
  walk_occupied(impl_->written_tree(), Eigen::Vector3d::Zero(), r, [&](const Eigen::Vector3d& c) { centers.push_back(c); });
}

Eigen::Vector3d OccupancyMap::voxel_center(const Eigen::Vector3d& p) const noexcept {
  const double res = impl_->params.resolution_m;
  return ((p.array() / res).floor() + 0.5).matrix() * res;
}

}  // namespace geoflight::mapping
