// compacta-demo: the best scenario the engine has so far. A cohesive ballistic deposit in a
// periodic box is shock-compacted by a piston; prints the solid fraction and solver statistics.
#include <cstdio>
#include <cstring>
#include <string>

#include "scenes.hpp"

int main(int argc, char** argv) {
  using namespace compacta;
  double stress_tilde = 10.0;  // σ̃ = σ r / F_c
  int count = 400;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--stress")) stress_tilde = std::stod(argv[a + 1]);
    if (!std::strcmp(argv[a], "--count")) count = std::stoi(argv[a + 1]);
  }
  WorldSettings ws;
  ws.time_step = 2e-3;
  ws.periodic_x = true;
  ws.period_x = 40.0;
  ws.particle_material = {
      .friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0, .cohesion_range = 1e-3};
  ws.solver.tolerance = 1e-5;
  ws.solver.max_sweeps = 500;
  World world(ws);
  const auto centres = scenes::ballistic_deposit({.count = count, .period_x = ws.period_x});
  const auto box = scenes::make_compaction_box(
      world, centres, {.piston_mass = 0.5 * count * 3.14159265, .piston_stress = stress_tilde});
  const double nu0 = scenes::solid_fraction(world, box);
  std::printf("ballistic deposit: N = %d, L_x = %.0f, initial solid fraction %.4f\n", count,
              ws.period_x, nu0);
  std::printf("shock compaction at sigma~ = %.3g\n", stress_tilde);
  for (int k = 0; k <= 20000; ++k) {
    const StepStats s = world.step();
    if (k % 1000 == 0) {
      std::printf("t = %7.3f  nu = %.4f  piston v = %+.4f  contacts %5u  sweeps %4d\n",
                  world.time(), scenes::solid_fraction(world, box), world.velocity(box.piston).y,
                  s.contacts, s.sweeps);
    }
  }
  const RunStats& r = world.run_stats();
  std::printf("steps %llu, mean sweeps %.1f, steps at cap %llu, necks formed %llu broken %llu\n",
              static_cast<unsigned long long>(r.steps),
              static_cast<double>(r.sweeps) / static_cast<double>(r.steps),
              static_cast<unsigned long long>(r.steps_at_cap),
              static_cast<unsigned long long>(r.necks_formed),
              static_cast<unsigned long long>(r.necks_broken));
  return 0;
}
