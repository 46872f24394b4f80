// The friction bounds of a row, shared by both dimensions (docs/physics.md M8, M8b, M12).
#pragma once

#include <algorithm>

namespace compacta {

// The bound on a contact torque (rolling in 2D and 3D, torsion in 3D) at the shifted normal
// impulse phat = P̂_n ≥ 0: arm·P̂_n under RollingLaw::load (arm = μ_r r̄ ≥ 0, M8), and
// |arm| min(P̂_n, F_c Δt) under RollingLaw::neck (arm = −μ_r r̄ < 0, M8b; 0 without a neck, whose
// cohesion_impulse is 0). The law travels in the sign of the arm, so that the rows stay small.
[[gnu::always_inline]] inline double moment_bound(double arm, double phat,
                                                  double cohesion_impulse) {
  return arm >= 0.0 ? arm * phat : -arm * std::min(phat, cohesion_impulse);
}

// Friction bounds held fixed (the Tresca problem of the threshold fixed point,
// SolverAcceleration::tresca): |P_t| ≤ t, |P_r| ≤ r while the contact is closed.
struct FrozenBounds {
  double t = 0.0, r = 0.0;
};

}  // namespace compacta
