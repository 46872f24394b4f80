// From a scenario to the initial state: the packing (ballistic, fractal or a CSV file) and the
// compaction box around it (floor, piston on the highest particle, necks where disks touch).
#pragma once

#include "constants.hpp"  // kBallisticSolidFraction: L_x from box.aspect_ratio
#include "packings.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// The engine settings of the scenario for a box of width period_x.
WorldSettings world_settings(const Scenario& s, double period_x);

// L_x of a ballistic deposit: box.period_x, or from N and box.aspect_ratio when that is > 0.
double ballistic_period_x(const Scenario& s);

Packing make_initial_packing(const Scenario& s);

// Adds the disks, the floor (y = 0) and the piston (resting on the highest disk, mass from the
// scenario) to the world, and gives necks to the touching pairs (gap < d_c/2).
scenes::CompactionBox place_packing(World& world, const Scenario& s, const Packing& packing);

}  // namespace compacta
