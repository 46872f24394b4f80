// From a scenario to the initial state: the packing (ballistic, fractal or a CSV file) and the
// compaction box around it (floor, piston on the highest particle, necks where disks touch).
#pragma once

#include "packings.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// Solid fraction of ballistic deposits used to turn an aspect ratio into L_x (box.aspect_ratio):
// the whole-deposit value measured for N ≈ 10³ (docs/packings.md). Python reads it as
// compacta.BALLISTIC_SOLID_FRACTION. The studies' NU_BALLISTIC = 0.32
// (analysis/compacta_analysis/studies/common.py, deposit heights for their time limits) is still
// its own number: taking this one changes every study's max_time by √(0.32/0.33).
inline constexpr double kBallisticSolidFraction = 0.33;

// The engine settings of the scenario for a box of width period_x.
WorldSettings world_settings(const Scenario& s, double period_x);

// L_x of a ballistic deposit: box.period_x, or from N and box.aspect_ratio when that is > 0.
double ballistic_period_x(const Scenario& s);

Packing make_initial_packing(const Scenario& s);

// Adds the disks, the floor (y = 0) and the piston (resting on the highest disk, mass from the
// scenario) to the world, and gives necks to the touching pairs (gap < d_c/2).
scenes::CompactionBox place_packing(World& world, const Scenario& s, const Packing& packing);

}  // namespace compacta
