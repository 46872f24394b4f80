// Everything `compacta run` would refuse, found before anything is written: the scenario's own
// checks (check_scenario), then the initial packing built (packing files read) and placed in a
// World. `compacta check` and `compacta run` both call it, so check accepts exactly what run
// starts.
#pragma once

#include <string>
#include <vector>

#include "packings.hpp"
#include "scenario.hpp"
#include "scenario_io.hpp"

namespace compacta {

// The issues, each with FILE:LINE and key (a packing file's problems with its own file and
// line, key packing.file). With none, *packing (if given) receives the initial packing.
std::vector<ScenarioIssue> check_setup(const Scenario& s, Packing* packing = nullptr);

}  // namespace compacta
