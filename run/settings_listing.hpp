// `compacta settings`: every engine setting (src/settings_fields.hpp) with its type, unit,
// engine default, range and meaning, and the scenario key that sets it with the scenario's
// default (run/scenario_keys.cpp), or why none does.
#pragma once

#include <string>

namespace compacta {

std::string describe_engine_settings();

}  // namespace compacta
