// Bad scenario files must be rejected, never crash. Every data/*.yaml is mutated (a key
// deleted, numbers turned into words or into 1e400 / -1e308 / nan / .inf, lists into
// scalars, the file cut short, binary junk, an unknown key, a negative obstacle radius) and
// each mutant is flown by uav_sim for 0.05 s: the exit code must be 0, 1 or 2, and a 2 comes
// with a message on stderr that names the file. Killed by a signal (a crash, a sanitizer
// abort, or the SIGALRM of a hang) is a failure. The fuzz corpus is replayed in-process.
//
// Runtime: the mutants are sampled (kMaxPerKind per kind and file) so that one scenario
// costs about 60 runs; about 5 s in Release and 20 s under ASan for free_flight.yaml.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
// GCC 12 with the sanitizers reports -Wmaybe-uninitialized inside libstdc++'s <regex>
// (std::function in its NFA): a known false positive in the library, not in this file.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <regex>
#pragma GCC diagnostic pop
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "temp_dir.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/world/mesh_io.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kMaxPerKind = 6;     // mutants of one kind per scenario file
constexpr unsigned kHangSeconds = 60;  // a run longer than this is a hang (SIGALRM)

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

struct Mutant {
  std::string name;  ///< also the file name
  std::string text;
  bool must_reject = false;  ///< exit code 2 is the only right answer
};

struct Outcome : ProcessOutcome {
  std::string err;  ///< stderr
};

/// Runs argv with stdout discarded and stderr captured, killed after kHangSeconds.
Outcome run(const std::vector<std::string>& argv, const fs::path& err_file) {
  Outcome o;
  static_cast<ProcessOutcome&>(o) = run_process(argv, kHangSeconds, "/dev/null", err_file);
  o.err = read_file(err_file);
  return o;
}

/// Up to `n` indices spread evenly over [0, count).
std::vector<std::size_t> sample(std::size_t count, std::size_t n) {
  std::vector<std::size_t> out;
  if (count == 0) return out;
  if (count <= n) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) out.push_back(i * (count - 1) / (n - 1));
  return out;
}

/// [begin, end) of every match of `re` in `text`.
std::vector<std::pair<std::size_t, std::size_t>> spans(const std::string& text, const std::regex& re) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.emplace_back(static_cast<std::size_t>(it->position(1)),
                     static_cast<std::size_t>(it->position(1) + it->length(1)));
  return out;
}

std::string replace_span(const std::string& text, std::pair<std::size_t, std::size_t> s, const std::string& with) {
  return text.substr(0, s.first) + with + text.substr(s.second);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

bool is_top_level_key(const std::string& line) {
  return !line.empty() && (std::isalpha(static_cast<unsigned char>(line[0])) || line[0] == '_') &&
         line.find(':') != std::string::npos;
}

std::vector<Mutant> mutate(const std::string& text) {
  std::vector<Mutant> m;
  const std::vector<std::string> lines = lines_of(text);

  // 1. Each top-level key deleted with its block.
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!is_top_level_key(lines[i])) continue;
    const std::string key = lines[i].substr(0, lines[i].find(':'));
    std::string out;
    for (std::size_t j = 0; j < lines.size(); ++j) {
      if (j == i) {
        while (j + 1 < lines.size() && !is_top_level_key(lines[j + 1])) ++j;
        continue;
      }
      out += lines[j] + "\n";
    }
    m.push_back({"delete_" + key, out, key == "frame" || key == "mission"});
  }

  // 2. Numbers -> a word, 1e400, -1e308, nan, .inf (sampled occurrences, one at a time).
  const std::regex number(R"((?:^|[\s\[,:{])(-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)(?=[\s,\]}]|$))");
  const auto nums = spans(text, number);
  const std::pair<const char*, const char*> specials[] = {
      {"word", "\"eleven\""}, {"1e400", "1e400"}, {"m1e308", "-1e308"}, {"nan", "nan"}, {"dotnan", ".nan"}, {"inf", ".inf"}};
  int k = 0;
  for (const auto& [tag, value] : specials) {
    // Each kind takes a different slice of the occurrences, so that together they touch many.
    const auto picks = sample(nums.size(), kMaxPerKind);
    for (std::size_t p = 0; p < picks.size(); ++p) {
      const std::size_t idx = (picks[p] + static_cast<std::size_t>(k)) % nums.size();
      m.push_back({std::string("number") + std::to_string(idx) + "_" + tag, replace_span(text, nums[idx], value)});
    }
    ++k;
  }

  // 3. Flow lists -> a scalar; block lists -> a scalar.
  const std::regex flow_list(R"((\[[^\[\]\n]*\]))");
  const auto lists = spans(text, flow_list);
  for (std::size_t idx : sample(lists.size(), kMaxPerKind))
    m.push_back({"list" + std::to_string(idx) + "_scalar", replace_span(text, lists[idx], "7")});
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    const std::string& l = lines[i];
    const auto first = lines[i + 1].find_first_not_of(' ');
    if (l.empty() || l.back() != ':' || first == std::string::npos || lines[i + 1].compare(first, 2, "- ") != 0) continue;
    std::string out;
    for (std::size_t j = 0; j < lines.size(); ++j) {
      if (j == i) {
        out += l + " 3\n";
        const std::size_t indent = first;
        while (j + 1 < lines.size() && lines[j + 1].find_first_not_of(' ') != std::string::npos &&
               lines[j + 1].find_first_not_of(' ') >= indent)
          ++j;
        continue;
      }
      out += lines[j] + "\n";
    }
    m.push_back({"block_list" + std::to_string(i) + "_scalar", out});
  }

  // 4. Truncated at several offsets (start, inside lines, just before the end).
  const std::size_t n = text.size();
  for (std::size_t cut : {std::size_t{0}, std::size_t{1}, n / 7, n / 3, n / 2, 2 * n / 3, 6 * n / 7, n ? n - 1 : 0})
    m.push_back({"truncated_" + std::to_string(cut), text.substr(0, cut), cut == 0});

  // 5. Binary junk: alone, appended, and inside the file.
  std::mt19937 rng(12345);
  std::string junk(512, '\0');
  for (char& c : junk) c = static_cast<char>(rng() & 0xff);
  m.push_back({"junk", junk, true});
  m.push_back({"junk_appended", text + junk});
  m.push_back({"junk_inside", text.substr(0, n / 2) + junk + text.substr(n / 2)});
  m.push_back({"nul_bytes", std::string(64, '\0'), true});
  m.push_back({"tabs_and_bom", "\xEF\xBB\xBF\t" + text});

  // 6. Unknown keys, at the top and inside the first section.
  m.push_back({"unknown_top_key", text + "\nnot_a_geoflight_key: 1\n", true});
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!is_top_level_key(lines[i]) || lines[i].back() != ':' || i + 1 >= lines.size() || lines[i + 1].rfind("  ", 0) != 0)
      continue;
    std::string out;
    for (std::size_t j = 0; j < lines.size(); ++j) {
      out += lines[j] + "\n";
      if (j == i) out += "  not_a_geoflight_key: 1\n";
    }
    m.push_back({"unknown_nested_key", out, true});
    break;
  }

  // 7. A negative obstacle radius: in place if the file has one, else a new obstacle.
  const std::regex radius(R"(radius_m:\s*(-?[\d.eE+-]+))");
  const auto radii = spans(text, radius);
  if (!radii.empty() && text.find("obstacles:") != std::string::npos) {
    m.push_back({"negative_radius", replace_span(text, radii.front(), "-1.5"), true});
  } else if (text.find("obstacles:") == std::string::npos) {
    m.push_back({"negative_radius",
                 text + "\nobstacles:\n  - {type: cylinder, center_m: [3, 3], radius_m: -1.5, height_m: 5}\n", true});
  }
  return m;
}

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(GEOFLIGHT_DATA_DIR))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path fuzz_corpus_dir() { return fs::path(GEOFLIGHT_DATA_DIR).parent_path() / "tests" / "fuzz" / "corpus"; }


}  // namespace

TEST(BadInputs, MutatedScenariosAreRejectedOrFlownNeverCrash) {
  const auto t0 = std::chrono::steady_clock::now();
  TempDir tmp("geoflight_bad_inputs");
  ASSERT_FALSE(tmp.path().empty());
  const fs::path out_dir = tmp.path() / "out";
  const fs::path err_file = tmp.path() / "stderr.txt";
  const auto files = scenario_files();
  ASSERT_FALSE(files.empty()) << "no scenarios under " << GEOFLIGHT_DATA_DIR;
  int runs = 0, rejected = 0;
  for (const fs::path& scenario : files) {
    const std::vector<Mutant> mutants = mutate(read_file(scenario));
    for (const Mutant& mu : mutants) {
      const fs::path file = tmp.path() / (scenario.stem().string() + "__" + mu.name + ".yaml");
      write_file(file, mu.text);
      const Outcome o = run({GEOFLIGHT_UAV_SIM, "--scenario", file.string(), "--out", out_dir.string(), "--duration",
                             "0.05", "--quiet"},
                            err_file);
      ++runs;
      SCOPED_TRACE(file.filename().string() + "\nstderr: " + o.err.substr(0, 2000));
      ASSERT_TRUE(o.exited) << "uav_sim killed by signal " << o.signal << (o.signal == SIGALRM ? " (hang)" : "");
      EXPECT_TRUE(o.code == 0 || o.code == 1 || o.code == 2) << "exit code " << o.code;
      if (o.code == 2) {
        ++rejected;
        EXPECT_NE(o.err.find(file.filename().string()), std::string::npos) << "the message does not name the file";
      }
      if (mu.must_reject) {
        EXPECT_EQ(o.code, 2) << "a bad file was accepted";
      }
      // The same text in-process: parse or throw something derived from std::exception.
      try {
        (void)geoflight::scenario::parse_scenario(mu.text, file.string());
      } catch (const std::exception&) {
      }
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d mutants of %zu scenario files, %d rejected with exit code 2, %.1f s\n", runs, files.size(),
              rejected, s);
}

TEST(BadInputs, FuzzCorpusReplaysThroughTheLoaders) {
  const fs::path corpus = fuzz_corpus_dir();
  ASSERT_TRUE(fs::is_directory(corpus / "scenario")) << corpus;
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(corpus / "scenario")) {
    if (!e.is_regular_file()) continue;
    SCOPED_TRACE(e.path().string());
    try {
      (void)geoflight::scenario::parse_scenario(read_file(e.path()), e.path().string());
    } catch (const geoflight::scenario::ScenarioError&) {
    } catch (const std::exception& ex) {
      ADD_FAILURE() << "not a ScenarioError: " << ex.what();
    }
    ++n;
  }
  EXPECT_GT(n, 0);
  // Mesh inputs: the first byte picks .obj (even) or .stl (odd), as in fuzz_mesh.cpp.
  if (!fs::is_directory(corpus / "mesh")) return;
  TempDir tmp("geoflight_bad_inputs");
  ASSERT_FALSE(tmp.path().empty());
  for (const auto& e : fs::recursive_directory_iterator(corpus / "mesh")) {
    if (!e.is_regular_file()) continue;
    const std::string bytes = read_file(e.path());
    if (bytes.empty()) continue;
    SCOPED_TRACE(e.path().string());
    const fs::path file = tmp.path() / ((static_cast<unsigned char>(bytes[0]) & 1u) ? "mesh.stl" : "mesh.obj");
    write_file(file, bytes.substr(1));
    try {
      const geoflight::world::TriangleMesh mesh = geoflight::world::load_mesh_file(file.string());
      EXPECT_NO_THROW(geoflight::world::validate_mesh(mesh, file.string()));
    } catch (const std::exception&) {
    }
  }
}
