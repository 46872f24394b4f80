// libFuzzer target: the scenario parser (parse_scenario, with check_scenario). Any input is
// either a ScenarioError or a scenario whose resolved text parses back to the same text; it
// never crashes, hangs or trips a sanitizer. Seeds: examples/*.toml.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scenario_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const compacta::Scenario s = compacta::parse_scenario(text, "fuzz.toml");
    const std::string resolved = compacta::write_scenario(s);
    const compacta::Scenario back = compacta::parse_scenario(resolved, "fuzz.toml");
    if (compacta::write_scenario(back) != resolved) std::abort();  // not a fixed point
  } catch (const compacta::ScenarioError&) {
  }
  return 0;
}
