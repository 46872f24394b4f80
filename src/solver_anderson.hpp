// Anderson acceleration of the Gauss–Seidel sweep (SolverAcceleration::anderson).
//
// The sweep is a fixed-point map x ↦ G(x) on the impulses of all rows, x = (P_n, P_t, P_r/r_j)
// per row, whose fixed points are the solutions of the contact problem. After sweep k, with
// g_k = G(x_k) and f_k = g_k − x_k, Anderson mixing (type II, Walker & Ni 2011, SIAM J. Numer.
// Anal. 49:1715) takes the last `depth` differences ΔF, ΔG and
//     γ = argmin ‖f_k − ΔF γ‖₂,      x_{k+1} = g_k − ΔG γ,
// then projects every row of x_{k+1} on its own contact law's bounds (P_n ≥ −F_c Δt,
// |P_t| ≤ μ P̂_n, |P_r| ≤ μ_r r̄ P̂_n) and moves the velocities to match (u = u_free + W P holds
// at every iterate). For a linear sweep this is GMRES on the fixed-point equation; here the map
// is piecewise linear, so a safeguard keeps it from doing harm:
//   - a mixed point whose next sweep changed the impulses more than the sweep before it did is
//     rejected: the plain sweep's result g_k is restored and the history cleared.
// Every accepted iterate is followed by a plain sweep, the sweep whose sums the stopping rule
// tests: the impulses a step ends with are always the output of a Gauss–Seidel sweep, and a
// converged step satisfies the same rule (M11) as without acceleration.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "solver_kernel.hpp"

namespace compacta {

class Anderson {
 public:
  // Before the first sweep of a solve.
  void begin(std::size_t rows, std::size_t bodies, int depth);
  // After a sweep that mapped x (the impulses before it, as last given to remember_input or
  // produced by mix) to the impulses now in `rows`. `change` is that sweep's Σ|ΔP|. (A change
  // of contact state does not restart the history: in a jammed packing some contact flips in
  // almost every sweep, and restarting then disables the acceleration, docs/performance.md.)
  // Returns false if the sweep's input was a mixed point
  // that did worse than the plain sweep before it: the plain result has been restored into
  // `rows` and `vel` and the sweep is to be counted as wasted.
  bool accept(std::span<SolverRow> rows, std::span<BodyVelocity> vel, double change);
  // Mixes: replaces the impulses in `rows` (a sweep's output) by the extrapolation and moves
  // `vel` accordingly. Returns whether it extrapolated (it needs two sweeps of history).
  bool mix(std::span<SolverRow> rows, std::span<BodyVelocity> vel, std::span<const BodyMass> mass);
  int restarts() const { return restarts_; }

 private:
  void restart();

  int depth_ = 0;
  std::size_t n_ = 0;      // 3 × rows
  std::vector<double> x_;  // input of the last sweep
  std::vector<double> g_prev_, f_prev_;
  std::vector<double> dg_, df_;  // depth columns of n_, circular
  std::vector<double> gram_;     // depth × depth: ΔFᵀΔF
  int columns_ = 0, next_ = 0;
  bool have_prev_ = false;
  bool mixed_input_ = false;     // the last sweep started from a mixed point
  double last_change_ = 0.0;     // Σ|ΔP| of the last plain-started sweep
  std::vector<double> saved_p_;  // the plain sweep's output before mixing
  std::vector<BodyVelocity> saved_vel_;
  int restarts_ = 0;
  std::vector<double> scratch_g_, scratch_f_;
  std::vector<double> scratch_gm_, scratch_b_;  // the small least-squares system of a mix
};

}  // namespace compacta
