// compacta-demo: the best scenario the engine has so far (until the scenario files and studies
// exist). A cohesive ballistic deposit in a periodic box is shock-compacted by a piston: the full
// stress is applied at t = 0 and the run ends when the piston has come to rest. Prints the solid
// fraction, the piston's course and the solver statistics.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include "scenes.hpp"

int main(int argc, char** argv) {
  using namespace compacta;
  double stress_tilde = 3.0;  // σ̃ = σ r / F_c (2D)
  int count = 300;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--stress")) stress_tilde = std::stod(argv[a + 1]);
    if (!std::strcmp(argv[a], "--count")) count = std::stoi(argv[a + 1]);
  }
  WorldSettings ws;
  ws.time_step = 5e-3;
  ws.periodic_x = true;
  ws.period_x = 30.0;
  ws.particle_material = {
      .friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0, .cohesion_range = 1e-3};
  ws.solver.tolerance = 1e-4;
  ws.solver.max_sweeps = 1000;
  World world(ws);
  const auto centres = scenes::ballistic_deposit({.count = count, .period_x = ws.period_x});
  const double particle_mass = count * std::numbers::pi;  // ρ = r = 1
  const auto box = scenes::make_compaction_box(
      world, centres, {.piston_mass = 0.5 * particle_mass, .piston_stress = stress_tilde});
  std::printf("ballistic deposit: N = %d, L_x = %.0f r, necks %llu, solid fraction %.4f\n", count,
              ws.period_x, static_cast<unsigned long long>(world.run_stats().necks_formed),
              scenes::solid_fraction(world, box));
  std::printf("shock compaction: sigma~ = %.3g, M_p = 0.5 x particle mass, dt = %g, eps = %g\n",
              stress_tilde, ws.time_step, ws.solver.tolerance);
  int quiet = 0;
  const int max_steps = 40000;
  int k = 0;
  for (; k < max_steps && quiet < 400; ++k) {
    const StepStats s = world.step();
    quiet = std::abs(world.velocity(box.piston).y) < 1e-3 ? quiet + 1 : 0;
    if (k % 500 == 0) {
      std::printf("t = %7.2f  nu = %.4f  piston v = %+.4f  contacts %5u  sweeps %4d\n",
                  world.time(), scenes::solid_fraction(world, box), world.velocity(box.piston).y,
                  s.contacts, s.sweeps);
    }
  }
  const RunStats& r = world.run_stats();
  std::printf("%s at t = %.2f: solid fraction %.4f\n", quiet >= 400 ? "at rest" : "stopped",
              world.time(), scenes::solid_fraction(world, box));
  std::printf("steps %llu, mean sweeps %.1f, steps at cap %llu, necks formed %llu broken %llu\n",
              static_cast<unsigned long long>(r.steps),
              static_cast<double>(r.sweeps) / static_cast<double>(r.steps),
              static_cast<unsigned long long>(r.steps_at_cap),
              static_cast<unsigned long long>(r.necks_formed),
              static_cast<unsigned long long>(r.necks_broken));
  return 0;
}
