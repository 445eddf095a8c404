#pragma once
// Ray-cast lidar: the planar scanner of the paper's Table VII (and a multi-layer variant),
// cast with Embree against the true world as triangle meshes. One scan() per lidar period.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "geoflight/math/constants.hpp"
#include "geoflight/world/triangle_mesh.hpp"

namespace geoflight::sensors {

/// Where the sensor sits on the vehicle. The sensor frame follows the body's FRD
/// convention: x forward, y right, z down; beam azimuth a turns from x towards y
/// (clockwise seen from above, like a heading) and elevation e is positive upwards (-z).
struct LidarMount {
  Eigen::Vector3d translation_body_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_sensor_to_body = Eigen::Matrix3d::Identity();

  /// The paper's mount: 0.0455 m under the body (body +z is down), upside down, i.e.
  /// rolled by pi about the body x axis: R = diag(1, -1, -1). For a planar scan that
  /// mirrors the azimuth: sensor beam a points along body azimuth -a, so beam index order
  /// runs anticlockwise in the body; the scan plane itself is unchanged. For a multi-layer
  /// scanner it also swaps up and down (+e layers look down).
  static LidarMount paper_default();
};

struct LidarParams {
  double rate_hz = 40.0;  ///< scan rate; the runner owns time, the scanner only reports it
  int beams_per_layer = 720;
  /// Azimuth span. A full circle is taken half-open, [min, min + 2 pi): Gazebo's inclusive
  /// [-pi, pi] would cast the beam at +-pi twice. A partial span is inclusive of both ends.
  double azimuth_min_rad = -math::kPi;
  double azimuth_max_rad = math::kPi;
  /// One elevation per layer; {0} is the planar scanner.
  std::vector<double> layer_elevations_rad = {0.0};
  double range_min_m = 0.25;    ///< closer returns are dropped (no-return)
  double range_max_m = 30.0;    ///< farther returns are dropped (no-return)
  double resolution_m = 0.01;   ///< ranges are rounded to multiples of this; 0 disables
  double noise_sigma_m = 0.01;  ///< Gaussian range noise, added before rounding; 0 disables
  std::uint64_t seed = 1;
  LidarMount mount = LidarMount::paper_default();

  /// Table VII: 40 Hz, 720 beams over [-pi, pi), 0.25-30 m, 0.01 m, sigma 0.01 m.
  static LidarParams paper_planar();
  /// `layers` layers evenly over [-half_fov_rad, +half_fov_rad] (e.g. 16 over +-15 deg).
  static LidarParams multi_layer(int layers, double half_fov_rad, int beams_per_layer = 720);
  /// A downward range sensor fixed under the body (the ArDrone's ultrasonic altimeter): a cone
  /// of half angle half_cone_rad about body +z, as `rings` rings of beams_per_ring beams at
  /// elevations -(pi/2 - k half_cone_rad / rings), k = 1..rings (straight down is not a valid
  /// elevation; the innermost ring stands for it). Identity mount at the body origin.
  static LidarParams downward_cone(double half_cone_rad, int rings, int beams_per_ring, double range_max_m);
};

/// One scan, beam-indexed: beam i = layer * beams_per_layer + azimuth index. Sized once by
/// the scanner and reused: scan() never reallocates a Scan it has filled before.
struct Scan {
  Eigen::Vector3d origin_world_m = Eigen::Vector3d::Zero();         ///< sensor origin
  Eigen::Matrix3d R_sensor_to_world = Eigen::Matrix3d::Identity();  ///< at scan time
  std::vector<std::uint8_t> is_return;          ///< 1: a hit within [range_min, range_max]
  std::vector<double> range_m;                  ///< measured range; +inf for a no-return
  std::vector<Eigen::Vector3d> point_world_m;   ///< origin + range * direction; NaN for a no-return
  std::vector<Eigen::Vector3d> direction_world; ///< unit beam direction (also for no-returns)
  std::size_t return_count = 0;

  std::size_t size() const noexcept { return range_m.size(); }
};

class LidarScanner {
 public:
  /// Builds the ray-casting scene once. Throws std::invalid_argument on bad parameters or a
  /// mesh with out-of-range indices, std::runtime_error if Embree fails.
  LidarScanner(const std::vector<world::TriangleMesh>& world, const LidarParams& params);
  ~LidarScanner();
  LidarScanner(LidarScanner&&) noexcept;
  LidarScanner& operator=(LidarScanner&&) noexcept;
  LidarScanner(const LidarScanner&) = delete;
  LidarScanner& operator=(const LidarScanner&) = delete;

  /// Casts every beam from the mount pose of a vehicle at `position_world_m` with attitude
  /// `R_body_to_world`. Deterministic for a given seed and sequence of calls. A non-finite
  /// pose gives a scan of no-returns.
  void scan(const Eigen::Vector3d& position_world_m, const Eigen::Matrix3d& R_body_to_world,
            Scan& out) noexcept;

  /// Restarts the noise sequence, as if freshly constructed with `seed`.
  void reseed(std::uint64_t seed) noexcept;

  const LidarParams& params() const noexcept;
  std::size_t beam_count() const noexcept;
  double period_s() const noexcept { return 1.0 / params().rate_hz; }
  /// Unit beam directions in the sensor frame, beam-indexed like Scan.
  const std::vector<Eigen::Vector3d>& beam_directions_sensor() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace geoflight::sensors
