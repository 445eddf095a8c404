// Scenario files -> Scenario. read() walks the top level in order; each section has its own
// reader in its own file (section_readers.hpp). docs/scenario_reference.md lists every key (a
// test keeps the two in step).

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "geoflight/scenario/world_generator.hpp"
#include "overrides.hpp"
#include "section_readers.hpp"

namespace geoflight::scenario {
namespace {

using detail::Section;

/// The sections that set up the vehicle and the loop, in the order the rest depends on them.
void read_vehicle_and_loop(const Section& top, Scenario& sc) {
  const model::QuadrotorParams ardrone = model::ardrone();
  const std::optional<Section> v = top.optional_child("vehicle");
  sc.vehicle = v ? detail::read_vehicle(*v, ardrone) : ardrone;
  if (v) v->finish();
  sc.plant = sc.vehicle;
  if (const std::optional<Section> p = top.optional_child("plant")) {  // the true vehicle
    detail::read_plant(*p, sc);
    p->finish();
  }
  if (const std::optional<Section> c = top.optional_child("controller")) {
    sc.controller = detail::read_controller(*c, sc.controller);
    sc.onboard_precision = detail::read_controller_precision(*c);
    c->finish();
  }
  if (const std::optional<Section> s = top.optional_child("simulator")) {
    detail::read_simulator(*s, sc);
    s->finish();
  }
  detail::check_controller_rates(top, sc);
  if (const std::optional<Section> s = top.optional_child("start")) {
    sc.start = detail::read_start(*s);
    s->finish();
  }
  detail::check_start_above_ground(top, sc);
}

void read_the_rest(const Section& top, Scenario& sc) {
  if (const std::optional<Section> e = top.optional_child("estimator")) {
    sc.estimator = detail::read_estimator(*e);
    e->finish();
  }
  if (const std::optional<Section> f = top.optional_child("faults")) {
    sc.faults = detail::read_faults(*f, sc.ideal_actuators);
    f->finish();
  }
  if (const std::optional<Section> l = top.optional_child("log")) {
    sc.log_rate_hz = detail::read_log_rate(*l, sc.log_rate_hz);
    l->finish();
  }
}

Scenario read(const YAML::Node& root, const std::string& file, const detail::OverrideNodes& overrides) {
  Scenario sc;
  sc.source_file = file;
  const Section top(root, "", file, &overrides);
  (void)top.choice("frame", {"NED"}, nullptr);
  sc.name = top.string_or("name", std::filesystem::path(file).stem().string());
  read_vehicle_and_loop(top, sc);
  const Section mission = top.child("mission");
  detail::read_mission(mission, sc);
  mission.finish();
  detail::read_obstacles(top, sc);
  detail::read_sensing(top, sc);
  detail::read_disturbances(top, sc);
  detail::read_wind(top, sc);
  detail::read_aerodynamics(top, sc);
  read_the_rest(top, sc);
  top.finish();
  return sc;
}

/// A file with a generate: section. The rest of the file is read first, with a stand-in goal,
/// for what the generator keeps (vehicle, loop, mission settings, sensing, collision radius);
/// what it draws is then written into the tree as the file's own obstacles, start, goals and
/// duration, and the tree is read again: the scenario flown is the one its resolved_yaml
/// states, read by the same readers.
Scenario read_generated(YAML::Node root, const std::string& file, const detail::OverrideNodes& overrides) {
  const Section top(root, "", file, &overrides);
  const Section gen = top.child("generate");
  const Section mission = top.child("mission");
  if (top.has("obstacles")) top.fail("obstacles", "no obstacles beside generate: (it draws them)");
  if (top.has("start")) top.fail("start", "no start beside generate: (it draws one on the ground)");
  if (mission.has("goals")) mission.fail("goals", "no goals beside generate: (it draws them)");
  const YAML::Node simulator = static_cast<const YAML::Node&>(root)["simulator"];
  const bool own_duration = simulator.IsDefined() && simulator.IsMap() && simulator["duration_s"].IsDefined() &&
                            !simulator["duration_s"].IsNull();

  root.remove("generate");
  // The APF missions need a goal to be read; any other type is read as it is, and refused below.
  const YAML::Node type = static_cast<const YAML::Node&>(root)["mission"]["type"];
  if (type.IsDefined() && type.IsScalar() && (type.Scalar() == "apf_offline" || type.Scalar() == "apf_online")) {
    YAML::Node stand_in(YAML::NodeType::Sequence);
    stand_in.push_back(detail::exact_vector(Eigen::Vector3d(0.0, 0.0, -1.0)));
    root["mission"]["goals"] = stand_in;
  }
  const Scenario base = read(root, file, overrides);

  const WorldGeneratorParams p = detail::read_generate(gen, base.mission.kind);
  const auto seed = static_cast<std::uint64_t>(gen.number_or("seed", static_cast<double>(base.seed), 0, 9.007199254740992e15));
  gen.finish();
  GeneratedWorld drawn;
  try {
    drawn = generate_world_detailed(p, seed, base);
  } catch (const std::runtime_error& e) {
    gen.fail("seed", std::string("a seed and parameters that give a world (") + e.what() + ")");
  }
  root["obstacles"] = detail::drawn_obstacles(drawn.drawn);
  root["start"]["position_m"] = detail::exact_vector(drawn.scenario.start.p);
  root["mission"]["goals"] = detail::exact_points(drawn.scenario.mission.goals);
  if (!own_duration) root["simulator"]["duration_s"] = detail::exact_number(drawn.scenario.duration_s);
  Scenario sc = read(root, file, overrides);
  sc.world_seed = seed;
  sc.resolved_yaml = "# " + file + " with its generate: section drawn: " + drawn.describe() + "\n" + YAML::Dump(root) + "\n";
  return sc;
}

Scenario parse(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file;
    if (e.mark.line >= 0) s << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    s << ": not valid YAML: " << e.msg;
    throw ScenarioError(s.str());
  }
  if (!root.IsMap()) throw ScenarioError(file + ":1:1: expected a mapping of keys at the top level");
  detail::OverrideNodes from_command_line;
  for (const std::string& o : overrides) detail::apply_override(root, o, file, from_command_line);
  try {
    if (static_cast<const YAML::Node&>(root)["generate"].IsDefined()) return read_generated(root, file, from_command_line);
    Scenario sc = read(root, file, from_command_line);
    sc.resolved_yaml = YAML::Dump(root) + "\n";
    return sc;
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ": " + e.what());
  }
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& label, const std::vector<std::string>& overrides) {
  return parse(yaml_text, label, overrides);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, overrides);
}

std::vector<std::string> accepted_keys() { return detail::accepted_keys(); }

}  // namespace geoflight::scenario
