// Constants of the runs that are not settings but that other code needs as numbers (the Python
// module, the analysis package's studies): each defined here once. `compacta settings --json`
// prints them under "constants", the Python module has them as compacta.constants, and
// analysis/compacta_analysis/compacta_defaults.json is that output (docs/settings.md).
#pragma once

namespace compacta {

// Solid fraction of ballistic deposits used to turn an aspect ratio into L_x (box.aspect_ratio):
// the whole-deposit value measured for N ≈ 10³ (docs/packings.md). The studies take it for the
// deposit heights behind their time limits (analysis/compacta_analysis/studies/common.py).
inline constexpr double kBallisticSolidFraction = 0.33;
// The same for ballistic deposits of spheres (dimension = 3), whole deposit at N ≈ 10³
// (docs/packings.md §5).
inline constexpr double kBallisticSolidFraction3D = 0.14;
// Default time step of dimension = 3 (solver.time_step unset) [time]: a quarter of the 2D
// default. Spheres at the 2D Δt moved ν by +0.004 when Δt was quartered; Δt/4 and Δt/8 agree
// within 0.001 in ν at σ̃ = 0.1 and 10 (5 seeds, docs/studies.md "3D time step").
inline constexpr double kTimeStep3D = 2.5e-3;

struct NamedConstant {
  const char* name;  // the Python and JSON name (lower case)
  double value;
  const char* unit;
  const char* help;
};

// Every constant above, by name.
inline constexpr NamedConstant kConstants[] = {
    {"ballistic_solid_fraction", kBallisticSolidFraction, "1",
     "solid fraction nu of ballistic deposits: L_x from N and box.aspect_ratio, the studies' "
     "deposit heights"},
    {"ballistic_solid_fraction_3d", kBallisticSolidFraction3D, "1",
     "solid fraction nu of ballistic deposits of spheres: L_x = L_z from N and box.aspect_ratio"},
    {"time_step_3d", kTimeStep3D, "time",
     "default solver.time_step of dimension = 3 (a quarter of the 2D default; the 3D studies' "
     "convergence measurement)"},
};

}  // namespace compacta
