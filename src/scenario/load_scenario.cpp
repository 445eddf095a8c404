// Scenario files -> Scenario. read() walks the top level in order; each section has its own
// reader in its own file (section_readers.hpp). docs/scenario_reference.md lists every key (a
// test keeps the two in step).

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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
  read_the_rest(top, sc);
  top.finish();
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
    return read(root, file, from_command_line);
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
