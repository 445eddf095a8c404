// Random worlds (scenario/world_generator.hpp): the generator's own guarantees, then flights
// through cities and forests, online (lidar -> OctoMap -> APF) and offline (the APF chart),
// with zero collisions and at least 95 % of all goals reached.
//
// GEOFLIGHT_GENERATED_WORLDS=N flies N worlds (0 skips) instead of the default (24; 4 in a build with
// AddressSanitizer, detected from the compiler's own macro, since the sanitizer build defines
// none of ours). GEOFLIGHT_GENERATED_WORLDS_SEED=S starts the seeds at S instead of 1.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geoflight/scenario/scenario.hpp"
#include "geoflight/scenario/world_generator.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/world/obstacle_world.hpp"
#include "log_table.hpp"
#include "scenario_fingerprint.hpp"

using namespace geoflight;
using scenario::MissionKind;
using scenario::WorldGeneratorParams;
using scenario::WorldKind;

#if defined(__SANITIZE_ADDRESS__)
#define GEOFLIGHT_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GEOFLIGHT_TEST_ASAN 1
#endif
#endif

namespace {

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == '\0' && n >= 0 ? n : fallback;
}

#ifdef GEOFLIGHT_TEST_ASAN
constexpr long kDefaultFlights = 4;
#else
constexpr long kDefaultFlights = 24;
#endif

WorldGeneratorParams params(WorldKind kind, MissionKind mission) {
  return kind == WorldKind::kCity ? WorldGeneratorParams::city(mission) : WorldGeneratorParams::forest(mission);
}

/// Every number that defines the world, at full precision.
/// The name and seed, and the drawn world.
std::string fingerprint(const scenario::Scenario& sc) {
  return sc.name + " seed " + std::to_string(sc.seed) + "\n" + test::world_fingerprint(sc);
}

/// Lowest point (most negative z) of an obstacle: its top in NED.
double top_z(const world::Obstacle& o) {
  if (const auto* c = std::get_if<world::CylinderSpec>(&o.shape)) return c->base_z_m - c->height_m;
  if (const auto* b = std::get_if<world::BoxSpec>(&o.shape)) return b->center_m.z() - 0.5 * b->size_m.z();
  double z = 0.0;
  for (const auto& v : std::get<world::MeshShape>(o.shape).mesh.vertices) z = std::min(z, v.z());
  return z;
}

double bottom_z(const world::Obstacle& o) {
  if (const auto* c = std::get_if<world::CylinderSpec>(&o.shape)) return c->base_z_m;
  if (const auto* b = std::get_if<world::BoxSpec>(&o.shape)) return b->center_m.z() + 0.5 * b->size_m.z();
  double z = -1e9;
  for (const auto& v : std::get<world::MeshShape>(o.shape).mesh.vertices) z = std::max(z, v.z());
  return z;
}

const std::vector<std::pair<WorldKind, MissionKind>>& all_kinds() {
  static const std::vector<std::pair<WorldKind, MissionKind>> k = {{WorldKind::kCity, MissionKind::kApfOnline},
                                                                   {WorldKind::kCity, MissionKind::kApfOffline},
                                                                   {WorldKind::kForest, MissionKind::kApfOnline},
                                                                   {WorldKind::kForest, MissionKind::kApfOffline}};
  return k;
}

/// f(params, scenario) for seeds 1..10 of every kind and mission, each under a SCOPED_TRACE.
template <class F>
void for_each_world(F&& f) {
  for (const auto& [kind, mission] : all_kinds()) {
    const WorldGeneratorParams p = params(kind, mission);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const scenario::Scenario sc = scenario::generate_world(p, seed);
      SCOPED_TRACE(sc.name);
      f(p, sc);
    }
  }
}

std::string fmt3(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.2f, %.2f, %.2f)", v.x(), v.y(), v.z());
  return b;
}

/// What the log says about a failed flight: where it ended, where it came closest, where the
/// vehicle lagged its reference most, and how low the reference and the vehicle went.
std::string diagnose(const sim::RunResult& r, const scenario::Scenario& sc) {
  const test::LogTable log(r.log);
  if (log.rows() == 0) return "  (empty log)";
  std::ostringstream s;
  s.precision(3);
  const std::size_t last = log.rows() - 1;
  auto where = [&](std::size_t k) {
    std::ostringstream w;
    w.precision(3);
    w << "t " << log.at(k, "t_s") << " s p " << fmt3(log.vec(k, "p_", "_m")) << " p_d " << fmt3(log.vec(k, "pd_", "_m"))
      << " |v| " << log.vec(k, "v_", "_mps").norm() << " |e_p| "
      << (log.vec(k, "p_", "_m") - log.vec(k, "pd_", "_m")).norm();
    if (log.has("clearance_m")) w << " clearance " << log.at(k, "clearance_m");
    return w.str();
  };
  std::size_t k_min_clear = 0, k_max_err = 0, k_low_ref = 0, k_low_p = 0;
  bool airborne = false;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    if (log.has("clearance_m") && log.at(k, "clearance_m") < log.at(k_min_clear, "clearance_m")) k_min_clear = k;
    const double e = (log.vec(k, "p_", "_m") - log.vec(k, "pd_", "_m")).norm();
    if (e > (log.vec(k_max_err, "p_", "_m") - log.vec(k_max_err, "pd_", "_m")).norm()) k_max_err = k;
    airborne = airborne || log.at(k, "p_z_m") < -0.5;
    if (airborne) {
      if (log.at(k, "pd_z_m") > log.at(k_low_ref, "pd_z_m") || k_low_ref == 0) k_low_ref = k;
      if (log.at(k, "p_z_m") > log.at(k_low_p, "p_z_m") || k_low_p == 0) k_low_p = k;
    }
  }
  world::ObstacleWorld w;
  for (const auto& o : sc.obstacles) w.add(o);
  auto nearest = [&](std::size_t k) {
    world::ObstacleDistance d;
    w.min_distance(log.vec(k, "p_", "_m"), sc.vehicle_radius_m, &d);
    const world::Obstacle& o = sc.obstacles[d.index];
    std::ostringstream n;
    n.precision(3);
    n << o.name << " (nearest point " << fmt3(d.nearest_m) << ", top at " << -top_z(o) << " m)";
    if (sc.mission.kind == MissionKind::kApfOnline) {  // did the map know it? (the map at the end)
      int mapped = 0;
      for (const auto& v : r.map_voxels) mapped += (v - d.nearest_m).norm() < 0.5;
      n << ", " << mapped << " map voxels within 0.5 m of that point at the end";
    }
    return n.str();
  };
  const int next = std::min<int>(r.summary.goals_reached, static_cast<int>(sc.mission.goals.size()) - 1);
  s << "  end:            " << where(last) << "\n"
    << "  next goal:      " << fmt3(sc.mission.goals[static_cast<std::size_t>(next)]) << " (goal " << next + 1 << ")\n"
    << "  min clearance:  " << where(k_min_clear) << "\n"
    << "                  nearest obstacle " << nearest(k_min_clear) << "\n"
    << "  max |p - p_d|:  " << where(k_max_err) << "\n"
    << "  lowest p_d after take-off: " << where(k_low_ref) << "\n"
    << "  lowest p after take-off:   " << where(k_low_p) << "\n"
    << "  saturated " << 100.0 * r.summary.saturated_fraction << " % (thrust "
    << 100.0 * r.summary.thrust_saturated_fraction << " %, torque " << 100.0 * r.summary.torque_saturated_fraction
    << " %), ground touches " << r.summary.ground_touches << ", max |a_d| "
    << r.summary.max_desired_acceleration_mps2.value_or(0.0) << " m/s2";
  return s.str();
}

}  // namespace

// ---- the generator ----------------------------------------------------------------------

TEST(GeneratedWorlds, SameSeedGivesTheSameWorldAnotherSeedAnother) {
  for (const auto& [kind, mission] : all_kinds()) {
    const WorldGeneratorParams p = params(kind, mission);
    const std::string a = fingerprint(scenario::generate_world(p, 7));
    EXPECT_EQ(a, fingerprint(scenario::generate_world(p, 7))) << scenario::name_of(kind);
    EXPECT_NE(a, fingerprint(scenario::generate_world(p, 8))) << scenario::name_of(kind);
  }
}

TEST(GeneratedWorlds, StartAndGoalsLieInFreeSpaceWithinTheExtent) {
  for_each_world([](const WorldGeneratorParams& p, const scenario::Scenario& sc) {
    {
      world::ObstacleWorld w;
      for (const auto& o : sc.obstacles) w.add(o);
      const double r = sc.vehicle_radius_m;
      EXPECT_EQ(sc.start.p.z(), 0.0);
      for (double h = 0.0; h <= p.altitude_max_m + 1e-9; h += 0.1)  // the climb from the ground
        EXPECT_GE(w.min_distance(Eigen::Vector3d(sc.start.p.x(), sc.start.p.y(), -h), r), 1.0) << "h " << h;
      ASSERT_GE(sc.mission.goals.size(), 2u);
      ASSERT_LE(sc.mission.goals.size(), 4u);
      Eigen::Vector2d from = sc.start.p.head<2>();
      for (const auto& g : sc.mission.goals) {
        EXPECT_GE(w.min_distance(g, r), 1.0) << g.transpose();
        EXPECT_FALSE(w.inside(g));
        EXPECT_GE(-g.z(), 1.0);
        EXPECT_LE(-g.z(), 3.0);
        EXPECT_LE(g.head<2>().cwiseAbs().maxCoeff(), 0.5 * p.extent_m);
        EXPECT_GE((g.head<2>() - from).norm(), p.min_leg_m);
        from = g.head<2>();
      }
      EXPECT_LE(sc.start.p.head<2>().cwiseAbs().maxCoeff(), 0.5 * p.extent_m);
    }
  });
}

TEST(GeneratedWorlds, TheGridConnectsEveryLegAndTheDurationCoversIt) {
  for (const auto& [kind, mission] : all_kinds()) {
    const WorldGeneratorParams p = params(kind, mission);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const scenario::GeneratedWorld gw = scenario::generate_world_detailed(p, seed);
      const scenario::Scenario& sc = gw.scenario;
      SCOPED_TRACE(gw.describe());
      const scenario::ConnectivityReport c = scenario::check_connectivity(sc, p);
      EXPECT_TRUE(c.start_free);
      EXPECT_TRUE(c.goals_free);
      EXPECT_TRUE(c.connected);
      ASSERT_EQ(c.leg_length_m.size(), sc.mission.goals.size());
      Eigen::Vector2d from = sc.start.p.head<2>();
      double climbs = 0.0, z = 0.0;
      for (std::size_t i = 0; i < c.leg_length_m.size(); ++i) {
        // A 4-neighbour path is at least the straight line's Manhattan length, less a cell.
        const Eigen::Vector2d to = sc.mission.goals[i].head<2>();
        EXPECT_GE(c.leg_length_m[i], (to - from).lpNorm<1>() - 2.0 * p.grid_cell_m);
        EXPECT_EQ(c.leg_length_m[i], gw.connectivity.leg_length_m[i]);
        climbs += std::abs(sc.mission.goals[i].z() - z);
        z = sc.mission.goals[i].z();
        from = to;
      }
      double grid = 0.0;
      for (double l : c.leg_length_m) grid += l;
      EXPECT_NEAR(gw.path_length_m, grid + climbs, 1e-9);
      EXPECT_GE(sc.duration_s, p.base_duration_s + gw.path_length_m / p.planning_speed_mps);
      EXPECT_GT(c.blocked_cells, 0);
    }
  }
}

TEST(GeneratedWorlds, TheGridSeesAWallThatCutsTheWorldAndAGoalInsideAnObstacle) {
  const WorldGeneratorParams p = WorldGeneratorParams::city(MissionKind::kApfOnline);
  scenario::Scenario sc = scenario::generate_world(p, 3);
  sc.obstacles.clear();
  sc.start.p = {-10.0, 0.0, 0.0};
  sc.mission.goals = {{10.0, 0.0, -2.0}};
  scenario::ConnectivityReport open = scenario::check_connectivity(sc, p);
  EXPECT_TRUE(open.ok());
  ASSERT_EQ(open.leg_length_m.size(), 1u);
  EXPECT_NEAR(open.leg_length_m[0], 20.0, 1.0);
  EXPECT_EQ(open.blocked_cells, 0);

  world::Obstacle wall;  // 50 m long: wider than the grid (extent 30 m + 2 x 3 m margin)
  wall.shape = world::BoxSpec{{0.0, 0.0, -5.0}, {0.3, 50.0, 10.0}, Eigen::Matrix3d::Identity()};
  sc.obstacles.push_back(wall);
  const scenario::ConnectivityReport cut = scenario::check_connectivity(sc, p);
  EXPECT_TRUE(cut.start_free);
  EXPECT_TRUE(cut.goals_free);
  EXPECT_FALSE(cut.connected);
  EXPECT_LT(cut.leg_length_m[0], 0.0);

  // A wall with a 3 m door: connected again, the long way round the door.
  sc.obstacles.clear();
  wall.shape = world::BoxSpec{{0.0, -14.0, -5.0}, {0.3, 25.0, 10.0}, Eigen::Matrix3d::Identity()};
  sc.obstacles.push_back(wall);
  wall.shape = world::BoxSpec{{0.0, 15.5, -5.0}, {0.3, 28.0, 10.0}, Eigen::Matrix3d::Identity()};
  sc.obstacles.push_back(wall);
  sc.mission.goals = {{10.0, -5.0, -2.0}};
  const scenario::ConnectivityReport door = scenario::check_connectivity(sc, p);
  EXPECT_TRUE(door.connected);
  EXPECT_GT(door.leg_length_m[0], 24.0);

  sc.mission.goals = {{0.0, -14.0, -2.0}};  // inside the wall
  EXPECT_FALSE(scenario::check_connectivity(sc, p).goals_free);
  sc.mission.goals = {{10.0, -5.0, -2.0}};
  sc.start.p = {0.6, -10.0, 0.0};  // 0.45 m from the wall's face
  EXPECT_FALSE(scenario::check_connectivity(sc, p).start_free);
}

TEST(GeneratedWorlds, ObstaclesLoadIntoTheObstacleWorldStandOnTheGroundAndRiseAboveTheFlightBand) {
  int meshes = 0, boxes = 0, city_cylinders = 0;
  for_each_world([&](const WorldGeneratorParams& p, const scenario::Scenario& sc) {
    const WorldKind kind = p.kind;
    {
      world::ObstacleWorld w;
      for (const auto& o : sc.obstacles) ASSERT_NO_THROW(w.add(o)) << o.name;
      EXPECT_EQ(w.size(), sc.obstacles.size());
      EXPECT_GE(static_cast<int>(sc.obstacles.size()), kind == WorldKind::kCity ? 5 : 15);
      EXPECT_LE(static_cast<int>(sc.obstacles.size()), p.obstacles_max);
      for (const auto& o : sc.obstacles) {
        EXPECT_LE(top_z(o), -(p.altitude_max_m + p.obstacle_top_above_flight_m) + 1e-9) << o.name;
        EXPECT_NEAR(bottom_z(o), 0.0, 1e-9) << o.name;
        if (kind == WorldKind::kForest) {
          const auto* c = std::get_if<world::CylinderSpec>(&o.shape);
          ASSERT_NE(c, nullptr) << o.name;
          EXPECT_GE(c->radius_m, p.tree_radius_min_m);
          EXPECT_LE(c->radius_m, p.tree_radius_max_m);
        } else {
          meshes += std::holds_alternative<world::MeshShape>(o.shape);
          boxes += std::holds_alternative<world::BoxSpec>(o.shape);
          city_cylinders += std::holds_alternative<world::CylinderSpec>(o.shape);
          if (const auto* m = std::get_if<world::MeshShape>(&o.shape)) {
            EXPECT_TRUE(m->closed) << o.name;
          }
        }
      }
    }
  });
  EXPECT_GT(meshes, 10);
  EXPECT_GT(boxes, 10);
  EXPECT_GT(city_cylinders, 5);
}

TEST(GeneratedWorlds, KeepTheShippedVehicleGainsAndSensors) {
  for (const MissionKind mission : {MissionKind::kApfOnline, MissionKind::kApfOffline}) {
    const scenario::Scenario base =
        scenario::load_scenario(data(mission == MissionKind::kApfOnline ? "city.yaml" : "gazebo_offline.yaml"));
    const scenario::Scenario sc = scenario::generate_world(WorldGeneratorParams::forest(mission), 5);
    EXPECT_EQ(sc.mission.kind, mission);
    EXPECT_EQ(sc.vehicle.mass_kg, base.vehicle.mass_kg);
    EXPECT_EQ(sc.plant.mass_kg, base.plant.mass_kg);
    for (std::size_t i = 0; i < sc.plant.rotors.size(); ++i) {
      EXPECT_EQ(sc.plant.rotors[i].speed_max_radps, base.plant.rotors[i].speed_max_radps);
      EXPECT_EQ(sc.plant.rotors[i].c_T, base.plant.rotors[i].c_T);
      EXPECT_EQ(sc.plant.rotors[i].spin_up_time_constant_s, base.plant.rotors[i].spin_up_time_constant_s);
    }
    EXPECT_EQ(sc.ideal_actuators, base.ideal_actuators);
    EXPECT_EQ(sc.controller.gains.K_p, base.controller.gains.K_p);
    EXPECT_EQ(sc.controller.outer_rate_hz, base.controller.outer_rate_hz);
    EXPECT_EQ(sc.vehicle_radius_m, base.vehicle_radius_m);
    EXPECT_EQ(sc.mission.goal_tolerance_m, base.mission.goal_tolerance_m);
    EXPECT_EQ(sc.mission.online.lidar.beams_per_layer, base.mission.online.lidar.beams_per_layer);
    EXPECT_EQ(sc.mission.online.map.resolution_m, base.mission.online.map.resolution_m);
    EXPECT_EQ(sc.estimator.enabled, base.estimator.enabled);
    EXPECT_EQ(sc.seed, 5u);
  }
}

TEST(GeneratedWorlds, BadParametersAreRejected) {
  WorldGeneratorParams p = WorldGeneratorParams::city(MissionKind::kApfDynamic);
  EXPECT_THROW(scenario::generate_world(p, 1), std::invalid_argument);
  p = WorldGeneratorParams::city(MissionKind::kApfOnline);
  p.altitude_min_m = 4.0;
  EXPECT_THROW(scenario::generate_world(p, 1), std::invalid_argument);
  p = WorldGeneratorParams::forest(MissionKind::kApfOffline);
  p.goals_min = 0;
  EXPECT_THROW(scenario::generate_world(p, 1), std::invalid_argument);
  // Impossible to satisfy: a forest so dense nothing is free.
  p = WorldGeneratorParams::forest(MissionKind::kApfOffline);
  p.extent_m = 6.0;
  p.min_leg_m = 20.0;
  p.max_world_draws = 3;
  EXPECT_THROW(scenario::generate_world(p, 1), std::runtime_error);
}

// ---- flights ------------------------------------------------------------------------------

// The bar of issue 14. Two changes made it pass (measured 2026-12-16, 2-core EPYC VM, Release,
// before them: 21 of 24 flights, 64 of 70 goals, 1 collision): the offline chart runs the
// local-minimum escape (seeds 2 and 18, city offline, stalled in true minima of the chart), and
// the online vehicle's downward altimeter maps the roof below its planar lidar (seed 9, city
// online, climbed a 3.5 m wall of the gas station and descended onto its unseen roof).
TEST(GeneratedWorldFlights, CitiesAndForestsOnlineAndOfflineWithoutCollisionReachNinetyFivePercentOfGoals) {
  const long flights = env_or("GEOFLIGHT_GENERATED_WORLDS", kDefaultFlights);
  const auto first_seed = static_cast<std::uint64_t>(env_or("GEOFLIGHT_GENERATED_WORLDS_SEED", 1));
  if (flights == 0) GTEST_SKIP() << "GEOFLIGHT_GENERATED_WORLDS=0";
  int collisions = 0, reached = 0, total = 0, successes = 0;
  std::vector<std::string> failures;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < flights; ++i) {
    // Alternate online / offline, and city / forest every two flights.
    const MissionKind mission = i % 2 == 0 ? MissionKind::kApfOnline : MissionKind::kApfOffline;
    const WorldKind kind = (i / 2) % 2 == 0 ? WorldKind::kCity : WorldKind::kForest;
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    const scenario::GeneratedWorld gw = scenario::generate_world_detailed(params(kind, mission), seed);
    const auto f0 = std::chrono::steady_clock::now();
    const sim::RunResult r = sim::run(gw.scenario);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count();
    const sim::Summary& s = r.summary;
    collisions += s.collisions;
    reached += s.goals_reached;
    total += s.goals_total;
    successes += s.success();
    char line[400];
    std::snprintf(line, sizeof line,
                  "[world] seed %llu %-6s %-11s %-9s goals %d/%d min clearance %.3f m  last goal at %.0f of %.0f s, "
                  "wall %.1f s  (%zu obstacles, grid path %.1f m)",
                  static_cast<unsigned long long>(seed), scenario::name_of(kind), scenario::name_of(mission),
                  s.status.c_str(), s.goals_reached, s.goals_total, s.min_clearance_m.value_or(-1.0),
                  s.time_to_goal_s.value_or(-1.0), gw.scenario.duration_s, wall, gw.scenario.obstacles.size(),
                  gw.path_length_m);
    std::cout << line << std::endl;
    if (!s.success()) {
      std::ostringstream f;
      f << line << "\n  " << gw.describe() << "\n  status_detail: " << s.status_detail << "\n"
        << diagnose(r, gw.scenario);
      std::cout << f.str().substr(f.str().find('\n') + 1) << std::endl;
      failures.push_back(f.str());
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double share = total ? static_cast<double>(reached) / total : 0.0;
  std::cout << "[worlds] " << flights << " flights from seed " << first_seed << ": " << successes << " succeeded, "
            << collisions << " collisions, goals " << reached << "/" << total << " (" << 100.0 * share
            << " %), wall " << wall << " s" << std::endl;
  std::string all_failures;
  for (const auto& f : failures) all_failures += f + "\n";
  EXPECT_EQ(collisions, 0) << all_failures;
  EXPECT_GE(share, 0.95) << (collisions ? std::string("(the failures are listed above)") : all_failures);
}
