// The local problem of one contact: the rigid-plastic contact law with cohesion (PHYSICS.md §4),
// solved exactly for given velocities of all other contacts (one Gauss–Seidel update, §5).
//
// Unknowns: the impulses P = (P_n, P_t, P_r) = Δt (R_n, R_t, T_r) on body j (−P on body i).
// Velocities at the end of the step, with u_free the contact velocity without this contact's
// own impulse and W the Delassus block of PHYSICS.md §3:
//     u' = u_free + W P,     u = (u_n, u_t, ω_rel).
// The normal row decouples from the other two (W_nt = W_nr = 0 for round bodies), so
//   1. shifted Signorini on the predicted gap h' = h + Δt u_n' (Moreau–Jean, §2):
//        R̂_n = R_n + F_c ≥ 0,  h' ≥ 0,  R̂_n h' = 0
//      has the closed form  P_n = max((−h/Δt − u_free,n)/W_nn, −F_c Δt);
//      (the cohesive bound −F_c is the clamp; F_c = 0 without a neck);
//   2. Coulomb and rolling friction with the shifted cones
//        |R_t| ≤ μ R̂_n,  |T_r| ≤ μ_r r̄ R̂_n,
//      stick/locked (zero velocity) inside, sliding/rolling against the velocity on the bound,
//      are exactly the optimality conditions of the box-constrained quadratic program
//        min ½ xᵀ W_2 x + u_freeᵀ x  over |x_t| ≤ μ P̂_n, |x_r| ≤ μ_r r̄ P̂_n,
//      with W_2 = [[W_tt, W_tr], [W_tr, W_rr]] symmetric positive definite. For equal disks
//      W_tr = 0 and both rows are plain clamps; for walls and polydisperse pairs they couple and
//      the program is solved exactly by testing its active sets.
#pragma once

#include <algorithm>
#include <cstdint>

namespace compacta {

// Bit set of a contact's state: open, or closed with a sliding and a rolling flag.
enum ContactState : std::uint8_t {
  kOpen = 0,
  kClosed = 1,   // held at h' = 0 (R̂_n > 0, or R̂_n = 0 exactly at the bound)
  kSliding = 2,  // |R_t| = μ R̂_n
  kRolling = 4,  // |T_r| = μ_r r̄ R̂_n
};

struct TangentialSolution {
  double t = 0.0;
  double r = 0.0;
  std::uint8_t state = 0;  // kSliding | kRolling as the bounds are active
};

// Exact minimiser of ½ xᵀ W x + bᵀ x on the box |x_t| ≤ bt, |x_r| ≤ br (W SPD, bt, br ≥ 0).
// The Karush–Kuhn–Tucker conditions read, with g = W x + b (the velocities u'):
//   |x_k| < B_k ⇒ g_k = 0,  x_k = +B_k ⇒ g_k ≤ 0,  x_k = −B_k ⇒ g_k ≥ 0.
inline TangentialSolution solve_tangential(double wtt, double wtr, double wrr, double bt_free,
                                           double br_free, double bt, double br) {
  TangentialSolution s;
  // Both free: x = −W⁻¹ b.
  const double det = wtt * wrr - wtr * wtr;
  const double xt = (-wrr * bt_free + wtr * br_free) / det;
  const double xr = (wtr * bt_free - wtt * br_free) / det;
  if (std::abs(xt) <= bt && std::abs(xr) <= br) {
    s = {xt, xr, 0};
  } else {
    // One coordinate on a bound, the other minimising along it (clamped): the minimiser is the
    // first such candidate whose bound coordinate satisfies its sign condition. (For SPD W one
    // always does; the projection of the free minimiser is only a guard.)
    s = {std::clamp(xt, -bt, bt), std::clamp(xr, -br, br), 0};
    bool found = false;
    for (int k = 0; k < 2 && !found; ++k) {
      for (const double side : {1.0, -1.0}) {
        TangentialSolution c;
        double g;
        if (k == 0) {
          c.t = side * bt;
          c.r = std::clamp(-(br_free + wtr * c.t) / wrr, -br, br);
          g = bt_free + wtt * c.t + wtr * c.r;
        } else {
          c.r = side * br;
          c.t = std::clamp(-(bt_free + wtr * c.r) / wtt, -bt, bt);
          g = br_free + wrr * c.r + wtr * c.t;
        }
        if (side * g <= 0.0) {
          s = c;
          found = true;
          break;
        }
      }
    }
  }
  // The state follows from the values alone, so that round-off in the free velocities cannot
  // flip it; a zero bound (no friction, no rolling friction) is never reported as active.
  s.state = static_cast<std::uint8_t>((bt > 0.0 && std::abs(s.t) >= bt ? kSliding : 0) |
                                      (br > 0.0 && std::abs(s.r) >= br ? kRolling : 0));
  return s;
}

}  // namespace compacta
