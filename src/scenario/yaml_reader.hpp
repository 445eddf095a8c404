#pragma once
// Strict, typed reading of a YAML mapping: every key that is read is recorded, so that
// finish() can reject the unknown ones, and every error names the file, line, column and the
// full key path with what was expected.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

#include "geoflight/scenario/scenario.hpp"

namespace geoflight::scenario::detail {

/// Every key path any loader has asked for ("mission.waypoints[].t_s"), for the docs test.
std::set<std::string>& accepted_keys();

class Section {
 public:
  Section(YAML::Node node, std::string path, std::string file);

  bool has(const std::string& key) const;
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
  /// A sequence of mappings (empty when absent).
  std::vector<Section> list(const std::string& key) const;
  /// A sequence of 3-vectors.
  std::vector<Eigen::Vector3d> vec3_list(const std::string& key, double lo, double hi) const;

  /// Throws on every key of the mapping that no call above asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& key, const std::string& expected) const;
  const std::string& path() const noexcept { return path_; }
  const std::string& file() const noexcept { return file_; }

 private:
  YAML::Node get(const std::string& key) const;
  std::string full(const std::string& key) const;
  double to_number(const YAML::Node& n, const std::string& key, double lo, double hi) const;

  YAML::Node node_;
  std::string path_, file_, list_path_;
  mutable std::set<std::string> used_;
};

}  // namespace geoflight::scenario::detail
