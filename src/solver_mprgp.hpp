// The frozen-threshold (Tresca) problem of one solve, by MPRGP (SolverAcceleration::mprgp).
//
// With the friction bounds held fixed, b_t = μ P̂_n and b_r = μ_r r̄ P̂_n (or the neck law's,
// M8b) taken from the normal impulses when they were frozen, the contact problem of a step is
// the convex quadratic program with box constraints (docs/physics.md, M11c)
//     min ½ Pᵀ W P + Pᵀ q,   P_n ≥ −F_c Δt,  |P_t| ≤ b_t,  |P_r| ≤ b_r,
// where W = J M⁻¹ Jᵀ is the Delassus matrix of all rows and the gradient W P + q = J u − u*
// is the relative velocity of each row minus its target (u* = −h/Δt for the normal rows, 0 for
// the tangential and rolling rows): its KKT conditions are the shifted Signorini condition (M9)
// and the sticking/sliding conditions under the frozen bounds (M10). It is solved by MPRGP,
// modified proportioning with reduced gradient projections (Dostál & Schöberl 2005, Comput.
// Optim. Appl. 30:23; Dostál, Optimal Quadratic Programming Algorithms, Springer 2009, ch. 5):
// conjugate gradients on the free rows while the chopped gradient of the rows at a bound is
// small against the free gradient (proportional iterates), an expansion step when CG would
// leave the box (the projected CG step P(x − α_cg p) where it lowers the objective, else the
// feasible CG step to the first bound and a projected gradient step of length ᾱ), and a
// proportioning step along the chopped gradient when it is not proportional. Every row is
// scaled by its diagonal W_kk (Jacobi preconditioning), ᾱ = 1.9/λ̄ with λ̄ a Gershgorin bound of
// the scaled W computed per solve. W is applied matrix-free: the impulses to the bodies, M⁻¹Jᵀ,
// then the relative velocities, J: one product costs about one Gauss–Seidel sweep.
//
// The iterate stays feasible and the velocities stay u = u_free + M⁻¹Jᵀ P at every iterate, as
// in the sweeps. Conjugate gradients need ~√κ products where Gauss–Seidel needs ~κ sweeps (κ the
// condition number of W on the free rows, which grows with the square of the height of a dense
// block): the slow mode of docs/performance.md. Measured there, it loses all the same: finding
// which rows are open or sliding costs one product per expansion step, where a sweep settles
// every row's own state at once, and the thresholds frozen from unconverged normal impulses
// pose the wrong problem (docs/performance.md, "Projected conjugate gradients (MPRGP)").
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "solver_kernel.hpp"

namespace compacta {

struct MprgpStats {
  int products = 0;        // products with W (each about one sweep of work)
  bool converged = false;  // the projected-gradient test held
  double residual = 0.0;   // Σ_k |g^P_k| / W_kk at the end (torques over r_j) [impulse]
};

class Mprgp {
 public:
  // Solves the frozen problem from the impulses in `rows` (moved into the box first) and the
  // velocities `vel` (which must satisfy u = u_free + M⁻¹Jᵀ P); leaves the solution in both.
  // Stops when Σ_k |g^P_k| / W_kk ≤ `tolerance` (the size of the Jacobi step that the
  // projected gradient asks for, in impulse units) or after `max_products` products.
  MprgpStats solve(std::span<SolverRow> rows, std::span<const FrozenBounds> bounds,
                   std::span<BodyVelocity> vel, std::span<const BodyMass> mass, double tolerance,
                   int max_products);

 private:
  // q ← W d for the flat row vector d (3 per row); body ← M⁻¹Jᵀ d.
  void product(std::span<const SolverRow> rows, std::span<const BodyMass> mass,
               const std::vector<double>& d, std::vector<double>& q,
               std::vector<BodyVelocity>& body);
  // g ← J u − u* from the velocities.
  void gradient(std::span<const SolverRow> rows, std::span<const BodyVelocity> vel,
                std::span<const BodyMass> mass);
  // The free and chopped gradients of the current iterate; returns the stopping measure.
  double split_gradient();
  // Adds s · body to the velocities.
  void move_velocities(std::span<BodyVelocity> vel, double s,
                       const std::vector<BodyVelocity>& body) const;

  std::vector<double> x_, lo_, hi_, inv_d_, weight_;  // iterate, box, 1/W_kk, stopping weights
  std::vector<double> g_, phi_, beta_, p_, ap_, step_, as_;  // as_ = W step_
  std::vector<BodyVelocity> body_, body_step_;               // M⁻¹Jᵀ p_ and M⁻¹Jᵀ step_
  double phi_norm_ = 0.0, beta_norm_ = 0.0;  // ‖φ‖², ‖β‖² in the scaled variables
};

}  // namespace compacta
