// Google Benchmark micro-benchmarks of the step's hot parts on the peers' pile
// (pile_scene.hpp), after `kSettle` steps so that the contact network is that of a pile:
//   NeighbourSearch/N         stage 2, the cell list
//   Solve/method/threads/N    stage 5 with one sweep and with eight: per sweep = (8 − 1)/7
//   Step/method/N             the whole step (World::step)
// The counters give rows (contact rows swept) and updates per second.
//   compacta-bench-micro --benchmark_filter=Solve --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "pile_scene.hpp"
#include "solver.hpp"
#include "world.hpp"

namespace compacta::bench {
namespace {

constexpr int kSettle = 200;

// One settled pile per (N, method, threads), built once per process.
World& settled_pile(int n, SolverMethod method, int threads) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<World>> cache;
  auto& slot = cache[{n, static_cast<int>(method), threads}];
  if (!slot) {
    PileSettings ps{.count = n, .method = method, .threads = threads};
    slot = std::make_unique<World>(pile_world_settings(ps));
    build_pile(*slot, ps);
    for (int k = 0; k < kSettle; ++k) slot->step();
  }
  return *slot;
}

void NeighbourSearchPile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  World& w = settled_pile(n, SolverMethod::sequential, 1);
  NeighbourSearch search;
  std::vector<CandidatePair> out;
  for (auto _ : state) {
    search.find(w.bodies(), {w.settings().alert_distance, false, 0.0}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["pairs"] = static_cast<double>(out.size());
  state.counters["disks_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

// Stage 5 on a copy of the settled pile's rows and velocities, `sweeps` sweeps per call.
void Solve(benchmark::State& state, SolverMethod method, int sweeps) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  World& w = settled_pile(n, method, threads);
  std::vector<ContactRow> rows(w.contact_set().rows().begin(), w.contact_set().rows().end());
  Bodies bodies = w.bodies();
  SolverSettings s = w.settings().solver;
  s.min_sweeps = s.max_sweeps = sweeps;
  Rng rng(1);
  for (auto _ : state) {
    SolverContext ctx{rows, bodies.velocity, bodies.mass, bodies.pose, s, rng};
    const SolveStats st = compacta::solve(ctx);
    benchmark::DoNotOptimize(st);
  }
  state.counters["rows"] = static_cast<double>(rows.size());
  state.counters["row_updates_per_s"] = benchmark::Counter(
      static_cast<double>(rows.size()) * sweeps * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

void StepPile(benchmark::State& state, SolverMethod method) {
  const int n = static_cast<int>(state.range(0));
  World& w = settled_pile(n, method, 1);
  for (auto _ : state) benchmark::DoNotOptimize(w.step());
  state.counters["rows"] = static_cast<double>(w.contact_set().size());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (const int n : {1000, 10000}) b->Args({n, 1});
  b->Args({10000, 2});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(NeighbourSearchPile)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Solve, sequential_1_sweep, SolverMethod::sequential, 1)
    ->Args({1000, 1})
    ->Args({10000, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Solve, sequential_8_sweeps, SolverMethod::sequential, 8)
    ->Args({1000, 1})
    ->Args({10000, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Solve, strips_1_sweep, SolverMethod::strips, 1)->Apply(sizes);
BENCHMARK_CAPTURE(Solve, strips_8_sweeps, SolverMethod::strips, 8)->Apply(sizes);
BENCHMARK_CAPTURE(StepPile, sequential, SolverMethod::sequential)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(StepPile, strips, SolverMethod::strips)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace compacta::bench

BENCHMARK_MAIN();
