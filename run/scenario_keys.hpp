// The one list of scenario keys: path, type, unit, default, meaning, allowed range. The TOML
// parser, `compacta --help` and the resolved scenario.toml are all generated from it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace toml {
inline namespace v3 {
class node;
}
}  // namespace toml

namespace compacta {

struct ScenarioKey {
  std::string path;  // e.g. "particles.friction"
  std::string type;  // "integer", "float", "boolean", "string" or "one of a|b|c"
  std::string unit;
  std::string help;
  // Reads the node into the scenario; returns an error message or "" (type and range checks).
  std::function<std::string(Scenario&, const toml::node&)> read;
  // The value as TOML text.
  std::function<std::string(const Scenario&)> write;
};

const std::vector<ScenarioKey>& scenario_keys();

// "  path  (type, unit, default D)  help" lines for --help.
std::string describe_scenario_keys();

}  // namespace compacta
