// The Newton correction of the normal impulses (SolverAcceleration::newton, docs/physics.md
// M11d). Between Gauss–Seidel sweeps, the rows that are closed and compressive (R̂_n > 0) are
// taken as the active set and their normal impulses are moved by one Newton step of the normal
// problem with everything else held:
//
//     (W_AA + δ diag W_AA) ΔP_n = −(u_n − u_target)_A                                  (M11d)
//
// W_AA = Σ_b n_aᵀ M_b⁻¹ n_c over the bodies b that rows a and c share (normal impulses act through
// the centres of disks: no spin), factored once per solve by a sparse LDLᵀ (Eigen, AMD order)
// and reused by every later correction of the solve; δ (`newton_regularisation`) keeps it
// definite where the packing is hyperstatic. The step is projected on each row's bounds
// (P_n ≥ −F_c Δt; a sliding or rolling row stays at its bound, which follows P̂_n) and applied to
// the bodies, and it is kept only if it lowers the energy ½PᵀWP + qᵀP of the normal problem:
// otherwise it is undone, and the same step is tried with a damped factorization, δ_d
// (`newton_damped_regularisation`, 10⁻²: in a jammed packing the near self-stress states of
// W_AA take most of the small-δ step and the projection spoils it), factored at the first such
// need in the solve and kept if it lowers the whole energy (all three impulses); once one is
// kept the solve goes on with damped steps alone, and after three corrections undone in a row
// it takes no more. Velocities and impulses stay consistent, so the
// fixed points of the sweep are unchanged; the stopping rule (M11) is tested on the plain sweeps
// only.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "bodies.hpp"
#include "solver_row_2d.hpp"

namespace compacta {

struct NewtonStats {
  int factorizations = 0;
  int corrections = 0;  // steps kept (the others were undone: they raised the energy)
};

class NormalNewton {
 public:
  NormalNewton();
  ~NormalNewton();
  NormalNewton(const NormalNewton&) = delete;
  NormalNewton& operator=(const NormalNewton&) = delete;

  // A new contact problem (a new step): the next correction factors afresh.
  void begin();
  // One correction of the rows' normal impulses (rows and states in the sweep's order).
  void correct(std::span<SolverRow> rows, std::span<const std::uint8_t> states,
               std::span<BodyVelocity> velocity, std::span<const BodyMass> mass,
               double regularisation, double damped_regularisation, NewtonStats& stats);

 private:
  struct Factor;  // a sparse LDLᵀ (Eigen), kept out of this header
  // The lower triangle of W_AA of the active rows (without the regularisation).
  void assemble(std::span<const SolverRow> rows, std::span<const BodyMass> mass);
  bool factor(Factor& f, std::span<const SolverRow> rows, double regularisation);
  // One projected step with factor f from the gradient in gradient_; kept if it lowers the
  // energy (true), else undone (false).
  bool try_step(Factor& f, std::span<SolverRow> rows, std::span<const std::uint8_t> states,
                std::span<BodyVelocity> velocity, std::span<const BodyMass> mass,
                bool whole_energy);

  std::unique_ptr<Factor> factor_, damped_;
  bool factored_ = false;
  bool prefer_damped_ = false;  // a damped step was kept in this solve: no more small-δ steps
  int failures_ = 0;            // corrections undone in a row in this solve
  static constexpr int kMaxFailedCorrections = 3;  // then no more corrections in this solve
  std::vector<std::uint32_t> active_;              // the rows of the factored system
  struct Entry {
    std::uint32_t row, column;
    double value;
  };
  std::vector<Entry> triplets_;
  std::vector<double> gradient_, saved_;
  struct BodyRow {
    std::uint32_t body, unknown;
    double sign;  // +1: the row's impulse acts along n on the body (body j), −1: body i
  };
  std::vector<BodyRow> body_rows_;
};

}  // namespace compacta
