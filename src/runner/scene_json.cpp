// scene.json: the world of a flight as a viewer needs it (scripts/flight_viewer.py), written
// from the scenario as loaded, so that generated worlds, --set overrides and mesh poses are
// the ones flown. World NED throughout; docs/log_format.md lists the keys.

#include <cmath>
#include <variant>

#include <nlohmann/json.hpp>

#include "geoflight/runner/runner.hpp"
#include "geoflight/world/obstacle.hpp"

namespace geoflight::sim {
namespace {

using Json = nlohmann::ordered_json;

// Coordinates to 0.1 mm (the precision of map_voxels.csv): a third of the digits of a double.
double rounded(double v) { return std::round(v * 1e4) / 1e4; }

Json vec3(const Eigen::Vector3d& v) { return Json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())}); }

const char* kind_name(const world::Obstacle& o) {
  if (std::holds_alternative<world::CylinderSpec>(o.shape)) return "cylinder";
  if (std::holds_alternative<world::BoxSpec>(o.shape)) return "box";
  return "mesh";
}

const char* mission_name(scenario::MissionKind k) {
  switch (k) {
    case scenario::MissionKind::kWaypoints: return "waypoints";
    case scenario::MissionKind::kApfOffline: return "apf_offline";
    case scenario::MissionKind::kApfDynamic: return "apf_dynamic";
    case scenario::MissionKind::kApfOnline: return "apf_online";
  }
  return "waypoints";
}

Json obstacle(const world::Obstacle& o) {
  // 5 mm chords: a 0.2 m pole gets 14 sides, a 0.7 m tank 26, and the file stays small.
  const world::TriangleMesh m = world::to_triangle_mesh(o, 5e-3);
  Json vertices = Json::array(), triangles = Json::array();
  for (const Eigen::Vector3d& v : m.vertices)
    for (int i = 0; i < 3; ++i) vertices.push_back(rounded(v[i]));
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) triangles.push_back(t[i]);
  Json j;
  j["name"] = o.name;
  j["kind"] = kind_name(o);
  j["vertices_m"] = std::move(vertices);
  j["triangles"] = std::move(triangles);
  return j;
}

}  // namespace

std::string scene_json(const scenario::Scenario& sc) {
  Json j;
  j["frame"] = "NED";
  j["scenario"] = sc.name;
  j["mission"] = mission_name(sc.mission.kind);
  j["start_m"] = vec3(sc.start.p);
  Json goals = Json::array();
  if (sc.mission.kind == scenario::MissionKind::kWaypoints) {
    for (std::size_t i = 1; i < sc.mission.waypoints.size(); ++i) goals.push_back(vec3(sc.mission.waypoints[i].position_m));
  } else {
    for (const Eigen::Vector3d& g : sc.mission.goals) goals.push_back(vec3(g));
  }
  j["goals_m"] = std::move(goals);
  j["collision_radius_m"] = sc.vehicle_radius_m;
  if (sc.mission.kind == scenario::MissionKind::kApfOnline) j["map_resolution_m"] = sc.mission.online.map.resolution_m;
  else j["map_resolution_m"] = nullptr;
  // Arm tips in body FRD (the plant's rotors: what flies), and each rotor's spin.
  Json rotors = Json::array();
  for (const model::Rotor& r : sc.plant.rotors) {
    Json rj;
    rj["position_m"] = vec3(r.position_m());
    rj["spin_direction"] = r.spin_direction;
    rotors.push_back(std::move(rj));
  }
  j["rotors"] = std::move(rotors);
  Json obstacles = Json::array();
  for (const world::Obstacle& o : sc.obstacles) obstacles.push_back(obstacle(o));
  j["obstacles"] = std::move(obstacles);
  return j.dump() + "\n";
}

}  // namespace geoflight::sim
