// The local problem of one sphere contact in 3D (PHYSICS.md §3–4; docs/physics.md, "3D"):
// the 3D counterpart of contact_law.hpp, solved exactly for given velocities of all other
// contacts (one Gauss–Seidel update). The 3D engine (issue 14) is not built yet; this is its
// contact law, specified by tests/test_contact_law_3d.cpp.
//
// Unknowns: the impulses on body j (their opposite on body i), in the frame of the unit normal
// n from i to j: the normal impulse P_n, the tangential impulse P_t (a vector in the tangent
// plane, acting at the contact point), the rolling torque impulse P_r (tangent plane) and the
// torsion torque impulse P_o (about n). The contact point sits at r_i n from centre i and −r_j n
// from centre j, so that the velocities of the contact are
//     u_n = (v_j − v_i)·n,
//     u_t = P_T (v_j − v_i) − (r_j ω_j + r_i ω_i) × n,    (P_T = 1 − n nᵀ)
//     ω_r = P_T (ω_j − ω_i),    ω_o = (ω_j − ω_i)·n,
// and the impulses change them by the Delassus block (isotropic spheres, I = 2/5 m r²)
//     Δu_n = w_nn P_n,
//     Δu_t = w_tt P_t + c n × P_r,
//     Δω_r = w_rr P_r − c n × P_t,
//     Δω_o = w_rr P_o,
// with w_nn = 1/m_i + 1/m_j, w_tt = w_nn + r_i²/I_i + r_j²/I_j, w_rr = 1/I_i + 1/I_j and
// c = r_j/I_j − r_i/I_i (0 for equal spheres; walls have 1/m = 1/I = 0). As in 2D the normal
// row decouples (shifted Signorini, closed form) and so does torsion (a clamp); the tangential
// and rolling impulses solve
//     min ½ xᵀ W x + bᵀ x   over |P_t| ≤ B_t = μ P̂_n, |P_r| ≤ B_r (disks in the tangent plane,
//                          the Coulomb and rolling cones — not boxes),
// whose optimality conditions are stick/lock inside and sliding/rolling against the velocity
// on the bound. With c = 0 both are radial clamps of the free solution; otherwise the exact
// minimiser is found by block coordinate descent (each block a radial clamp, W being isotropic
// in each block), which converges linearly at the rate c²/(w_tt w_rr) < 1 to the unique
// minimiser of this strictly convex problem: for a sphere on a wall the rate is 5/7.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact_law.hpp"
#include "vec3.hpp"

namespace compacta {

// The 3D state bit added to ContactState (open, closed, sliding, rolling).
inline constexpr std::uint8_t kTwisting = 8;  // |T_o| = μ_o r̄ R̂_n

struct Delassus3 {
  double w_nn = 0.0, w_tt = 0.0, w_rr = 0.0;  // the torsion row's is w_rr too
  double c = 0.0;                             // coupling of the tangential and rolling rows
};

// The Delassus block of a contact between bodies i and j with inverse masses, inverse
// inertias (spheres: isotropic) and radii (0 for walls), PHYSICS.md §3.
constexpr Delassus3 delassus_3d(double inv_mi, double inv_ii, double ri, double inv_mj,
                                double inv_ij, double rj) {
  return {inv_mi + inv_mj, inv_mi + inv_mj + ri * ri * inv_ii + rj * rj * inv_ij, inv_ii + inv_ij,
          rj * inv_ij - ri * inv_ii};
}

struct Tangential3 {
  Vec3 t{};                // P_t
  Vec3 r{};                // P_r
  int iterations = 0;      // block coordinate sweeps (0: closed form)
  std::uint8_t state = 0;  // kSliding | kRolling as the cones are reached
};

// x clamped radially onto the disk |x| ≤ bound.
inline Vec3 clamp_to_disk(Vec3 x, double bound) {
  const double len = norm(x);
  return len > bound ? (len > 0.0 ? (bound / len) * x : Vec3{}) : x;
}

// Exact minimiser of ½ xᵀ W x + bᵀ x over |x_t| ≤ bt, |x_r| ≤ br, x = (x_t, x_r) and
// b = (b_t, b_r) in the tangent plane of n (b the free velocities u_t, ω_r without this
// contact's impulse). Karush–Kuhn–Tucker, with g = W x + b the velocities after the update:
// |x_k| < B_k ⇒ g_k = 0; |x_k| = B_k ⇒ g_k = −λ x_k for some λ ≥ 0 (against the impulse).
inline Tangential3 solve_tangential_3d(const Delassus3& w, Vec3 n, Vec3 b_t, Vec3 b_r, double bt,
                                       double br) {
  Tangential3 s;
  if (w.c == 0.0) {
    s.t = clamp_to_disk((-1.0 / w.w_tt) * b_t, bt);
    s.r = w.w_rr > 0.0 ? clamp_to_disk((-1.0 / w.w_rr) * b_r, br) : Vec3{};
  } else {
    // Free minimiser: eliminating x_r = (−b_r + c n × x_t)/w_rr, with n × (n × x) = −x.
    const double schur = w.w_tt - w.c * w.c / w.w_rr;
    const Vec3 xt = (1.0 / schur) * (-1.0 * b_t + (w.c / w.w_rr) * cross(n, b_r));
    const Vec3 xr = (1.0 / w.w_rr) * (-1.0 * b_r + w.c * cross(n, xt));
    if (norm(xt) <= bt && norm(xr) <= br) {
      s.t = xt;
      s.r = xr;
    } else {
      s.t = clamp_to_disk(xt, bt);
      s.r = clamp_to_disk(xr, br);
      const double scale = bt + br * std::sqrt(w.w_rr / w.w_tt) + 1e-300;
      for (s.iterations = 1; s.iterations <= 2000; ++s.iterations) {
        const Vec3 t_new = clamp_to_disk((-1.0 / w.w_tt) * (b_t + w.c * cross(n, s.r)), bt);
        const Vec3 r_new = clamp_to_disk((-1.0 / w.w_rr) * (b_r - w.c * cross(n, t_new)), br);
        const double change = norm(t_new - s.t) + std::sqrt(w.w_rr / w.w_tt) * norm(r_new - s.r);
        s.t = t_new;
        s.r = r_new;
        if (change <= 1e-15 * scale) break;
      }
    }
  }
  // As in 2D the state follows from the values; a zero bound is never reported as active.
  s.state = static_cast<std::uint8_t>((bt > 0.0 && norm(s.t) >= bt * (1.0 - 1e-12) ? kSliding : 0) |
                                      (br > 0.0 && norm(s.r) >= br * (1.0 - 1e-12) ? kRolling : 0));
  return s;
}

struct LocalSolution3 {
  double pn = 0.0;
  Vec3 t{}, r{};
  double o = 0.0;
  std::uint8_t state = kOpen;
};

// The free velocities of a contact (its own impulse removed) and the data of its law.
struct ContactFree3 {
  Vec3 n{};                       // unit normal from i to j
  double un = 0.0;                // u_free,n
  Vec3 ut{}, wr{};                // u_free,t and ω_free,r (tangent plane)
  double wo = 0.0;                // ω_free,o
  double un_target = 0.0;         // −h/Δt
  double cohesion_impulse = 0.0;  // F_c Δt with a neck, else 0
  double mu = 0.0;                // μ
  double roll_arm = 0.0;          // μ_r r̄ [length]
  double torsion_arm = 0.0;       // μ_o r̄ [length]
};

// The exact local solution (M9 and its 3D friction cones): shifted Signorini for P_n, then
// the tangential/rolling cones and the torsion clamp at P̂_n = P_n + F_c Δt.
inline LocalSolution3 local_solution_3d(const Delassus3& w, const ContactFree3& f) {
  LocalSolution3 s;
  const double pn_closed = (f.un_target - f.un) / w.w_nn;
  s.pn = std::max(pn_closed, -f.cohesion_impulse);
  s.state = pn_closed > -f.cohesion_impulse ? kClosed : kOpen;
  const double phat = s.pn + f.cohesion_impulse;
  if (phat > 0.0) {
    const Tangential3 tr = solve_tangential_3d(w, f.n, f.ut, f.wr, f.mu * phat, f.roll_arm * phat);
    s.t = tr.t;
    s.r = tr.r;
    const double bo = f.torsion_arm * phat;
    s.o = w.w_rr > 0.0 ? std::clamp(-f.wo / w.w_rr, -bo, bo) : 0.0;
    if (s.state & kClosed) {
      s.state = static_cast<std::uint8_t>(s.state | tr.state |
                                          (bo > 0.0 && std::abs(s.o) >= bo ? kTwisting : 0));
    }
  }
  return s;
}

}  // namespace compacta
