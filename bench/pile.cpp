// compacta-bench-pile: the peers' 'pile' (pile_scene.hpp), timed as the Box2D peer times it:
// `steps` steps, the last `timed` timed, each stage on its own clock (World::set_profile,
// step_profile.hpp).
//   compacta-bench-pile [--count 10000] [--steps 1500] [--timed 500] [--sweeps 8]
//                       [--method sequential|strips] [--threads 1] [--order ...]
//                       [--width 100] [--trace K]
//   compacta-bench-pile --check [--count 1000] [--steps 200]   profiled step == plain step?
// Prints one line of key=value pairs. "contacts" are the touching (closed) contacts, as Box2D
// counts manifold points; "rows" are all rows of the contact problem (candidate pairs within
// their per-pair alert distance, and the pairs stage 5b added), which the sweep visits too.
// prof_ms_solve is stage 5 (the solve over all rows, solver_ms_per_step); prof_ms_resolve is
// stage 5b (rows for the pairs the solved velocities close, the solve resumed around them), in
// ms_per_step but not in the solver time or the solver's update rates.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "pile_scene.hpp"
#include "world.hpp"

using namespace compacta;
using namespace compacta::bench;

namespace {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Resident set size now [KiB], from /proc/self/status.
long rss_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return 0;
}

double mean_height(const Bodies& b) {
  double s = 0.0;
  for (const auto d : b.disks) s += b.pose[d].x.y;
  return b.disks.empty() ? 0.0 : s / static_cast<double>(b.disks.size());
}

double rms_speed(const Bodies& b) {
  double s = 0.0;
  for (const auto d : b.disks) s += dot(b.velocity[d].v, b.velocity[d].v);
  return b.disks.empty() ? 0.0 : std::sqrt(s / static_cast<double>(b.disks.size()));
}

// A World stepped with the stage clocks against one without: the same bits, or the first
// difference. Also counts the steps whose stage 5b added rows, so that a pass says whether it
// was exercised.
int check(const PileSettings& ps, int steps) {
  World world(pile_world_settings(ps));
  build_pile(world, ps);
  World profiled(pile_world_settings(ps));
  build_pile(profiled, ps);
  StepProfile profile;
  profiled.set_profile(&profile);
  int resolved_steps = 0;
  std::uint64_t added = 0;
  for (int k = 0; k < steps; ++k) {
    const StepStats a = world.step();
    const StepStats b = profiled.step();
    resolved_steps += profile.last_resolve.rounds > 0 ? 1 : 0;
    added += profile.last_resolve.added;
    if (a.sweeps != b.sweeps || a.contacts != b.contacts) {
      std::printf("check=mismatch step=%d sweeps=%d/%d rows=%u/%u\n", k, a.sweeps, b.sweeps,
                  a.contacts, b.contacts);
      return 1;
    }
    for (std::uint32_t body = 0; body < world.body_count(); ++body) {
      const Vec2 x = world.bodies().pose[body].x;
      const Vec2 y = profiled.bodies().pose[body].x;
      const BodyVelocity& u = world.bodies().velocity[body];
      const BodyVelocity& v = profiled.bodies().velocity[body];
      if (std::memcmp(&x, &y, sizeof x) != 0 || std::memcmp(&u, &v, sizeof u) != 0) {
        std::printf("check=mismatch step=%d body=%u\n", k, body);
        return 1;
      }
    }
  }
  std::printf(
      "check=ok N=%d steps=%d method=%s threads=%d steps_with_added_rows=%d "
      "rows_added=%llu\n",
      ps.count, steps, enum_name(ps.method), ps.threads, resolved_steps,
      static_cast<unsigned long long>(added));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args(argc, argv);
  PileSettings ps;
  ps.count = args.integer("--count", 10000);
  ps.sweeps = args.integer("--sweeps", 8);
  ps.method = args.method(SolverMethod::sequential);
  ps.threads = args.integer("--threads", 1);
  ps.order = args.order(SweepOrder::random_each_sweep);
  ps.time_step = 1.0 / args.real("--rate", 60.0);
  ps.width = args.real("--width", ps.width);  // a wider box: the same depth for a larger N
  if (args.flag("--check")) return check(ps, args.integer("--steps", 200));
  // Settling with a converged solve (ε, sweep cap) instead of the fixed sweeps; 0: fixed.
  const double settle_tolerance = args.real("--settle-tolerance", 0.0);
  const int settle_max_sweeps = args.integer("--settle-max-sweeps", 1000);
  const int steps = args.integer("--steps", 1500);
  const int timed = std::clamp(args.integer("--timed", 500), 1, steps);

  const long rss_before = rss_kib();
  World w(pile_world_settings(ps));
  build_pile(w, ps);
  StepProfile profile;
  w.set_profile(&profile);
  const int trace = args.integer("--trace", 0);  // print the state every `trace` steps
  const SolverSettings fixed_sweeps = w.settings().solver;
  if (settle_tolerance > 0.0) {
    SolverSettings converged = fixed_sweeps;
    converged.tolerance = settle_tolerance;
    converged.min_sweeps = 1;
    converged.max_sweeps = settle_max_sweeps;
    w.set_solver(converged);
  }
  for (int k = 0; k < steps - timed; ++k) {
    const StepStats last = w.step();
    if (trace > 0 && k % trace == 0) {
      std::fprintf(stderr, "step %d mean_height %.4f rms_speed %.4f rows %u closed %u sweeps %d\n",
                   k, mean_height(w.bodies()), rms_speed(w.bodies()), last.contacts, last.closed,
                   last.sweeps);
    }
  }
  w.set_solver(fixed_sweeps);
  const double height_start = mean_height(w.bodies());
  profile = {};
  std::vector<double> step_ms;
  double rows = 0.0, closed = 0.0, candidates = 0.0, added = 0.0, resolve_sweeps = 0.0;
  const double cpu0 = process_cpu_seconds();
  for (int k = 0; k < timed; ++k) {
    const double before = profile.total();
    const StepStats st = w.step();
    step_ms.push_back(1e3 * (profile.total() - before));
    rows += static_cast<double>(st.contacts);
    closed += st.closed;
    candidates += static_cast<double>(w.candidate_count());
    added += profile.last_resolve.added;
    resolve_sweeps += profile.last_resolve.sweeps;
  }
  const double cpu_s = process_cpu_seconds() - cpu0;
  rows /= timed;
  closed /= timed;
  candidates /= timed;
  added /= timed;
  resolve_sweeps /= timed;
  const StepProfile& t = profile;
  std::vector<double> sorted = step_ms;
  std::sort(sorted.begin(), sorted.end());
  const double step_s = t.total() / timed;
  const double solve_s = t.solve / timed;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const long rss_after = rss_kib();
  const double per_particle = 1024.0 * static_cast<double>(ru.ru_maxrss - rss_before) / ps.count;
  std::printf(
      "scene=pile N=%d width=%g steps=%d timed_steps=%d sweeps=%d method=%s threads=%d order=%s "
      "rows=%.1f contacts_touching=%.1f ms_per_step=%.4f ms_per_step_median=%.4f "
      "cpu_ms_per_step=%.4f solver_ms_per_step=%.4f "
      "contact_updates_per_s_solver=%.4g row_updates_per_s_solver=%.4g "
      "contact_updates_per_s=%.4g us_per_step_per_contact=%.5f "
      "prof_ms_integrate=%.4f prof_ms_search=%.4f prof_ms_contacts=%.4f "
      "prof_ms_warm_start=%.4f prof_ms_solve=%.4f prof_ms_resolve=%.4f prof_ms_store=%.4f "
      "resolve_rows_added_per_step=%.2f resolve_sweeps_per_step=%.2f "
      "mean_height_start_timed=%.5f mean_height_end=%.5f rms_speed_end=%.5f "
      "max_rss_kib=%ld rss_kib_end=%ld bytes_per_particle=%.0f\n",
      ps.count, ps.width, steps, timed, ps.sweeps, enum_name(ps.method), ps.threads,
      enum_name(ps.order), rows, closed, 1e3 * step_s, sorted[sorted.size() / 2],
      1e3 * cpu_s / timed, 1e3 * solve_s, closed * ps.sweeps / solve_s, rows * ps.sweeps / solve_s,
      closed * ps.sweeps / step_s, 1e6 * step_s / closed, 1e3 * t.integrate / timed,
      1e3 * t.search / timed, 1e3 * t.contacts / timed, 1e3 * t.warm_start / timed, 1e3 * solve_s,
      1e3 * t.resolve / timed, 1e3 * t.store / timed, added, resolve_sweeps, height_start,
      mean_height(w.bodies()), rms_speed(w.bodies()), ru.ru_maxrss, rss_after, per_particle);
  return 0;
}
