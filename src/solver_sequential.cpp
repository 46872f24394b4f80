#include "solver_sequential.hpp"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

#include "solver_sweep.hpp"

namespace compacta {

namespace {

// The height of a row for the load-following order: its bodies' mean y, or the disk's alone
// when the other body is a wall or the piston (radius 0 in BodyMass).
template <class Row, class Pose, class Mass>
double row_height(const Row& r, std::span<const Pose> pose, std::span<const Mass> mass) {
  const bool wi = mass[r.i].radius == 0.0, wj = mass[r.j].radius == 0.0;
  if (wi && !wj) return pose[r.j].x.y;
  if (wj && !wi) return pose[r.i].x.y;
  return 0.5 * (pose[r.i].x.y + pose[r.j].x.y);
}

// Kept from solve to solve by the thread that steps the World (no allocation in steady state);
// rebuilt from the rows on every call.
template <class Packed>
struct SequentialScratch {
  std::vector<std::uint32_t> source;  // index in ctx.rows of each packed row
  std::vector<double> key;
  std::vector<Packed> rows;
  std::vector<std::uint8_t> states;
  std::vector<std::uint32_t> order;  // visiting order of the packed rows (random_each_sweep)
};

template <class Context>
class SequentialSweep final : public BasicSweep<PackedRow<Context>> {
 public:
  using Packed = PackedRow<Context>;
  SequentialSweep(Context& ctx, SequentialScratch<Packed>& scratch)
      : ctx_(ctx),
        source_(scratch.source),
        key_(scratch.key),
        rows_(scratch.rows),
        states_(scratch.states),
        order_(scratch.order) {
    const auto m = static_cast<std::uint32_t>(ctx.rows.size());
    source_.resize(m);
    std::iota(source_.begin(), source_.end(), 0u);
    const SolverSettings& s = ctx.settings;
    // random_each_step: the step's permutation is drawn on the rows before they are packed, so
    // that every sweep streams through the packed rows in memory order (the same visits as
    // visiting the rows in a permuted order, without a cache miss per row on large packings).
    if (s.order == SweepOrder::random_each_step) ctx.rng.shuffle(std::span(source_));
    if (s.order == SweepOrder::symmetric_y) {
      // Sorted by jittered height, highest first: a forward sweep runs from the piston down.
      key_.resize(m);
      double mean_radius = 0.0, count = 0.0;
      for (const auto& r : ctx.rows) {
        for (const std::uint32_t b : {r.i, r.j}) {
          if (ctx.mass[b].radius > 0.0) {
            mean_radius += ctx.mass[b].radius;
            count += 1.0;
          }
        }
      }
      const double jitter = count > 0.0 ? mean_radius / count : 0.0;
      for (std::uint32_t k = 0; k < m; ++k) {
        key_[k] = row_height(ctx.rows[k], ctx.pose, ctx.mass) + jitter * (ctx.rng.uniform() - 0.5);
      }
      std::stable_sort(source_.begin(), source_.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return key_[a] > key_[b]; });
    }
    rows_.resize(m);
    states_.resize(m);
    for (std::uint32_t p = 0; p < m; ++p) {
      rows_[p] = pack_row(ctx.rows[source_[p]]);
      states_[p] = ctx.rows[source_[p]].state;
    }
    if (s.order == SweepOrder::random_each_sweep) {
      order_.resize(m);
      std::iota(order_.begin(), order_.end(), 0u);
    }
  }

  SweepSums sweep(bool sums, double negligible) override {
    const SolverSettings& s = ctx_.settings;
    auto* vel = ctx_.velocity.data();
    const auto* mass = ctx_.mass.data();
    SweepSums out;
    const auto m = static_cast<std::uint32_t>(rows_.size());
    const auto visit = [&](std::uint32_t p) {
      const FrozenBounds* f = this->frozen.empty() ? nullptr : &this->frozen[p];
      if (sums) {
        update_row<true, true>(rows_[p], states_[p], vel, mass, negligible, out, f);
      } else {
        update_row<true, false>(rows_[p], states_[p], vel, mass, negligible, out, f);
      }
    };
    switch (s.order) {
      case SweepOrder::symmetric_y:
        // Down on odd sweeps (the first), up on even ones; the sums in row order either way.
        if (forward_) {
          for (std::uint32_t p = 0; p < m; ++p) visit(p);
        } else {
          for (std::uint32_t p = m; p-- > 0;) visit(p);
        }
        forward_ = !forward_;
        break;
      case SweepOrder::random_each_sweep:
        ctx_.rng.shuffle(std::span(order_));
        for (const std::uint32_t p : order_) visit(p);
        break;
      case SweepOrder::random_each_step:  // packed in the step's order
      case SweepOrder::fixed:
        for (std::uint32_t p = 0; p < m; ++p) visit(p);
        break;
    }
    return out;
  }

  std::span<Packed> rows() override { return rows_; }
  std::span<std::uint8_t> states() override { return states_; }

  void scatter() {
    for (std::size_t p = 0; p < rows_.size(); ++p) {
      auto& r = ctx_.rows[source_[p]];
      unpack_row(rows_[p], r);
      r.state = states_[p];
    }
  }

 private:
  Context& ctx_;
  std::vector<std::uint32_t>& source_;
  std::vector<double>& key_;
  std::vector<Packed>& rows_;
  std::vector<std::uint8_t>& states_;
  std::vector<std::uint32_t>& order_;
  bool forward_ = true;
};

template <class Context>
SolveStats solve_sequential_any(Context& ctx) {
  if (ctx.rows.empty()) return {};
  thread_local SequentialScratch<PackedRow<Context>> scratch;
  SequentialSweep<Context> sweep(ctx, scratch);
  const SolveStats stats = iterate(sweep, ctx);
  sweep.scatter();
  return stats;
}

}  // namespace

SolveStats solve_sequential(SolverContext& ctx) {
  return solve_sequential_any(ctx);
}

SolveStats solve_sequential(SolverContext3& ctx) {
  return solve_sequential_any(ctx);
}

}  // namespace compacta
