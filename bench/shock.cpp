// compacta-bench-shock: the shock compaction of shock_scene.hpp run to rest in-process, with the
// solver statistics the sweeps study needs (docs/performance.md, "Sweeps per step").
//   compacta-bench-shock [--sigma 1] [--count 1000] [--method sequential|strips]
//                        [--threads 1] [--order
//                        symmetric_y|random_each_sweep|random_each_step|fixed]
//                        [--tolerance 1e-4] [--max-sweeps 1000] [--seed 12345]
//                        [--acceleration none|anderson|tresca|mprgp|newton] [--depth 5] [--inner
//                        50]
//                        [--interval 8] [--regularisation 1e-6] [--damped-regularisation 1e-2]
//                        [--solver-seed 0]
//                        [--dt 5e-3] [--max-steps 200000] [--rolling-law load|neck] [--mu-r 0.1]
//                        [--law-tolerance 0]
// (defaults: the scenario defaults, acceleration newton; the load rolling law of the LAMMPS peer)
// Prints one line of key=value pairs.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "bench_args.hpp"
#include "measure.hpp"
#include "observables.hpp"
#include "settings_fields.hpp"
#include "shock_scene.hpp"

using namespace compacta;
using namespace compacta::bench;

int main(int argc, char** argv) {
  const Args args(argc, argv);
  ShockBenchSettings bs;
  read_shock_scene(args, bs);
  bs.seed = static_cast<std::uint64_t>(args.integer("--seed", 12345));
  bs.solver.tolerance = args.real("--tolerance", bs.solver.tolerance);
  bs.solver.max_sweeps = args.integer("--max-sweeps", bs.solver.max_sweeps);
  bs.solver.method = args.method(SolverMethod::sequential);
  bs.solver.threads = args.integer("--threads", 1);
  bs.solver.order = args.order(bs.solver.order);
  bs.solver.acceleration = args.acceleration(bs.solver.acceleration);
  bs.solver.anderson_depth = args.integer("--depth", bs.solver.anderson_depth);
  bs.solver.tresca_sweeps = args.integer("--inner", bs.solver.tresca_sweeps);
  bs.solver.newton_interval = args.integer("--interval", bs.solver.newton_interval);
  bs.solver.newton_regularisation = args.real("--regularisation", bs.solver.newton_regularisation);
  bs.solver.newton_damped_regularisation =
      args.real("--damped-regularisation", bs.solver.newton_damped_regularisation);
  bs.solver.seed = static_cast<std::uint64_t>(args.integer("--solver-seed", 0));
  bs.solver.law_tolerance = args.real("--law-tolerance", bs.solver.law_tolerance);
  bs.time_step = args.real("--dt", bs.time_step);
  if (const char* r = args.find("--rest-rule")) {
    bs.rest_rule = std::string(r) == "strict" ? RestRule::strict : RestRule::settled;
  }
  const int max_steps = args.integer("--max-steps", 200000);
  // --series FILE: one row per step: t, piston y and v_y, kinetic energy per disk, sweeps, the
  // change of the last sweep (M11), converged (0/1), the law residual (M11b) mean and max.
  const char* series_path = args.find("--series");
  std::FILE* series = series_path ? std::fopen(series_path, "w") : nullptr;

  const auto t0 = std::chrono::steady_clock::now();
  ShockScene scene = make_shock_scene(shock_scenario(bs));
  RestDetector rest(scene.scenario);
  World& w = *scene.world;
  const double nu0 = solid_fraction(w, scene.box);
  std::vector<int> sweeps;
  bool at_rest = false;
  double law_max = 0.0, law_mean = 0.0;  // contact-law residual: worst step, mean over steps
  for (int k = 0; k < max_steps && !at_rest; ++k) {
    const StepStats st = w.step();
    sweeps.push_back(st.sweeps);
    law_max = std::max(law_max, st.law_residual_max);
    law_mean += st.law_residual_mean;
    at_rest = rest.at_rest(scene);
    if (series) {
      std::fprintf(
          series, "%.4f %.6f %.3e %.3e %d %.3e %d %.3e %.3e\n", w.time(),
          w.position(scene.box.piston).y, w.velocity(scene.box.piston).y,
          kinetic_energy(w, scene.box).disks() / static_cast<double>(scene.box.disks.size()),
          st.sweeps, st.residual, st.converged ? 1 : 0, st.law_residual_mean, st.law_residual_max);
    }
  }
  law_mean /= static_cast<double>(std::max<std::size_t>(1, sweeps.size()));
  const auto t1 = std::chrono::steady_clock::now();
  if (series) std::fclose(series);
  const RunStats& r = w.run_stats();
  std::vector<int> sorted = sweeps;
  std::sort(sorted.begin(), sorted.end());
  const auto pct = [&](double q) {
    return sorted.empty()
               ? 0
               : sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
  };
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const Measurement m = measure(w, scene.box, 0.0);
  std::printf(
      "scene=shock N=%d sigma_tilde=%g method=%s threads=%d order=%s acceleration=%s tolerance=%g "
      "max_sweeps=%d at_rest=%d steps=%llu sim_time=%.3f wall_s=%.3f nu_initial=%.4f "
      "nu_final=%.5f z_final=%.3f sweeps_total=%llu sweeps_mean=%.1f sweeps_median=%d "
      "sweeps_p90=%d sweeps_max=%d steps_at_cap=%llu necks_formed=%llu necks_broken=%llu "
      "max_rss_kib=%ld law_residual_max=%.3g law_residual_mean=%.3g\n",
      bs.count, bs.stress_tilde, enum_name(bs.solver.method), bs.solver.threads,
      enum_name(bs.solver.order), enum_name(bs.solver.acceleration), bs.solver.tolerance,
      bs.solver.max_sweeps, at_rest ? 1 : 0, static_cast<unsigned long long>(r.steps), w.time(),
      std::chrono::duration<double>(t1 - t0).count(), nu0, m.nu, m.z,
      static_cast<unsigned long long>(r.sweeps),
      static_cast<double>(r.sweeps) / static_cast<double>(std::max<std::uint64_t>(1, r.steps)),
      pct(0.5), pct(0.9), r.max_sweeps_in_a_step, static_cast<unsigned long long>(r.steps_at_cap),
      static_cast<unsigned long long>(r.necks_formed),
      static_cast<unsigned long long>(r.necks_broken), ru.ru_maxrss, law_max, law_mean);
  return at_rest ? 0 : 1;
}
