// The scenario loader in-process: empty sections, the lists of expected keys, the controller
// gains' one range check, where mesh files are found, and the reference's mission types.
// Each test names what was wrong on 69ad7f3.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "geoflight/scenario/scenario.hpp"
#include "temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using geoflight::scenario::parse_scenario;
using geoflight::scenario::Scenario;
using geoflight::scenario::ScenarioError;

const fs::path kData = GEOFLIGHT_DATA_DIR;

const std::string kWaypoints = R"(frame: NED
mission:
  type: waypoints
  waypoints: [{t_s: 0, position_m: [0, 0, 0]}, {t_s: 1, position_m: [0, 0, -1]}]
)";

const std::string kOffline = R"(frame: NED
mission:
  type: apf_offline
  goals: [[4, 0, -1]]
)";

/// The loader's message for `yaml`, or "" when it loads.
std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

/// The keys an "unknown key" message offers: what follows "expected one of: ".
std::set<std::string> offered_keys(const std::string& message) {
  std::set<std::string> keys;
  const auto from = message.find("expected one of: ");
  if (from == std::string::npos) return keys;
  std::istringstream list(message.substr(from + 17, message.find(" (docs", from) - from - 17));
  for (std::string k; std::getline(list, k, ',');) keys.insert(k.substr(k.find_first_not_of(' ')));
  return keys;
}

std::size_t mesh_triangles(const Scenario& sc, std::size_t i) {
  return std::get<geoflight::world::MeshShape>(sc.obstacles.at(i).shape).mesh.triangles.size();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

// On 69ad7f3 an optional section written with nothing under it (YAML null) was rejected as
// "unknown key": the loader skipped it without recording its key. It now reads as all
// defaults, the same Scenario as leaving the section out.
TEST(ScenarioLoader, AnEmptyTopLevelSectionIsAllDefaults) {
  const Scenario none = parse_scenario(kWaypoints, "test.yaml");
  for (const char* section : {"vehicle", "plant", "controller", "simulator", "start", "obstacles", "lidar",
                              "altimeter", "map", "disturbances", "estimator", "faults", "log"}) {
    Scenario sc;
    ASSERT_NO_THROW(sc = parse_scenario(kWaypoints + section + ":\n", "test.yaml")) << section << ": "
                                                                                   << error_of(kWaypoints + section + ":\n");
    EXPECT_EQ(sc.vehicle.mass_kg, none.vehicle.mass_kg) << section;
    EXPECT_EQ(sc.plant.inertia_kgm2, none.plant.inertia_kgm2) << section;
    EXPECT_EQ(sc.controller.gains.K_p, none.controller.gains.K_p) << section;
    EXPECT_EQ(sc.controller.max_tilt_rad, none.controller.max_tilt_rad) << section;
    EXPECT_EQ(sc.sim.dt_s, none.sim.dt_s) << section;
    EXPECT_EQ(sc.duration_s, none.duration_s) << section;
    EXPECT_EQ(sc.start.p, none.start.p) << section;
    EXPECT_EQ(sc.mission.online.lidar.rate_hz, none.mission.online.lidar.rate_hz) << section;
    EXPECT_EQ(sc.mission.online.altimeter_params.layer_elevations_rad,
              none.mission.online.altimeter_params.layer_elevations_rad) << section;
    EXPECT_EQ(sc.mission.online.map.resolution_m, none.mission.online.map.resolution_m) << section;
    EXPECT_EQ(sc.estimator.enabled, none.estimator.enabled) << section;
    EXPECT_EQ(sc.faults.rotors.size(), 0u) << section;
    EXPECT_EQ(sc.log_rate_hz, none.log_rate_hz) << section;
    EXPECT_EQ(sc.name, none.name) << section;
  }
}

TEST(ScenarioLoader, AnEmptyNestedSectionIsAllDefaults) {
  EXPECT_EQ(error_of(kWaypoints + "vehicle:\n  rotor:\n"), "");
  EXPECT_EQ(error_of(kWaypoints + "faults:\n  state_noise:\n  lidar:\n"), "");
  EXPECT_EQ(error_of(kWaypoints + "obstacles:\n  - {type: box, center_m: [9, 9, -1], size_m: [1, 1, 1], apf: }\n"), "");
  const Scenario none = parse_scenario(kOffline, "test.yaml");
  const std::string empty = kOffline + "  apf:\n  planner:\n    filter:\n    stuck:\n  limits:\n  escape:\n";
  ASSERT_EQ(error_of(empty), "");
  const Scenario sc = parse_scenario(empty, "test.yaml");
  EXPECT_EQ(sc.mission.offline.apf.attractive.k_a, none.mission.offline.apf.attractive.k_a);
  EXPECT_EQ(sc.mission.offline.dt_s, none.mission.offline.dt_s);
  EXPECT_EQ(sc.mission.offline.alpha.alpha0, none.mission.offline.alpha.alpha0);
  EXPECT_EQ(sc.mission.offline.stuck.window_s, none.mission.offline.stuck.window_s);
  EXPECT_EQ(sc.mission.limits_enabled, none.mission.limits_enabled);
  EXPECT_EQ(sc.mission.offline.escape, none.mission.offline.escape);
  const std::string online = R"(frame: NED
mission:
  type: apf_online
  goals: [[4, 0, -1]]
  online:
)";
  EXPECT_EQ(error_of(online), "");
}

// On 69ad7f3 Section::has() recorded nothing, so an optional sub-section that the file left
// out was missing from the keys an "unknown key" error offers (the `else { s.has(...); }`
// branches meant to record it did nothing).
TEST(ScenarioLoader, AnUnknownKeyOffersEveryOptionalSubSection) {
  struct Case {
    std::string yaml;
    std::set<std::string> offered;
  };
  const std::vector<Case> cases = {
      {kWaypoints + "vehicle: {bogus: 1}\n", {"layout", "mass_kg", "inertia_kgm2", "gravity_mps2", "rotor", "rotors"}},
      {kWaypoints + "plant: {bogus: 1}\n", {"actuators", "rotor", "rotors"}},
      {kOffline + "  bogus: 1\n", {"type", "goals", "apf", "planner", "limits", "escape"}},
      {kOffline + "  planner: {bogus: 1}\n", {"dt_s", "filter", "stuck"}},
      {kWaypoints + "faults: {bogus: 1}\n", {"rotors", "state_noise", "lidar"}},
      {kWaypoints + "obstacles:\n  - {type: box, center_m: [9, 9, -1], size_m: [1, 1, 1], bogus: 1}\n",
       {"name", "type", "center_m", "size_m", "apf"}},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.yaml);
    ASSERT_NE(message.find("unknown key"), std::string::npos) << c.yaml << "\n" << message;
    const std::set<std::string> offered = offered_keys(message);
    for (const std::string& k : c.offered) EXPECT_TRUE(offered.count(k)) << "'" << k << "' not offered: " << message;
  }
}

// On 69ad7f3 the mission section was never finished, so an unknown key in it (a typo, or a
// key of another mission type, such as `escape` on apf_dynamic, which the reference says is
// rejected) was silently ignored.
TEST(ScenarioLoader, AnUnknownMissionKeyIsRejected) {
  EXPECT_NE(error_of(kOffline + "  goals_tolerance_m: 0.1\n").find("test.yaml:5:3: key 'mission.goals_tolerance_m': unknown key"),
            std::string::npos)
      << error_of(kOffline + "  goals_tolerance_m: 0.1\n");
  const std::string dynamic = R"(frame: NED
mission:
  type: apf_dynamic
  goals: [[4, 0, -1]]
  escape: {enabled: false}
)";
  EXPECT_NE(error_of(dynamic).find("key 'mission.escape': unknown key"), std::string::npos) << error_of(dynamic);
  EXPECT_NE(error_of(kWaypoints + "  goals: [[1, 2, 3]]\n").find("'mission.goals'"), std::string::npos);
}

// The gains had two range checks that disagreed: the loader's [1e-9, 1e6] and the
// controller's validate() (> 0, finite). On 69ad7f3 a gain of 1e-10, which the controller
// accepts, was rejected by the loader. Now validate() is the one check, reported at the key.
TEST(ScenarioLoader, ControllerGainsHaveOneRangeCheck) {
  const std::string tiny = kWaypoints + "controller: {K_v: [1e-10, 4.7, 4.7]}\n";
  ASSERT_EQ(error_of(tiny), "");
  EXPECT_EQ(parse_scenario(tiny, "test.yaml").controller.gains.K_v.x(), 1e-10);
  const std::string message = error_of(kWaypoints + "controller:\n  K_R: [0, 2.3, 0.15]\n");
  EXPECT_NE(message.find("test.yaml:6:8: key 'controller.K_R': expected"), std::string::npos) << message;
  EXPECT_NE(message.find("must be positive"), std::string::npos) << message;
  EXPECT_NE(error_of(kWaypoints + "controller: {K_p: [6, -6, 6]}\n").find("'controller.K_p'"), std::string::npos);
}

// On 69ad7f3 a relative mesh path was tried against the current directory, the compiled-in
// data/ and the install prefix, never against the scenario file's own folder: a scenario with
// its mesh beside it failed unless run from that folder. The folder is now tried first.
TEST(ScenarioLoader, AMeshBesideTheScenarioIsFoundFirst) {
  const TempDir dir("geoflight_mesh_beside");
  ASSERT_FALSE(dir.path().empty());
  fs::copy_file(kData / "meshes" / "unit_cube.obj", dir.path() / "cube_beside_the_scenario.obj");
  fs::create_directories(dir.path() / "meshes");
  // The same name as a shipped mesh, but a cube: the scenario's folder must win over data/.
  fs::copy_file(kData / "meshes" / "unit_cube.obj", dir.path() / "meshes" / "l_building.obj");
  std::ofstream(dir.path() / "beside.yaml")
      << kWaypoints << "obstacles:\n"
      << "  - {type: mesh, file: cube_beside_the_scenario.obj, position_m: [5, 5, -1]}\n"
      << "  - {type: mesh, file: meshes/l_building.obj, position_m: [9, 9, -1]}\n";
  Scenario sc;
  ASSERT_NO_THROW(sc = geoflight::scenario::load_scenario((dir.path() / "beside.yaml").string()));
  const Scenario shipped = parse_scenario(kWaypoints + "obstacles:\n  - {type: mesh, file: meshes/l_building.obj}\n"
                                                       "  - {type: mesh, file: meshes/unit_cube.obj}\n",
                                          "test.yaml");
  ASSERT_NE(mesh_triangles(shipped, 0), mesh_triangles(shipped, 1)) << "the test needs two different meshes";
  EXPECT_EQ(mesh_triangles(sc, 0), mesh_triangles(shipped, 1));
  EXPECT_EQ(mesh_triangles(sc, 1), mesh_triangles(shipped, 1)) << "data/meshes/l_building.obj was taken";
}

// On 69ad7f3 GEOFLIGHT_DATA_DIR moved the scenario lookup (data_directory()) but not the mesh
// lookup: a mesh that exists only under that directory was not found.
TEST(ScenarioLoader, GeoflightDataDirMovesTheMeshLookup) {
  const TempDir data("geoflight_data_dir");
  ASSERT_FALSE(data.path().empty());
  fs::create_directories(data.path() / "meshes");
  fs::copy_file(kData / "meshes" / "unit_cube.obj", data.path() / "meshes" / "only_in_geoflight_data_dir.obj");
  const std::string yaml = kWaypoints + "obstacles:\n  - {type: mesh, file: meshes/only_in_geoflight_data_dir.obj}\n";
  EXPECT_NE(error_of(yaml).find("'obstacles[0].file'"), std::string::npos) << "found without the variable";
  const char* before = std::getenv("GEOFLIGHT_DATA_DIR");
  const std::string saved = before ? before : "";
  ::setenv("GEOFLIGHT_DATA_DIR", data.path().c_str(), 1);
  const std::string message = error_of(yaml);
  const std::string scenario_dir = geoflight::scenario::data_directory();
  if (before) ::setenv("GEOFLIGHT_DATA_DIR", saved.c_str(), 1);
  else ::unsetenv("GEOFLIGHT_DATA_DIR");
  EXPECT_EQ(message, "");
  EXPECT_EQ(scenario_dir, data.path().string());
}

// On 69ad7f3 docs/scenario_reference.md listed waypoints, apf_offline and apf_dynamic as the
// values of mission.type, not apf_online (which city.yaml uses).
TEST(ScenarioLoader, TheReferenceListsEveryMissionType) {
  const std::string message = error_of(kWaypoints.substr(0, kWaypoints.find("  type:")) + "  type: teleport\n");
  const auto from = message.find("expected one of ");
  ASSERT_NE(from, std::string::npos) << message;
  const std::string md = read_text(kData / ".." / "docs" / "scenario_reference.md");
  const auto row = md.find("| `mission.type` |");
  ASSERT_NE(row, std::string::npos);
  std::istringstream cells(md.substr(row, md.find('\n', row) - row));
  std::string cell;
  for (int i = 0; i < 5; ++i) std::getline(cells, cell, '|');  // "", key, unit, default, allowed
  std::istringstream values(message.substr(from + 16, message.find(", got", from) - from - 16));
  int n = 0;
  for (std::string v; std::getline(values, v, ',');) {
    v = v.substr(v.find_first_not_of(' '));
    EXPECT_NE(cell.find("`" + v + "`"), std::string::npos) << v << " missing from the allowed cell:" << cell;
    ++n;
  }
  EXPECT_EQ(n, 4) << message;
}
