#include "staged_step.hpp"

#include <algorithm>
#include <chrono>

#include "integrate.hpp"

namespace compacta::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

// World::base_alert_distance() (world.cpp): the lower bound of the per-pair alert distances,
// max(alert_distance, 2 d_c).
double base_alert_distance(const Bodies& bodies, const WorldSettings& settings) {
  double d_c = settings.particle_material.cohesion_range;
  for (const auto& info : bodies.info) {
    if (info.kind != BodyKind::disk) d_c = std::max(d_c, info.material.cohesion_range);
  }
  return std::max(settings.alert_distance, 2.0 * d_c);
}

}  // namespace

StagedWorld::StagedWorld(const World& world)
    : settings_(world.settings()), bodies_(world.bodies()), rng_(world.settings().solver.seed) {}

// World::solve_contacts() and the solve of World::solve_around().
SolveStats StagedWorld::solve(std::span<ContactRow> rows) {
  SolverContext ctx{rows, bodies_.velocity, bodies_.mass, bodies_.pose, settings_.solver, rng_};
  return compacta::solve(ctx);
}

// World::step (step.cpp), stage by stage.
SolveStats StagedWorld::step() {
  auto t = Clock::now();
  // 1. Free velocities.
  integrate_external_forces(bodies_, settings_);
  times.integrate += seconds_since(t);
  // 2. Candidate pairs within their per-pair alert distance (World::find_contacts_per_pair).
  const double alert = base_alert_distance(bodies_, settings_);
  alert_extensions(bodies_, settings_, 0.25 * alert, free_velocity_, extension_);
  search_.find(bodies_,
               {alert, settings_.periodic_x, settings_.period_x, settings_.time_step, extension_},
               candidates_);
  times.search += seconds_since(t);
  // 3. Persistent contacts.
  contacts_.update(candidates_, bodies_, settings_);
  times.contacts += seconds_since(t);
  // 4. Warm start.
  contacts_.warm_start(bodies_, settings_.time_step, settings_.solver.warm_start);
  times.warm_start += seconds_since(t);
  // 5. The solve over all rows.
  SolveStats s = solve(contacts_.rows());
  times.solve += seconds_since(t);
  // 5b. Rows for the pairs the solved velocities close, the solve resumed around them
  //     (World::solve_around), and the solve over all rows again if the solve had converged.
  resolve_ = {};
  for (int round = 0; round < 64; ++round) {
    contacts_.find_closing_pairs(search_, bodies_, free_velocity_, extension_, settings_, added_);
    if (added_.empty()) break;
    contacts_.insert(added_, bodies_, settings_);
    contacts_.gather_near(added_, bodies_, near_);
    const int sweeps = solve(near_.rows).sweeps;
    contacts_.scatter_near(near_);
    s.sweeps += sweeps;
    resolve_.sweeps += sweeps;
    resolve_.added += static_cast<std::uint32_t>(added_.size());
    ++resolve_.rounds;
  }
  if (resolve_.rounds > 0 && s.converged) {
    const SolveStats check = solve(contacts_.rows());
    s.sweeps += check.sweeps;
    s.residual = check.residual;
    s.converged = check.converged;
    resolve_.sweeps += check.sweeps;
    resolve_.full_solve = true;
  }
  times.resolve += seconds_since(t);
  // 6. Positions.
  integrate_positions(bodies_, settings_);
  times.integrate += seconds_since(t);
  // 7. Forces kept; necks of pairs that touched.
  contacts_.store_forces(settings_.time_step);
  if (settings_.neck_formation == NeckFormation::on_contact) {
    contacts_.form_necks_on_contact(bodies_, settings_);
  }
  times.store += seconds_since(t);
  return s;
}

std::uint32_t closed_contacts(const ContactSet& contacts) {
  std::uint32_t n = 0;
  for (const ContactRow& r : contacts.rows()) n += (r.state & kClosed) ? 1u : 0u;
  return n;
}

}  // namespace compacta::bench
