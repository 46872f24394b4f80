#include "energy_books.hpp"

namespace compacta {

PistonBefore piston_before(const World& world, const scenes::CompactionBox& box) {
  return {.y = world.position(box.piston).y, .vy = world.velocity(box.piston).y};
}

void book_step(const World& world, const scenes::CompactionBox& box, const Scenario& s,
               const PistonBefore& before, RunState& state) {
  const double dy = world.position(box.piston).y - before.y;
  // Work of the piston on the particles: the force the particles feel from it times its
  // displacement (positive when it compresses).
  const Vec2 on_piston = world.contact_force_on(box.piston);
  const double work = -on_piston.y * dy;
  state.piston_work += work;
  // The piston's own book. Implicit Euler moves it by Δy = Δt v⁺, so
  // M_p (v⁺ − v⁻) v⁺ = ΔE_kin,p + ½ M_p (v⁺ − v⁻)²: the drive's and gravity's work on it equals
  // the work it passes on, its kinetic energy gained and ½ M_p (Δv)², the energy the scheme
  // dissipates in the velocity jumps of impacts. A prescribed velocity takes from its drive
  // exactly what it passes on.
  if (s.protocol.kind == ProtocolKind::strain) {
    state.drive_work += work;
  } else {
    const double m_p = world.mass(box.piston);
    const double dv = world.velocity(box.piston).y - before.vy;
    state.drive_work += state.applied_stress * world.settings().period_x * -dy;
    state.piston_gravity_work += m_p * -s.gravity * dy;
    state.piston_impact_loss += 0.5 * m_p * dv * dv;
  }
  if (s.gravity != 0.0) {
    const double dt = s.time_step;
    for (const BodyId d : box.disks) {
      state.gravity_work += world.mass(d) * (-s.gravity) * world.velocity(d).y * dt;
    }
  }
}

double piston_kinetic_energy(const World& world, const scenes::CompactionBox& box) {
  const double v = world.velocity(box.piston).y;
  return 0.5 * world.mass(box.piston) * v * v;
}

double dissipated_energy(const RunState& state, double kinetic_energy) {
  const double energy_in = state.piston_work + state.gravity_work;
  return energy_in - (kinetic_energy - state.initial_kinetic);
}

}  // namespace compacta
