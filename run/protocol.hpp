// The protocols (docs/formats.md, [protocol]): how each one drives the piston, and after every
// step whether the run goes on. Shock and V_min hold a stress until rest, strain pushes at a
// velocity up to a solid fraction or a stress, quasi-static raises the stress level by level.
#pragma once

#include "output_files.hpp"
#include "run_state.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// The stress the particles must carry at rest [force/length]: the applied stress plus the
// piston's weight per length.
double piston_load(const World& world, const scenes::CompactionBox& box, const Scenario& s,
                   const RunState& state);

// Drives the piston (state.piston) as the protocol's first stage asks; sets
// state.applied_stress.
void begin_protocol(World& world, const Scenario& s, RunState& state);

// After a step: whether the run goes on. At its end sets state.finished (1 at rest or target
// reached, 2 time limit); V_min then takes the final solid fraction as nu_max. A quasi-static
// level that ends writes its relaxed state to levels.csv (`files`) and raises the stress.
bool step_protocol(World& world, const scenes::CompactionBox& box, const Scenario& s,
                   RunState& state, double& nu_max, OutputFiles& files);

}  // namespace compacta
