#include "shock_scene.hpp"

#include <algorithm>
#include <cmath>

#include "observables.hpp"
#include "packing_setup.hpp"

namespace compacta::bench {

Scenario shock_scenario(const ShockBenchSettings& s) {
  Scenario sc;
  sc.seed = s.seed;
  sc.time_step = s.time_step;
  sc.packing.count = s.count;
  sc.box.period_x = s.period_x;
  sc.particles = {
      .friction = s.friction, .rolling_friction = s.rolling_friction, .cohesion_force = 1.0};
  sc.particles.rolling_law = s.rolling_law;
  sc.piston.mass_ratio = s.piston_ratio;
  sc.protocol.kind = ProtocolKind::shock;
  sc.protocol.stress = s.stress_tilde;
  sc.protocol.rest_rule = s.rest_rule;
  sc.solver = s.solver;
  sc.output.png = false;
  sc.output.checkpoint_steps = 0;
  sc.output.progress = false;
  sc.output.series_interval = 1.0;
  sc.output.profile_interval = 0.0;
  return sc;
}

ShockScene make_shock_scene(const Scenario& s) {
  ShockScene scene;
  scene.scenario = s;
  const Packing packing = make_initial_packing(s);
  // As `compacta run` (run/packing_setup.hpp): periodic box, the scenario's law and solver.
  const WorldSettings ws = world_settings(s, packing.period_x);
  scene.world = std::make_unique<World>(ws);
  scene.box = place_packing(*scene.world, s, packing);
  // Shock: the full stress σ = σ̃ F_c / r on the piston from t = 0 (paper Eq. 3, 2D).
  const double sigma = sigma_of(s, s.protocol.stress);
  scene.world->set_piston_force(scene.box.piston, sigma * packing.period_x);
  return scene;
}

bool RestDetector::at_rest(const ShockScene& scene) {
  const World& w = *scene.world;
  const double n = static_cast<double>(scene.box.disks.size());
  // The load of a shock: the applied stress (no gravity in this scene).
  const double load = sigma_of(s_, s_.protocol.stress);
  const RestSample x{.piston_y = w.position(scene.box.piston).y,
                     .piston_vy = w.velocity(scene.box.piston).y,
                     .kinetic = packing_kinetic_energy(w, scene.box) / n,
                     .piston_stress = piston_contact_stress(w, scene.box),
                     .converged = w.last_step().converged};
  return rest_after_step(s_.protocol.rest_rule, rest_bounds(s_, load), x, state_);
}

}  // namespace compacta::bench
