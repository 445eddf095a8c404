// libFuzzer target: the scenario loader on arbitrary bytes. Any input must either parse or
// throw an exception derived from std::exception (ScenarioError for every bad file); a crash,
// abort, sanitizer report or hang is a bug in the loader.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "geoflight/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)geoflight::scenario::parse_scenario(text, "fuzz.yaml");
  } catch (const geoflight::scenario::ScenarioError&) {
    // the expected way to reject a file
  } catch (const std::exception&) {
    // tolerated (the contract is "std::exception derived"), though ScenarioError is preferred
  }
  return 0;
}
