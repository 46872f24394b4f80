// compacta-bench-error: how far a step's solution is after k sweeps. The shock compaction of
// shock_scene.hpp is run with the default solver to step --at; from that state one step is
// solved to a tight reference (ε = 10⁻⁹, at most --ref-sweeps sweeps) and, for k = 1, 2, 4, …,
// --max-k, with exactly k sweeps. Printed per k: the error of the disks' velocities and spins
// and of the contacts' normal forces against the reference (mean absolute, relative to the mean
// |v_y| and the mean |R_n| of the reference) and the contact-law residual (M11b)
// (docs/performance.md, "What keeps the sweeps per step high").
//   compacta-bench-error [--sigma 1] [--count 1000] [--period 80] [--at 3000] [--mu 0.3]
//                        [--mu-r 0.1] [--rolling-law load|neck]
//                        [--order random_each_sweep|symmetric_y|...] [--ref-sweeps 20000]
//                        [--max-k 1024] [--acceleration none|anderson|tresca|mprgp|newton]
//                        [--depth 5] [--inner 50] [--interval 8] [--regularisation 1e-6] [--dump
//                        FILE --dump-k 32] [--rule 1e-3,1e-4]
// (the accelerations apply to the k-sweep solves, not to the reference). --dump writes, for the
// solve with --dump-k sweeps, one line per disk and per contact with its error against the
// reference (bench/error_structure.py reads it: where the error sits in space and by state).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_args.hpp"
#include "shock_scene.hpp"
#include "world.hpp"

using namespace compacta;
using namespace compacta::bench;

int main(int argc, char** argv) {
  const Args args(argc, argv);
  ShockBenchSettings bs;
  read_shock_scene(args, bs);
  const int at = args.integer("--at", 3000);
  const int max_k = args.integer("--max-k", 1024);
  ShockScene scene = make_shock_scene(shock_scenario(bs));
  World& w = *scene.world;
  for (int k = 0; k < at; ++k) w.step();

  World ref = w;
  SolverSettings tight = w.settings().solver;
  tight.order = args.order(tight.order);
  tight.tolerance = 1e-9;
  tight.min_sweeps = 1;
  tight.max_sweeps = args.integer("--ref-sweeps", 20000);
  ref.set_solver(tight);
  const StepStats rs = ref.step();
  const auto& disks = ref.bodies().disks;
  double v_scale = 0.0;
  for (const auto d : disks) v_scale += std::abs(ref.bodies().velocity[d].v.y);
  v_scale /= static_cast<double>(disks.size());
  const std::vector<ContactView> ref_contacts = ref.contacts();
  double f_scale = 0.0;
  for (const ContactView& c : ref_contacts) f_scale += std::abs(c.force_n);
  std::printf("at=%d t=%.2f rows=%u ref_sweeps=%d ref_residual=%.3g mean_abs_vy=%.4g\n", at,
              w.time(), rs.contacts, rs.sweeps, rs.residual, v_scale);
  // The errors of a solved copy against the reference, as one line's fields.
  const auto errors = [&](const World& t) {
    double dv = 0.0, dw = 0.0;
    for (const auto d : disks) {
      const BodyVelocity& a = t.bodies().velocity[d];
      const BodyVelocity& b = ref.bodies().velocity[d];
      dv += std::abs(a.v.x - b.v.x) + std::abs(a.v.y - b.v.y);
      dw += std::abs(a.w - b.w);
    }
    const std::vector<ContactView> cs = t.contacts();
    double df = 0.0;
    const bool same_rows = cs.size() == ref_contacts.size();
    for (std::size_t c = 0; same_rows && c < cs.size(); ++c) {
      df += std::abs(cs[c].force_n - ref_contacts[c].force_n);
    }
    const double n = static_cast<double>(disks.size());
    char line[160];
    std::snprintf(line, sizeof line, "velocity_error=%.3e spin_error=%.3e force_error=%s%.3e",
                  dv / n / v_scale, dw / n / v_scale, same_rows ? "" : "(rows differ)",
                  same_rows ? df / f_scale : NAN);
    return std::string(line);
  };
  for (int k = 1; k <= max_k; k *= 2) {
    World t = w;
    SolverSettings fixed = tight;
    fixed.min_sweeps = fixed.max_sweeps = k;
    fixed.acceleration = args.acceleration(SolverAcceleration::none);
    fixed.anderson_depth = args.integer("--depth", fixed.anderson_depth);
    fixed.tresca_sweeps = args.integer("--inner", fixed.tresca_sweeps);
    fixed.newton_interval = args.integer("--interval", fixed.newton_interval);
    fixed.newton_regularisation = args.real("--regularisation", fixed.newton_regularisation);
    t.set_solver(fixed);
    const StepStats st = t.step();
    if (const char* dump = args.find("--dump"); dump && k == args.integer("--dump-k", 32)) {
      // One line per disk ("d x y dvx dvy dw vx_ref vy_ref") and per contact
      // ("c x y state_ref state_k fn_ref fn_k ft_ref ft_k tr_ref tr_k").
      const std::vector<ContactView> cs = t.contacts();
      std::FILE* f = std::fopen(dump, "w");
      for (const auto d : disks) {
        const BodyVelocity& a = t.bodies().velocity[d];
        const BodyVelocity& b = ref.bodies().velocity[d];
        const Vec2 x = ref.bodies().pose[d].x;
        std::fprintf(f, "d %.6f %.6f %.6e %.6e %.6e %.6e %.6e\n", x.x, x.y, a.v.x - b.v.x,
                     a.v.y - b.v.y, a.w - b.w, b.v.x, b.v.y);
      }
      for (std::size_t c = 0; cs.size() == ref_contacts.size() && c < cs.size(); ++c) {
        const ContactView& r = ref_contacts[c];
        std::fprintf(f, "c %.6f %.6f %d %d %.6e %.6e %.6e %.6e %.6e %.6e\n", r.point.x, r.point.y,
                     r.state, cs[c].state, r.force_n, cs[c].force_n, r.force_t, cs[c].force_t,
                     r.torque_r, cs[c].torque_r);
      }
      std::fclose(f);
    }
    std::printf("k=%d %s law_residual=%.3e\n", k, errors(t).c_str(), st.law_residual_mean);
  }
  // The step as a run solves it: the scene's solver (its acceleration, cap and stopping rule)
  // with --order and, for each --rule tolerance, that epsilon. Shows how far from the
  // reference the stopping rule leaves a step, order by order.
  if (const char* rules = args.find("--rule")) {
    for (const char* p = rules; *p;) {
      char* end = nullptr;
      const double eps = std::strtod(p, &end);
      if (end == p) break;
      World t = w;
      SolverSettings as_run = w.settings().solver;
      as_run.order = args.order(as_run.order);
      as_run.acceleration = args.acceleration(as_run.acceleration);
      as_run.tolerance = eps;
      as_run.law_residual = true;
      t.set_solver(as_run);
      const StepStats st = t.step();
      std::printf("rule eps=%.1e sweeps=%d %s law_residual=%.3e\n", eps, st.sweeps,
                  errors(t).c_str(), st.law_residual_mean);
      p = *end == ',' ? end + 1 : end;
    }
  }
  return 0;
}
