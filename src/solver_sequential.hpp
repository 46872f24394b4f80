// Stage 5, sequential: nonlinear Gauss–Seidel on one thread, the rows visited in the order of
// SolverSettings::order (a seeded permutation per sweep or per step, the list order, or the
// load-following symmetric order along y), iterated by solver_sweep.hpp.
#pragma once

#include "solver.hpp"

namespace compacta {

SolveStats solve_sequential(SolverContext& ctx);
SolveStats solve_sequential(SolverContext3& ctx);

}  // namespace compacta
