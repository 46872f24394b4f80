#include "protocol.hpp"

#include <cmath>

#include "measure.hpp"
#include "observables.hpp"
#include "rest_rule.hpp"

namespace compacta {

namespace {

// σ̃ of a quasi-static level: geometric steps from stress_start to stress_end.
double level_stress_tilde(const Scenario& s, int level) {
  const auto& p = s.protocol;
  if (p.levels <= 1) return p.stress_start;
  const double f = static_cast<double>(level) / (p.levels - 1);
  return p.stress_start * std::pow(p.stress_end / p.stress_start, f);
}

}  // namespace

double piston_load(const World& world, const scenes::CompactionBox& box, const Scenario& s,
                   const RunState& state) {
  return state.applied_stress + s.gravity * world.mass(box.piston) / world.settings().period_x;
}

void begin_protocol(World& world, const Scenario& s, RunState& state) {
  const auto& p = s.protocol;
  const BodyId piston{state.piston};
  switch (p.kind) {
    case ProtocolKind::shock:
    case ProtocolKind::vmin:
      state.applied_stress = sigma_of(s, p.stress);
      world.set_piston_force(piston, state.applied_stress * world.settings().period_x);
      break;
    case ProtocolKind::strain:
      state.applied_stress = 0.0;
      world.set_piston_velocity(piston, -p.velocity);
      break;
    case ProtocolKind::quasistatic:
      state.applied_stress = sigma_of(s, level_stress_tilde(s, 0));
      world.set_piston_force(piston, state.applied_stress * world.settings().period_x);
      break;
  }
}

bool step_protocol(World& world, const scenes::CompactionBox& box, const Scenario& s,
                   RunState& state, double& nu_max, OutputFiles& files) {
  const auto& p = s.protocol;
  // Only what the protocol decides on, every step: kinetic energy, piston velocity, ν, and the
  // stress on the piston. The full Measurement is taken for outputs.
  const double n = static_cast<double>(box.disks.size());
  const double piston_vy = world.velocity(box.piston).y;
  const double nu = solid_fraction(world, box);
  // At rest (docs/formats.md, protocol.rest_*, rest_rule.hpp): the packing does not move and
  // the piston is held by the particles with the applied stress. A kinetic criterion alone
  // accepts a still packing whose forces are far from balance.
  const RestSample sample{.piston_y = world.position(box.piston).y,
                          .piston_vy = piston_vy,
                          .kinetic = packing_kinetic_energy(world, box) / n,
                          .piston_stress = piston_contact_stress(world, box),
                          .converged = world.last_step().converged};
  const bool at_rest = rest_after_step(
      p.rest_rule, rest_bounds(s, piston_load(world, box, s, state)), sample, state.rest);
  const double level_time = static_cast<double>(state.step - state.level_start_step) * s.time_step;
  const bool out_of_time = level_time >= p.max_time;
  switch (p.kind) {
    case ProtocolKind::shock:
    case ProtocolKind::vmin:
      if (at_rest || out_of_time) {
        state.finished = at_rest ? 1 : 2;
        if (p.kind == ProtocolKind::vmin) nu_max = nu;
        return false;
      }
      return true;
    case ProtocolKind::strain: {
      const double sigma_tilde_y = sigma_tilde_of(s, piston_contact_stress(world, box));
      if (nu >= p.final_solid_fraction || sigma_tilde_y >= p.max_stress || out_of_time) {
        state.finished = out_of_time ? 2 : 1;
        return false;
      }
      return true;
    }
    case ProtocolKind::quasistatic:
      if (!(at_rest || out_of_time)) return true;
      {
        // Record the relaxed state of this level (levels.csv), then raise the stress.
        const double sigma_tilde = level_stress_tilde(s, state.level);
        files.write_level(state.level, sigma_tilde, measure(world, box, nu_max), at_rest, s);
        ++state.level;
        if (state.level >= p.levels) {
          state.finished = 1;
          return false;
        }
        state.level_start_step = state.step;
        state.rest = {};
        state.applied_stress = sigma_of(s, level_stress_tilde(s, state.level));
        world.set_piston_force(box.piston, state.applied_stress * world.settings().period_x);
        return true;
      }
  }
  return false;
}

}  // namespace compacta
