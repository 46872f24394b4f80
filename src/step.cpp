// The time step, one named call per stage (PHYSICS.md §2–5), for both dimensions: World (disks)
// and World3 (spheres) give the stages, this is their order; and the parts of the stages that
// are the same code for both (alert distances, the solves, explicit necks).
#include <algorithm>

#include "integrate.hpp"
#include "integrate_3d.hpp"
#include "world.hpp"
#include "world_3d.hpp"

namespace compacta {

struct StepStages {
  template <class W>
  static StepStats step(W& w);

  // The lower bound of the per-pair alert distances: every pair below max(alert_distance, 2 d_c)
  // gets a row, so that a neck stays a candidate up to d_c.
  template <class W>
  static double base_alert_distance(const W& w) {
    double d_c = w.settings_.particle_material.cohesion_range;
    for (const auto& info : w.bodies_.info) {
      if (info.kind != BodyKind::disk) d_c = std::max(d_c, info.material.cohesion_range);
    }
    return std::max(w.settings_.alert_distance, 2.0 * d_c);
  }

  // One global alert (form_necks): two bodies approach each other by at most 2 v_max Δt per
  // step; a factor 2 of margin for velocities raised by impulses within the step.
  template <class W>
  static double alert_distance(const W& w) {
    return std::max(base_alert_distance(w), 4.0 * max_speed(w.bodies_) * w.settings_.time_step);
  }

  template <class W, class Rows>
  static SolveStats solve_rows(W& w, Rows& rows, const SolverSettings& settings) {
    typename W::SolverContextType ctx{rows,           w.bodies_.velocity, w.bodies_.mass,
                                      w.bodies_.pose, settings,           w.rng_};
    return solve(ctx);
  }

  template <class W>
  static SolveStats solve_contacts(W& w) {
    auto rows = w.contacts_.rows();
    return solve_rows(w, rows, w.settings_.solver);
  }

  // Resumes the solve on the rows within two rows of the pairs just added (stage 5b). The step's
  // residual is that of the full solve: no residual pass over the near rows.
  template <class W, class Pair>
  static SolveStats solve_around(W& w, std::span<const Pair> added) {
    w.contacts_.gather_near(added, w.bodies_, w.near_);
    SolverSettings near_settings = w.settings_.solver;
    near_settings.law_residual = false;
    near_settings.law_tolerance = 0.0;  // the full solve after the rounds tests it
    const SolveStats stats = solve_rows(w, w.near_.rows, near_settings);
    w.contacts_.scatter_near(w.near_);
    return stats;
  }

  template <class W>
  static std::uint64_t form_necks(W& w, double max_gap) {
    w.find_contacts(std::max(alert_distance(w), max_gap));
    const NeckEvents e = w.update_contacts();
    const std::uint64_t formed =
        e.formed + w.contacts_.form_necks_within(max_gap, w.bodies_, w.settings_);
    w.run_.necks_formed += formed;
    w.run_.necks_broken += e.broken;
    return formed;
  }
};

StepStats World::step() {
  return StepStages::step(*this);
}
StepStats World3::step() {
  return StepStages::step(*this);
}
double World::base_alert_distance() const {
  return StepStages::base_alert_distance(*this);
}
double World3::base_alert_distance() const {
  return StepStages::base_alert_distance(*this);
}
double World::alert_distance() const {
  return StepStages::alert_distance(*this);
}
double World3::alert_distance() const {
  return StepStages::alert_distance(*this);
}
SolveStats World::solve_contacts() {
  return StepStages::solve_contacts(*this);
}
SolveStats World3::solve_contacts() {
  return StepStages::solve_contacts(*this);
}
SolveStats World::solve_around(std::span<const CandidatePair> added) {
  return StepStages::solve_around(*this, added);
}
SolveStats World3::solve_around(std::span<const CandidatePair3> added) {
  return StepStages::solve_around(*this, added);
}
std::uint64_t World::form_necks(double max_gap) {
  return StepStages::form_necks(*this, max_gap);
}
std::uint64_t World3::form_necks(double max_gap) {
  return StepStages::form_necks(*this, max_gap);
}

template <class W>
StepStats StepStages::step(W& w) {
  auto& bodies = w.bodies_;
  auto& settings = w.settings_;
  auto& contacts = w.contacts_;
  auto& added = w.added_;
  auto& run = w.run_;
  StepStats s;
  StageClock clock(w.profile_);
  // 1. Free velocities: v_free = v + Δt M⁻¹ F_ext.
  integrate_external_forces(bodies, settings);
  clock.lap(&StepProfile::integrate);
  // 2. Candidate pairs within their per-pair alert distance (M3): the lower bound, plus what the
  //    pair's approach at the start of the step and the allowed velocity changes close in Δt.
  s.alert = w.base_alert_distance();
  w.find_contacts_per_pair(s.alert);
  clock.lap(&StepProfile::search);
  // 3. Persistent contacts: frames frozen at the start of the step, gaps, necks, Delassus blocks.
  const NeckEvents broken = w.update_contacts();
  clock.lap(&StepProfile::contacts);
  // 4. Warm start: the previous step's impulses of persisting pairs.
  w.warm_start();
  clock.lap(&StepProfile::warm_start);
  // 5. Nonlinear Gauss–Seidel on the predicted-gap contact law.
  SolveStats solve = w.solve_contacts();
  clock.lap(&StepProfile::solve);
  // 5b. A pair left without a row is exact as long as the solved velocities keep it open
  //     (h' ≥ 0 with zero force, M2). That holds for every pair whose bodies changed velocity by
  //     less than the extensions allowed; the pairs of the others are tested exactly, and those
  //     that close get rows and the solve resumes, on the rows within two rows of them, from
  //     where it stopped, until none is left (each round adds a pair; the cap only bounds a
  //     pathological cascade). Every pair of the step thus obeys (M2) as if all had rows: the
  //     alert decides which rows the sweeps visit, never which contacts can close. If the
  //     solve had converged, one more solve over all rows makes (M11) cover the added rows.
  StepProfile::Resolve resolve;
  for (int round = 0; round < 64; ++round) {
    w.find_closing_pairs();
    if (added.empty()) break;
    w.insert_added();
    const int sweeps = w.solve_around(added).sweeps;
    solve.sweeps += sweeps;
    resolve.sweeps += sweeps;
    resolve.added += static_cast<std::uint32_t>(added.size());
    ++resolve.rounds;
  }
  if (resolve.rounds > 0 && solve.converged) {
    const SolveStats check = w.solve_contacts();
    solve.sweeps += check.sweeps;
    resolve.sweeps += check.sweeps;
    resolve.full_solve = true;
    solve.residual = check.residual;
    solve.converged = check.converged;
    solve.law_residual_max = check.law_residual_max;
    solve.law_residual_mean = check.law_residual_mean;
  }
  if (w.profile_ != nullptr) w.profile_->last_resolve = resolve;
  clock.lap(&StepProfile::resolve);
  // 6. Positions with the end-of-step velocities.
  w.move_bodies();
  clock.lap(&StepProfile::integrate);
  // 7. Forces for output and the next warm start; necks of pairs that touched.
  w.store_forces();
  std::uint64_t formed = broken.formed;
  if (settings.neck_formation == NeckFormation::on_contact) {
    formed += contacts.form_necks_on_contact(bodies, settings);
  }
  clock.lap(&StepProfile::store);

  w.time_ += settings.time_step;
  s.sweeps = solve.sweeps;
  s.residual = solve.residual;
  s.converged = solve.converged;
  s.law_residual_max = solve.law_residual_max;
  s.law_residual_mean = solve.law_residual_mean;
  s.contacts = static_cast<std::uint32_t>(contacts.size());
  for (const auto& r : contacts.rows()) s.closed += (r.state & kClosed) ? 1u : 0u;
  s.necks_formed = formed;
  s.necks_broken = broken.broken;
  ++run.steps;
  run.steps_at_cap += solve.converged ? 0 : 1;
  run.sweeps += static_cast<std::uint64_t>(solve.sweeps);
  run.max_sweeps_in_a_step = std::max(run.max_sweeps_in_a_step, solve.sweeps);
  run.max_residual = std::max(run.max_residual, solve.residual);
  run.max_law_residual = std::max(run.max_law_residual, solve.law_residual_max);
  run.sum_law_residual_mean += solve.law_residual_mean;
  run.necks_formed += formed;
  run.necks_broken += broken.broken;
  w.last_ = s;
  return s;
}

}  // namespace compacta
