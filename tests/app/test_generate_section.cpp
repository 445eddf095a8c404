// A scenario file's generate: section (docs/scenario_reference.md, generate): the generator
// draws obstacles, start, goals and duration on the file's own settings, the same world for the
// same seed; the scenario as flown (resolved_yaml, uav_sim --write-scenario) reads back into the
// identical scenario and flies the identical flight; and bad generate: files are errors that
// name the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/scenario/world_generator.hpp"
#include "process.hpp"
#include "scenario_fingerprint.hpp"
#include "temp_dir.hpp"

using namespace geoflight;
namespace fs = std::filesystem;
using scenario::MissionKind;

namespace {

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

const char* const kBase = R"(frame: NED
name: gen
simulator: {dt_s: 0.001, collision_radius_m: 0.2}
mission:
  type: apf_offline
  goal_tolerance_m: 0.05
  apf: {k_a: 0.5, k_r: 0.7, eta0_m: 2.5, gamma: 3}
  planner: {dt_s: 0.01}
)";

std::string error_of(const std::string& text) {
  try {
    scenario::parse_scenario(text, "gen.yaml");
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(GenerateSection, DrawsTheGeneratorsWorldOnTheFilesOwnSettings) {
  const scenario::Scenario a = scenario::load_scenario(data("generated_city.yaml"), {"generate.seed=5"});
  const scenario::Scenario city = scenario::load_scenario(data("city.yaml"));
  EXPECT_EQ(a.world_seed, std::optional<std::uint64_t>(5));
  EXPECT_EQ(a.name, "generated_city");
  EXPECT_EQ(a.mission.kind, MissionKind::kApfOnline);
  // What the file states is flown as stated (city.yaml's settings, copied into the file).
  EXPECT_EQ(a.controller.gains.K_p, city.controller.gains.K_p);
  EXPECT_EQ(a.plant.mass_kg, city.plant.mass_kg);
  EXPECT_EQ(a.mission.online.lidar.beams_per_layer, city.mission.online.lidar.beams_per_layer);
  EXPECT_EQ(a.vehicle_radius_m, city.vehicle_radius_m);
  // What it draws is the generator's world for that seed: the same start, goals and obstacles
  // as generate_world on city.yaml (whose settings the file repeats), and it keeps the
  // generator's guarantees.
  const scenario::WorldGeneratorParams p = scenario::WorldGeneratorParams::city(MissionKind::kApfOnline);
  const scenario::GeneratedWorld g = scenario::generate_world_detailed(p, 5);
  EXPECT_EQ(test::world_fingerprint(a), test::world_fingerprint(g.scenario));
  EXPECT_TRUE(scenario::check_connectivity(a, p).ok());
  EXPECT_GE(a.mission.goals.size(), 2u);
  EXPECT_GE(a.obstacles.size(), 1u);

  EXPECT_EQ(test::world_fingerprint(a),
            test::world_fingerprint(scenario::load_scenario(data("generated_city.yaml"), {"generate.seed=5"})));
  EXPECT_NE(test::world_fingerprint(a),
            test::world_fingerprint(scenario::load_scenario(data("generated_city.yaml"), {"generate.seed=6"})));
  // A duration the file sets is kept; without one it is the generator's.
  EXPECT_EQ(a.duration_s, g.scenario.duration_s);
  const scenario::Scenario fixed =
      scenario::load_scenario(data("generated_city.yaml"), {"generate.seed=5", "simulator.duration_s=42"});
  EXPECT_EQ(fixed.duration_s, 42.0);
  // Without generate.seed, the world seed is simulator.seed.
  const scenario::Scenario by_sim_seed =
      scenario::parse_scenario(std::string(kBase) + "generate: {world: forest}\n", "gen.yaml", {"simulator.seed=9"});
  EXPECT_EQ(by_sim_seed.world_seed, std::optional<std::uint64_t>(9));
}

TEST(GenerateSection, TheScenarioAsFlownReadsBackIdenticalAndFliesTheSameFlight) {
  TempDir tmp;
  for (const char* file : {"generated_city.yaml", "generated_forest.yaml"}) {
    const scenario::Scenario drawn = scenario::load_scenario(data(file), {"generate.seed=3"});
    const fs::path written = tmp.path() / (std::string("resolved_") + file);
    sim::write_scenario(drawn, written.string());
    const scenario::Scenario again = scenario::load_scenario(written.string());
    EXPECT_FALSE(again.world_seed) << file;
    EXPECT_EQ(test::world_fingerprint(drawn), test::world_fingerprint(again)) << file;
    sim::RunOptions opts;
    opts.duration_s = 4.0;  // off the ground and into the obstacles' influence
    const sim::RunResult a = sim::run(drawn, opts), b = sim::run(again, opts);
    EXPECT_EQ(a.log.text(), b.log.text()) << file;
    EXPECT_EQ(a.summary.min_clearance_m, b.summary.min_clearance_m) << file;
    EXPECT_EQ(a.summary.world_seed, std::optional<long long>(3)) << file;
  }
}

TEST(GenerateSection, UavSimWritesTheScenarioItDrewAndItsReplayGivesTheSameSummary) {
  TempDir tmp;
  const fs::path written = tmp.path() / "drawn" / "scenario.yaml";
  const ProcessOutcome first =
      run_process({GEOFLIGHT_UAV_SIM, "--quiet", "--scenario", data("generated_forest.yaml"), "--set",
                   "generate.seed=4", "--write-scenario", written.string(), "--out", (tmp.path() / "a").string()},
                  300);
  ASSERT_TRUE(first.exited);
  ASSERT_TRUE(fs::is_regular_file(written));
  const ProcessOutcome replay = run_process(
      {GEOFLIGHT_UAV_SIM, "--quiet", "--scenario", written.string(), "--out", (tmp.path() / "b").string()}, 300);
  ASSERT_TRUE(replay.exited);
  EXPECT_EQ(first.code, replay.code);
  EXPECT_EQ(read_file(tmp.path() / "a" / "log.csv"), read_file(tmp.path() / "b" / "log.csv"));
  nlohmann::json sa = nlohmann::json::parse(read_file(tmp.path() / "a" / "summary.json"));
  nlohmann::json sb = nlohmann::json::parse(read_file(tmp.path() / "b" / "summary.json"));
  EXPECT_EQ(sa["world_seed"], 4);
  EXPECT_TRUE(sb["world_seed"].is_null());
  for (const char* clock : {"wall_time_s", "real_time_factor", "control_step_us", "world_seed"}) {
    sa.erase(clock);
    sb.erase(clock);
  }
  EXPECT_EQ(sa, sb);
  // A file that does not draw is written as read, with its overrides.
  const fs::path plain = tmp.path() / "free_flight.yaml";
  ASSERT_TRUE(run_process({GEOFLIGHT_UAV_SIM, "--quiet", "--scenario", "free_flight.yaml", "--set",
                           "controller.K_p=[5, 5, 5]", "--write-scenario", plain.string(), "--duration", "1", "--out",
                           (tmp.path() / "c").string()},
                          300)
                  .exited);
  EXPECT_EQ(scenario::load_scenario(plain.string()).controller.gains.K_p, Eigen::Vector3d(5, 5, 5));
}

TEST(GenerateSection, BadGenerateSectionsNameTheKey) {
  const std::string base(kBase);
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos ? ::testing::AssertionSuccess()
                                               : ::testing::AssertionFailure() << msg;
  };
  EXPECT_TRUE(has(error_of(base + "generate: {seed: 1}\n"), "key 'generate.world'"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: desert}\n"), "key 'generate.world'"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: city, extent: 20}\n"), "extent"));
  EXPECT_TRUE(
      has(error_of(base + "generate: {world: city, obstacles_min: 9, obstacles_max: 3}\n"), "generate.obstacles_max"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: city, edge_margin_m: 20, extent_m: 30}\n"),
                  "generate.edge_margin_m"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: city, city_box_share: 0.8, city_cylinder_share: 0.5}\n"),
                  "generate.city_cylinder_share"));
  // A world that cannot be drawn: legs of 50 m in a 10 m square.
  EXPECT_TRUE(has(error_of(base + "generate: {world: forest, extent_m: 10, min_leg_m: 50, goal_attempts: 5, "
                                  "max_world_draws: 2}\n"),
                  "key 'generate.seed'"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: forest}\nobstacles:\n  - {type: cylinder, center_m: [1, 1], "
                                  "radius_m: 1, height_m: 3}\n"),
                  "key 'obstacles': expected no obstacles beside generate"));
  EXPECT_TRUE(has(error_of(base + "generate: {world: forest}\nstart: {position_m: [1, 1, 0]}\n"), "key 'start'"));
  std::string with_goals = base;
  with_goals.insert(with_goals.find("  apf:"), "  goals: [[1, 1, -2]]\n");
  EXPECT_TRUE(has(error_of(with_goals + "generate: {world: forest}\n"), "key 'mission.goals'"));
  EXPECT_TRUE(has(error_of("frame: NED\nmission:\n  type: waypoints\n  waypoints:\n    - {t_s: 0, position_m: [0, 0, "
                           "-1]}\n    - {t_s: 5, position_m: [1, 0, -1]}\ngenerate: {world: city}\n"),
                  "apf_offline or apf_online"));
  // The file and line of the offending key.
  EXPECT_TRUE(has(error_of(base + "generate:\n  world: city\n  goals_max: 0\n"), "gen.yaml:11:"));
}
