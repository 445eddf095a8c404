#include "geoflight/sensors/lidar.hpp"

#include <embree3/rtcore.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace geoflight::sensors {

LidarMount LidarMount::paper_default() {
  LidarMount m;
  m.translation_body_m = Eigen::Vector3d(0.0, 0.0, 0.0455);  // under the body: +z in FRD
  m.R_sensor_to_body = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // roll pi
  return m;
}

LidarParams LidarParams::paper_planar() { return LidarParams{}; }

LidarParams LidarParams::multi_layer(int layers, double half_fov_rad, int beams_per_layer) {
  if (layers < 1) throw std::invalid_argument("LidarParams::multi_layer: layers must be >= 1");
  LidarParams p;
  p.beams_per_layer = beams_per_layer;
  p.layer_elevations_rad.clear();
  for (int k = 0; k < layers; ++k) {
    const double t = layers == 1 ? 0.5 : static_cast<double>(k) / (layers - 1);
    p.layer_elevations_rad.push_back(-half_fov_rad + 2.0 * half_fov_rad * t);
  }
  return p;
}

LidarParams LidarParams::downward_cone(double half_cone_rad, int rings, int beams_per_ring, double range_max_m) {
  if (rings < 1) throw std::invalid_argument("LidarParams::downward_cone: rings must be >= 1");
  if (!(half_cone_rad > 0.0 && half_cone_rad < 0.5 * math::kPi))
    throw std::invalid_argument("LidarParams::downward_cone: half_cone_rad must lie in (0, pi/2)");
  LidarParams p;
  p.beams_per_layer = beams_per_ring;
  p.layer_elevations_rad.clear();
  for (int k = 1; k <= rings; ++k) p.layer_elevations_rad.push_back(-(0.5 * math::kPi - k * half_cone_rad / rings));
  p.range_min_m = 0.05;
  p.range_max_m = range_max_m;
  p.mount = LidarMount{};
  return p;
}

namespace {

void validate(const LidarParams& p) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("LidarParams: " + what);
  };
  if (!(p.rate_hz > 0.0) || !std::isfinite(p.rate_hz)) fail("rate_hz must be positive");
  if (p.beams_per_layer < 1) fail("beams_per_layer must be >= 1");
  if (!std::isfinite(p.azimuth_min_rad) || !std::isfinite(p.azimuth_max_rad) ||
      !(p.azimuth_max_rad >= p.azimuth_min_rad) ||
      p.azimuth_max_rad - p.azimuth_min_rad > math::kTwoPi + 1e-9)
    fail("azimuth span must satisfy min <= max <= min + 2 pi");
  if (p.layer_elevations_rad.empty()) fail("layer_elevations_rad must not be empty");
  for (double e : p.layer_elevations_rad)
    if (!(std::abs(e) < 0.5 * math::kPi)) fail("layer elevations must lie in (-pi/2, pi/2)");
  if (!(p.range_min_m >= 0.0) || !(p.range_max_m > p.range_min_m) || !std::isfinite(p.range_max_m))
    fail("ranges must satisfy 0 <= range_min_m < range_max_m < inf");
  if (!(p.resolution_m >= 0.0) || !std::isfinite(p.resolution_m))
    fail("resolution_m must be >= 0 (0 disables rounding)");
  if (!(p.noise_sigma_m >= 0.0) || !std::isfinite(p.noise_sigma_m))
    fail("noise_sigma_m must be >= 0");
  if (!p.mount.translation_body_m.allFinite()) fail("mount translation must be finite");
  const Eigen::Matrix3d& R = p.mount.R_sensor_to_body;
  if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0.0)
    fail("mount rotation must be a rotation matrix");
}

void validate(const world::TriangleMesh& mesh, std::size_t index) {
  const auto n = static_cast<int>(mesh.vertices.size());
  for (const auto& v : mesh.vertices)
    if (!v.allFinite())
      throw std::invalid_argument("LidarScanner: mesh " + std::to_string(index) +
                                  " has a non-finite vertex");
  for (const auto& t : mesh.triangles)
    if (t.minCoeff() < 0 || t.maxCoeff() >= n)
      throw std::invalid_argument("LidarScanner: mesh " + std::to_string(index) +
                                  " has a triangle index out of range");
}

}  // namespace

struct LidarScanner::Impl {
  LidarParams params;
  std::vector<Eigen::Vector3d> dirs_sensor;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::mt19937_64 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  float tfar = 0.0f;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

LidarScanner::LidarScanner(const std::vector<world::TriangleMesh>& world, const LidarParams& params)
    : impl_(std::make_unique<Impl>()) {
  validate(params);
  for (std::size_t i = 0; i < world.size(); ++i) validate(world[i], i);
  Impl& s = *impl_;
  s.params = params;
  s.rng.seed(params.seed);

  const double span = params.azimuth_max_rad - params.azimuth_min_rad;
  const int n = params.beams_per_layer;
  const bool full_circle = span > math::kTwoPi - 1e-9;
  const double step = full_circle ? span / n : (n > 1 ? span / (n - 1) : 0.0);
  s.dirs_sensor.reserve(static_cast<std::size_t>(n) * params.layer_elevations_rad.size());
  for (double e : params.layer_elevations_rad) {
    for (int i = 0; i < n; ++i) {
      const double a = params.azimuth_min_rad + step * i;
      // FRD sensor frame: elevation up is -z.
      s.dirs_sensor.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e));
    }
  }
  // Cast a little past range_max so that noise can move a return across it either way.
  s.tfar = static_cast<float>(params.range_max_m + 6.0 * params.noise_sigma_m + params.resolution_m);

  // One thread: deterministic BVH builds and no thread-pool start-up cost.
  s.device = rtcNewDevice("threads=1");
  if (!s.device) throw std::runtime_error("LidarScanner: rtcNewDevice failed");
  s.scene = rtcNewScene(s.device);
  // Robust mode makes the intersection watertight: a beam along a shared edge of a
  // tessellated cylinder must not slip through.
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_HIGH);
  for (const auto& mesh : world) {
    if (mesh.triangles.empty()) continue;
    RTCGeometry g = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    if (!v || !idx) {
      rtcReleaseGeometry(g);
      throw std::runtime_error("LidarScanner: Embree buffer allocation failed");
    }
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k)
      for (int c = 0; c < 3; ++c) v[3 * k + c] = static_cast<float>(mesh.vertices[k][c]);
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k)
      for (int c = 0; c < 3; ++c) idx[3 * k + c] = static_cast<unsigned>(mesh.triangles[k][c]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(s.scene, g);
    rtcReleaseGeometry(g);  // the scene holds its own reference
  }
  rtcCommitScene(s.scene);
  const RTCError err = rtcGetDeviceError(s.device);
  if (err != RTC_ERROR_NONE)
    throw std::runtime_error("LidarScanner: Embree error " + std::to_string(static_cast<int>(err)) +
                             " while building the scene");
}

LidarScanner::~LidarScanner() = default;
LidarScanner::LidarScanner(LidarScanner&&) noexcept = default;
LidarScanner& LidarScanner::operator=(LidarScanner&&) noexcept = default;

const LidarParams& LidarScanner::params() const noexcept { return impl_->params; }
std::size_t LidarScanner::beam_count() const noexcept { return impl_->dirs_sensor.size(); }
const std::vector<Eigen::Vector3d>& LidarScanner::beam_directions_sensor() const noexcept {
  return impl_->dirs_sensor;
}

void LidarScanner::reseed(std::uint64_t seed) noexcept {
  impl_->rng.seed(seed);
  impl_->noise.reset();  // drop the cached second normal variate
}

void LidarScanner::scan(const Eigen::Vector3d& position_world_m, const Eigen::Matrix3d& R_body_to_world,
                        Scan& out) noexcept {
  Impl& s = *impl_;
  const LidarParams& p = s.params;
  const std::size_t n = s.dirs_sensor.size();
  // resize() only allocates the first time a Scan is used with this scanner.
  out.is_return.resize(n);
  out.range_m.resize(n);
  out.point_world_m.resize(n);
  out.direction_world.resize(n);
  out.return_count = 0;

  const Eigen::Matrix3d R = R_body_to_world * p.mount.R_sensor_to_body;
  const Eigen::Vector3d o = position_world_m + R_body_to_world * p.mount.translation_body_m;
  out.origin_world_m = o;
  out.R_sensor_to_world = R;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d kNaN = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const bool pose_ok = o.allFinite() && R.allFinite();

  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = R * s.dirs_sensor[i];
    out.direction_world[i] = d;
    out.is_return[i] = 0;
    out.range_m[i] = kInf;
    out.point_world_m[i] = kNaN;
    if (!pose_ok) continue;

    // Every field is set per ray: Embree writes tfar and the hit in place, and a mask of 0
    // would hit nothing.
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = s.tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = static_cast<unsigned>(i);
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(s.scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;

    double r = static_cast<double>(rh.ray.tfar);
    if (p.noise_sigma_m > 0.0) r += p.noise_sigma_m * s.noise(s.rng);
    if (p.resolution_m > 0.0) r = std::round(r / p.resolution_m) * p.resolution_m;
    // Out of [range_min, range_max] is a no-return, never a point clamped to the limit.
    if (r < p.range_min_m || r > p.range_max_m) continue;
    out.is_return[i] = 1;
    out.range_m[i] = r;
    out.point_world_m[i] = o + r * d;
    ++out.return_count;
  }
}

}  // namespace geoflight::sensors
