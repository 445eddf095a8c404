#pragma once
// Online occupancy map: an OctoMap octree updated from lidar scans fast enough for a 40 Hz,
// 720-beam scanner, with the range queries the online APF needs and an FCL distance for
// clearance checks.
//
// Update path (why not octomap's insertPointCloud: a full 30 m scan costs ~25 ms at 0.1 m,
// the whole 25 ms budget of one scan):
//  - every scan, each return's end point is marked occupied, once per voxel (deduplicated);
//  - free space is cleared by ray casting only every clear_every_n_scans-th scan, and only
//    up to clear_range_m from the sensor (stopping clear_stop_short_m before a hit so that
//    rays grazing a surface do not erode it); no-return beams add no points, and are
//    optionally cleared up to clear_range_m too;
//  - a voxel hit in a scan is never cleared by the same scan;
//  - each voxel changes at most once a scan, and only voxels whose log-odds change are
//    written to the octree, in one depth-first pass (a brick copy of the log-odds says
//    which: log_odds_bricks.hpp). The tree ends exactly as octomap's own non-lazy
//    updateNode() of each voxel in turn leaves it (test_map.cpp compares them leaf by leaf).
// Ground: the true world contains the ground plane, which a tilted planar lidar hits. Hits
// with z > -ground_clearance_m (NED: within ground_clearance_m of the plane z = 0, or below
// it) are ground, not obstacles: they are never marked occupied (the beam is still used
// for clearing). The price is that the lowest ground_clearance_m of every obstacle stays
// unmapped.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "geoflight/sensors/lidar.hpp"

namespace octomap {
class OcTree;
}

namespace geoflight::mapping {

struct OccupancyMapParams {
  /// 0.1 m: half the thinnest obstacles we fly near (0.2 m walls, 0.4 m poles), and a
  /// voxel-centre error (<= 0.087 m) small next to the APF's influence range (2.5 m).
  /// 0.2 m would make a 0.4 m pole up to 0.8 m wide in the map. The update path above is
  /// what keeps 0.1 m affordable.
  double resolution_m = 0.1;
  double insert_max_range_m = 30.0;  ///< returns farther than this are not marked occupied
  double clear_range_m = 6.0;        ///< free space is cleared this far from the sensor
  int clear_every_n_scans = 4;       ///< 1 clears on every scan; 0 never clears
  double clear_stop_short_m = 0.1;   ///< clearing rays end this far before their hit
  bool clear_along_no_returns = true;
  bool reject_ground = true;
  double ground_clearance_m = 0.15;  ///< hits with z > -ground_clearance_m are ground
  // OctoMap's sensor model (its defaults).
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
  double occupancy_threshold = 0.5;
};

/// The point of the voxel cube centred at c (half its side half_m) nearest to q: q itself
/// when q is inside.
inline Eigen::Vector3d nearest_on_voxel(const Eigen::Vector3d& q, const Eigen::Vector3d& c, double half_m) noexcept {
  return q.cwiseMax((c.array() - half_m).matrix()).cwiseMin((c.array() + half_m).matrix());
}

/// Nearest occupied voxel, voxels taken as solid cubes of side resolution_m.
struct NearestOccupied {
  bool found = false;             ///< false: nothing within the search radius
  double distance_m = 0.0;        ///< from q to the cube (0 if q is inside one); the search radius if !found
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();   ///< nearest point on that cube
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  ///< that voxel's centre
};

/// Result of the FCL sphere-vs-octree distance.
struct Clearance {
  bool found = false;      ///< false: the map has no occupied voxel
  bool collision = false;  ///< the sphere overlaps an occupied voxel
  double distance_m = 0.0; ///< sphere surface to nearest voxel cube; 0 in collision; DBL_MAX if !found
  Eigen::Vector3d nearest_map_point_m = Eigen::Vector3d::Zero();  ///< on the voxel (if found, no collision)
};

enum class VoxelState { kUnknown, kFree, kOccupied };

/// A voxel that became occupied, or stopped being occupied (freed; never unknown again).
struct OccupancyChange {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  std::uint64_t order = 0;  ///< its voxel_order()
  bool occupied = false;    ///< true: became occupied
};

class OccupancyMap {
 public:
  /// Throws std::invalid_argument on bad parameters.
  explicit OccupancyMap(const OccupancyMapParams& params = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// Integrates one scan (world frame points and origin, as the scanner gives them).
  /// Buffers are reused: after the first few scans this does not allocate, apart from
  /// octree nodes for newly seen space.
  void insert_scan(const sensors::Scan& scan) noexcept;
  /// Integrates the returns of another sensor (e.g. a downward altimeter): hits, and free
  /// space along each return's beam up to clear_range_m; its no-returns clear nothing and it
  /// does not advance the lidar's clearing schedule (scans_inserted()).
  void insert_returns(const sensors::Scan& scan) noexcept;

  /// Clears `centers` and fills it with the centres of occupied voxels whose centre lies
  /// within radius_m of q, in increasing voxel_order() (whether or not the tree pruned them).
  /// Returns their number. No allocation once centers has capacity.
  std::size_t occupied_within(const Eigen::Vector3d& q, double radius_m,
                              std::vector<Eigen::Vector3d>& centers) const noexcept;

  /// Nearest occupied voxel cube within search_radius_m of q (branch and bound over the
  /// octree; no allocation).
  NearestOccupied nearest_occupied(const Eigen::Vector3d& q, double search_radius_m) const noexcept;

  /// FCL distance between a sphere (q, radius_m) and the octree (fcl::OcTree, GST_INDEP,
  /// exact sphere-box distances). Several hundred microseconds at 10k voxels: for clearance
  /// checks, not for every control step. Allocates a few small FCL objects per call.
  Clearance fcl_clearance(const Eigen::Vector3d& q, double radius_m) const noexcept;

  VoxelState state(const Eigen::Vector3d& p) const noexcept;
  bool is_occupied(const Eigen::Vector3d& p) const noexcept { return state(p) == VoxelState::kOccupied; }

  /// Occupied voxels at the map resolution (pruned octree nodes count as all their voxels).
  /// Walks the occupied part of the tree: O(occupied voxels).
  std::size_t occupied_voxels() const noexcept;
  /// Centres of all occupied voxels (for tests and visualisation).
  void occupied_voxel_centers(std::vector<Eigen::Vector3d>& centers) const noexcept;

  /// Centre of the voxel containing p (for comparisons with the map's own discretisation).
  Eigen::Vector3d voxel_center(const Eigen::Vector3d& p) const noexcept;

  const OccupancyMapParams& params() const noexcept;
  /// The OctoMap itself (e.g. to save it with writeBinary); the map alone writes to it.
  const octomap::OcTree& octree() const noexcept;
  std::size_t scans_inserted() const noexcept;
  /// Changes with every insert and clear: a cache of the map's contents is valid while it is.
  std::size_t revision() const noexcept;
  /// Changes of the occupied set so far (insert and clear). A cache of occupied voxels made
  /// at count c is brought up to date by changes c, c + 1, ... (clear() jumps past them).
  std::size_t occupancy_changes() const noexcept;
  /// Change number i, or nullptr if it has not happened or is forgotten (the map keeps the
  /// last 65536).
  const OccupancyChange* occupancy_change(std::size_t i) const noexcept;
  /// The position of p's voxel in a depth-first walk of the tree (octomap's child order);
  /// occupied_within() lists voxels in increasing order. 0 outside the map.
  std::uint64_t voxel_order(const Eigen::Vector3d& p) const noexcept;
  void clear() noexcept;

 private:
  void integrate(const sensors::Scan& scan, bool clearing, bool clear_no_returns) noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace geoflight::mapping
