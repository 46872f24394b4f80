// `compacta settings`: every engine setting (src/settings_fields.hpp) with its type, unit,
// engine default, range and meaning, and the scenario key that sets it with the scenario's
// default (run/scenario_keys.cpp), or why none does, and why a scenario's default is not the
// engine's where it is not.
#pragma once

#include <string>

namespace compacta {

std::string describe_engine_settings();

// `compacta settings --json`: {"constants": {name: value} of run/constants.hpp, "scenario":
// {key: default} of every scenario key}. analysis/compacta_analysis/compacta_defaults.json is
// this text (the analysis package reads its defaults and constants from it).
std::string settings_json();

}  // namespace compacta
