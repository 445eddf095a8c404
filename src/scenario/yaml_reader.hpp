#pragma once
// Strict, typed reading of a YAML mapping: every key that is read is recorded, so that
// finish() can reject the unknown ones and list the known ones, and every error names where
// the value came from (file:line:col, or the --set that put it there), the full key path and
// what was expected.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"
#include "overrides.hpp"

namespace geoflight::scenario::detail {

/// Records a key path a loader asked for ("mission.waypoints[].t_s"), for the docs test.
/// Thread-safe: scenarios may be loaded in several threads at once (the Python package).
void note_accepted_key(std::string generic_path);
/// Every key path noted so far in this process, sorted.
std::vector<std::string> accepted_keys();

class Section {
 public:
  /// `overrides` (may be null) names the nodes --set put into the tree; it must outlive the
  /// section and every section read from it.
  Section(YAML::Node node, std::string path, std::string file, const OverrideNodes* overrides = nullptr);

  // Each reader records `key` as known, whether or not the file gives it. An absent key is
  // the fallback; a key given no value (`key:`, null, `--set key=`) is an error for a value
  // and all defaults for a section or a list.
  double number(const std::string& key, double lo, double hi) const;
  double number_or(const std::string& key, double fallback, double lo, double hi) const;
  int integer_or(const std::string& key, int fallback, int lo, int hi) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const char* fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  Eigen::Vector3d vec3(const std::string& key, double lo, double hi) const;
  Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback, double lo, double hi) const;
  std::vector<double> numbers_or(const std::string& key, std::size_t n_min, std::size_t n_max,
                                 const std::vector<double>& fallback) const;
  Section child(const std::string& key) const;  ///< a required mapping
  /// An optional mapping: nothing when the key is absent or empty (`log:` with nothing under
  /// it), which means all defaults.
  std::optional<Section> optional_child(const std::string& key) const;
  /// An optional mapping read as an empty one (every key its default) when absent or empty.
  Section child_or_empty(const std::string& key) const;
  /// A sequence of mappings (empty when absent).
  std::vector<Section> list(const std::string& key) const;
  /// A sequence of 3-vectors.
  std::vector<Eigen::Vector3d> vec3_list(const std::string& key, double lo, double hi) const;

  /// Whether the file gives `key` a value (not absent, not empty). A question only: it does
  /// not record the key as known.
  bool has(const std::string& key) const;

  /// Throws on every key of the mapping that no reader above asked for, listing those that were.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& key, const std::string& expected) const;
  const std::string& path() const noexcept { return path_; }
  const std::string& file() const noexcept { return file_; }

 private:
  YAML::Node get(const std::string& key) const;
  std::string full(const std::string& key) const;
  /// "file:line:col", or "--set 'spec'" for a node an override put into the tree.
  std::string where(const YAML::Node& at) const;
  double to_number(const YAML::Node& n, const std::string& key, double lo, double hi) const;
  /// False when `n` (the value of `key`) is absent; fails, naming `expected`, when it is null.
  bool given(const YAML::Node& n, const std::string& key, const std::string& expected) const;

  YAML::Node node_;
  std::string path_, file_;
  const OverrideNodes* overrides_;
  mutable std::set<std::string> used_;
};

}  // namespace geoflight::scenario::detail
