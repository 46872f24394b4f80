#include "solver_sweep.hpp"

#include <vector>

#include "solver_anderson.hpp"
#include "solver_mprgp.hpp"
#include "solver_newton.hpp"

namespace compacta {

namespace {
std::vector<FrozenBounds>& tresca_bounds() {
  thread_local std::vector<FrozenBounds> b;
  return b;
}
// The friction bounds of the live law at the current normal impulses, frozen.
void freeze_bounds(std::span<const SolverRow> packed, std::vector<FrozenBounds>& bounds) {
  bounds.resize(packed.size());
  for (std::size_t k = 0; k < packed.size(); ++k) {
    const double phat = std::max(0.0, packed[k].pn + packed[k].cohesion_impulse);
    bounds[k] = {packed[k].mu * phat, rolling_bound(packed[k], phat)};
  }
}

// The one stopping rule after a sweep (docs/physics.md, M11 and after M11b): the change of
// (M11) within ε and no contact changed state, and, with solver.law_tolerance set, the
// contact-law residual (M11b) within it (one pass, only where the rest holds).
template <class SweepT, class Context>
bool stop_rule(const SweepSums& sums, SolveStats& stats, SweepT& sweep, Context& ctx) {
  const SolverSettings& s = ctx.settings;
  if (stats.sweeps < s.min_sweeps || sums.state_changed) return false;
  if (!change_within(sums, s, [&] {
        return roundoff_sum(sweep.rows(), ctx.velocity.data(), ctx.mass.data());
      })) {
    return false;
  }
  if (s.law_tolerance <= 0.0) return true;
  const LawResidual r = law_residual(sweep.rows(), ctx.velocity.data(), ctx.mass.data());
  stats.law_residual_max = r.max;
  stats.law_residual_mean = r.mean;
  return r.mean <= s.law_tolerance;
}

template <class SweepT, class Context>
void finish(SolveStats& stats, SweepT& sweep, Context& ctx) {
  // A solve that stopped under law_tolerance has the residual of its last sweep already.
  if (stats.converged && ctx.settings.law_tolerance > 0.0) return;
  if (ctx.settings.law_residual) {
    const LawResidual r = law_residual(sweep.rows(), ctx.velocity.data(), ctx.mass.data());
    stats.law_residual_max = r.max;
    stats.law_residual_mean = r.mean;
  }
}

// Plain Gauss–Seidel, either dimension: sweeps until the stopping rule (M11) holds or the cap.
template <class SweepT, class Context>
SolveStats iterate_plain(SweepT& sweep, Context& ctx) {
  const SolverSettings& s = ctx.settings;
  SolveStats stats;
  stats.converged = false;
  const double rows = static_cast<double>(sweep.rows().size());
  double negligible = 0.0;  // every state change counts in the first sweep
  while (stats.sweeps < s.max_sweeps) {
    // The sums of sweep k serve the test after it (k ≥ min_sweeps) and ε Σ|P|/M in sweep k + 1.
    const bool sums_needed = stats.sweeps + 2 >= s.min_sweeps;
    const SweepSums sums = sweep.sweep(sums_needed, negligible);
    ++stats.sweeps;
    if (!sums_needed) continue;
    const double scale = sums.scale();
    stats.residual = scale > 0.0 ? sums.change / scale : 0.0;
    negligible = s.tolerance * scale / rows;
    if (stop_rule(sums, stats, sweep, ctx)) {
      stats.converged = true;
      break;
    }
  }
  finish(stats, sweep, ctx);
  return stats;
}

// One plain sweep with its sums, tested by the stopping rule (M11): counts the sweep, sets the
// residual and the negligible impulse of the next sweep (ε Σ|P|/M); true when it converged.
bool tested_sweep(Sweep& sweep, SolverContext& ctx, SolveStats& stats, double& negligible,
                  SweepSums& sums) {
  const SolverSettings& s = ctx.settings;
  sums = sweep.sweep(true, negligible);
  ++stats.sweeps;
  const double scale = sums.scale();
  stats.residual = scale > 0.0 ? sums.change / scale : 0.0;
  negligible = s.tolerance * scale / static_cast<double>(sweep.rows().size());
  stats.converged = stop_rule(sums, stats, sweep, ctx);
  return stats.converged;
}

// SolverAcceleration::mprgp: plain sweeps under the live law, tested by the stopping rule; when
// a sweep still changes the impulses by more than ε, the thresholds are frozen at its normal
// impulses and the frozen problem is solved by MPRGP to a quarter of that tolerance. Every
// product of MPRGP counts as a sweep against the cap. A sweep whose only fault is a change of
// state is followed by another plain sweep: it settles the flags that MPRGP does not keep.
SolveStats iterate_mprgp(Sweep& sweep, SolverContext& ctx) {
  const SolverSettings& s = ctx.settings;
  SolveStats stats;
  stats.converged = false;
  std::vector<FrozenBounds>& bounds = tresca_bounds();
  thread_local Mprgp mprgp;
  double negligible = 0.0;
  SweepSums sums;
  while (stats.sweeps < s.max_sweeps) {
    if (tested_sweep(sweep, ctx, stats, negligible, sums)) break;
    const double scale = sums.scale();
    if (sums.change <= s.tolerance * scale || stats.sweeps >= s.max_sweeps) continue;
    freeze_bounds(sweep.rows(), bounds);
    const MprgpStats m =
        mprgp.solve(sweep.rows(), bounds, ctx.velocity, ctx.mass, 0.25 * s.tolerance * scale,
                    std::min(s.tresca_sweeps, s.max_sweeps - stats.sweeps));
    stats.sweeps += m.products;
    stats.accelerated += m.products;
    ++stats.restarts;
  }
  finish(stats, sweep, ctx);
  return stats;
}

// SolverAcceleration::newton: plain sweeps, each tested by the stopping rule; after every
// `newton_interval` sweeps that do not converge, one Newton correction of the normal impulses
// (solver_newton.hpp, M11d). The corrections kept count in `accelerated`, the factorizations
// in `restarts`.
SolveStats iterate_newton(Sweep& sweep, SolverContext& ctx) {
  const SolverSettings& s = ctx.settings;
  SolveStats stats;
  stats.converged = false;
  thread_local NormalNewton newton;
  newton.begin();
  NewtonStats ns;
  double negligible = 0.0;
  SweepSums sums;
  while (stats.sweeps < s.max_sweeps) {
    if (tested_sweep(sweep, ctx, stats, negligible, sums)) break;
    if (stats.sweeps % s.newton_interval != 0 || stats.sweeps >= s.max_sweeps) continue;
    newton.correct(sweep.rows(), sweep.states(), ctx.velocity, ctx.mass, s.newton_regularisation,
                   s.newton_damped_regularisation, ns);
  }
  stats.accelerated = ns.corrections;
  stats.restarts = ns.factorizations;
  finish(stats, sweep, ctx);
  return stats;
}

}  // namespace

SolveStats iterate(Sweep3& sweep, SolverContext3& ctx) {
  return iterate_plain(sweep, ctx);
}

SolveStats iterate(Sweep& sweep, SolverContext& ctx) {
  const SolverSettings& s = ctx.settings;
  if (s.acceleration == SolverAcceleration::none) return iterate_plain(sweep, ctx);
  if (s.acceleration == SolverAcceleration::mprgp) return iterate_mprgp(sweep, ctx);
  if (s.acceleration == SolverAcceleration::newton) return iterate_newton(sweep, ctx);
  SolveStats stats;
  stats.converged = false;
  const bool accelerate = s.acceleration != SolverAcceleration::none;
  const bool tresca = s.acceleration == SolverAcceleration::tresca;
  std::vector<FrozenBounds>& bounds = tresca_bounds();
  int inner = 0;  // sweeps since the thresholds were frozen
  thread_local Anderson anderson;
  if (accelerate) anderson.begin(sweep.rows().size(), ctx.velocity.size(), s.anderson_depth);
  const double rows = static_cast<double>(sweep.rows().size());
  double negligible = 0.0;  // every state change counts in the first sweep
  while (stats.sweeps < s.max_sweeps) {
    // The sums of sweep k serve the test after it (k ≥ min_sweeps), ε Σ|P|/M in sweep k + 1 and
    // the accelerator.
    const bool sums_needed = accelerate || stats.sweeps + 2 >= s.min_sweeps;
    if (tresca && inner == 0) {
      // Freeze the thresholds at the current normal impulses.
      freeze_bounds(sweep.rows(), bounds);
      sweep.frozen = bounds;
    }
    const SweepSums sums = sweep.sweep(sums_needed, negligible);
    ++stats.sweeps;
    if (!sums_needed) continue;
    const double scale = sums.scale();
    stats.residual = scale > 0.0 ? sums.change / scale : 0.0;
    negligible = s.tolerance * scale / rows;
    if (tresca && !sweep.frozen.empty()) {
      // Inner (Tresca) sweeps until their change is below ε or the inner cap; then one sweep
      // under the live thresholds decides.
      ++inner;
      if (sums.change <= s.tolerance * scale || inner >= s.tresca_sweeps) {
        sweep.frozen = {};
        anderson.begin(sweep.rows().size(), ctx.velocity.size(), s.anderson_depth);
      } else if (anderson.accept(sweep.rows(), ctx.velocity, sums.change)) {
        stats.accelerated += anderson.mix(sweep.rows(), ctx.velocity, ctx.mass) ? 1 : 0;
      }
      continue;
    }
    inner = 0;
    if (stop_rule(sums, stats, sweep, ctx)) {
      stats.converged = true;
      break;
    }
    if (!tresca && accelerate && stats.sweeps < s.max_sweeps) {
      if (anderson.accept(sweep.rows(), ctx.velocity, sums.change)) {
        stats.accelerated += anderson.mix(sweep.rows(), ctx.velocity, ctx.mass) ? 1 : 0;
      }
    }
  }
  if (accelerate) stats.restarts = anderson.restarts();
  finish(stats, sweep, ctx);
  return stats;
}

}  // namespace compacta
