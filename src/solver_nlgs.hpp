// Stage 5 of the step: nonlinear Gauss–Seidel over the contacts (PHYSICS.md §5).
//
// Each update removes the contact's own impulse from the current velocities, solves the local
// problem of contact_law.hpp exactly, and applies the new impulse to both bodies at once. The
// sweep is repeated until the relative change of the impulses Σ|ΔR|/Σ|R| over one sweep is
// below ε and no contact changed its state (open/stick/slide/roll) during that sweep, or until
// the sweep cap. Torques enter the sums divided by the radius of body j, so all terms are forces.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bodies.hpp"
#include "contact_set.hpp"
#include "rng.hpp"
#include "settings.hpp"

namespace compacta {

struct SolveStats {
  int sweeps = 0;         // sweeps done this step
  double residual = 0.0;  // Σ|ΔR|/Σ|R| of the last sweep (0 when no contact carries force)
  bool converged = true;  // false: the step stopped at the sweep cap
};

// Everything a solver variant reads and writes, passed explicitly (no globals).
struct SolverContext {
  std::span<ContactRow> rows;
  std::span<BodyVelocity> velocity;
  std::span<const BodyMass> mass;
  const SolverSettings& settings;
  Rng& rng;
  std::vector<std::uint32_t>& order;  // scratch: the visiting order of the rows
};

// One signature for every solver variant, so they can be compared on the same scenes.
using SolveFunction = SolveStats (*)(SolverContext&);

// Plain sequential nonlinear Gauss–Seidel.
SolveStats solve_nlgs(SolverContext& ctx);

}  // namespace compacta
