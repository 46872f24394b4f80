// Stage 5 of the step, parallel variant: nonlinear Gauss–Seidel in strips (PHYSICS.md §5).
//
// The contact graph (the bodies a contact moves, joined by the contacts between two of them)
// is cut into strips of consecutive breadth-first levels; a contact belongs to the strip of its
// lower level, so it moves bodies of its own strip and of the first level of the next strip
// only. The even strips then share no movable body (walls and a velocity-driven piston, of
// infinite mass, are never written), nor do the odd ones: a sweep is a phase of even strips, a
// phase of odd strips and a phase of the contacts of hubs (bodies with more than 16 contacts,
// a force-driven piston), done by one thread. The strips of a phase are shared among the
// threads, each strip done by one thread in order, so every sweep is a sequential Gauss–Seidel
// sweep in some permutation of the contacts: each contact update is the exact local solution of
// contact_law.hpp, the fixed points (the solutions of the contact problem) are those of
// solver_sequential.cpp, and so is the stopping rule (M11) of docs/physics.md, with one refinement
// documented in docs/performance.md: a change of state counts against convergence only where it
// moves an impulse by more than the per-contact share of the tolerance, ε Σ|P|/M; round-off
// flips at a friction bound alone never stop convergence.
//
// Randomness (SweepOrder): the order of the three phases and the direction of the strips
// (forward or backward) are drawn from the seeded generator every sweep (random_each_sweep) or
// once per step (random_each_step); fixed: even, odd, hubs, forward; symmetric_y: even, odd, hubs
// forward, then hubs, odd, even backward, alternately (the strips are breadth-first levels of the
// contact graph, not heights: this is a symmetric sweep, not the load-following one).
//
// Determinism: the strips depend on the contacts and SolverSettings::strip_rows only, and the
// sums of the stopping rule are added in fixed blocks of rows in layout order, so the whole
// solve, the number of sweeps included, is the same for every thread count.
#pragma once

#include "solver.hpp"

namespace compacta {

// Gauss–Seidel in strips on SolverSettings::threads threads (thread_team.hpp).
SolveStats solve_strips(SolverContext& ctx);
SolveStats solve_strips(SolverContext3& ctx);

}  // namespace compacta
