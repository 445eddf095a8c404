#pragma once
// uav_sim --set key.path=value: each override replaces one value of the YAML tree before it
// is read, and the nodes it put there are remembered so that an error in one of them names
// the command line, not a position in a file.

#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

namespace geoflight::scenario::detail {

/// The nodes the overrides put into the tree, each with the override that put it there.
class OverrideNodes {
 public:
  /// "--set 'spec'" for the latest override whose nodes contain `n`; empty when none does.
  std::string origin_of(const YAML::Node& n) const;
  void add(const YAML::Node& node, const std::string& spec);

 private:
  std::vector<std::pair<YAML::Node, std::string>> nodes_;
};

/// Applies one "a.b.c=value" to `root` (list entries by index, missing mappings created) and
/// records what it put there. `file` is named in the errors about the spec itself.
void apply_override(YAML::Node root, const std::string& spec, const std::string& file, OverrideNodes& nodes);

}  // namespace geoflight::scenario::detail
