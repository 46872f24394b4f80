#include "summary.hpp"

#include <nlohmann/json.hpp>

#include "energy_books.hpp"
#include "measure.hpp"
#include "output_files.hpp"
#include "protocol.hpp"
#include "scenario_io.hpp"
#include "version.hpp"

namespace compacta {

namespace {

// The final state: measured, the energy books, and how close to rest it was.
nlohmann::ordered_json final_state(const World& world, const scenes::CompactionBox& box,
                                   const Scenario& s, const RunState& state, double nu_max) {
  const Measurement m = measure(world, box, nu_max);
  const double load = piston_load(world, box, s, state);
  nlohmann::ordered_json f;
  f["nu"] = m.nu;
  f["volume_excess"] = m.volume_excess >= 0 ? nlohmann::ordered_json(m.volume_excess) : nullptr;
  f["nu_max"] = nu_max > 0 ? nlohmann::ordered_json(nu_max) : nullptr;
  f["sigma_applied"] = state.applied_stress;
  f["sigma_tilde_applied"] = sigma_tilde_of(s, state.applied_stress);
  f["sigma_x"] = m.sigma_xx;
  f["sigma_y"] = m.sigma_yy;
  f["sigma_tilde_x"] = sigma_tilde_of(s, m.sigma_xx);
  f["sigma_tilde_y"] = sigma_tilde_of(s, m.sigma_yy);
  f["sigma_tilde_piston"] = sigma_tilde_of(s, m.sigma_piston);
  // σ on the piston over the load it must carry at rest (1 when balanced; null without load).
  f["piston_balance"] = load > 0 ? nlohmann::ordered_json(m.sigma_piston / load) : nullptr;
  f["last_step_converged"] = world.last_step().converged;
  // The settled rest rule's last window (docs/formats.md): its mean piston speed, kinetic
  // energy per particle and piston stress over the load. The instantaneous balance above
  // jitters with the solver's tolerance; these means are what the rule tested.
  if (state.rest.windows > 0) {
    f["rest_window"] = {
        {"piston_speed", state.rest.last_speed},
        {"kinetic_energy_per_particle", state.rest.last_kinetic},
        {"piston_balance",
         load > 0 ? nlohmann::ordered_json(state.rest.last_stress / load) : nullptr}};
  }
  f["z"] = m.z;
  f["z_no_rattlers"] = m.z_no_rattlers;
  f["necks"] = m.necks;
  f["kinetic_energy"] = m.kinetic_energy;
  f["piston_work"] = state.piston_work;
  f["dissipated_energy"] = dissipated_energy(state, m.kinetic_energy);
  f["gravity_work"] = state.gravity_work;
  f["piston_kinetic_energy"] = piston_kinetic_energy(world, box);
  f["drive_work"] = state.drive_work;
  f["piston_gravity_work"] = state.piston_gravity_work;
  f["piston_impact_loss"] = state.piston_impact_loss;
  return f;
}

}  // namespace

void write_summary(const std::filesystem::path& dir, const World& world,
                   const scenes::CompactionBox& box, const Scenario& s, const RunState& state,
                   double nu_max, const char* status, double wall_seconds) {
  const RunStats& r = world.run_stats();
  nlohmann::ordered_json j;
  j["compacta_version"] = version();
  j["status"] = status;
  j["at_rest"] = state.finished == 1;
  j["protocol"] = scenario_value(s, "protocol.kind");
  j["particles"] = box.disks.size();
  j["period_x"] = world.settings().period_x;
  j["time"] = world.time();
  j["steps"] = r.steps;
  j["steps_at_sweep_cap"] = r.steps_at_cap;
  j["mean_sweeps"] = r.steps ? static_cast<double>(r.sweeps) / static_cast<double>(r.steps) : 0.0;
  j["max_sweeps_in_a_step"] = r.max_sweeps_in_a_step;
  // The contact-law residual relative to the mean force (docs/physics.md M11b).
  j["law_residual"] = {
      {"max", r.max_law_residual},
      {"mean", r.steps ? r.sum_law_residual_mean / static_cast<double>(r.steps) : 0.0}};
  j["wall_time_s"] = wall_seconds;
  j["initial"] = {{"nu", state.initial_nu}, {"z", state.initial_z}};
  j["final"] = final_state(world, box, s, state, nu_max);
  j["necks_formed"] = r.necks_formed;
  j["necks_broken"] = r.necks_broken;
  if (s.protocol.kind == ProtocolKind::quasistatic) j["levels_file"] = "levels.csv";
  write_text_atomically(dir / "summary.json", j.dump(2) + "\n");
}

}  // namespace compacta
