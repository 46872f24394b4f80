// When a run has blown up (docs/formats.md, "When a run ends"): a non-finite number, a body
// outside the box, a solid fraction outside (0, 1), or kinetic energy gained without the work
// that could supply it. The runner stops such a run as "diverged" (exit status 3).
#pragma once

#include <string>

#include "run_state.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// What is wrong with the state after a step, or "" when nothing is. `state` supplies the
// energy sums of the run (work of the piston and of gravity on the particles, the initial
// kinetic energy).
std::string divergence(const World& world, const scenes::CompactionBox& box, const Scenario& s,
                       const RunState& state);

}  // namespace compacta
