#include "geoflight/world/obstacle_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "geoflight/math/constants.hpp"
#include "geoflight/world/mesh_io.hpp"

namespace geoflight::world {

// ---- specs --------------------------------------------------------------------------------

Eigen::Matrix3d rotation_from_yaw_pitch_roll(double yaw_rad, double pitch_rad, double roll_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {

void require(bool ok, const std::string& what, const std::string& expected) {
  if (!ok) throw GeometryError(what + ": " + expected);
}

bool is_rotation(const Eigen::Matrix3d& R, bool allow_reflection) {
  if (!R.allFinite()) return false;
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) return false;
  return allow_reflection || R.determinant() > 0.0;
}

}  // namespace

void validate(const CylinderSpec& c, const std::string& what) {
  require(std::isfinite(c.x_m) && std::isfinite(c.y_m) && std::isfinite(c.base_z_m), what,
          "centre and base_z_m must be finite");
  require(std::isfinite(c.radius_m) && c.radius_m > 0.0, what,
          "radius_m must be finite and > 0 (got " + std::to_string(c.radius_m) + ")");
  require(std::isfinite(c.height_m) && c.height_m > 0.0, what,
          "height_m must be finite and > 0 (got " + std::to_string(c.height_m) + ")");
}

void validate(const BoxSpec& b, const std::string& what) {
  require(b.center_m.allFinite(), what, "center_m must be finite");
  require(b.size_m.allFinite() && (b.size_m.array() > 0.0).all(), what,
          "every size_m entry must be finite and > 0");
  require(is_rotation(b.R, false), what, "R must be a rotation matrix (orthonormal, det +1)");
}

void validate(const MeshPose& p, const std::string& what) {
  require(p.translation_m.allFinite(), what, "translation_m must be finite");
  require(std::isfinite(p.scale) && p.scale > 0.0, what, "scale must be finite and > 0");
  require(is_rotation(p.R, true), what, "R must be orthonormal");
}

// ---- export as triangles ------------------------------------------------------------------

TriangleMesh to_triangle_mesh(const CylinderSpec& c, double max_chord_error_m) {
  validate(c);
  require(max_chord_error_m > 0.0, "cylinder tessellation", "max_chord_error_m must be > 0");
  // An inscribed n-gon departs from the circle by the sagitta r (1 - cos(pi/n)).
  const double ratio = std::max(-1.0, 1.0 - max_chord_error_m / c.radius_m);
  const int n = std::max(8, static_cast<int>(std::ceil(math::kPi / std::acos(ratio))) + 1);
  const double z_bottom = c.base_z_m, z_top = c.base_z_m - c.height_m;
  TriangleMesh m;
  m.vertices.reserve(2 * n + 2);
  for (int i = 0; i < n; ++i) {
    const double a = math::kTwoPi * i / n;
    const double x = c.x_m + c.radius_m * std::cos(a), y = c.y_m + c.radius_m * std::sin(a);
    m.vertices.emplace_back(x, y, z_bottom);  // 2 i
    m.vertices.emplace_back(x, y, z_top);     // 2 i + 1
  }
  const int cb = 2 * n, ct = 2 * n + 1;
  m.vertices.emplace_back(c.x_m, c.y_m, z_bottom);
  m.vertices.emplace_back(c.x_m, c.y_m, z_top);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int bi = 2 * i, ti = 2 * i + 1, bj = 2 * j, tj = 2 * j + 1;
    m.triangles.emplace_back(bi, ti, bj);  // side, normal radially out
    m.triangles.emplace_back(bj, ti, tj);
    m.triangles.emplace_back(cb, bi, bj);  // bottom cap, normal +z (down)
    m.triangles.emplace_back(ct, tj, ti);  // top cap, normal -z (up)
  }
  return m;
}

TriangleMesh to_triangle_mesh(const BoxSpec& b) {
  validate(b);
  const Eigen::Vector3d h = 0.5 * b.size_m;
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    m.vertices.push_back(b.center_m + b.R * corner);
  }
  // Two triangles per face, counter-clockwise seen from outside (corner bit k = axis k sign).
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh to_triangle_mesh(const Obstacle& o, double max_chord_error_m) {
  if (const auto* c = std::get_if<CylinderSpec>(&o.shape)) return to_triangle_mesh(*c, max_chord_error_m);
  if (const auto* b = std::get_if<BoxSpec>(&o.shape)) return to_triangle_mesh(*b);
  return std::get<MeshShape>(o.shape).mesh;
}

// ---- the world ----------------------------------------------------------------------------

namespace {

enum class Kind { cylinder, box, mesh };

// Per-obstacle data the queries need besides FCL: the analytic shape or, for meshes, the
// triangles for the inside test.
struct Entry {
  Kind kind = Kind::cylinder;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // cylinder or box centre
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();   // box to world
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half extents; cylinder (r, r, h/2)
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  std::unique_ptr<fcl::CollisionObjectd> object;
  // Meshes: triangle corners flattened for the parity test, and the AABB.
  std::vector<Eigen::Vector3d> corners;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  bool closed = false;
};

// Möller-Trumbore: does the ray q + t d, t > 0, cross triangle (a, b, c)?
bool ray_hits(const Eigen::Vector3d& q, const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
              const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = q - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(qv) * inv > 0.0;
}

// Ray parity for a closed mesh. A ray through an edge or a vertex can miscount, so three
// rays in unrelated directions vote.
bool mesh_contains(const Entry& e, const Eigen::Vector3d& q) {
  if (!e.closed) return false;
  if ((q.array() < e.lo.array()).any() || (q.array() > e.hi.array()).any()) return false;
  static const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773502691896258, 0.5773502691896257, 0.5773502691896259),
                                          Eigen::Vector3d(-0.2672612419124244, 0.8017837257372732, -0.5345224838248488),
                                          Eigen::Vector3d(0.8164965809277261, -0.4082482904638630, -0.4082482904638631)};
  auto odd = [&](const Eigen::Vector3d& d) {
    int hits = 0;
    for (std::size_t i = 0; i + 2 < e.corners.size(); i += 3)
      if (ray_hits(q, d, e.corners[i], e.corners[i + 1], e.corners[i + 2])) ++hits;
    return (hits & 1) != 0;
  };
  const bool a = odd(dirs[0]), b = odd(dirs[1]);
  return a == b ? a : odd(dirs[2]);  // the third ray only breaks a tie
}

// Analytic inside test and nearest surface point for the primitives (FCL reports no
// distance for a point inside a primitive). Returns the depth (>= 0) when inside.
bool primitive_inside(const Entry& e, const Eigen::Vector3d& q, double* depth, Eigen::Vector3d* surface) {
  if (e.kind == Kind::cylinder) {
    const Eigen::Vector3d p = q - e.center;
    const double r = e.half.x(), hz = e.half.z();
    const double rho = std::hypot(p.x(), p.y());
    if (rho > r || std::abs(p.z()) > hz) return false;
    const double side = r - rho, cap = hz - std::abs(p.z());
    Eigen::Vector3d s = p;
    if (side <= cap) {
      const Eigen::Vector2d u = rho > 0.0 ? Eigen::Vector2d(p.x() / rho, p.y() / rho) : Eigen::Vector2d(1.0, 0.0);
      s.x() = r * u.x();
      s.y() = r * u.y();
      *depth = side;
    } else {
      s.z() = p.z() >= 0.0 ? hz : -hz;
      *depth = cap;
    }
    *surface = e.center + s;
    return true;
  }
  // Box
  const Eigen::Vector3d p = e.R.transpose() * (q - e.center);
  if ((p.cwiseAbs().array() > e.half.array()).any()) return false;
  const Eigen::Vector3d gap = e.half - p.cwiseAbs();
  int k = 0;
  *depth = gap.minCoeff(&k);
  Eigen::Vector3d s = p;
  s[k] = p[k] >= 0.0 ? e.half[k] : -e.half[k];
  *surface = e.center + e.R * s;
  return true;
}

// One obstacle seen from q: signed clearance and nearest surface point.
ObstacleDistance measure(const Entry& e, std::size_t i, const fcl::DistanceRequestd& request,
                         fcl::CollisionObjectd* query, const Eigen::Vector3d& q, double radius) {
  ObstacleDistance d;
  d.index = i;
  double depth = 0.0;
  if (e.kind != Kind::mesh && primitive_inside(e, q, &depth, &d.nearest_m)) {
    d.inside = true;
    d.distance_m = -depth - radius;
    return d;
  }
  fcl::DistanceResultd result;
  fcl::distance(e.object.get(), query, request, result);
  // nearest_points[0] belongs to the first object; meshes sit at identity, and FCL returns
  // the primitives' points in the world frame as well (checked against analytic values in
  // tests/world/test_geometry_primitives.cpp).
  d.nearest_m = result.nearest_points[0];
  const double centre = std::max(0.0, result.min_distance);
  d.inside = e.kind == Kind::mesh && mesh_contains(e, q);
  d.distance_m = d.inside ? -centre - radius : centre - radius;
  return d;
}

using Entries = std::vector<std::unique_ptr<Entry>>;  // stable addresses: FCL objects point into them

}  // namespace

struct ObstacleWorld::Impl {
  std::vector<Obstacle> obstacles;
  Entries entries;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // The query is a point (a sphere of radius 0): FCL then measures centre distances, and the
  // vehicle's radius is subtracted exactly, so the radius costs nothing and never changes FCL.
  std::shared_ptr<fcl::Sphered> point = std::make_shared<fcl::Sphered>(0.0);
  fcl::DistanceRequestd request{true, false, 0.0, 0.0, 1e-6, fcl::GST_INDEP};
};

ObstacleWorld::ObstacleWorld() : impl_(std::make_unique<Impl>()) {}
ObstacleWorld::~ObstacleWorld() = default;
ObstacleWorld::ObstacleWorld(ObstacleWorld&&) noexcept = default;
ObstacleWorld& ObstacleWorld::operator=(ObstacleWorld&&) noexcept = default;

std::size_t ObstacleWorld::size() const noexcept { return impl_->obstacles.size(); }

const Obstacle& ObstacleWorld::obstacle(std::size_t i) const { return impl_->obstacles.at(i); }

std::size_t ObstacleWorld::add(Obstacle o) {
  const std::size_t index = impl_->obstacles.size();
  const std::string what = "obstacle " + std::to_string(index) + (o.name.empty() ? "" : " '" + o.name + "'");
  if (o.apf) {
    try {
      o.apf->validate();
    } catch (const std::invalid_argument& ex) {
      throw GeometryError(what + ": " + ex.what());
    }
  }
  auto e = std::make_unique<Entry>();
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  if (const auto* c = std::get_if<CylinderSpec>(&o.shape)) {
    validate(*c, what);
    e->kind = Kind::cylinder;
    e->center = Eigen::Vector3d(c->x_m, c->y_m, c->base_z_m - 0.5 * c->height_m);
    e->half = Eigen::Vector3d(c->radius_m, c->radius_m, 0.5 * c->height_m);
    e->geometry = std::make_shared<fcl::Cylinderd>(c->radius_m, c->height_m);  // axis z, centred
    tf.translation() = e->center;
  } else if (const auto* b = std::get_if<BoxSpec>(&o.shape)) {
    validate(*b, what);
    e->kind = Kind::box;
    e->center = b->center_m;
    e->R = b->R;
    e->half = 0.5 * b->size_m;
    e->geometry = std::make_shared<fcl::Boxd>(b->size_m);
    tf.linear() = b->R;
    tf.translation() = b->center_m;
  } else {
    const MeshShape& m = std::get<MeshShape>(o.shape);
    validate_mesh(m.mesh, m.source.empty() ? what : m.source);
    e->kind = Kind::mesh;
    e->closed = is_closed(m.mesh);
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();  // OBBRSS: AABB has no distance
    std::vector<fcl::Triangle> tris;
    tris.reserve(m.mesh.triangles.size());
    e->corners.reserve(3 * m.mesh.triangles.size());
    for (const Eigen::Vector3i& t : m.mesh.triangles) {
      tris.emplace_back(t[0], t[1], t[2]);
      for (int k = 0; k < 3; ++k) e->corners.push_back(m.mesh.vertices[t[k]]);
    }
    model->beginModel();
    model->addSubModel(m.mesh.vertices, tris);
    model->endModel();
    e->geometry = model;
    e->lo = e->hi = m.mesh.vertices.front();
    for (const Eigen::Vector3d& v : m.mesh.vertices) {
      e->lo = e->lo.cwiseMin(v);
      e->hi = e->hi.cwiseMax(v);
    }
  }
  e->geometry->computeLocalAABB();
  e->object = std::make_unique<fcl::CollisionObjectd>(e->geometry, tf);
  e->object->computeAABB();
  e->object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(index)));
  impl_->obstacles.push_back(std::move(o));
  impl_->entries.push_back(std::move(e));
  impl_->manager.registerObject(impl_->entries.back()->object.get());
  impl_->manager.setup();
  return index;
}

std::size_t ObstacleWorld::add(const CylinderSpec& c, std::optional<planning::RepulsiveParams> apf, std::string name) {
  return add(Obstacle{c, apf, std::move(name)});
}

std::size_t ObstacleWorld::add(const BoxSpec& b, std::optional<planning::RepulsiveParams> apf, std::string name) {
  return add(Obstacle{b, apf, std::move(name)});
}

std::size_t ObstacleWorld::add(const MeshFileSpec& m, std::optional<planning::RepulsiveParams> apf, std::string name) {
  MeshShape shape = load_mesh(m);
  if (name.empty()) name = shape.source;
  return add(Obstacle{std::move(shape), apf, std::move(name)});
}

namespace {

std::size_t index_of(const fcl::CollisionObjectd* o) {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(o->getUserData()));
}

struct WithinData {
  const Entries* entries;
  const fcl::DistanceRequestd* request;
  fcl::CollisionObjectd* query;
  Eigen::Vector3d q;
  double radius, range;
  std::vector<ObstacleDistance>* out;
};

// Broadphase trick (REFERENCE.md section 5): record the object, keep dist at the search
// radius and return false, so the manager visits every object whose AABB is within it.
bool within_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
  auto* w = static_cast<WithinData*>(data);
  const fcl::CollisionObjectd* obstacle = o1 == w->query ? o2 : o1;
  const std::size_t i = index_of(obstacle);
  const ObstacleDistance d = measure(*(*w->entries)[i], i, *w->request, w->query, w->q, w->radius);
  if (d.distance_m <= w->range) w->out->push_back(d);
  dist = w->range + w->radius;  // centre-to-AABB distance that can still be in range
  return false;
}

struct NearestData {
  const Entries* entries;
  const fcl::DistanceRequestd* request;
  fcl::CollisionObjectd* query;
  Eigen::Vector3d q;
  double radius;
  ObstacleDistance best;
  bool found = false;
};

bool nearest_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
  auto* n = static_cast<NearestData*>(data);
  const fcl::CollisionObjectd* obstacle = o1 == n->query ? o2 : o1;
  const std::size_t i = index_of(obstacle);
  const ObstacleDistance d = measure(*(*n->entries)[i], i, *n->request, n->query, n->q, n->radius);
  if (!n->found || d.distance_m < n->best.distance_m) {
    n->best = d;
    n->found = true;
  }
  // Prune by centre distance; a tiny positive floor keeps visiting AABBs that contain q
  // (another obstacle may be penetrated more deeply).
  dist = std::max(n->best.distance_m + n->radius, 1e-9);
  return false;
}

}  // namespace

void ObstacleWorld::distances_within(const Eigen::Vector3d& q, double radius_m, double range_m,
                                     std::vector<ObstacleDistance>& out) const {
  out.clear();
  if (impl_->obstacles.empty()) return;
  fcl::CollisionObjectd query(impl_->point, fcl::Transform3d(Eigen::Translation3d(q)));
  query.computeAABB();
  WithinData data{&impl_->entries, &impl_->request, &query, q, radius_m, range_m, &out};
  impl_->manager.distance(&query, &data, within_callback);
}

double ObstacleWorld::min_distance(const Eigen::Vector3d& q, double radius_m, ObstacleDistance* nearest) const {
  if (impl_->obstacles.empty()) return std::numeric_limits<double>::infinity();
  fcl::CollisionObjectd query(impl_->point, fcl::Transform3d(Eigen::Translation3d(q)));
  query.computeAABB();
  NearestData data{&impl_->entries, &impl_->request, &query, q, radius_m, {}, false};
  impl_->manager.distance(&query, &data, nearest_callback);
  if (nearest) *nearest = data.best;
  return data.found ? data.best.distance_m : std::numeric_limits<double>::infinity();
}

bool ObstacleWorld::inside(std::size_t i, const Eigen::Vector3d& q) const {
  const Entry& e = *impl_->entries.at(i);
  if (e.kind == Kind::mesh) return mesh_contains(e, q);
  double depth;
  Eigen::Vector3d s;
  return primitive_inside(e, q, &depth, &s);
}

bool ObstacleWorld::inside(const Eigen::Vector3d& q) const {
  for (std::size_t i = 0; i < impl_->entries.size(); ++i)
    if (inside(i, q)) return true;
  return false;
}

bool ObstacleWorld::in_collision(const Eigen::Vector3d& q, double radius_m) const {
  return min_distance(q, radius_m) <= 0.0;
}

std::vector<TriangleMesh> ObstacleWorld::triangle_meshes(double max_chord_error_m) const {
  std::vector<TriangleMesh> out;
  out.reserve(impl_->obstacles.size());
  for (const Obstacle& o : impl_->obstacles) out.push_back(to_triangle_mesh(o, max_chord_error_m));
  return out;
}

// ---- APF source ---------------------------------------------------------------------------

WorldApfSource::WorldApfSource(const ObstacleWorld& world, const planning::RepulsiveParams& defaults,
                               double vehicle_radius_m)
    : world_(&world), radius_m_(vehicle_radius_m) {
  defaults.validate();
  if (!(vehicle_radius_m >= 0.0) || !std::isfinite(vehicle_radius_m))
    throw std::invalid_argument("WorldApfSource: vehicle_radius_m must be finite and >= 0");
  params_.reserve(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    params_.push_back(world.obstacle(i).apf.value_or(defaults));
    max_range_m_ = std::max(max_range_m_, params_.back().eta0_m);
  }
  scratch_.reserve(world.size());
}

void WorldApfSource::operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept {
  // One broadphase query at the largest eta_0, then each obstacle against its own eta_0_i.
  world_->distances_within(q, radius_m_, max_range_m_, scratch_);
  for (const ObstacleDistance& d : scratch_) {
    if (d.index >= params_.size()) continue;  // added after this source was built
    const planning::RepulsiveParams& p = params_[d.index];
    if (d.distance_m > p.eta0_m) continue;
    planning::ObstacleInfluence o;
    o.eta_m = d.distance_m;
    o.nearest_m = d.nearest_m;
    o.inside = d.inside;
    o.params = p;
    acc.add(o);
  }
}

}  // namespace geoflight::world
