// compacta-bench-solvers: the solver variants side by side on the same contact problems. The
// shock compaction of shock_scene.hpp is run with the default solver to step --at; from that
// state each variant then steps --steps times (all start from the same bits), and the program
// prints per variant the mean sweeps per step, the steps at the cap and the contact-law
// residual (docs/performance.md, "Sweeps per step").
//   compacta-bench-solvers [--sigma 1] [--count 400] [--period 40] [--at 6000] [--steps 20]
//                          [--tolerance 1e-4] [--max-sweeps 1000]
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "shock_scene.hpp"

using namespace compacta;
using namespace compacta::bench;

namespace {

struct Variant {
  std::string name;
  SweepOrder order;
  SolverAcceleration acceleration;
  int depth;
  SolverMethod method = SolverMethod::sequential;
};

}  // namespace

int main(int argc, char** argv) {
  const Args args(argc, argv);
  ShockBenchSettings bs;
  bs.count = 400;  // this benchmark's scene: 400 disks, L_x = 40
  bs.period_x = 40.0;
  read_shock_scene(args, bs);
  bs.solver.tolerance = args.real("--tolerance", bs.solver.tolerance);
  bs.solver.max_sweeps = args.integer("--max-sweeps", bs.solver.max_sweeps);
  const int at = args.integer("--at", 6000);
  const int steps = args.integer("--steps", 20);
  ShockScene scene = make_shock_scene(shock_scenario(bs));
  for (int k = 0; k < at; ++k) scene.world->step();
  std::stringstream state;
  scene.world->write_state(state);
  const std::string snapshot = state.str();

  const std::vector<Variant> variants = {
      {"random_each_sweep", SweepOrder::random_each_sweep, SolverAcceleration::none, 0},
      {"symmetric_y", SweepOrder::symmetric_y, SolverAcceleration::none, 0},
      {"symmetric_y+anderson5", SweepOrder::symmetric_y, SolverAcceleration::anderson, 5},
      {"symmetric_y+anderson20", SweepOrder::symmetric_y, SolverAcceleration::anderson, 20},
      {"random_each_sweep+anderson20", SweepOrder::random_each_sweep, SolverAcceleration::anderson,
       20},
      {"symmetric_y+tresca5", SweepOrder::symmetric_y, SolverAcceleration::tresca, 5},
      {"random_each_sweep+tresca5", SweepOrder::random_each_sweep, SolverAcceleration::tresca, 5},
      {"strips", SweepOrder::random_each_sweep, SolverAcceleration::none, 0, SolverMethod::strips},
  };
  for (const Variant& v : variants) {
    WorldSettings ws = scene.world->settings();
    ws.solver.order = v.order;
    ws.solver.acceleration = v.acceleration;
    ws.solver.anderson_depth = v.depth;
    ws.solver.method = v.method;
    World w(ws);
    std::stringstream in(snapshot);
    w.read_state(in);
    double sweeps = 0.0, law_max = 0.0, law_mean = 0.0;
    int capped = 0;
    for (int k = 0; k < steps; ++k) {
      const StepStats st = w.step();
      sweeps += st.sweeps;
      capped += st.converged ? 0 : 1;
      law_max = std::max(law_max, st.law_residual_max);
      law_mean += st.law_residual_mean / steps;
    }
    std::printf(
        "variant=%s at=%d steps=%d sweeps_mean=%.1f steps_at_cap=%d law_max=%.3g law_mean=%.3g\n",
        v.name.c_str(), at, steps, sweeps / steps, capped, law_max, law_mean);
  }
  return 0;
}
