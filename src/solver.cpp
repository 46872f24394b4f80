#include "solver.hpp"

#include "solver_sequential.hpp"
#include "solver_strips.hpp"

namespace compacta {

SolveStats solve(SolverContext& ctx) {
  switch (ctx.settings.method) {
    case SolverMethod::strips:
      return solve_strips(ctx);
    case SolverMethod::sequential:
      break;
  }
  return solve_sequential(ctx);
}

SolveStats solve(SolverContext3& ctx) {
  switch (ctx.settings.method) {
    case SolverMethod::strips:
      return solve_strips(ctx);
    case SolverMethod::sequential:
      break;
  }
  return solve_sequential(ctx);
}

}  // namespace compacta
