#include "staged_step.hpp"

#include <algorithm>
#include <chrono>

#include "integrate.hpp"
#include "solver_colored.hpp"

namespace compacta::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

// World::alert_distance() (world.cpp): the lower bound, 2 d_c, and 4 v_max Δt.
double alert_distance(const Bodies& bodies, const WorldSettings& settings) {
  double d_c = settings.particle_material.cohesion_range;
  for (const auto& info : bodies.info) {
    if (info.kind != BodyKind::disk) d_c = std::max(d_c, info.material.cohesion_range);
  }
  const double sweep = 4.0 * max_speed(bodies) * settings.time_step;
  return std::max({settings.alert_distance, 2.0 * d_c, sweep});
}

}  // namespace

StagedWorld::StagedWorld(const World& world)
    : settings_(world.settings()), bodies_(world.bodies()), rng_(world.settings().solver.seed) {}

SolveStats StagedWorld::step() {
  auto t = Clock::now();
  integrate_external_forces(bodies_, settings_);
  times.integrate += seconds_since(t);
  const double alert = alert_distance(bodies_, settings_);
  search_.find(bodies_, {alert, settings_.periodic_x, settings_.period_x}, candidates_);
  times.search += seconds_since(t);
  contacts_.update(candidates_, bodies_, settings_);
  times.contacts += seconds_since(t);
  contacts_.warm_start(bodies_, settings_.time_step, settings_.solver.warm_start);
  times.warm_start += seconds_since(t);
  SolverContext ctx{
      contacts_.rows(), bodies_.velocity, bodies_.mass, settings_.solver, rng_, order_};
  const SolveStats s =
      settings_.solver.method == SolverMethod::colored ? solve_colored(ctx) : solve_nlgs(ctx);
  times.solve += seconds_since(t);
  integrate_positions(bodies_, settings_);
  times.integrate += seconds_since(t);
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
