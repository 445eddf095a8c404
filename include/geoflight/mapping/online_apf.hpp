#pragma once
// The online APF of section VII-B: the repulsion of eqs. (19)-(22) computed from an
// occupancy map built from lidar scans while flying (the planner never sees the true world).
//
// Every occupied voxel within eta_0 is an obstacle point of its own, at the point of its cube
// nearest to the vehicle: eta = |q - p| - vehicle radius. The cube, not its centre: a planar
// lidar flown level maps a one-voxel band whose centres lie up to half a voxel above or below
// the vehicle; with centres, every point force gets a vertical part of the same sign, which
// the attraction toward a goal at the same altitude barely opposes (k_a dz / |e|), and the
// vehicle crept up the walls it was held off by (it climbed over the city's gas station). The
// cube's nearest point is level with the vehicle whenever the band spans its altitude, and it
// is the conservative distance (never more than the centre's).
// Repulsion modes (OnlineRepulsionMode):
//  - kPointSum: the paper's online rule, the point forces summed. Its size
//    is the voxel count times a point's force: it grows as the resolution shrinks (x8 from
//    0.2 m to 0.1 m for a surface seen from several heights) and is huge near a dense wall.
//  - kAreaWeighted: the same sum, each voxel weighted by resolution^2 / reference_area_m2, so
//    that a surface of voxels approximates (1 / A_ref) times the surface integral of eq. (20).
//    Resolution-independent for surfaces mapped over their whole height, but a planar lidar
//    flown level maps a one-voxel band (a line), whose weight still scales with resolution.
//  - kNormalisedSum (default): F = max_i |f_i| * (sum_i f_i) / (sum_i |f_i|). The magnitude is
//    the nearest point's (what the offline planner's nearest-point-per-obstacle gives), the
//    direction is the paper's smooth average over all points, and the coherence factor
//    |sum f_i| / sum |f_i| in [0, 1] lets opposite walls cancel as in the sum. Both factors are
//    ratios of sums that converge as the resolution shrinks: the force does not depend on
//    resolution, voxel count or whether a surface is a band or a plane, and is never larger than
//    one point's. Every f_i vanishes at eta_0, so voxels entering or leaving the range add no step.
//  - kNearest: one obstacle, the nearest occupied voxel cube (OccupancyMap::nearest_occupied),
//    eta = distance to the cube - vehicle radius: the "one obstacle at a time" of section IV-B.
//
// Shaping applied per voxel in every mode:
//  - ground: voxels whose centre has z > -ground_clearance_m are never obstacles (the map
//    already rejects ground hits; this guards maps built with other settings);
//  - climbing over (the spikes of section VII-B, fig. 36): once the vehicle rises above an
//    obstacle, its oscillations tilt the planar lidar onto the obstacle's top and the map gains
//    close points of a horizontal surface seen only partly, whose point forces have a large
//    horizontal part that appears suddenly and pushes the vehicle back off the obstacle it is
//    passing. A surface lying entirely below the vehicle's sphere cannot be hit by horizontal
//    motion, only by descending: so for voxels whose cube top lies more than below_start_m
//    below the vehicle's centre the horizontal part of f_i is faded out (smoothly, to zero at
//    below_end_m) while the vertical, upward part is kept in full. Defaults: start = vehicle
//    radius + one voxel, end = start + 0.3 m. The roof still holds the vehicle off from below;
//    it no longer kicks it sideways.
//    The rest of the paper's spikes came from points that flickered in and out of each scan
//    (their repulsion used the current scan only). The map keeps what it has seen, so here the
//    remaining jumps are voxels newly mapped close by; the low-pass below takes them out (a
//    wobbling climb over obs_1: max |dF_rep| per 10 ms step 0.19 unfiltered, 0.009 at 50 ms).
// Filtering over time (update(), once per planner cycle):
//  - a first-order low-pass on F_rep, F_f += (1 - exp(-dt / tau)) (F_raw - F_f), tau =
//    smoothing_time_constant_s (0: off); it starts at the first raw value, not at zero (a
//    vehicle starting next to a wall must be repelled at once);
//  - optionally a rate limit |dF_f/dt| <= max_rate_per_s and a cap |F_f| <= max_force (both off
//    by default: they delay the barrier when closing in fast, and the normalised mode is bounded
//    by one point's force anyway).
//
// Per planner cycle (e.g. 100 Hz), at the position the planner uses (the runner's p_d):
//     online.update(q, dt);          // one map query, filter advanced
//     apf.step(q, dt, online);       // DynamicApf; operator() emits the filtered force at q
// or, with the local-minimum escape of local_minimum.hpp wrapped around it:
//     online.update(q, dt);
//     escape.update(q, apf.goal(), dt);
//     apf.step(q, dt, escape);
// Per lidar scan: map.insert_scan(scan) (the source holds a const reference to the map).
// operator() at another point than the last update()'s (e.g. a probe) queries the map afresh
// and emits the unfiltered force there. No call allocates once the voxel buffer has grown to
// the largest neighbourhood seen (reserve_voxels at construction). The map's range walk (about
// 60 % of a query's cost) is redone only when q moved by walk_margin_m: in between, the voxels
// that became occupied or free (OccupancyMap::occupancy_change) are inserted into or erased
// from it in the walk's own order, so every query sums the same voxels in the same order as a
// fresh walk would, to the bit.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "geoflight/mapping/occupancy_map.hpp"
#include "geoflight/planning/apf.hpp"

namespace geoflight::mapping {

// The planner's vocabulary: this source feeds planning::total_force like any other.
using planning::kDefaultEtaMin_m;
using planning::ObstacleInfluence;
using planning::RepulsionAccumulator;
using planning::RepulsiveParams;

enum class OnlineRepulsionMode { kPointSum, kAreaWeighted, kNormalisedSum, kNearest };

const char* to_string(OnlineRepulsionMode m) noexcept;

struct OnlineApfParams {
  RepulsiveParams repulsive{0.05, 5.5, 3};  ///< k_r, eta_0, gamma for every voxel (the city run)
  double vehicle_radius_m = 0.25;
  OnlineRepulsionMode mode = OnlineRepulsionMode::kNormalisedSum;
  double reference_area_m2 = 0.01;   ///< kAreaWeighted: A_ref; 0.01 = one 0.1 m voxel face
  double eta_min_m = kDefaultEtaMin_m;
  double ground_clearance_m = 0.15;  ///< voxels with centre z > -this are ground
  double below_start_m = 0.35;       ///< horizontal part of f_i faded for voxels this far below...
  double below_end_m = 0.65;         ///< ... down to zero this far below (infinite: no fade)
  double smoothing_time_constant_s = 0.05;  ///< tau of the low-pass on F_rep; 0: off
  double max_rate_per_s = std::numeric_limits<double>::infinity();  ///< |dF_rep/dt| limit
  double max_force = std::numeric_limits<double>::infinity();       ///< |F_rep| cap
  std::size_t reserve_voxels = 32768;
  /// The map's range walk is reused (and patched with the map's changes) while q moved less
  /// than this (it is taken this much wider); 0 walks on every query. The force does not
  /// depend on it, only the cost. city.yaml's mean query: 0.2 m 180 us (a walk every third
  /// query), 1 m 70 us, 2 m 105 us (the sum visits more voxels than it walks less).
  double walk_margin_m = 1.0;

  void validate() const;  ///< throws std::invalid_argument
};

/// One evaluation of the online repulsion.
struct OnlineRepulsion {
  Eigen::Vector3d raw = Eigen::Vector3d::Zero();       ///< shaped, unfiltered F_rep at q
  Eigen::Vector3d filtered = Eigen::Vector3d::Zero();  ///< after update()'s filter (= raw in query())
  double min_eta_m = std::numeric_limits<double>::infinity();  ///< clearance to the nearest non-ground voxel cube
  Eigen::Vector3d nearest_m = Eigen::Vector3d::Zero();  ///< the nearest point of that voxel's cube
  bool inside = false;                ///< q lies in an occupied voxel
  std::size_t voxels_in_range = 0;    ///< non-ground voxels whose cube lies within eta_0 + radius
  std::size_t voxels_used = 0;        ///< the same (kNearest through nearest_occupied: 1)
};

class OnlineApfSource {
 public:
  /// Keeps a reference to the map, which must outlive the source. Throws on bad parameters.
  OnlineApfSource(const mapping::OccupancyMap& map, const OnlineApfParams& params);

  /// The force at q from the map as it is now, without the time filter (filtered = raw).
  OnlineRepulsion query(const Eigen::Vector3d& q) const noexcept;

  /// One planner cycle: query at q and advance the filter by dt_s (dt_s <= 0: no filter step).
  const OnlineRepulsion& update(const Eigen::Vector3d& q, double dt_s) noexcept;

  /// The source interface of apf_planner.hpp. At the point of the last update() it adds the
  /// filtered force (RepulsionAccumulator::add_force); elsewhere a fresh, unfiltered query.
  /// Reports the true clearance and inside flag (report_clearance): count() grows by one, the
  /// map counting as one obstacle, not by the voxel count.
  void operator()(const Eigen::Vector3d& q, RepulsionAccumulator& acc) const noexcept;

  /// Forgets the filter state (a new flight).
  void reset() noexcept;

  const OnlineRepulsion& last() const noexcept { return last_; }
  const OnlineApfParams& params() const noexcept { return p_; }
  const mapping::OccupancyMap& map() const noexcept { return *map_; }
  std::size_t buffer_capacity() const noexcept { return centers_.capacity(); }
  std::size_t map_walks() const noexcept { return walks_; }  ///< range walks done so far

 private:
  void emit(const OnlineRepulsion& r, const Eigen::Vector3d& f, RepulsionAccumulator& acc) const noexcept;

  const mapping::OccupancyMap* map_;
  OnlineApfParams p_;
  bool patch_walk(std::size_t changes, double walk_radius_m) const noexcept;
  void point_forces(const Eigen::Map<Eigen::ArrayXd>& n, const Eigen::Map<Eigen::ArrayXd>& dx,
                    const Eigen::Map<Eigen::ArrayXd>& dy, const Eigen::Map<Eigen::ArrayXd>& dz,
                    Eigen::Map<Eigen::ArrayXd>& fx, Eigen::Map<Eigen::ArrayXd>& fy, Eigen::Map<Eigen::ArrayXd>& fz,
                    Eigen::Map<Eigen::ArrayXd>& fn) const noexcept;

  // The last range walk in the map's voxel order, kept up to date with the map's changes
  // and reused by every query (not thread-safe: one source per thread).
  mutable std::vector<Eigen::Vector3d> centers_;
  mutable std::vector<std::uint64_t> orders_;  // voxel_order() of centers_, increasing
  mutable Eigen::Vector3d walk_q_ = Eigen::Vector3d::Zero();
  mutable bool has_walk_ = false;
  mutable std::size_t synced_changes_ = 0;  // the map's occupancy_changes() centers_ includes
  mutable std::size_t walks_ = 0;
  // The voxels in reach of a query, column by column (distance^2, q - on_cube, distance,
  // force, |force|), and their indices in centers_; sized with centers_.
  static constexpr std::size_t kScratchColumns = 9;
  mutable std::vector<double> scratch_;
  mutable std::vector<std::uint32_t> in_reach_;
  OnlineRepulsion last_{};
  Eigen::Vector3d last_q_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool has_filter_state_ = false;
};

}  // namespace geoflight::mapping
