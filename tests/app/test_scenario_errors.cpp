// Bad scenario files: every error class gives exit code 2 and a message naming the file,
// line, column and key.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "geoflight/scenario/scenario.hpp"

namespace {
namespace fs = std::filesystem;

const char* kGood = R"(frame: NED
vehicle:
  mass_kg: 1.52
controller:
  K_p: [6, 6, 6]
simulator:
  duration_s: 1
mission:
  type: waypoints
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 1, position_m: [0, 0, -1]}
)";

struct Result {
  int exit_code;
  std::string err;
};

Result run_uav_sim(const std::string& yaml, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() / ("geoflight_err_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << yaml;
  const std::string cmd = std::string(GEOFLIGHT_UAV_SIM) + " --quiet --scenario " + file.string() + " --out " +
                          (dir / "out").string() + " " + extra + " 2>" + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir / "err.txt");
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

struct Case {
  const char* what;
  std::string yaml;
  std::string key;
  int line;
};

/// Each case exits with code 2 and names bad.yaml:line: and the key with what was expected.
void expect_each_rejected(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const Result r = run_uav_sim(c.yaml);
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find("bad.yaml:" + std::to_string(c.line) + ":"), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find("'" + c.key + "'"), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find("expected"), std::string::npos) << c.what << ": " << r.err;
  }
}
}  // namespace

TEST(ScenarioErrors, TheGoodFileFlies) {
  const Result r = run_uav_sim(kGood);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(ScenarioErrors, EachErrorClassNamesFileLineColumnAndKey) {
  const std::vector<Case> cases = {
      {"unknown key", replace(kGood, "  mass_kg: 1.52", "  mass_kgg: 1.52"), "vehicle.mass_kgg", 3},
      {"wrong type", replace(kGood, "mass_kg: 1.52", "mass_kg: heavy"), "vehicle.mass_kg", 3},
      {"wrong type (list)", replace(kGood, "K_p: [6, 6, 6]", "K_p: 6"), "controller.K_p", 5},
      {"list length", replace(kGood, "K_p: [6, 6, 6]", "K_p: [6, 6]"), "controller.K_p", 5},
      {"out of range", replace(kGood, "mass_kg: 1.52", "mass_kg: -1"), "vehicle.mass_kg", 3},
      {"non-finite", replace(kGood, "mass_kg: 1.52", "mass_kg: .nan"), "vehicle.mass_kg", 3},
      {"missing required", replace(kGood, "  type: waypoints\n", ""), "mission.type", 9},
      {"missing frame", replace(kGood, "frame: NED\n", ""), "frame", 1},
      {"wrong frame", replace(kGood, "frame: NED", "frame: ENU"), "frame", 1},
      {"bad choice", replace(kGood, "type: waypoints", "type: teleport"), "mission.type", 9},
      {"waypoint time order", replace(kGood, "{t_s: 1,", "{t_s: 0,"), "mission.waypoints[1].t_s", 12},
      {"start below ground", std::string(kGood) + "start:\n  position_m: [0, 0, 3]\n", "start.position_m", 14},
      {"altimeter cone", std::string(kGood) + "altimeter:\n  half_cone_deg: 90\n", "altimeter.half_cone_deg", 14},
  };
  expect_each_rejected(cases);
}

TEST(ScenarioErrors, BadWindAndAerodynamicsNameTheirKeys) {
  const std::string g = kGood;
  const std::vector<Case> cases = {
      {"intensity", g + "wind:\n  turbulence: {intensity: strong, altitude_m: 10, airspeed_mps: 3}\n",
       "wind.turbulence.intensity", 14},
      {"altitude below 10 ft", g + "wind:\n  turbulence: {intensity: moderate, altitude_m: 1, airspeed_mps: 3}\n",
       "wind.turbulence.altitude_m", 14},
      {"no convection speed", g + "wind:\n  turbulence: {intensity: moderate, altitude_m: 10}\n",
       "wind.turbulence.airspeed_mps", 14},
      {"gust duration", g + "wind:\n  gusts:\n    - {start_s: 1, amplitude_mps: [1, 0, 0]}\n", "wind.gusts[0].duration_s",
       15},
      {"mean wind", g + "wind:\n  mean_mps: [90, 90, 0]\n", "wind.mean_mps", 14},
      {"negative rotor drag", g + "aerodynamics:\n  rotor_drag_Ns_per_m_rad: -1\n", "aerodynamics.rotor_drag_Ns_per_m_rad", 14},
      {"ground-effect clamp", g + "aerodynamics:\n  ground_effect: {rotor_radius_m: 0.1, min_height_radii: 0.2}\n",
       "aerodynamics.ground_effect.min_height_radii", 14},
  };
  expect_each_rejected(cases);
}

TEST(ScenarioErrors, BrokenYamlAndMissingFilesAreBadInput) {
  EXPECT_EQ(run_uav_sim("frame: NED\nmission: [unclosed\n").exit_code, 2);
  const Result r = run_uav_sim(kGood, "--set controller.K_pp=[1,1,1]");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'controller.K_pp'"), std::string::npos) << r.err;
  const int status = std::system((std::string(GEOFLIGHT_UAV_SIM) + " --quiet --scenario /nonexistent.yaml 2>/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

TEST(ScenarioErrors, BareNamesAreFoundInTheDataDirectory) {
  const std::string p = geoflight::scenario::resolve_scenario_path("free_flight.yaml");
  EXPECT_TRUE(fs::exists(p)) << p;
}

// An empty optional section (`log:` with nothing under it, YAML null) is "all defaults". On
// 69ad7f3 uav_sim rejected it with "unknown key 'log'": the loader skipped a null section
// without recording its key. (Every section is checked in-process in test_scenario_loader.cpp.)
TEST(ScenarioErrors, AnEmptyOptionalSectionFlies) {
  const Result r = run_uav_sim(std::string(kGood) + "log:\nestimator:\nfaults:\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The list printed with an unknown top-level key names every top-level key the loader
// accepts. On 69ad7f3 it named only the sections present in the file or read as lists
// (log, estimator, faults, plant, start, lidar, map were missing from it).
TEST(ScenarioErrors, AnUnknownTopLevelKeyListsEveryAcceptedKey) {
  const Result r = run_uav_sim(std::string(kGood) + "bogus: 1\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:13:1: key 'bogus': unknown key"), std::string::npos) << r.err;
  const auto from = r.err.find("expected one of: ");
  ASSERT_NE(from, std::string::npos) << r.err;
  const std::string list = r.err.substr(from, r.err.find(" (docs", from) - from) + ",";
  for (const char* key : {"frame", "name", "vehicle", "plant", "controller", "simulator", "start", "mission",
                          "obstacles", "lidar", "altimeter", "map", "disturbances", "estimator", "faults", "log"})
    EXPECT_NE(list.find(std::string(" ") + key + ","), std::string::npos) << key << " missing from: " << list;
}

// A vehicle that validate() rejects is reported at the key that made it invalid. On 69ad7f3
// every such failure was reported under 'vehicle.mass_kg' (at the mass's line).
TEST(ScenarioErrors, AnInvalidVehicleNamesTheKeyThatFailed) {
  const std::string rotors_in_a_row =
      "  rotors: [{angle_deg: 0}, {angle_deg: 0}, {angle_deg: 0}, {angle_deg: 0}]\n";
  const std::vector<Case> cases = {
      {"inertia not positive definite",
       replace(kGood, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n  inertia_kgm2: [0.03, -0.04, 0.09]\n"),
       "vehicle.inertia_kgm2", 4},
      {"plant inertia not symmetric",
       std::string(kGood) + "plant:\n  inertia_kgm2: [0.03, 0.01, 0, 0, 0.04, 0, 0, 0, 0.09]\n",
       "plant.inertia_kgm2", 14},
      {"singular rotor layout", replace(kGood, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n" + rotors_in_a_row),
       "vehicle.rotors", 4},
      {"rotor speeds", replace(kGood, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n  rotor: {speed_min_radps: 5000}\n"),
       "vehicle.rotor.speed_min_radps", 4},
  };
  expect_each_rejected(cases);
}

// A wrong --set value is reported as coming from the command line, naming the --set. On
// 69ad7f3 it was reported at "bad.yaml:1:1" (the position inside the parsed value string).
TEST(ScenarioErrors, AWrongOverrideNamesTheCommandLine) {
  struct Override {
    std::string set;
    std::string key;
  };
  const std::vector<Override> overrides = {
      {"vehicle.mass_kg=heavy", "vehicle.mass_kg"},
      {"mission.waypoints.1.t_s=-5", "mission.waypoints[1].t_s"},
      {"start.position_m=[0,0]", "start.position_m"},
      {"controller.K_pp=[1,1,1]", "controller.K_pp"},
  };
  for (const Override& c : overrides) {
    const Result r = run_uav_sim(kGood, "--set '" + c.set + "'");
    EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.err;
    EXPECT_NE(r.err.find("--set '" + c.set + "': key '" + c.key + "': "), std::string::npos) << c.set << ": " << r.err;
    EXPECT_EQ(r.err.find("bad.yaml:1:1"), std::string::npos) << c.set << ": " << r.err;
  }
}

// A key written with no value is a value forgotten, not a request for the default (leaving
// the key out is that): on 389920e `mass_kg:`, `K_p: ~` and `--set mission.goal_tolerance_m=`
// flew silently with the defaults. An empty section still means all defaults (above).
TEST(ScenarioErrors, AKeyWithNoValueIsAnError) {
  expect_each_rejected({
      {"empty number", replace(kGood, "mass_kg: 1.52", "mass_kg:"), "vehicle.mass_kg", 3},
      {"null vector", replace(kGood, "K_p: [6, 6, 6]", "K_p: ~"), "controller.K_p", 5},
      {"null choice", replace(kGood, "frame: NED", "frame: null"), "frame", 1},
  });
  for (const std::string set : {"mission.goal_tolerance_m=", "mission.goal_tolerance_m=null", "log.rate_hz=~"}) {
    const Result r = run_uav_sim(kGood, "--set '" + set + "'");
    EXPECT_EQ(r.exit_code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find("--set '" + set + "'"), std::string::npos) << set << ": " << r.err;
    EXPECT_NE(r.err.find("for its default"), std::string::npos) << set << ": " << r.err;
  }
}
