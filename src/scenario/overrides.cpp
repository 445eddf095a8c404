#include "overrides.hpp"

#include <sstream>

#include "geoflight/scenario/scenario.hpp"

namespace geoflight::scenario::detail {
namespace {

bool contains(const YAML::Node& tree, const YAML::Node& n) {
  if (tree.is(n)) return true;
  if (tree.IsSequence()) {
    for (const YAML::Node& e : tree)
      if (contains(e, n)) return true;
  } else if (tree.IsMap()) {
    for (const auto& kv : tree)
      if (contains(kv.first, n) || contains(kv.second, n)) return true;
  }
  return false;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  return parts;
}

}  // namespace

std::string OverrideNodes::origin_of(const YAML::Node& n) const {
  if (!n.IsDefined()) return "";
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it)
    if (contains(it->first, n)) return "--set '" + it->second + "'";
  return "";
}

void OverrideNodes::add(const YAML::Node& node, const std::string& spec) { nodes_.emplace_back(node, spec); }

void apply_override(YAML::Node root, const std::string& spec, const std::string& file, OverrideNodes& nodes) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(file + ": --set '" + spec + "': expected key.path=value");
  YAML::Node value;
  try {
    value = YAML::Load(spec.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ": --set '" + spec + "': the value is not valid YAML (" + e.msg + ")");
  }
  const std::vector<std::string> parts = split_path(spec.substr(0, eq));
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    walked += (walked.empty() ? "" : ".") + p;
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (p.empty() || *end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= cur.size())
        throw ScenarioError(file + ": --set '" + spec + "': '" + walked + "' is not an index of that list (0.." +
                            std::to_string(cur.size()) + ")");
      if (last) cur[static_cast<std::size_t>(idx)] = value;
      else cur.reset(cur[static_cast<std::size_t>(idx)]);
      continue;
    }
    if (!cur.IsMap()) throw ScenarioError(file + ": --set '" + spec + "': '" + walked + "' is not inside a mapping");
    if (last) {
      cur[p] = value;
    } else {
      if (!cur[p].IsDefined() || cur[p].IsNull()) {
        cur[p] = YAML::Node(YAML::NodeType::Map);
        nodes.add(cur[p], spec);  // a mapping this override created
      }
      YAML::Node next = cur[p];
      cur.reset(next);
    }
  }
  nodes.add(value, spec);
}

}  // namespace geoflight::scenario::detail
