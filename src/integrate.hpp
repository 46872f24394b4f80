// Stages 1 and 6 of the step: Moreau–Jean implicit Euler (θ = 1), PHYSICS.md §2.
//     v' = v + Δt M⁻¹ (F_ext + R),   x' = x + Δt v'.
// integrate_external_forces adds the Δt M⁻¹ F_ext part (gravity, applied forces, piston drive)
// before the contact impulses are solved; integrate_positions then moves the bodies with v'.
#pragma once

#include <vector>

#include "bodies.hpp"
#include "settings.hpp"

namespace compacta {

void integrate_external_forces(Bodies& bodies, const WorldSettings& settings);

// Moves disks and the piston; wraps disk centres into [0, L_x) on a periodic x boundary.
void integrate_positions(Bodies& bodies, const WorldSettings& settings);

// Per-body data of the per-pair alert distance (PHYSICS.md §2, M3), after
// integrate_external_forces: the free velocities v_free, and the extension
//     e_b = max(floor, 2 Δt |Δv_ext,b|, Δt |v_free,b|),   Δv_ext,b = Δt M⁻¹ F_ext,b   [length]:
// how far body b moves in one step relative to its free motion if the contacts change its
// velocity by up to twice the kick of its external forces (minus that kick holds a body resting
// on others) or bring it to rest (an impact). It is an estimate, not a bound: the check after the
// solve (ContactSet::find_closing_pairs) catches the bodies whose velocity changed by more. The
// floor spares that check the bodies that round-off alone moves.
void alert_extensions(const Bodies& bodies, const WorldSettings& settings, double floor,
                      std::vector<Vec2>& free_velocity, std::vector<double>& extension);

// Largest speed of any body, rotation included (|v| + r|ω|) [length/time].
double max_speed(const Bodies& bodies);

}  // namespace compacta
