#include "solver_colored.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "contact_law.hpp"
#include "solver_team.hpp"

namespace compacta {

namespace {

// A body with more contacts than this gets its contacts done in one extra, sequential class.
constexpr std::uint32_t kHubDegree = 16;
// Colour classes are bits of a 64-bit mask; a contact that finds none free joins that class too.
constexpr std::uint32_t kMaxColours = 64;
// Rows per block: the unit of work of a thread and of the fixed-order sums.
constexpr std::uint32_t kBlockRows = 256;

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

// Scratch kept from step to step by the thread that steps the World (no allocation in steady
// state). It is rebuilt from the rows on every call: no result depends on what it held before.
struct Scratch {
  std::vector<PackedRow> packed;
  std::vector<std::uint8_t> state;
  std::vector<std::uint32_t> source;  // index in ctx.rows of each packed row
  std::vector<std::uint32_t> degree;  // per body
  std::vector<std::uint64_t> used;    // per body: colours taken by its contacts
  std::vector<std::uint8_t> key;      // per row: 2 colour + (body i fixed), or the hub class
  std::vector<std::uint32_t> key_start;
  std::vector<Block> blocks;
  std::vector<std::uint32_t> group_first_block;  // per class, plus one past the end
  std::vector<std::uint32_t> group_order;
  std::vector<SweepSums> partial;    // per block
  std::vector<std::uint64_t> pairs;  // (i, j) of each row, to reuse the classes
  std::vector<std::uint8_t> fixed;   // per body: infinite mass (never moved by a contact)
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
SweepSums sweep_block(Scratch& s, const Block& b, BodyVelocity* vel, const BodyMass* mass,
                      double negligible, double omega) {
  SweepSums sums;
  for (std::uint32_t p = b.begin; p < b.end; ++p) {
    update_row<WriteI, Sums>(s.packed[p], s.state[p], vel, mass, negligible, omega, sums);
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

// Whether the classes of the last call still hold: the same pairs, in the same order, on
// bodies of unchanged mobility. The colouring is a function of these alone.
bool same_graph(const SolverContext& ctx, Scratch& s) {
  const auto nb = ctx.velocity.size();
  bool same = s.pairs.size() == ctx.rows.size() && s.fixed.size() == nb;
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

// Colour classes, layout and blocks of this step's rows: greedy colouring in list order, the
// smallest colour that neither movable body of the row has taken yet.
void build_classes(const SolverContext& ctx, Scratch& s) {
  const auto m = static_cast<std::uint32_t>(ctx.rows.size());
  const auto nb = static_cast<std::uint32_t>(ctx.velocity.size());
  s.degree.assign(nb, 0);
  for (const ContactRow& r : ctx.rows) {
    ++s.degree[r.i];
    ++s.degree[r.j];
  }
  s.used.assign(nb, 0);
  s.key.resize(m);
  constexpr std::uint8_t kHubKey = 2 * kMaxColours;
  for (std::uint32_t k = 0; k < m; ++k) {
    const ContactRow& r = ctx.rows[k];
    const bool fixed_i = s.fixed[r.i] != 0;
    const bool hub =
        s.degree[r.j] > kHubDegree || s.fixed[r.j] != 0 || (!fixed_i && s.degree[r.i] > kHubDegree);
    const std::uint64_t taken = (fixed_i ? 0 : s.used[r.i]) | s.used[r.j];
    const auto colour = static_cast<std::uint32_t>(std::countr_zero(~taken));
    if (hub || colour >= kMaxColours) {
      s.key[k] = kHubKey;
      continue;
    }
    const std::uint64_t bit = std::uint64_t{1} << colour;
    if (!fixed_i) s.used[r.i] |= bit;
    s.used[r.j] |= bit;
    s.key[k] = static_cast<std::uint8_t>(2 * colour + (fixed_i ? 1 : 0));
  }
  // Counting sort by key, stable in list order: within a class the rows stay sorted by body,
  // which keeps the body reads close in memory; rows on a fixed body i come last in their class.
  s.key_start.assign(kHubKey + 2, 0);
  for (std::uint32_t k = 0; k < m; ++k) ++s.key_start[s.key[k] + 1u];
  for (std::uint32_t k = 0; k + 1 < s.key_start.size(); ++k) s.key_start[k + 1] += s.key_start[k];
  s.source.resize(m);
  {
    std::vector<std::uint32_t>& fill = s.degree;  // reused: degrees are no longer needed
    fill.assign(s.key_start.begin(), s.key_start.end() - 1);
    for (std::uint32_t k = 0; k < m; ++k) s.source[fill[s.key[k]]++] = k;
  }
  // Blocks per class; the hub class is one block, done by one thread in list order.
  s.blocks.clear();
  s.group_first_block.clear();
  for (std::uint32_t colour = 0; colour < kMaxColours; ++colour) {
    const std::uint32_t lo = s.key_start[2 * colour], mid = s.key_start[2 * colour + 1];
    const std::uint32_t hi = s.key_start[2 * colour + 2];
    if (lo == hi) continue;
    s.group_first_block.push_back(static_cast<std::uint32_t>(s.blocks.size()));
    for (std::uint32_t b = lo; b < mid; b += kBlockRows) {
      s.blocks.push_back({b, std::min(mid, b + kBlockRows), true});
    }
    for (std::uint32_t b = mid; b < hi; b += kBlockRows) {
      s.blocks.push_back({b, std::min(hi, b + kBlockRows), false});
    }
  }
  if (s.key_start[kHubKey] < m) {
    s.group_first_block.push_back(static_cast<std::uint32_t>(s.blocks.size()));
    s.blocks.push_back({s.key_start[kHubKey], m, true});
  }
  s.group_first_block.push_back(static_cast<std::uint32_t>(s.blocks.size()));
  s.partial.resize(s.blocks.size());
}

// The order of the classes for this step: colour order (fixed) or a seeded permutation.
void order_classes(SolverContext& ctx, Scratch& s) {
  const auto groups = static_cast<std::uint32_t>(s.group_first_block.size() - 1);
  s.group_order.resize(groups);
  std::iota(s.group_order.begin(), s.group_order.end(), 0u);
  if (ctx.settings.order == SweepOrder::random_each_step) {
    ctx.rng.shuffle(std::span(s.group_order));
  }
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

// The sweeps: classes one after the other, the blocks of a class shared among the threads.
class Sweeper {
 public:
  Sweeper(SolverContext& ctx, Scratch& s) : ctx_(ctx), s_(s) {}

  SolveStats run() {
    const auto rows = static_cast<std::int64_t>(s_.packed.size());
    const std::int64_t per_thread = std::max(1, ctx_.settings.rows_per_thread);
    const int threads = static_cast<int>(
        std::clamp<std::int64_t>(rows / per_thread, 1, std::max(1, ctx_.settings.threads)));
    begin_sweep();
    if (threads == 1) {
      while (!done_) {
        for (const std::uint32_t g : s_.group_order) {
          for (std::uint32_t b = s_.group_first_block[g]; b < s_.group_first_block[g + 1]; ++b) {
            do_block(b);
          }
        }
        end_sweep();
        if (!done_) begin_sweep();
      }
    } else {
      s_.team.run(threads, [&](int t) {
        while (!done_) {
          for (const std::uint32_t g : s_.group_order) {
            // A static share of the class's blocks, as equal as the blocks allow.
            const std::uint32_t lo = s_.group_first_block[g], hi = s_.group_first_block[g + 1];
            const std::uint32_t n = hi - lo;
            const std::uint32_t first = lo + n * static_cast<std::uint32_t>(t) / threads;
            const std::uint32_t last = lo + n * static_cast<std::uint32_t>(t + 1) / threads;
            for (std::uint32_t b = first; b < last; ++b) do_block(b);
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
    if (ctx_.settings.order == SweepOrder::random_each_sweep) {
      ctx_.rng.shuffle(std::span(s_.group_order));
    }
  }

  void do_block(std::uint32_t b) {
    const Block& block = s_.blocks[b];
    BodyVelocity* vel = ctx_.velocity.data();
    const BodyMass* mass = ctx_.mass.data();
    const double omega = ctx_.settings.relaxation;
    if (sums_) {
      s_.partial[b] = block.write_i
                          ? sweep_block<true, true>(s_, block, vel, mass, negligible_, omega)
                          : sweep_block<false, true>(s_, block, vel, mass, negligible_, omega);
    } else if (block.write_i) {
      sweep_block<true, false>(s_, block, vel, mass, negligible_, omega);
    } else {
      sweep_block<false, false>(s_, block, vel, mass, negligible_, omega);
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
  if (!same_graph(ctx, scratch)) build_classes(ctx, scratch);
  order_classes(ctx, scratch);
  gather(ctx, scratch);
  const SolveStats stats = Sweeper(ctx, scratch).run();
  scatter(ctx, scratch);
  return stats;
}

}  // namespace compacta
