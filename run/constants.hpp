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
};

}  // namespace compacta
