// Stages 1 and 6 of the step: Moreau–Jean implicit Euler (θ = 1), PHYSICS.md §2.
//     v' = v + Δt M⁻¹ (F_ext + R),   x' = x + Δt v'.
// integrate_external_forces adds the Δt M⁻¹ F_ext part (gravity, applied forces, piston drive)
// before the contact impulses are solved; integrate_positions then moves the bodies with v'.
#pragma once

#include "bodies.hpp"
#include "settings.hpp"

namespace compacta {

void integrate_external_forces(Bodies& bodies, const WorldSettings& settings);

// Moves disks and the piston; wraps disk centres into [0, L_x) on a periodic x boundary.
void integrate_positions(Bodies& bodies, const WorldSettings& settings);

// Largest speed of any body, rotation included (|v| + r|ω|) [length/time].
double max_speed(const Bodies& bodies);

}  // namespace compacta
