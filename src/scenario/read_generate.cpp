// generate: a world drawn by the generator (world_generator.hpp) instead of obstacles, start
// and goals written out; the keys are WorldGeneratorParams' fields, named as there.

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <type_traits>

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

/// A [<name>_min<unit>, <name>_max<unit>] pair within [lo, hi]: the max defaults to at least the
/// min, and a max below the min is reported at the max's key.
template <class T>
void read_range(const Section& g, const std::string& name, const char* unit, T& min, T& max, double lo, double hi) {
  const std::string min_key = name + "_min" + unit, max_key = name + "_max" + unit;
  auto read = [&](const std::string& key, T fallback) -> T {
    if constexpr (std::is_same_v<T, int>) return g.integer_or(key, fallback, static_cast<int>(lo), static_cast<int>(hi));
    else return g.number_or(key, fallback, lo, hi);
  };
  min = read(min_key, min);
  max = read(max_key, std::max(max, min));
  if (!(max >= min)) g.fail(max_key, "a value >= " + min_key + " (" + std::to_string(min) + ")");
}

}  // namespace

/// The shortest text that reads back as exactly v (std::to_chars), so that a written-out
/// world is read back bit for bit.
YAML::Node exact_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return YAML::Node(std::string(buf, r.ptr));
}

YAML::Node exact_vector(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(exact_number(v(i)));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

WorldGeneratorParams read_generate(const Section& g, MissionKind mission) {
  const std::string world = g.choice("world", {"city", "forest"}, nullptr);
  if (mission != MissionKind::kApfOffline && mission != MissionKind::kApfOnline)
    g.fail("world", std::string("mission.type apf_offline or apf_online with generate: (the file flies ") +
                        name_of(mission) + ")");
  WorldGeneratorParams p = world == "city" ? WorldGeneratorParams::city(mission) : WorldGeneratorParams::forest(mission);
  p.extent_m = g.number_or("extent_m", p.extent_m, 1.0, 1e4);
  read_range(g, "obstacles", "", p.obstacles_min, p.obstacles_max, 0, 100000);
  p.min_gap_m = g.number_or("min_gap_m", p.min_gap_m, 0, 1e3);
  p.placement_attempts = g.integer_or("placement_attempts", p.placement_attempts, 1, 1000000);
  p.obstacle_top_above_flight_m = g.number_or("obstacle_top_above_flight_m", p.obstacle_top_above_flight_m, 0, 1e3);
  p.city_box_share = g.number_or("city_box_share", p.city_box_share, 0, 1);
  p.city_cylinder_share = g.number_or("city_cylinder_share", p.city_cylinder_share, 0, 1);
  if (p.city_box_share + p.city_cylinder_share > 1.0)
    g.fail("city_cylinder_share", "a share <= 1 - city_box_share (the rest are meshes)");
  read_range(g, "box_side", "_m", p.box_side_min_m, p.box_side_max_m, 1e-3, 1e3);
  read_range(g, "building_height", "_m", p.building_height_min_m, p.building_height_max_m, 1e-3, 1e3);
  read_range(g, "city_cylinder_radius", "_m", p.city_cylinder_radius_min_m, p.city_cylinder_radius_max_m, 1e-3, 1e3);
  read_range(g, "tree_radius", "_m", p.tree_radius_min_m, p.tree_radius_max_m, 1e-3, 1e3);
  read_range(g, "tree_height", "_m", p.tree_height_min_m, p.tree_height_max_m, 1e-3, 1e3);
  read_range(g, "altitude", "_m", p.altitude_min_m, p.altitude_max_m, 1e-3, 1e3);
  read_range(g, "goals", "", p.goals_min, p.goals_max, 1, 1000);
  p.goal_clearance_m = g.number_or("goal_clearance_m", p.goal_clearance_m, 0, 1e3);
  p.edge_margin_m = g.number_or("edge_margin_m", p.edge_margin_m, 0, 1e3);
  if (!(2.0 * p.edge_margin_m < p.extent_m)) g.fail("edge_margin_m", "a margin below half of extent_m");
  p.min_leg_m = g.number_or("min_leg_m", p.min_leg_m, 0, 1e4);
  p.goal_attempts = g.integer_or("goal_attempts", p.goal_attempts, 1, 1000000);
  p.grid_cell_m = g.number_or("grid_cell_m", p.grid_cell_m, 1e-3, 1e3);
  p.grid_margin_m = g.number_or("grid_margin_m", p.grid_margin_m, 0, 1e3);
  if ((p.extent_m + 2.0 * p.grid_margin_m) / p.grid_cell_m > 4096.0)
    g.fail("grid_cell_m", "a cell that keeps the grid within 4096 cells a side (extent_m + 2 grid_margin_m)");
  p.grid_block_clearance_m = g.number_or("grid_block_clearance_m", p.grid_block_clearance_m, 0, 1e3);
  p.grid_slice_m = g.number_or("grid_slice_m", p.grid_slice_m, 1e-3, 1e3);
  p.base_duration_s = g.number_or("base_duration_s", p.base_duration_s, 0, 1e6);
  p.planning_speed_mps = g.number_or("planning_speed_mps", p.planning_speed_mps, 1e-3, 1e3);
  p.max_world_draws = g.integer_or("max_world_draws", p.max_world_draws, 1, 100000);
  try {
    p.validate();  // the generator's own check, behind the ones above
  } catch (const std::invalid_argument& e) {
    g.fail("world", std::string("parameters the generator accepts (") + e.what() + ")");
  }
  return p;
}

YAML::Node drawn_obstacles(const std::vector<DrawnObstacle>& drawn) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const DrawnObstacle& o : drawn) {
    YAML::Node n;
    n["name"] = o.name;
    n["type"] = o.type;
    const Eigen::Vector3d ypr(o.yaw_deg, 0.0, 0.0);
    if (o.type == "box") {
      n["center_m"] = exact_vector(o.position_m);
      n["size_m"] = exact_vector(o.size_m);
      n["yaw_pitch_roll_deg"] = exact_vector(ypr);
    } else if (o.type == "cylinder") {
      YAML::Node xy(YAML::NodeType::Sequence);
      xy.push_back(exact_number(o.position_m.x()));
      xy.push_back(exact_number(o.position_m.y()));
      xy.SetStyle(YAML::EmitterStyle::Flow);
      n["center_m"] = xy;
      n["radius_m"] = exact_number(o.radius_m);
      n["height_m"] = exact_number(o.height_m);
    } else {
      n["file"] = o.file;
      n["position_m"] = exact_vector(o.position_m);
      n["yaw_pitch_roll_deg"] = exact_vector(ypr);
      n["scale"] = exact_number(o.scale);
    }
    n.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(n);
  }
  return list;
}

YAML::Node exact_points(const std::vector<Eigen::Vector3d>& points) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const Eigen::Vector3d& p : points) list.push_back(exact_vector(p));
  return list;
}

}  // namespace geoflight::scenario::detail
