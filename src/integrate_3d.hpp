// Stages 1 and 6 of the 3D step (issue 14): Moreau–Jean implicit Euler (θ = 1), PHYSICS.md §2,
// the counterparts of integrate.hpp with the same contracts:
//     v' = v + Δt M⁻¹ (F_ext + R),   x' = x + Δt v',   q' = rotation(Δt ω') q.
// In 3D the gravity of WorldSettings (a Vec2) is the vector (g.x, g.y, 0): along −y.
#pragma once

#include <vector>

#include "bodies_3d.hpp"
#include "settings.hpp"

namespace compacta {

// v += Δt M⁻¹ (F + m g) (per-axis inverse mass: 0 along a fixed axis), ω += Δt I⁻¹ τ.
void integrate_external_forces(Bodies3& bodies, const WorldSettings& settings);

// Moves spheres and the piston (fixed planes stay): x += Δt v, q ← rotation(Δt ω) q with ω in
// the world frame, renormalised; wraps sphere centres into [0, L) on each periodic axis of box.
void integrate_positions(Bodies3& bodies, const WorldSettings& settings, const Periodicity3& box);

// Per-body data of the per-pair alert distance (PHYSICS.md §2, M3), as in 2D: the free velocities
// v_free and the extension
//     e_b = max(floor, 2 Δt |Δv_ext,b|, Δt |v_free,b|),   Δv_ext,b = Δt M⁻¹ F_ext,b   [length].
void alert_extensions(const Bodies3& bodies, const WorldSettings& settings, double floor,
                      std::vector<Vec3>& free_velocity, std::vector<double>& extension);

// Largest speed of any body, rotation included (|v| + r|ω|) [length/time].
double max_speed(const Bodies3& bodies);

}  // namespace compacta
