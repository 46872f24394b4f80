// The energy books of a run (docs/formats.md, "Energy books"): the work of the piston and of
// gravity on the particles and what they dissipate, and the piston's own book (the work of its
// drive and of gravity on it, and what implicit Euler dissipates in its velocity jumps).
#pragma once

#include "run_state.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// The piston before a step: what the books of the step are taken against.
struct PistonBefore {
  double y = 0.0;
  double vy = 0.0;
};

PistonBefore piston_before(const World& world, const scenes::CompactionBox& box);

// Adds the step just taken to the books in `state`.
void book_step(const World& world, const scenes::CompactionBox& box, const Scenario& s,
               const PistonBefore& before, RunState& state);

// ½ M_p v_p², the piston's kinetic energy.
double piston_kinetic_energy(const World& world, const scenes::CompactionBox& box);

// The energy the particles have dissipated: the work done on them less the kinetic energy
// they gained (`kinetic_energy` is theirs now).
double dissipated_energy(const RunState& state, double kinetic_energy);

}  // namespace compacta
