// compacta-bench-micro3d: the cost of a 3D step per contact beside the 2D one (issue 14,
// docs/performance.md "3D step cost"). Both scenes are shocks of a cohesive ballistic deposit
// under the piston at σ̃ = 1 from t = 0, no gravity, with the same law and solver settings:
//   3D  ballistic_deposit_3d (scenes/packings_3d.hpp), N spheres, L_x = L_z, floor and piston
//       (run/compaction_box_3d.hpp), σ = σ̃ F_c/r², piston mass 0.02 of the spheres' mass;
//   2D  the shock of bench/shock_scene.hpp (N disks, L_x, the same piston ratio), rolling law
//       and torsion-free law otherwise the same.
// Each runs `settle` untimed steps, then `steps` timed steps with the stage clocks on
// (World::set_profile). Reported per scene:
//   step_us                 wall time of a step [µs]
//   rows, sweeps            mean contact rows and sweeps per step
//   step_us_per_contact     Σ step time / Σ rows [µs]
//   sweep_us_per_contact    Σ (stage 5 + 5b) time / Σ (rows × sweeps) [µs]: one contact update
//                           (5b's resumed solves cover fewer rows, so this is a slight
//                           overestimate)
//   compacta-bench-micro3d [--count 2000] [--period 20] [--count2d 1000] [--period2d 80]
//                          [--settle 500] [--steps 200] [--dt 1e-2] [--tolerance 1e-3]
//                          [--mu 0.3] [--mu-r 1] [--mu-o 0.1] [--sigma 1] [--seed 1]
// Prints one line of key=value pairs per scene.
#include <chrono>
#include <cstdio>
#include <numeric>

#include "bench_args.hpp"
#include "compaction_box_3d.hpp"
#include "shock_scene.hpp"
#include "step_profile.hpp"
#include "world_3d.hpp"

using namespace compacta;
using namespace compacta::bench;

namespace {

struct Cost {
  int steps = 0;
  double seconds = 0.0, solve_seconds = 0.0;  // [s]
  double rows = 0.0, row_sweeps = 0.0;        // Σ rows, Σ rows × sweeps
  double sweeps = 0.0;                        // Σ sweeps
};

// World or World3: `settle` steps, then `steps` timed ones.
template <class W>
Cost time_steps(W& w, int settle, int steps) {
  for (int k = 0; k < settle; ++k) w.step();
  StepProfile profile;
  w.set_profile(&profile);
  Cost c;
  for (int k = 0; k < steps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepStats st = w.step();
    c.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.rows += st.contacts;
    c.row_sweeps += static_cast<double>(st.contacts) * st.sweeps;
    c.sweeps += st.sweeps;
    ++c.steps;
  }
  w.set_profile(nullptr);
  c.solve_seconds = profile.solve + profile.resolve;
  return c;
}

void print(const char* scene, int count, const Cost& c) {
  const double n = c.steps;
  std::printf(
      "scene=%s count=%d steps=%d step_us=%.1f rows=%.0f rows_per_particle=%.2f sweeps=%.1f "
      "step_us_per_contact=%.4f sweep_us_per_contact=%.5f solve_share=%.2f\n",
      scene, count, c.steps, 1e6 * c.seconds / n, c.rows / n, c.rows / n / count, c.sweeps / n,
      1e6 * c.seconds / c.rows, 1e6 * c.solve_seconds / c.row_sweeps, c.solve_seconds / c.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args(argc, argv);
  const int count = args.integer("--count", 2000);
  const double period = args.real("--period", 20.0);
  const int settle = args.integer("--settle", 500);
  const int steps = args.integer("--steps", 200);
  const double sigma_tilde = args.real("--sigma", 1.0);
  const auto seed = static_cast<std::uint64_t>(args.integer("--seed", 1));
  Material law{.friction = args.real("--mu", 0.3),
               .rolling_friction = args.real("--mu-r", 1.0),
               .torsion_friction = args.real("--mu-o", 0.1),
               .cohesion_force = 1.0,
               .rolling_law = RollingLaw::neck};
  SolverSettings solver = Scenario{}.solver;
  solver.tolerance = args.real("--tolerance", 1e-3);
  solver.method = SolverMethod::sequential;  // the 3D engine has no other yet
  solver.acceleration = SolverAcceleration::none;
  solver.seed = seed;
  const double dt = args.real("--dt", 1e-2);
  const double piston_ratio = ShockBenchSettings{}.piston_ratio;

  // 3D (r = 1, F_c = 1: σ = σ̃).
  {
    const Packing3 p = ballistic_deposit_3d(
        {.count = count, .radius = 1.0, .period_x = period, .period_z = period, .seed = seed});
    WorldSettings ws;
    ws.time_step = dt;
    ws.periodic_x = true;
    ws.period_x = period;
    ws.particle_material = law;
    ws.solver = solver;
    World3 w(ws, period);
    const double mass = count * 4.0 / 3.0 * 3.141592653589793;
    make_compaction_box(w, p, {.piston_mass = piston_ratio * mass, .piston_stress = sigma_tilde});
    print("3d", count, time_steps(w, settle, steps));
  }
  // 2D: the bench shock with the same law (no torsion in 2D) and solver.
  {
    ShockBenchSettings bs;
    bs.count = args.integer("--count2d", bs.count);
    bs.period_x = args.real("--period2d", bs.period_x);
    bs.stress_tilde = sigma_tilde;
    bs.seed = seed;
    bs.time_step = dt;
    bs.friction = law.friction;
    bs.rolling_friction = law.rolling_friction;
    bs.solver = solver;
    Scenario sc = shock_scenario(bs);
    sc.particles.rolling_law = RollingLaw::neck;
    ShockScene scene = make_shock_scene(sc);
    print("2d", bs.count, time_steps(*scene.world, settle, steps));
  }
  return 0;
}
