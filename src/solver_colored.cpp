#include "solver_colored.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "contact_law.hpp"
#include "solver_team.hpp"

namespace compacta {

namespace {

// A body with more contacts than this (a force-driven piston) gets its contacts done in one
// extra, sequential phase.
constexpr std::uint32_t kHubDegree = 16;
// At most this many strips (SolverSettings::strip_rows sets their least size): more only cost
// bookkeeping.
constexpr std::uint32_t kMaxStrips = 4096;
constexpr std::uint32_t kNoLevel = std::numeric_limits<std::uint32_t>::max();

// Hot row of the sweep, packed from ContactRow once per step with the divisions done (128 bytes,
// two cache lines). The radii are read from BodyMass (0 for walls, as in ContactRow).
struct PackedRow {
  std::uint32_t i = 0, j = 0;
  Vec2 n{};
  double inv_wnn = 0.0;                       // 1/W_nn
  double w_tt = 0.0, w_tr = 0.0, w_rr = 0.0;  // Delassus block of the tangential rows
  double inv_wtt = 0.0, inv_wrr = 0.0;        // 1/W_tt, 1/W_rr: the uncoupled case W_tr = 0
  double target = 0.0;                        // (−h/Δt)/W_nn: the impulse that closes the gap
  double cohesion_impulse = 0.0, mu = 0.0, roll_arm = 0.0;
  double pn = 0.0, pt = 0.0, pr = 0.0;
};
static_assert(sizeof(PackedRow) == 128);

struct SweepSums {
  double change = 0.0;    // Σ|ΔP|
  double total = 0.0;     // Σ|P|
  double cohesion = 0.0;  // Σ F_c Δt over necked rows
  bool state_changed = false;
};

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
struct Scratch {
  std::vector<PackedRow> packed;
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

// The local tangential problem (M10). For equal disks W_tr = 0: the rows decouple and each is a
// clamp of its unconstrained solution; otherwise the exact box solver of contact_law.hpp.
[[gnu::always_inline]] inline TangentialSolution tangential(const PackedRow& c, double free_t,
                                                            double free_r, double bt, double br) {
  if (c.w_tr != 0.0) return solve_tangential(c.w_tt, c.w_tr, c.w_rr, free_t, free_r, bt, br);
  TangentialSolution s{std::clamp(-free_t * c.inv_wtt, -bt, bt),
                       std::clamp(-free_r * c.inv_wrr, -br, br), 0};
  s.state = static_cast<std::uint8_t>((bt > 0.0 && std::abs(s.t) >= bt ? kSliding : 0) |
                                      (br > 0.0 && std::abs(s.r) >= br ? kRolling : 0));
  return s;
}

[[gnu::always_inline]] inline TangentialSolution over_relax(const TangentialSolution& exact,
                                                            double pt, double pr, double omega,
                                                            double bt, double br) {
  TangentialSolution s{std::clamp(pt + omega * (exact.t - pt), -bt, bt),
                       std::clamp(pr + omega * (exact.r - pr), -br, br), 0};
  s.state = static_cast<std::uint8_t>((bt > 0.0 && std::abs(s.t) >= bt ? kSliding : 0) |
                                      (br > 0.0 && std::abs(s.r) >= br ? kRolling : 0));
  return s;
}

// One Gauss–Seidel update: the exact local solution of contact_law.hpp, as in solver_nlgs.cpp.
// Sums: add the terms of the stopping rule (not needed in sweeps before min_sweeps − 1).
template <bool WriteI, bool Sums>
[[gnu::always_inline]] inline void update_row(PackedRow& c, std::uint8_t& state_io,
                                              BodyVelocity* vel, const BodyMass* mass,
                                              double negligible, double omega, SweepSums& sums) {
  BodyVelocity& bi = vel[c.i];
  BodyVelocity& bj = vel[c.j];
  const BodyMass& mi = mass[c.i];
  const BodyMass& mj = mass[c.j];
  const double ri = mi.radius;
  const double rj = mj.radius;
  const Vec2 n = c.n;
  const Vec2 t = perp(n);

  const Vec2 dv = bj.v - bi.v;
  const double un = dot(dv, n);

  // Shifted Signorini (M9): P_n = max((−h/Δt − u_free,n)/W_nn, −F_c Δt).
  const double pn_closed = c.pn + c.target - un * c.inv_wnn;
  const double open_bound = -c.cohesion_impulse;
  if (pn_closed <= open_bound && c.pn == open_bound && c.pt == 0.0 && c.pr == 0.0) {
    // Open before and after, with no tangential impulse: the update changes nothing.
    if constexpr (Sums) {
      sums.total += c.cohesion_impulse;
      sums.cohesion += c.cohesion_impulse;
    }
    state_io = kOpen;
    return;
  }
  const double ut = dot(dv, t) - rj * bj.w - ri * bi.w;
  const double ur = bj.w - bi.w;
  const double free_t = ut - (c.w_tt * c.pt + c.w_tr * c.pr);
  const double free_r = ur - (c.w_tr * c.pt + c.w_rr * c.pr);
  // Projected over-relaxation (ω ≠ 1): the step towards the local solution is scaled by ω and
  // projected back on the bounds; the fixed points, the solutions, are those of ω = 1.
  const double pn_new = omega == 1.0 ? pn_closed : c.pn + omega * (pn_closed - c.pn);
  const double pn = std::max(pn_new, open_bound);
  const double phat = pn + c.cohesion_impulse;
  std::uint8_t state = pn_new > open_bound ? kClosed : kOpen;

  TangentialSolution tr;
  if (phat > 0.0) {
    const double bt = c.mu * phat, br = c.roll_arm * phat;
    tr = tangential(c, free_t, free_r, bt, br);
    if (omega != 1.0) tr = over_relax(tr, c.pt, c.pr, omega, bt, br);
    if (state & kClosed) state = static_cast<std::uint8_t>(state | tr.state);
  }

  const double dn = pn - c.pn;
  const double dt = tr.t - c.pt;
  const double dr = tr.r - c.pr;
  const Vec2 dp = dn * n + dt * t;
  bj.v += hadamard(mj.inv_mass, dp);
  bj.w += mj.inv_inertia * (dr - rj * dt);
  if constexpr (WriteI) {
    bi.v -= hadamard(mi.inv_mass, dp);
    bi.w -= mi.inv_inertia * (dr + ri * dt);
  }

  if constexpr (Sums) {
    // The sums of the stopping rule (M11); torques enter divided by r_j: all terms are forces.
    const double torque_scale = 1.0 / rj;
    const double change = std::abs(dn) + std::abs(dt) + std::abs(dr) * torque_scale;
    sums.change += change;
    sums.total += std::abs(pn) + std::abs(tr.t) + std::abs(tr.r) * torque_scale;
    sums.cohesion += c.cohesion_impulse;
    // A change of state counts where the contact carries a force and the update moved its
    // impulse by more than ε Σ|P|/M: at zero force, or within round-off of a friction bound,
    // the flags flip without the solution changing.
    const double phat_old = c.pn + c.cohesion_impulse;
    sums.state_changed |=
        state != state_io && std::max(phat, phat_old) > negligible && change > negligible;
  }
  c.pn = pn;
  c.pt = tr.t;
  c.pr = tr.r;
  state_io = state;
}

template <bool WriteI, bool Sums>
SweepSums sweep_block(Scratch& s, const Block& b, bool backward, BodyVelocity* vel,
                      const BodyMass* mass, double negligible, double omega) {
  SweepSums sums;
  if (backward) {
    for (std::uint32_t p = b.end; p-- > b.begin;) {
      update_row<WriteI, Sums>(s.packed[p], s.state[p], vel, mass, negligible, omega, sums);
    }
  } else {
    for (std::uint32_t p = b.begin; p < b.end; ++p) {
      update_row<WriteI, Sums>(s.packed[p], s.state[p], vel, mass, negligible, omega, sums);
    }
  }
  return sums;
}

// The resolution of the impulses at the current velocities, Σ_c (|v_i|₁ + |v_j|₁ + r_i|ω_i| +
// r_j|ω_j| + |h|/Δt)/W_nn (docs/physics.md, after M11): changes below 64 ε_mach times it are
// round-off.
double roundoff_sum(const Scratch& s, const BodyVelocity* vel, const BodyMass* mass) {
  double sum = 0.0;
  for (const PackedRow& c : s.packed) {
    const BodyVelocity& bi = vel[c.i];
    const BodyVelocity& bj = vel[c.j];
    sum += (std::abs(bi.v.x) + std::abs(bi.v.y) + std::abs(bj.v.x) + std::abs(bj.v.y) +
            mass[c.i].radius * std::abs(bi.w) + mass[c.j].radius * std::abs(bj.w)) *
               c.inv_wnn +
           std::abs(c.target);
  }
  return sum;
}

// Whether the strips of the last call still hold: the same pairs, in the same order, on
// bodies of unchanged mobility. The strips are a function of these alone.
bool same_graph(const SolverContext& ctx, Scratch& s) {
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
void build_strips(const SolverContext& ctx, Scratch& s) {
  const auto m = static_cast<std::uint32_t>(ctx.rows.size());
  const auto nb = static_cast<std::uint32_t>(ctx.velocity.size());
  s.degree.assign(nb, 0);
  for (const ContactRow& r : ctx.rows) {
    ++s.degree[r.i];
    ++s.degree[r.j];
  }
  const auto hub_row = [&](const ContactRow& r) {
    return s.degree[r.j] > kHubDegree || s.fixed[r.j] != 0 ||
           (s.fixed[r.i] == 0 && s.degree[r.i] > kHubDegree);
  };
  // Adjacency (CSR) of the rows between two movable bodies, hub rows left out.
  s.adj_start.assign(nb + 1, 0);
  for (const ContactRow& r : ctx.rows) {
    if (hub_row(r) || s.fixed[r.i] != 0) continue;
    ++s.adj_start[r.i + 1];
    ++s.adj_start[r.j + 1];
  }
  for (std::uint32_t b = 0; b < nb; ++b) s.adj_start[b + 1] += s.adj_start[b];
  s.adj.resize(s.adj_start[nb]);
  {
    std::vector<std::uint32_t>& fill = s.queue;  // reused before the BFS
    fill.assign(s.adj_start.begin(), s.adj_start.end() - 1);
    for (const ContactRow& r : ctx.rows) {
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
    const ContactRow& r = ctx.rows[k];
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
    const ContactRow& r = ctx.rows[k];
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

void gather(const SolverContext& ctx, Scratch& s) {
  const auto m = s.source.size();
  s.packed.resize(m);
  s.state.resize(m);
  for (std::size_t p = 0; p < m; ++p) {
    const ContactRow& r = ctx.rows[s.source[p]];
    PackedRow& q = s.packed[p];
    q.i = r.i;
    q.j = r.j;
    q.n = r.n;
    q.inv_wnn = 1.0 / r.w_nn;
    q.w_tt = r.w_tt;
    q.w_tr = r.w_tr;
    q.w_rr = r.w_rr;
    q.inv_wtt = 1.0 / r.w_tt;
    q.inv_wrr = r.w_rr > 0.0 ? 1.0 / r.w_rr : 0.0;
    q.target = r.un_target * q.inv_wnn;
    q.cohesion_impulse = r.cohesion_impulse;
    q.mu = r.mu;
    q.roll_arm = r.roll_arm;
    q.pn = r.pn;
    q.pt = r.pt;
    q.pr = r.pr;
    s.state[p] = r.state;
  }
}

void scatter(SolverContext& ctx, const Scratch& s) {
  for (std::size_t p = 0; p < s.source.size(); ++p) {
    ContactRow& r = ctx.rows[s.source[p]];
    r.pn = s.packed[p].pn;
    r.pt = s.packed[p].pt;
    r.pr = s.packed[p].pr;
    r.state = s.state[p];
  }
}

// The order of a sweep: the order of the three phases and the direction of the strips
// (SweepOrder). Drawn by the thread that runs the step only.
void draw_order(Rng& rng, Scratch& s) {
  std::uint32_t order[kPhases] = {0, 1, 2};
  rng.shuffle(std::span<std::uint32_t>(order));
  std::copy(std::begin(order), std::end(order), s.phase_order);
  s.backward = (rng.next() >> 63) != 0;
}

// The sweeps: phases one after the other, the strips of a phase shared among the threads.
class Sweeper {
 public:
  Sweeper(SolverContext& ctx, Scratch& s) : ctx_(ctx), s_(s) {}

  SolveStats run() {
    const auto rows = static_cast<std::int64_t>(s_.packed.size());
    const std::int64_t per_thread = std::max(1, ctx_.settings.rows_per_thread);
    const int threads = static_cast<int>(
        std::clamp<std::int64_t>(rows / per_thread, 1, std::max(1, ctx_.settings.threads)));
    if (ctx_.settings.order == SweepOrder::fixed) {
      std::iota(std::begin(s_.phase_order), std::end(s_.phase_order), 0u);
      s_.backward = false;
    } else if (ctx_.settings.order == SweepOrder::random_each_step) {
      draw_order(ctx_.rng, s_);
    }
    begin_sweep();
    if (threads == 1) {
      while (!done_) {
        for (const std::uint32_t ph : s_.phase_order) {
          do_strips(s_.phase_first_strip[ph], s_.phase_first_strip[ph + 1], s_.backward);
        }
        end_sweep();
        if (!done_) begin_sweep();
      }
    } else {
      // A static share of each phase's strips, cut where the rows before it reach t/threads
      // of the phase's rows; the hub phase goes to thread 0.
      std::vector<std::uint32_t> cut(static_cast<std::size_t>(kPhases) * (threads + 1));
      for (int ph = 0; ph < kPhases; ++ph) {
        const std::uint32_t lo = s_.phase_first_strip[ph], hi = s_.phase_first_strip[ph + 1];
        std::uint64_t total = 0;
        for (std::uint32_t k = lo; k < hi; ++k) total += s_.strips[k].rows;
        std::uint32_t* c = &cut[static_cast<std::size_t>(ph) * (threads + 1)];
        c[0] = lo;
        std::uint64_t before = 0;
        std::uint32_t k = lo;
        for (int t = 1; t < threads; ++t) {
          const std::uint64_t goal =
              ph == 2 ? total : total * static_cast<std::uint64_t>(t) / threads;
          while (k < hi && before + s_.strips[k].rows / 2 < goal) before += s_.strips[k++].rows;
          c[t] = k;
        }
        c[threads] = hi;
      }
      s_.team.run(threads, [&](int t) {
        while (!done_) {
          // Read before the first barrier of the sweep, after which thread 0 may draw the next
          // sweep's order (when the last phases are empty).
          std::uint32_t order[kPhases];
          std::copy(std::begin(s_.phase_order), std::end(s_.phase_order), order);
          const bool backward = s_.backward;
          for (const std::uint32_t ph : order) {
            const std::uint32_t* c = &cut[static_cast<std::size_t>(ph) * (threads + 1)];
            if (c[0] == c[threads]) continue;  // an empty phase needs no barrier
            do_strips(c[t], c[t + 1], backward);
            s_.team.barrier();
          }
          if (t == 0) {
            end_sweep();
            if (!done_) begin_sweep();
          }
          s_.team.barrier();
        }
      });
    }
    return stats_;
  }

 private:
  void begin_sweep() {
    // The sums of sweep k serve the test after it (k ≥ min_sweeps) and ε Σ|P|/M in sweep k + 1.
    sums_ = stats_.sweeps + 2 >= ctx_.settings.min_sweeps;
    if (ctx_.settings.order == SweepOrder::random_each_sweep) draw_order(ctx_.rng, s_);
  }

  void do_strips(std::uint32_t lo, std::uint32_t hi, bool backward) {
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
    BodyVelocity* vel = ctx_.velocity.data();
    const BodyMass* mass = ctx_.mass.data();
    const double omega = ctx_.settings.relaxation;
    const double eps = negligible_;
    if (sums_) {
      s_.partial[b] = block.write_i
                          ? sweep_block<true, true>(s_, block, backward, vel, mass, eps, omega)
                          : sweep_block<false, true>(s_, block, backward, vel, mass, eps, omega);
    } else if (block.write_i) {
      sweep_block<true, false>(s_, block, backward, vel, mass, eps, omega);
    } else {
      sweep_block<false, false>(s_, block, backward, vel, mass, eps, omega);
    }
  }

  // The stopping rule (M11) on the sums added in block order, as solver_nlgs.cpp.
  void end_sweep() {
    const SolverSettings& st = ctx_.settings;
    ++stats_.sweeps;
    if (!sums_) {
      if (stats_.sweeps >= st.max_sweeps) done_ = true;
      return;
    }
    SweepSums sums;
    for (const SweepSums& p : s_.partial) {
      sums.change += p.change;
      sums.total += p.total;
      sums.cohesion += p.cohesion;
      sums.state_changed |= p.state_changed;
    }
    const double scale = std::max(sums.total, sums.cohesion);
    stats_.residual = scale > 0.0 ? sums.change / scale : 0.0;
    negligible_ = st.tolerance * scale / static_cast<double>(s_.packed.size());
    const bool testable = stats_.sweeps >= st.min_sweeps && !sums.state_changed;
    bool small = sums.change <= st.tolerance * scale;
    if (testable && !small) {
      // Only now can the round-off floor decide; it costs a pass over the rows.
      const double floor = 64.0 * std::numeric_limits<double>::epsilon() *
                           roundoff_sum(s_, ctx_.velocity.data(), ctx_.mass.data());
      small = sums.change <= st.tolerance * scale + floor;
    }
    if (testable && small) {
      stats_.converged = true;
      done_ = true;
    } else if (stats_.sweeps >= st.max_sweeps) {
      done_ = true;
    }
  }

  SolverContext& ctx_;
  Scratch& s_;
  SolveStats stats_{.sweeps = 0, .residual = 0.0, .converged = false};
  double negligible_ = 0.0;  // every state change counts in the first sweep
  bool sums_ = true;         // this sweep adds the sums of the stopping rule
  bool done_ = false;
};

}  // namespace

SolveStats solve_colored(SolverContext& ctx) {
  if (ctx.rows.empty()) return {};
  thread_local Scratch scratch;
  if (!same_graph(ctx, scratch)) build_strips(ctx, scratch);
  gather(ctx, scratch);
  const SolveStats stats = Sweeper(ctx, scratch).run();
  scatter(ctx, scratch);
  return stats;
}

}  // namespace compacta
