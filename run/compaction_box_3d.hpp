// The 3D compaction box of a packing (issue 14), as scenes::make_compaction_box in 2D: the
// spheres of a Packing3 (scenes/packings_3d.hpp) in a World3 periodic in x and z with the
// packing's periods, the floor plane y = 0 (normal +ŷ), the piston on the highest sphere with the
// downward force F = σ L_x L_z, and a neck for every pair closer than touch_gap.
#pragma once

#include "observables_3d.hpp"
#include "packings_3d.hpp"

namespace compacta {

struct CompactionBox3Settings {
  double density = 1.0;        // ρ [mass/length³]
  double piston_mass = 1.0;    // M_p [mass]
  double piston_stress = 1.0;  // σ [force/length²]; σ̃ = σ r²/F_c
  double touch_gap = 1e-9;     // pairs closer than this get a neck at t = 0 [length]
};

// The World3 must be periodic with L_x = p.period_x (WorldSettings) and L_z = p.period_z.
CompactionBox3 make_compaction_box(World3& world, const Packing3& p,
                                   const CompactionBox3Settings& s);

}  // namespace compacta
