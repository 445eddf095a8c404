#include "yaml_reader.hpp"

#include <cmath>
#include <mutex>
#include <sstream>

namespace geoflight::scenario::detail {

namespace {
struct AcceptedKeys {
  std::mutex mutex;
  std::set<std::string> keys;
};
AcceptedKeys& accepted() {
  static AcceptedKeys k;
  return k;
}
}  // namespace

void note_accepted_key(std::string generic_path) {
  AcceptedKeys& k = accepted();
  const std::lock_guard<std::mutex> lock(k.mutex);
  k.keys.insert(std::move(generic_path));
}

std::vector<std::string> accepted_keys() {
  AcceptedKeys& k = accepted();
  const std::lock_guard<std::mutex> lock(k.mutex);
  return {k.keys.begin(), k.keys.end()};
}

namespace {
std::string shown(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

std::string range_text(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

// The path with list indices dropped, as the docs list it: "obstacles[3].radius_m" -> "obstacles[].radius_m".
std::string generic(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (char c : path) {
    if (c == '[') { in_index = true; out += "[]"; continue; }
    if (c == ']') { in_index = false; continue; }
    if (!in_index) out += c;
  }
  return out;
}
}  // namespace

Section::Section(YAML::Node node, std::string path, std::string file, const OverrideNodes* overrides)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)), overrides_(overrides) {
  if (!node_.IsMap()) {
    throw ScenarioError(where(node_) + ": key '" + (path_.empty() ? "<top level>" : path_) +
                        "': expected a mapping of keys, got " + shown(node_));
  }
}

std::string Section::where(const YAML::Node& at) const {
  if (overrides_) {
    const std::string origin = overrides_->origin_of(at);
    if (!origin.empty()) return origin;
  }
  std::ostringstream s;
  s << file_;
  const YAML::Mark m = at.Mark();
  if (m.line >= 0) s << ":" << m.line + 1 << ":" << m.column + 1;
  else s << " (set on the command line)";
  return s.str();
}

std::string Section::full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

YAML::Node Section::get(const std::string& key) const {
  used_.insert(key);
  note_accepted_key(generic(full(key)));
  return node_[key];
}

bool Section::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

bool Section::given(const YAML::Node& n, const std::string& key, const std::string& expected) const {
  if (!n.IsDefined()) return false;
  // `key:` with no value (or null, or --set key=): a value forgotten, not a request for the
  // default, which leaving the key out gives.
  if (!n.IsNull()) return true;
  // A null has the position of what follows it: name the key's own, unless --set put it there.
  YAML::Node at = n;
  if (!overrides_ || overrides_->origin_of(n).empty())
    for (const auto& kv : node_)
      if (kv.first.IsScalar() && kv.first.Scalar() == key) at = kv.first;
  fail_at(at, key, expected + " (or no key at all, for its default)");
}

void Section::fail(const std::string& key, const std::string& expected) const {
  const YAML::Node n = node_[key];
  fail_at(n.IsDefined() ? n : node_, key, expected);
}

void Section::fail_at(const YAML::Node& at, const std::string& key, const std::string& expected) const {
  const YAML::Node n = node_[key];
  throw ScenarioError(where(at) + ": key '" + full(key) + "': expected " + expected + ", got " + shown(n));
}

double Section::to_number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
  double v = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    const std::string& s = n.Scalar();
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    ok = !s.empty() && end == s.c_str() + s.size();
  }
  if (!ok || !std::isfinite(v) || v < lo || v > hi)
    fail_at(n, key, "a number in " + range_text(lo, hi));
  return v;
}

double Section::number(const std::string& key, double lo, double hi) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail_at(node_, key, "a number in " + range_text(lo, hi) + " (required)");
  return to_number(n, key, lo, hi);
}

double Section::number_or(const std::string& key, double fallback, double lo, double hi) const {
  const YAML::Node n = get(key);
  if (!given(n, key, "a number in " + range_text(lo, hi))) return fallback;
  return to_number(n, key, lo, hi);
}

int Section::integer_or(const std::string& key, int fallback, int lo, int hi) const {
  const YAML::Node n = get(key);
  if (!given(n, key, "a whole number in " + range_text(lo, hi))) return fallback;
  const double v = to_number(n, key, lo, hi);
  if (v != std::floor(v)) fail_at(n, key, "a whole number in " + range_text(lo, hi));
  return static_cast<int>(v);
}

bool Section::boolean_or(const std::string& key, bool fallback) const {
  const YAML::Node n = get(key);
  if (!given(n, key, "true or false")) return fallback;
  const std::string s = n.IsScalar() ? n.Scalar() : std::string();
  if (s == "true") return true;
  if (s == "false") return false;
  fail_at(n, key, "true or false");
}

std::string Section::string_or(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = get(key);
  if (!given(n, key, "a string")) return fallback;
  if (!n.IsScalar()) fail_at(n, key, "a string");
  return n.Scalar();
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed, const char* fallback) const {
  const YAML::Node n = get(key);
  std::string options;
  for (const auto& a : allowed) options += (options.empty() ? "" : ", ") + a;
  if ((!n.IsDefined() || n.IsNull()) && !fallback) fail_at(node_, key, "one of " + options + " (required)");
  if (!given(n, key, "one of " + options)) return fallback;
  if (n.IsScalar())
    for (const auto& a : allowed)
      if (n.Scalar() == a) return a;
  fail_at(n, key, "one of " + options);
}

std::vector<double> Section::numbers_or(const std::string& key, std::size_t n_min, std::size_t n_max,
                                        const std::vector<double>& fallback) const {
  const YAML::Node n = get(key);
  const std::string expected = n_min == n_max ? "a list of " + std::to_string(n_min) + " numbers"
                                              : "a list of " + std::to_string(n_min) + " to " +
                                                    std::to_string(n_max) + " numbers";
  if (!given(n, key, expected)) return fallback;
  if (!n.IsSequence() || n.size() < n_min || n.size() > n_max) fail_at(n, key, expected);
  std::vector<double> out;
  for (const auto& e : n) {
    double v = 0.0;
    bool ok = e.IsScalar();
    if (ok) {
      char* end = nullptr;
      v = std::strtod(e.Scalar().c_str(), &end);
      ok = !e.Scalar().empty() && end == e.Scalar().c_str() + e.Scalar().size() && std::isfinite(v);
    }
    if (!ok) fail_at(e, key, expected + " (finite)");
    out.push_back(v);
  }
  return out;
}

Eigen::Vector3d Section::vec3_or(const std::string& key, const Eigen::Vector3d& fallback, double lo, double hi) const {
  const std::vector<double> v = numbers_or(key, 3, 3, {fallback.x(), fallback.y(), fallback.z()});
  for (double x : v)
    if (x < lo || x > hi) fail(key, "a list of 3 numbers in " + range_text(lo, hi));
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d Section::vec3(const std::string& key, double lo, double hi) const {
  get(key);
  if (!has(key)) fail_at(node_, key, "a list of 3 numbers (required)");
  return vec3_or(key, Eigen::Vector3d::Zero(), lo, hi);
}

Section Section::child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail_at(node_, key, "a mapping (required)");
  if (!n.IsMap()) fail_at(n, key, "a mapping of keys");
  return Section(n, full(key), file_, overrides_);
}

std::optional<Section> Section::optional_child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsMap()) fail_at(n, key, "a mapping of keys");
  return Section(n, full(key), file_, overrides_);
}

Section Section::child_or_empty(const std::string& key) const {
  if (std::optional<Section> given = optional_child(key)) return *given;
  return Section(YAML::Node(YAML::NodeType::Map), full(key), file_, overrides_);
}

std::vector<Section> Section::list(const std::string& key) const {
  const YAML::Node n = get(key);
  std::vector<Section> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail_at(n, key, "a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = full(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ScenarioError(where(n[i]) + ": key '" + p + "': expected a mapping of keys, got " + shown(n[i]));
    out.emplace_back(n[i], p, file_, overrides_);
  }
  return out;
}

std::vector<Eigen::Vector3d> Section::vec3_list(const std::string& key, double lo, double hi) const {
  const YAML::Node n = get(key);
  std::vector<Eigen::Vector3d> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail_at(n, key, "a list of [x, y, z] positions");
  for (const auto& e : n) {
    bool ok = e.IsSequence() && e.size() == 3;
    Eigen::Vector3d v;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      char* end = nullptr;
      const std::string s = e[k].IsScalar() ? e[k].Scalar() : std::string();
      v(k) = std::strtod(s.c_str(), &end);
      ok = !s.empty() && end == s.c_str() + s.size() && std::isfinite(v(k)) && v(k) >= lo && v(k) <= hi;
    }
    if (!ok) fail_at(e, key, "a list of [x, y, z] positions with numbers in " + range_text(lo, hi));
    out.push_back(v);
  }
  return out;
}

void Section::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!used_.count(k)) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      // A key --set added has no position of its own: its value tells which override it was.
      const bool from_command_line = overrides_ && !overrides_->origin_of(kv.second).empty();
      throw ScenarioError(where(from_command_line ? kv.second : kv.first) + ": key '" + full(k) +
                          "': unknown key, expected one of: " + known +
                          " (docs/scenario_reference.md lists every key)");
    }
  }
}

}  // namespace geoflight::scenario::detail
