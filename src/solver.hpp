// Stage 5 of the step: the contact problem of one step, solved by nonlinear Gauss–Seidel
// (PHYSICS.md §5, docs/physics.md M9–M11). The one core (solver_kernel.hpp: the hot row, the
// update of a row, the sums and the stopping rule) is driven by
//   solver_sequential.cpp  one thread, the rows in a seeded random, fixed or load-following order;
//   solver_strips.cpp      strips of the contact graph, parallel over a thread team;
//   solver_anderson.cpp    Anderson acceleration of either sweep (SolverSettings::acceleration).
// The sweep is repeated until the relative change of the impulses Σ|ΔR|/Σ|R| over one sweep is
// below ε and no contact changed its state (open/stick/slide/roll) during that sweep, or until
// the sweep cap; with solver.law_tolerance set, the contact-law residual (M11b) must also be
// within it. Torques enter the sums divided by the radius of body j, so all terms are forces.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bodies.hpp"
#include "bodies_3d.hpp"
#include "contact_row_3d.hpp"
#include "contact_set.hpp"
#include "rng.hpp"
#include "settings.hpp"

namespace compacta {

struct SolveStats {
  int sweeps = 0;         // sweeps done this step
  double residual = 0.0;  // Σ|ΔR|/Σ|R| of the last sweep (0 when no contact carries force)
  bool converged = true;  // false: the step stopped at the sweep cap
  // The contact-law residual at the end of the solve (solver_kernel.hpp, M11b), relative to the
  // mean force of the step: worst row and mean over the rows. Computed when
  // SolverSettings::law_residual is set (one extra pass over the rows), else 0.
  double law_residual_max = 0.0;
  double law_residual_mean = 0.0;
  int accelerated =
      0;  // Anderson steps accepted this step; mprgp: products with W; newton: corrections kept
  int restarts = 0;  // Anderson restarts (an extrapolation rejected); mprgp: frozen solves;
                     // newton: factorizations
};

// Everything a solver variant reads and writes, passed explicitly (no globals); one for each
// dimension (SolverContext: disks, SolverContext3: spheres).
template <class ContactRowT, class VelocityT, class MassT, class PoseT>
struct BasicSolverContext {
  using Row = ContactRowT;
  std::span<ContactRowT> rows;
  std::span<VelocityT> velocity;
  std::span<const MassT> mass;
  std::span<const PoseT> pose;  // read by the load-following order only
  const SolverSettings& settings;
  Rng& rng;
};
using SolverContext = BasicSolverContext<ContactRow, BodyVelocity, BodyMass, BodyPose>;
using SolverContext3 = BasicSolverContext<ContactRow3, BodyVelocity3, BodyMass3, BodyPose3>;

// One signature for every solver variant, so they can be compared on the same scenes.
using SolveFunction = SolveStats (*)(SolverContext&);

// The solver that SolverSettings::method and ::acceleration name.
SolveStats solve(SolverContext& ctx);
// In 3D: the sequential and the strip sweeps, without acceleration (World3 refuses it,
// docs/physics.md §7b).
SolveStats solve(SolverContext3& ctx);

}  // namespace compacta
