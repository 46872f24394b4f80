// Stage 5 of the step, parallel variant: graph-coloured nonlinear Gauss–Seidel (PHYSICS.md §5).
//
// The contacts are split into colour classes such that no two contacts of a class share a body
// that the contact can move (a wall or a velocity-driven piston, of infinite mass, may be shared).
// The updates of one class are then independent of each other: the class can be done in any
// order and by any number of threads with the same result, bit for bit. A sweep visits the
// classes one after the other; each contact update is the exact local solution of
// contact_law.hpp, as in solver_nlgs.cpp. Gauss–Seidel with this order is still Gauss–Seidel:
// each update sees the latest impulses of every contact it is coupled to, the fixed points (the
// solutions of the contact problem) are the same, and so is the stopping rule (M11) of
// docs/physics.md, with one refinement documented in docs/performance.md: a change of state
// counts against convergence only where it moves an impulse by more than the per-contact share
// of the tolerance, ε Σ|P|/M; round-off flips at a friction bound alone never stop convergence.
//
// Randomness (SweepOrder): random_each_sweep colours the contacts greedily in a seeded random
// order each step and visits the classes in a fresh seeded order every sweep; random_each_step
// keeps one class order for the step; fixed colours in contact list order and visits the
// classes in colour order. Bodies with more than kHubDegree contacts (a force-driven piston)
// would need one class per contact; their contacts form one extra class done by one thread.
//
// Determinism: the sums of the stopping rule are added in fixed blocks of rows in layout order,
// so the whole solve, the number of sweeps included, is the same for every thread count.
#pragma once

#include "solver_nlgs.hpp"

namespace compacta {

// Graph-coloured Gauss–Seidel on SolverSettings::threads threads (solver_team.hpp).
SolveStats solve_colored(SolverContext& ctx);

}  // namespace compacta
