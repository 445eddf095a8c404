#include "geoflight/scenario/world_generator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <variant>

#include "geoflight/math/constants.hpp"
#include "geoflight/world/mesh_io.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace geoflight::scenario {
namespace {

/// Uniform numbers from the raw 64-bit stream (not std::uniform_real_distribution, whose
/// output is implementation-defined): the same seed gives the same world everywhere.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) {  ///< [lo, hi]
    const auto n = static_cast<std::uint64_t>(hi - lo + 1);
    return lo + static_cast<int>(rng_() % n);
  }

 private:
  std::mt19937_64 rng_;
};

/// A disc that contains the obstacle's footprint (x, y).
struct Footprint {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = 0.0;
};

Footprint footprint_of(const world::Obstacle& o) {
  Footprint f;
  if (const auto* c = std::get_if<world::CylinderSpec>(&o.shape)) {
    f.c = {c->x_m, c->y_m};
    f.r = c->radius_m;
  } else if (const auto* b = std::get_if<world::BoxSpec>(&o.shape)) {
    f.c = b->center_m.head<2>();
    f.r = 0.5 * b->size_m.norm();  // any rotation: the half-diagonal bounds every corner
  } else {
    const auto& m = std::get<world::MeshShape>(o.shape).mesh;
    Eigen::Vector2d lo = m.vertices.front().head<2>(), hi = lo;
    for (const auto& v : m.vertices) {
      lo = lo.cwiseMin(v.head<2>());
      hi = hi.cwiseMax(v.head<2>());
    }
    f.c = 0.5 * (lo + hi);
    for (const auto& v : m.vertices) f.r = std::max(f.r, (v.head<2>() - f.c).norm());
  }
  return f;
}

/// The 2-D grid over the extent plus its margin: blocked cells, and BFS over free ones.
class FlightGrid {
 public:
  FlightGrid(const world::ObstacleWorld& w, const std::vector<world::Obstacle>& obstacles, double radius_m,
             const WorldGeneratorParams& p)
      : cell_(p.grid_cell_m), half_(0.5 * p.extent_m + p.grid_margin_m) {
    n_ = static_cast<int>(std::ceil(2.0 * half_ / cell_));
    blocked_.assign(static_cast<std::size_t>(n_) * n_, 0);
    std::vector<Footprint> fp;
    for (const auto& o : obstacles) fp.push_back(footprint_of(o));
    std::vector<double> slices;
    for (double h = p.altitude_min_m; h < p.altitude_max_m - 1e-9; h += p.grid_slice_m) slices.push_back(-h);
    slices.push_back(-p.altitude_max_m);
    const double reach = radius_m + p.grid_block_clearance_m + 1e-9;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        const Eigen::Vector2d xy = center(i, j);
        bool near = false;  // the discs spare the exact query almost everywhere
        for (const auto& f : fp) near = near || (xy - f.c).norm() - f.r < reach;
        if (!near) continue;
        for (double z : slices) {
          if (w.min_distance(Eigen::Vector3d(xy.x(), xy.y(), z), radius_m) < p.grid_block_clearance_m) {
            blocked_[index(i, j)] = 1;
            break;
          }
        }
      }
    }
  }

  int n() const { return n_; }
  bool inside(const Eigen::Vector2d& xy) const {
    return xy.x() >= -half_ && xy.y() >= -half_ && cell_of(xy.x()) < n_ && cell_of(xy.y()) < n_;
  }
  std::size_t cell(const Eigen::Vector2d& xy) const { return index(cell_of(xy.x()), cell_of(xy.y())); }
  bool blocked(std::size_t c) const { return blocked_[c] != 0; }
  int blocked_count() const { return static_cast<int>(std::count(blocked_.begin(), blocked_.end(), 1)); }
  int free_count() const { return n_ * n_ - blocked_count(); }

  /// Steps from `from` to every cell through free cells (4-neighbour); -1 unreachable.
  std::vector<int> bfs(std::size_t from) const {
    std::vector<int> d(blocked_.size(), -1);
    if (blocked(from)) return d;
    std::deque<std::size_t> queue{from};
    d[from] = 0;
    while (!queue.empty()) {
      const std::size_t c = queue.front();
      queue.pop_front();
      const int i = static_cast<int>(c) / n_, j = static_cast<int>(c) % n_;
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int a = i + di[k], b = j + dj[k];
        if (a < 0 || b < 0 || a >= n_ || b >= n_) continue;
        const std::size_t nb = index(a, b);
        if (blocked_[nb] || d[nb] >= 0) continue;
        d[nb] = d[c] + 1;
        queue.push_back(nb);
      }
    }
    return d;
  }
  double cell_m() const { return cell_; }

 private:
  int cell_of(double v) const { return static_cast<int>(std::floor((v + half_) / cell_)); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * n_ + j; }
  Eigen::Vector2d center(int i, int j) const { return {-half_ + (i + 0.5) * cell_, -half_ + (j + 0.5) * cell_}; }

  double cell_, half_;
  int n_ = 0;
  std::vector<unsigned char> blocked_;
};

/// The start's vertical column, from the ground to the top of the flight band.
bool column_free(const world::ObstacleWorld& w, const Eigen::Vector2d& xy, double radius_m,
                 const WorldGeneratorParams& p) {
  for (double h = 0.0;; h += p.grid_slice_m) {
    h = std::min(h, p.altitude_max_m);
    if (w.min_distance(Eigen::Vector3d(xy.x(), xy.y(), -h), radius_m) < p.goal_clearance_m) return false;
    if (h >= p.altitude_max_m) return true;
  }
}

world::ObstacleWorld make_world(const std::vector<world::Obstacle>& obstacles) {
  world::ObstacleWorld w;
  for (const auto& o : obstacles) w.add(o);
  return w;
}

ConnectivityReport connectivity(const world::ObstacleWorld& w, const FlightGrid& grid, const Scenario& sc,
                                const WorldGeneratorParams& p) {
  ConnectivityReport r;
  const double radius = sc.vehicle_radius_m;
  r.free_cells = grid.free_count();
  r.blocked_cells = grid.blocked_count();
  r.start_free = column_free(w, sc.start.p.head<2>(), radius, p);
  r.goals_free = !sc.mission.goals.empty();
  for (const auto& g : sc.mission.goals)
    r.goals_free = r.goals_free && w.min_distance(g, radius) >= p.goal_clearance_m;
  r.connected = true;
  Eigen::Vector2d from = sc.start.p.head<2>();
  for (const auto& g : sc.mission.goals) {
    double len = -1.0;
    if (grid.inside(from) && grid.inside(g.head<2>())) {
      const int steps = grid.bfs(grid.cell(from))[grid.cell(g.head<2>())];
      if (steps >= 0) len = steps * grid.cell_m();
    }
    r.leg_length_m.push_back(len);
    r.connected = r.connected && len >= 0.0;
    from = g.head<2>();
  }
  return r;
}

/// A mesh file in its own frame, and what placing it needs.
struct MeshModel {
  std::string file;
  std::string label;  ///< "city_house"
  world::MeshShape local;
  double height_m = 0.0;
  Footprint footprint;  ///< in the file's frame
};

std::vector<MeshModel> load_models(const WorldGeneratorParams& p) {
  std::vector<MeshModel> models;
  for (const std::string& file : p.mesh_files) {
    MeshModel m;
    m.file = file;
    const std::size_t slash = file.find_last_of('/'), dot = file.find_last_of('.');
    m.label = file.substr(slash == std::string::npos ? 0 : slash + 1);
    if (dot != std::string::npos && dot > slash + 1) m.label = file.substr(slash + 1, dot - slash - 1);
    m.local = world::load_mesh(world::MeshFileSpec{file, {}});
    for (const auto& v : m.local.mesh.vertices) m.height_m = std::max(m.height_m, -v.z());
    world::Obstacle o;
    o.shape = m.local;
    m.footprint = footprint_of(o);
    models.push_back(std::move(m));
  }
  return models;
}

/// A yaw as scenario files give it (degrees), turned into R with the reader's arithmetic.
Eigen::Matrix3d yaw_rotation(double yaw_deg) {
  constexpr double kDeg = math::kPi / 180.0;  // section_readers.hpp's
  return world::rotation_from_yaw_pitch_roll(yaw_deg * kDeg, 0.0 * kDeg, 0.0 * kDeg);
}

/// One obstacle of the kind's mix, centred (its footprint) at xy; `spec` receives it as a
/// scenario file entry.
world::Obstacle draw_obstacle(Draw& d, const WorldGeneratorParams& p, const std::vector<MeshModel>& models,
                              int index, DrawnObstacle& spec) {
  const double top = p.altitude_max_m + p.obstacle_top_above_flight_m;
  auto height = [&](double lo, double hi) { return d.uniform(std::max(lo, top), std::max(hi, top)); };
  const Eigen::Vector2d xy(d.uniform(-0.5 * p.extent_m, 0.5 * p.extent_m),
                           d.uniform(-0.5 * p.extent_m, 0.5 * p.extent_m));
  world::Obstacle o;
  // A vertical cylinder standing on the ground at xy (a tree or a tower).
  auto cylinder = [&](double radius_m, double height_m, const char* kind) {
    world::CylinderSpec c;
    c.x_m = xy.x();
    c.y_m = xy.y();
    c.radius_m = radius_m;
    c.height_m = height_m;
    o.shape = c;
    o.name = kind + std::to_string(index);
    spec = DrawnObstacle{};
    spec.type = "cylinder";
    spec.position_m = {xy.x(), xy.y(), 0.0};
    spec.radius_m = radius_m;
    spec.height_m = height_m;
  };
  if (p.kind == WorldKind::kForest) {
    const double r = d.uniform(p.tree_radius_min_m, p.tree_radius_max_m);
    cylinder(r, height(p.tree_height_min_m, p.tree_height_max_m), "tree_");
    return o;
  }
  const double u = d.unit();
  if (u < p.city_box_share || models.empty()) {
    world::BoxSpec b;
    const double h = height(p.building_height_min_m, p.building_height_max_m);
    b.size_m = {d.uniform(p.box_side_min_m, p.box_side_max_m), d.uniform(p.box_side_min_m, p.box_side_max_m), h};
    b.center_m = {xy.x(), xy.y(), -0.5 * h};
    const double yaw_deg = d.uniform(-180.0, 180.0);
    b.R = yaw_rotation(yaw_deg);
    o.shape = b;
    o.name = "box_" + std::to_string(index);
    spec = DrawnObstacle{};
    spec.type = "box";
    spec.position_m = b.center_m;
    spec.size_m = b.size_m;
    spec.yaw_deg = yaw_deg;
  } else if (u < p.city_box_share + p.city_cylinder_share) {
    const double r = d.uniform(p.city_cylinder_radius_min_m, p.city_cylinder_radius_max_m);
    cylinder(r, height(p.building_height_min_m, p.building_height_max_m), "tower_");
  } else {
    const MeshModel& m = models[static_cast<std::size_t>(d.integer(0, static_cast<int>(models.size()) - 1))];
    world::MeshPose pose;
    pose.scale = std::max(1.0, top / m.height_m);
    const double yaw_deg = d.uniform(-180.0, 180.0);
    pose.R = yaw_rotation(yaw_deg);
    // The footprint's centre goes to xy: p_world = t + R (s p_file).
    const Eigen::Vector3d c_local(m.footprint.c.x(), m.footprint.c.y(), 0.0);
    pose.translation_m = Eigen::Vector3d(xy.x(), xy.y(), 0.0) - pose.R * (pose.scale * c_local);
    world::MeshShape shape;
    shape.mesh = world::apply_pose(m.local.mesh, pose);
    shape.source = m.local.source;
    shape.closed = m.local.closed;
    o.shape = std::move(shape);
    o.name = m.label + "_" + std::to_string(index);
    spec = DrawnObstacle{};
    spec.type = "mesh";
    spec.position_m = pose.translation_m;
    spec.yaw_deg = yaw_deg;
    spec.scale = pose.scale;
    spec.file = m.file;
  }
  spec.name = o.name;
  return o;
}

Scenario base_scenario(MissionKind mission) {
  const std::string file = mission == MissionKind::kApfOffline ? "gazebo_offline.yaml" : "city.yaml";
  return load_scenario(data_directory() + "/" + file);
}

}  // namespace

const char* name_of(WorldKind k) noexcept { return k == WorldKind::kCity ? "city" : "forest"; }

const char* name_of(MissionKind k) noexcept {
  switch (k) {
    case MissionKind::kWaypoints: return "waypoints";
    case MissionKind::kApfOffline: return "apf_offline";
    case MissionKind::kApfDynamic: return "apf_dynamic";
    case MissionKind::kApfOnline: return "apf_online";
  }
  return "unknown";
}

WorldGeneratorParams WorldGeneratorParams::city(MissionKind mission) {
  WorldGeneratorParams p;
  p.kind = WorldKind::kCity;
  p.mission = mission;
  return p;
}

WorldGeneratorParams WorldGeneratorParams::forest(MissionKind mission) {
  WorldGeneratorParams p;
  p.kind = WorldKind::kForest;
  p.mission = mission;
  p.obstacles_min = 20;
  p.obstacles_max = 40;
  return p;
}

void WorldGeneratorParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("WorldGeneratorParams: ") + what);
  };
  require(mission == MissionKind::kApfOffline || mission == MissionKind::kApfOnline,
          "mission must be apf_offline or apf_online");
  require(extent_m > 0.0 && std::isfinite(extent_m), "extent_m must be finite and > 0");
  require(obstacles_min >= 0 && obstacles_max >= obstacles_min, "need 0 <= obstacles_min <= obstacles_max");
  require(min_gap_m >= 0.0, "min_gap_m must be >= 0");
  require(placement_attempts > 0 && goal_attempts > 0 && max_world_draws > 0, "attempt counts must be > 0");
  require(obstacle_top_above_flight_m >= 0.0, "obstacle_top_above_flight_m must be >= 0");
  require(city_box_share >= 0.0 && city_cylinder_share >= 0.0 && city_box_share + city_cylinder_share <= 1.0,
          "city_box_share and city_cylinder_share must be >= 0 and add up to <= 1");
  require(box_side_min_m > 0.0 && box_side_max_m >= box_side_min_m, "need 0 < box_side_min_m <= box_side_max_m");
  require(building_height_min_m > 0.0 && building_height_max_m >= building_height_min_m,
          "need 0 < building_height_min_m <= building_height_max_m");
  require(city_cylinder_radius_min_m > 0.0 && city_cylinder_radius_max_m >= city_cylinder_radius_min_m,
          "need 0 < city_cylinder_radius_min_m <= city_cylinder_radius_max_m");
  require(tree_radius_min_m > 0.0 && tree_radius_max_m >= tree_radius_min_m,
          "need 0 < tree_radius_min_m <= tree_radius_max_m");
  require(tree_height_min_m > 0.0 && tree_height_max_m >= tree_height_min_m,
          "need 0 < tree_height_min_m <= tree_height_max_m");
  require(altitude_min_m > 0.0 && altitude_max_m >= altitude_min_m, "need 0 < altitude_min_m <= altitude_max_m");
  require(goals_min >= 1 && goals_max >= goals_min, "need 1 <= goals_min <= goals_max");
  require(goal_clearance_m >= 0.0 && edge_margin_m >= 0.0 && min_leg_m >= 0.0,
          "goal_clearance_m, edge_margin_m and min_leg_m must be >= 0");
  require(2.0 * edge_margin_m < extent_m, "edge_margin_m must leave room inside extent_m");
  require(grid_cell_m > 0.0 && grid_slice_m > 0.0 && grid_margin_m >= 0.0 && grid_block_clearance_m >= 0.0,
          "grid_cell_m and grid_slice_m must be > 0, grid_margin_m and grid_block_clearance_m >= 0");
  require((extent_m + 2.0 * grid_margin_m) / grid_cell_m <= 4096.0, "the grid would exceed 4096 cells a side");
  require(base_duration_s >= 0.0 && planning_speed_mps > 0.0, "need base_duration_s >= 0, planning_speed_mps > 0");
}

ConnectivityReport check_connectivity(const Scenario& sc, const WorldGeneratorParams& p) {
  p.validate();
  const world::ObstacleWorld w = make_world(sc.obstacles);
  const FlightGrid grid(w, sc.obstacles, sc.vehicle_radius_m, p);
  return connectivity(w, grid, sc, p);
}

GeneratedWorld generate_world_detailed(const WorldGeneratorParams& p, std::uint64_t seed) {
  return generate_world_detailed(p, seed, base_scenario(p.mission));  // which validates p
}

GeneratedWorld generate_world_detailed(const WorldGeneratorParams& p, std::uint64_t seed, Scenario sc) {
  p.validate();
  if (sc.mission.kind != p.mission)
    throw std::invalid_argument(std::string("WorldGeneratorParams: mission is ") + name_of(p.mission) +
                                " but the base scenario flies " + name_of(sc.mission.kind));
  GeneratedWorld out;
  out.kind = p.kind;
  out.seed = seed;
  const std::vector<MeshModel> models = p.kind == WorldKind::kCity ? load_models(p) : std::vector<MeshModel>{};
  const double radius = sc.vehicle_radius_m;
  const double lo = -0.5 * p.extent_m + p.edge_margin_m, hi = 0.5 * p.extent_m - p.edge_margin_m;
  Draw d(seed);

  for (int draw = 1; draw <= p.max_world_draws; ++draw) {
    // Obstacles, footprints at least min_gap_m apart.
    std::vector<world::Obstacle> obstacles;
    std::vector<DrawnObstacle> drawn;
    std::vector<Footprint> placed;
    const int count = d.integer(p.obstacles_min, p.obstacles_max);
    for (int i = 0; i < count; ++i) {
      for (int attempt = 0; attempt < p.placement_attempts; ++attempt) {
        DrawnObstacle spec;
        world::Obstacle o = draw_obstacle(d, p, models, i + 1, spec);
        const Footprint f = footprint_of(o);
        bool clear = true;
        for (const auto& q : placed) clear = clear && (f.c - q.c).norm() >= f.r + q.r + p.min_gap_m;
        if (!clear) continue;
        placed.push_back(f);
        obstacles.push_back(std::move(o));
        drawn.push_back(std::move(spec));
        break;
      }
    }
    const world::ObstacleWorld w = make_world(obstacles);
    const FlightGrid grid(w, obstacles, radius, p);

    // Start on the ground, its column clear; goals in free space, reachable on the grid.
    bool ok = false;
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    std::vector<int> reach;
    for (int attempt = 0; attempt < p.goal_attempts && !ok; ++attempt) {
      start = {d.uniform(lo, hi), d.uniform(lo, hi)};
      if (!column_free(w, start, radius, p) || grid.blocked(grid.cell(start))) continue;
      reach = grid.bfs(grid.cell(start));
      ok = std::count_if(reach.begin(), reach.end(), [](int s) { return s >= 0; }) > 1;
    }
    if (!ok) continue;
    const int n_goals = d.integer(p.goals_min, p.goals_max);
    std::vector<Eigen::Vector3d> goals;
    Eigen::Vector2d from = start;
    for (int g = 0; g < n_goals && ok; ++g) {
      ok = false;
      for (int attempt = 0; attempt < p.goal_attempts; ++attempt) {
        const Eigen::Vector3d q(d.uniform(lo, hi), d.uniform(lo, hi), -d.uniform(p.altitude_min_m, p.altitude_max_m));
        if ((q.head<2>() - from).norm() < p.min_leg_m) continue;
        if (w.min_distance(q, radius) < p.goal_clearance_m) continue;
        if (reach[grid.cell(q.head<2>())] < 0) continue;
        goals.push_back(q);
        from = q.head<2>();
        ok = true;
        break;
      }
    }
    if (!ok) continue;

    sc.obstacles = std::move(obstacles);
    sc.start.p = Eigen::Vector3d(start.x(), start.y(), 0.0);
    sc.start.v.setZero();
    sc.start.omega.setZero();
    sc.start.R.setIdentity();
    sc.mission.goals = goals;
    out.connectivity = connectivity(w, grid, sc, p);
    if (!out.connectivity.ok()) continue;  // cannot happen by construction; never hand out a bad world

    double path = 0.0, z = 0.0;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      path += out.connectivity.leg_length_m[i] + std::abs(goals[i].z() - z);
      z = goals[i].z();
    }
    out.path_length_m = path;
    sc.duration_s = std::ceil(p.base_duration_s + path / p.planning_speed_mps);
    sc.seed = seed;
    sc.name = std::string("generated_") + name_of(p.kind) + "_" +
              (p.mission == MissionKind::kApfOffline ? "offline" : "online") + "_" + std::to_string(seed);
    out.world_draws = draw;
    out.drawn = std::move(drawn);
    out.scenario = std::move(sc);
    return out;
  }
  std::ostringstream msg;
  msg << "generate_world: no valid " << name_of(p.kind) << " world in " << p.max_world_draws
      << " draws from seed " << seed << " (too dense for the gap, clearance and connectivity asked?)";
  throw std::runtime_error(msg.str());
}

Scenario generate_world(const WorldGeneratorParams& p, std::uint64_t seed) {
  return generate_world_detailed(p, seed).scenario;
}

std::string GeneratedWorld::describe() const {
  int boxes = 0, cylinders = 0, meshes = 0;
  for (const auto& o : scenario.obstacles) {
    boxes += std::holds_alternative<world::BoxSpec>(o.shape);
    cylinders += std::holds_alternative<world::CylinderSpec>(o.shape);
    meshes += std::holds_alternative<world::MeshShape>(o.shape);
  }
  std::ostringstream s;
  s.precision(4);
  s << "seed " << seed << " " << name_of(kind) << " " << name_of(scenario.mission.kind) << ": "
    << scenario.obstacles.size() << " obstacles (" << boxes << " boxes, " << cylinders << " cylinders, " << meshes
    << " meshes), start (" << scenario.start.p.x() << ", " << scenario.start.p.y() << "), "
    << scenario.mission.goals.size() << " goals";
  for (const auto& g : scenario.mission.goals) s << " (" << g.x() << ", " << g.y() << ", " << g.z() << ")";
  s << ", grid path " << path_length_m << " m, duration "
    << scenario.duration_s << " s, world draws " << world_draws;
  return s.str();
}

}  // namespace geoflight::scenario
