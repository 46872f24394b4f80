#include "solver_strips.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "solver_kernel.hpp"
#include "solver_sweep.hpp"
#include "thread_team.hpp"

namespace compacta {

namespace {

// A body with more contacts than this (a force-driven piston) gets its contacts done in one
// extra, sequential phase.
constexpr std::uint32_t kHubDegree = 16;
// At most this many strips (SolverSettings::strip_rows sets their least size): more only cost
// bookkeeping.
constexpr std::uint32_t kMaxStrips = 4096;
constexpr std::uint32_t kNoLevel = std::numeric_limits<std::uint32_t>::max();

struct Block {
  std::uint32_t begin = 0, end = 0;
  bool write_i = true;  // false: body i has infinite mass and is never written
};

// A strip: a run of BFS levels of the contact graph and the rows keyed to them, done by one
// thread in order. Its blocks are [first_block, end_block).
struct Strip {
  std::uint32_t first_block = 0, end_block = 0;
  std::uint32_t rows = 0;
};

// The phases of a sweep: the even strips, the odd strips, the hub rows (one strip).
constexpr int kPhases = 3;

// Scratch kept from step to step by the thread that steps the World (no allocation in steady
// state). It is rebuilt from the rows on every call: no result depends on what it held before.
template <class Packed>
struct Scratch {
  std::vector<Packed> packed;
  std::vector<std::uint8_t> state;
  std::vector<std::uint32_t> source;          // index in ctx.rows of each packed row
  std::vector<std::uint32_t> degree;          // per body
  std::vector<std::uint32_t> adj_start, adj;  // per body: its neighbours in the strip graph
  std::vector<std::uint32_t> level;           // per body: BFS level, kNoLevel outside the graph
  std::vector<std::uint32_t> queue;
  std::vector<std::uint32_t> key;        // per row: its level, then 2 × strip rank + (i fixed)
  std::vector<std::uint32_t> key_start;  // counting sort
  std::vector<std::uint32_t> strip_of_level;
  std::vector<Block> blocks;
  std::vector<Strip> strips;  // in layout order: even, odd, then the hub
  std::uint32_t phase_first_strip[kPhases + 1] = {};
  std::uint32_t phase_order[kPhases] = {0, 1, 2};
  bool backward = false;             // this sweep visits each strip's rows in reverse
  std::vector<SweepSums> partial;    // per block
  std::vector<std::uint64_t> pairs;  // (i, j) of each row, to reuse the strips
  std::vector<std::uint8_t> fixed;   // per body: infinite mass (never moved by a contact)
  int strip_rows = 0;                // SolverSettings::strip_rows of the strips
  ThreadTeam team;
};

bool fixed_body(const BodyMass& m) {
  return m.inv_mass.x == 0.0 && m.inv_mass.y == 0.0 && m.inv_inertia == 0.0;
}
bool fixed_body(const BodyMass3& m) {
  return m.inv_mass == Vec3{} && m.inv_inertia == 0.0;
}

template <bool WriteI, bool Sums, class S, class Velocity, class Mass>
SweepSums sweep_block(S& s, const Block& b, bool backward, Velocity* vel, const Mass* mass,
                      double negligible, const FrozenBounds* frozen) {
  SweepSums sums;
  const auto visit = [&](std::uint32_t p) {
    update_row<WriteI, Sums>(s.packed[p], s.state[p], vel, mass, negligible, sums,
                             frozen ? frozen + p : nullptr);
  };
  if (backward) {
    for (std::uint32_t p = b.end; p-- > b.begin;) visit(p);
  } else {
    for (std::uint32_t p = b.begin; p < b.end; ++p) visit(p);
  }
  return sums;
}

// Whether the strips of the last call still hold: the same pairs, in the same order, on
// bodies of unchanged mobility. The strips are a function of these alone.
template <class Context, class S>
bool same_graph(const Context& ctx, S& s) {
  const auto nb = ctx.velocity.size();
  bool same = s.pairs.size() == ctx.rows.size() && s.fixed.size() == nb &&
              s.strip_rows == ctx.settings.strip_rows;
  s.strip_rows = ctx.settings.strip_rows;
  s.fixed.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint8_t f = fixed_body(ctx.mass[b]) ? 1 : 0;
    same = same && s.fixed[b] == f;
    s.fixed[b] = f;
  }
  s.pairs.resize(ctx.rows.size());
  for (std::size_t k = 0; k < ctx.rows.size(); ++k) {
    const std::uint64_t pair = (std::uint64_t{ctx.rows[k].i} << 32) | ctx.rows[k].j;
    same = same && s.pairs[k] == pair;
    s.pairs[k] = pair;
  }
  return same;
}

// Strips of this step's rows (docs/performance.md, "The parallel sweep"). The graph: the bodies
// that a row moves, except hubs, joined by the rows between two of them. Breadth-first levels
// of it (from the lowest unvisited body, component after component) have the property that a
// row joins bodies of the same or of consecutive levels. Runs of consecutive levels form the
// strips, each with at least kStripRows rows; a row belongs to the strip of its lower level.
// Then the rows of strip s move only bodies of strip s and of the first level of strip s + 1,
// so the even strips share no movable body with each other, nor do the odd ones: a sweep is
// two phases of independent strips and a phase of hub rows. Nothing here depends on the
// number of threads.
template <class Context, class S>
void build_strips(const Context& ctx, S& s) {
  const auto m = static_cast<std::uint32_t>(ctx.rows.size());
  const auto nb = static_cast<std::uint32_t>(ctx.velocity.size());
  s.degree.assign(nb, 0);
  for (const auto& r : ctx.rows) {
    ++s.degree[r.i];
    ++s.degree[r.j];
  }
  const auto hub_row = [&](const auto& r) {
    return s.degree[r.j] > kHubDegree || s.fixed[r.j] != 0 ||
           (s.fixed[r.i] == 0 && s.degree[r.i] > kHubDegree);
  };
  // Adjacency (CSR) of the rows between two movable bodies, hub rows left out.
  s.adj_start.assign(nb + 1, 0);
  for (const auto& r : ctx.rows) {
    if (hub_row(r) || s.fixed[r.i] != 0) continue;
    ++s.adj_start[r.i + 1];
    ++s.adj_start[r.j + 1];
  }
  for (std::uint32_t b = 0; b < nb; ++b) s.adj_start[b + 1] += s.adj_start[b];
  s.adj.resize(s.adj_start[nb]);
  {
    std::vector<std::uint32_t>& fill = s.queue;  // reused before the BFS
    fill.assign(s.adj_start.begin(), s.adj_start.end() - 1);
    for (const auto& r : ctx.rows) {
      if (hub_row(r) || s.fixed[r.i] != 0) continue;
      s.adj[fill[r.i]++] = r.j;
      s.adj[fill[r.j]++] = r.i;
    }
  }
  // Breadth-first levels, component after component in body order.
  s.level.assign(nb, kNoLevel);
  s.queue.resize(nb);
  std::uint32_t levels = 0;
  for (std::uint32_t root = 0; root < nb; ++root) {
    if (s.level[root] != kNoLevel || s.fixed[root] != 0 || s.degree[root] == 0) continue;
    std::uint32_t head = 0, tail = 0;
    s.queue[tail++] = root;
    s.level[root] = levels;
    while (head < tail) {
      const std::uint32_t b = s.queue[head++];
      for (std::uint32_t e = s.adj_start[b]; e < s.adj_start[b + 1]; ++e) {
        const std::uint32_t o = s.adj[e];
        if (s.level[o] != kNoLevel) continue;
        s.level[o] = s.level[b] + 1;
        s.queue[tail++] = o;
      }
    }
    levels = s.level[s.queue[tail - 1]] + 1;
  }
  // Rows per level, and the strips: runs of levels with at least `target` rows each.
  s.key.resize(m);
  s.key_start.assign(levels + 1, 0);
  std::uint32_t graph_rows = 0;
  for (std::uint32_t k = 0; k < m; ++k) {
    const auto& r = ctx.rows[k];
    if (hub_row(r)) {
      s.key[k] = kNoLevel;
      continue;
    }
    const std::uint32_t l = s.fixed[r.i] != 0 ? s.level[r.j] : std::min(s.level[r.i], s.level[r.j]);
    s.key[k] = l;
    ++s.key_start[l];
    ++graph_rows;
  }
  const auto least = static_cast<std::uint32_t>(std::max(1, ctx.settings.strip_rows));
  const std::uint32_t target = std::max(least, (graph_rows + kMaxStrips - 1) / kMaxStrips);
  s.strip_of_level.resize(levels);
  std::uint32_t strips = 0, in_strip = 0;
  for (std::uint32_t l = 0; l < levels; ++l) {
    s.strip_of_level[l] = strips;
    in_strip += s.key_start[l];
    if (in_strip >= target && l + 1 < levels) {
      ++strips;
      in_strip = 0;
    }
  }
  if (levels > 0) ++strips;
  // Layout: the even strips, then the odd ones, then the hub rows; in a strip the rows that
  // move both bodies, then those on a fixed body i; each in list order (sorted by body).
  const std::uint32_t even = (strips + 1) / 2;
  const auto rank = [&](std::uint32_t strip) {
    return strip % 2 == 0 ? strip / 2 : even + strip / 2;
  };
  const std::uint32_t hub_key = 2 * strips;
  for (std::uint32_t k = 0; k < m; ++k) {
    const auto& r = ctx.rows[k];
    s.key[k] = s.key[k] == kNoLevel
                   ? hub_key
                   : 2 * rank(s.strip_of_level[s.key[k]]) + (s.fixed[r.i] != 0 ? 1u : 0u);
  }
  s.key_start.assign(hub_key + 2, 0);
  for (std::uint32_t k = 0; k < m; ++k) ++s.key_start[s.key[k] + 1u];
  for (std::uint32_t k = 0; k + 1 < s.key_start.size(); ++k) s.key_start[k + 1] += s.key_start[k];
  s.source.resize(m);
  {
    std::vector<std::uint32_t>& fill = s.queue;
    fill.assign(s.key_start.begin(), s.key_start.end() - 1);
    for (std::uint32_t k = 0; k < m; ++k) s.source[fill[s.key[k]]++] = k;
  }
  s.blocks.clear();
  s.strips.clear();
  const auto add_strip = [&](std::uint32_t key) {
    Strip st{static_cast<std::uint32_t>(s.blocks.size()), 0, 0};
    const std::uint32_t lo = s.key_start[key], mid = s.key_start[key + 1];
    const std::uint32_t hi = key == hub_key ? mid : s.key_start[key + 2];
    if (lo < mid) s.blocks.push_back({lo, mid, true});
    if (mid < hi) s.blocks.push_back({mid, hi, false});
    st.end_block = static_cast<std::uint32_t>(s.blocks.size());
    st.rows = hi - lo;
    if (st.rows > 0) s.strips.push_back(st);
  };
  s.phase_first_strip[0] = 0;
  for (std::uint32_t r = 0; r < strips; ++r) {
    if (r == even) s.phase_first_strip[1] = static_cast<std::uint32_t>(s.strips.size());
    add_strip(2 * r);
  }
  if (even == strips) s.phase_first_strip[1] = static_cast<std::uint32_t>(s.strips.size());
  s.phase_first_strip[2] = static_cast<std::uint32_t>(s.strips.size());
  add_strip(hub_key);
  s.phase_first_strip[3] = static_cast<std::uint32_t>(s.strips.size());
  s.partial.resize(s.blocks.size());
}

template <class Context, class S>
void gather(const Context& ctx, S& s) {
  const auto m = s.source.size();
  s.packed.resize(m);
  s.state.resize(m);
  for (std::size_t p = 0; p < m; ++p) {
    const auto& r = ctx.rows[s.source[p]];
    s.packed[p] = pack_row(r);
    s.state[p] = r.state;
  }
}

template <class Context, class S>
void scatter(Context& ctx, const S& s) {
  for (std::size_t p = 0; p < s.source.size(); ++p) {
    auto& r = ctx.rows[s.source[p]];
    unpack_row(s.packed[p], r);
    r.state = s.state[p];
  }
}

// The order of a sweep: the order of the three phases and the direction of the strips
// (SweepOrder). Drawn by the thread that runs the step only.
template <class S>
void draw_order(Rng& rng, S& s) {
  std::uint32_t order[kPhases] = {0, 1, 2};
  rng.shuffle(std::span<std::uint32_t>(order));
  std::copy(std::begin(order), std::end(order), s.phase_order);
  s.backward = (rng.next() >> 63) != 0;
}

// One sweep: the phases one after the other, the strips of a phase shared among the threads.
// Thread 0 runs the iteration (solver_sweep.cpp) and calls sweep(); the other threads wait at
// the team's barrier for each sweep to begin.
template <class Context>
class StripSweep final : public BasicSweep<PackedRow<Context>> {
 public:
  using Packed = PackedRow<Context>;
  StripSweep(Context& ctx, Scratch<Packed>& s, int threads) : ctx_(ctx), s_(s), threads_(threads) {
    if (ctx_.settings.order == SweepOrder::random_each_step) draw_order(ctx_.rng, s_);
    if (threads_ > 1) cut_phases();
  }

  SweepSums sweep(bool sums, double negligible) override {
    const SweepOrder order = ctx_.settings.order;
    if (order == SweepOrder::random_each_sweep) {
      draw_order(ctx_.rng, s_);
    } else if (order == SweepOrder::fixed) {
      std::iota(std::begin(s_.phase_order), std::end(s_.phase_order), 0u);
      s_.backward = false;
    } else if (order == SweepOrder::symmetric_y) {
      // The phases and the strips' rows forward, then the same backward.
      std::iota(std::begin(s_.phase_order), std::end(s_.phase_order), 0u);
      if (!forward_) std::reverse(std::begin(s_.phase_order), std::end(s_.phase_order));
      s_.backward = !forward_;
      forward_ = !forward_;
    }
    sums_ = sums;
    negligible_ = negligible;
    if (threads_ == 1) {
      for (const std::uint32_t ph : s_.phase_order) {
        do_strips(s_.phase_first_strip[ph], s_.phase_first_strip[ph + 1]);
      }
    } else {
      s_.team.barrier();  // the workers start this sweep
      do_share(0);
    }
    SweepSums total;
    if (sums) {
      for (const SweepSums& p : s_.partial) total.add(p);
    }
    return total;
  }

  std::span<Packed> rows() override { return s_.packed; }
  std::span<std::uint8_t> states() override { return s_.state; }

  // Workers (t ≥ 1): each sweep begins at a barrier; `stop` ends the solve.
  void work(int t) {
    for (;;) {
      s_.team.barrier();
      if (stop_) return;
      do_share(t);
    }
  }
  void stop() {
    stop_ = true;
    s_.team.barrier();
  }

 private:
  // Thread t's strips of each phase, a barrier after each non-empty phase.
  void do_share(int t) {
    std::uint32_t order[kPhases];
    std::copy(std::begin(s_.phase_order), std::end(s_.phase_order), order);
    for (const std::uint32_t ph : order) {
      const std::uint32_t* c = &cut_[static_cast<std::size_t>(ph) * (threads_ + 1)];
      if (c[0] == c[threads_]) continue;  // an empty phase needs no barrier
      do_strips(c[t], c[t + 1]);
      s_.team.barrier();
    }
  }

  // A static share of each phase's strips, cut where the rows before it reach t/threads of the
  // phase's rows; the hub phase goes to thread 0.
  void cut_phases() {
    cut_.assign(static_cast<std::size_t>(kPhases) * (threads_ + 1), 0);
    for (int ph = 0; ph < kPhases; ++ph) {
      const std::uint32_t lo = s_.phase_first_strip[ph], hi = s_.phase_first_strip[ph + 1];
      std::uint64_t total = 0;
      for (std::uint32_t k = lo; k < hi; ++k) total += s_.strips[k].rows;
      std::uint32_t* c = &cut_[static_cast<std::size_t>(ph) * (threads_ + 1)];
      c[0] = lo;
      std::uint64_t before = 0;
      std::uint32_t k = lo;
      for (int t = 1; t < threads_; ++t) {
        const std::uint64_t goal =
            ph == 2 ? total : total * static_cast<std::uint64_t>(t) / threads_;
        while (k < hi && before + s_.strips[k].rows / 2 < goal) before += s_.strips[k++].rows;
        c[t] = k;
      }
      c[threads_] = hi;
    }
  }

  void do_strips(std::uint32_t lo, std::uint32_t hi) {
    const bool backward = s_.backward;
    for (std::uint32_t k = lo; k < hi; ++k) {
      const Strip& st = s_.strips[k];
      if (backward) {
        for (std::uint32_t b = st.end_block; b-- > st.first_block;) do_block(b, true);
      } else {
        for (std::uint32_t b = st.first_block; b < st.end_block; ++b) do_block(b, false);
      }
    }
  }

  void do_block(std::uint32_t b, bool backward) {
    const Block& block = s_.blocks[b];
    auto* vel = ctx_.velocity.data();
    const auto* mass = ctx_.mass.data();
    const double eps = negligible_;
    // Frozen friction bounds (the Tresca problem) per packed row, as in the sequential sweep.
    const FrozenBounds* f = this->frozen.empty() ? nullptr : this->frozen.data();
    if (sums_) {
      s_.partial[b] = block.write_i
                          ? sweep_block<true, true>(s_, block, backward, vel, mass, eps, f)
                          : sweep_block<false, true>(s_, block, backward, vel, mass, eps, f);
    } else if (block.write_i) {
      sweep_block<true, false>(s_, block, backward, vel, mass, eps, f);
    } else {
      sweep_block<false, false>(s_, block, backward, vel, mass, eps, f);
    }
  }

  Context& ctx_;
  Scratch<Packed>& s_;
  int threads_ = 1;
  std::vector<std::uint32_t> cut_;
  double negligible_ = 0.0;
  bool sums_ = true;
  bool forward_ = true;
  bool stop_ = false;
};

template <class Context>
SolveStats solve_strips_any(Context& ctx) {
  if (ctx.rows.empty()) return {};
  thread_local Scratch<PackedRow<Context>> scratch;
  if (!same_graph(ctx, scratch)) build_strips(ctx, scratch);
  gather(ctx, scratch);
  const auto rows = static_cast<std::int64_t>(scratch.packed.size());
  const std::int64_t per_thread = std::max(1, ctx.settings.rows_per_thread);
  const int threads = static_cast<int>(
      std::clamp<std::int64_t>(rows / per_thread, 1, std::max(1, ctx.settings.threads)));
  StripSweep<Context> sweep(ctx, scratch, threads);
  SolveStats stats;
  if (threads == 1) {
    stats = iterate(sweep, ctx);
  } else {
    scratch.team.run(threads, [&](int t) {
      if (t == 0) {
        stats = iterate(sweep, ctx);
        sweep.stop();
      } else {
        sweep.work(t);
      }
    });
  }
  scatter(ctx, scratch);
  return stats;
}

}  // namespace

SolveStats solve_strips(SolverContext& ctx) {
  return solve_strips_any(ctx);
}

SolveStats solve_strips(SolverContext3& ctx) {
  return solve_strips_any(ctx);
}

}  // namespace compacta
