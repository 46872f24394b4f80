#include "solver_sweep.hpp"

#include "solver_anderson.hpp"

namespace compacta {

SolveStats iterate(Sweep& sweep, SolverContext& ctx) {
  const SolverSettings& s = ctx.settings;
  SolveStats stats;
  stats.converged = false;
  const bool accelerate = s.acceleration == SolverAcceleration::anderson;
  thread_local Anderson anderson;
  if (accelerate) anderson.begin(sweep.rows().size(), ctx.velocity.size(), s.anderson_depth);
  const double rows = static_cast<double>(sweep.rows().size());
  double negligible = 0.0;  // every state change counts in the first sweep
  while (stats.sweeps < s.max_sweeps) {
    // The sums of sweep k serve the test after it (k ≥ min_sweeps), ε Σ|P|/M in sweep k + 1 and
    // the accelerator.
    const bool sums_needed = accelerate || stats.sweeps + 2 >= s.min_sweeps;
    const SweepSums sums = sweep.sweep(sums_needed, negligible);
    ++stats.sweeps;
    if (!sums_needed) continue;
    const double scale = sums.scale();
    stats.residual = scale > 0.0 ? sums.change / scale : 0.0;
    negligible = s.tolerance * scale / rows;
    if (sweep_converged(sums, stats.sweeps, s, [&] {
          return roundoff_sum(sweep.rows(), ctx.velocity.data(), ctx.mass.data());
        })) {
      stats.converged = true;
      break;
    }
    if (accelerate && stats.sweeps < s.max_sweeps) {
      if (anderson.accept(sweep.rows(), ctx.velocity, sums.change)) {
        stats.accelerated += anderson.mix(sweep.rows(), ctx.velocity, ctx.mass) ? 1 : 0;
      }
    }
  }
  if (accelerate) stats.restarts = anderson.restarts();
  if (s.law_residual) {
    const LawResidual r = law_residual(sweep.rows(), ctx.velocity.data(), ctx.mass.data());
    stats.law_residual_max = r.max;
    stats.law_residual_mean = r.mean;
  }
  return stats;
}

}  // namespace compacta
