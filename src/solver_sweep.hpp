// The iteration of stage 5 over any sweep: the one loop with the one stopping rule (M11) and
// the optional Anderson acceleration (solver_anderson.hpp). The orderings (the sequential sweep
// of solver_sequential.cpp, the parallel strips of solver_strips.cpp) only say how one sweep
// visits the packed rows.
#pragma once

#include <cstdint>
#include <span>
#include <utility>

#include "solver.hpp"
#include "solver_kernel.hpp"

namespace compacta {

template <class Row>
class BasicSweep {
 public:
  virtual ~BasicSweep() = default;
  // One Gauss–Seidel sweep over rows(): every row updated once by update_row. With `sums` the
  // returned sums are those of the stopping rule (added in an order fixed by the layout).
  virtual SweepSums sweep(bool sums, double negligible) = 0;
  // The packed rows and their states, in the sweep's layout.
  virtual std::span<Row> rows() = 0;
  virtual std::span<std::uint8_t> states() = 0;
  // Friction bounds per packed row held fixed in the sweeps that follow (the Tresca problem);
  // empty: the live bounds μ P̂_n, μ_r r̄ P̂_n.
  std::span<const FrozenBounds> frozen;
};

using Sweep = BasicSweep<SolverRow>;
// The packed row of a dimension's contact row (SolverRow, SolverRow3).
template <class Context>
using PackedRow = decltype(pack_row(std::declval<const typename Context::Row&>()));
using Sweep3 = BasicSweep<SolverRow3>;

// Sweeps until the stopping rule holds or the cap (and accelerates them as the settings say).
SolveStats iterate(Sweep& sweep, SolverContext& ctx);
// In 3D: plain sweeps (no acceleration) until the stopping rule holds or the cap.
SolveStats iterate(Sweep3& sweep, SolverContext3& ctx);

}  // namespace compacta
