// The hot row of the 2D solver (disks) and its local solution: the dimension-specific half of the
// solver core (solver_kernel.hpp holds the half both dimensions share). docs/physics.md M9–M10.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bodies.hpp"
#include "contact_law.hpp"
#include "contact_set.hpp"
#include "solver_bounds.hpp"

namespace compacta {

// Hot row of the sweep, packed from ContactRow once per step with the divisions done (128 bytes,
// two cache lines). The radii are read from BodyMass (0 for walls, as in ContactRow).
struct SolverRow {
  std::uint32_t i = 0, j = 0;
  Vec2 n{};
  double inv_wnn = 0.0;                       // 1/W_nn
  double w_tt = 0.0, w_tr = 0.0, w_rr = 0.0;  // Delassus block of the tangential rows
  double inv_wtt = 0.0, inv_wrr = 0.0;        // 1/W_tt, 1/W_rr: the uncoupled case W_tr = 0
  double target = 0.0;                        // (−h/Δt)/W_nn: the impulse that closes the gap
  double cohesion_impulse = 0.0, mu = 0.0, roll_arm = 0.0;
  double pn = 0.0, pt = 0.0, pr = 0.0;
};
static_assert(sizeof(SolverRow) == 128);

inline SolverRow pack_row(const ContactRow& r) {
  SolverRow q;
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
  return q;
}

inline void unpack_row(const SolverRow& q, ContactRow& r) {
  r.pn = q.pn;
  r.pt = q.pt;
  r.pr = q.pr;
}

// The bound on |P_r| of row c at P̂_n = phat (solver_bounds.hpp): the sweep, the Anderson
// projection and the frozen Tresca bounds all call it.
[[gnu::always_inline]] inline double rolling_bound(const SolverRow& c, double phat) {
  return moment_bound(c.roll_arm, phat, c.cohesion_impulse);
}

// The local tangential problem (M10). For equal disks W_tr = 0: the rows decouple and each is a
// clamp of its unconstrained solution; otherwise the exact box solver of contact_law.hpp.
[[gnu::always_inline]] inline TangentialSolution tangential(const SolverRow& c, double free_t,
                                                            double free_r, double bt, double br) {
  if (c.w_tr != 0.0) return solve_tangential(c.w_tt, c.w_tr, c.w_rr, free_t, free_r, bt, br);
  TangentialSolution s{std::clamp(-free_t * c.inv_wtt, -bt, bt),
                       std::clamp(-free_r * c.inv_wrr, -br, br), 0};
  s.state = static_cast<std::uint8_t>((bt > 0.0 && std::abs(s.t) >= bt ? kSliding : 0) |
                                      (br > 0.0 && std::abs(s.r) >= br ? kRolling : 0));
  return s;
}

// The impulses of a row (P_n, P_t, P_r), or their change in one update, with the state that the
// local solution gives them (contact_law.hpp).
struct LocalSolution {
  double pn = 0.0, pt = 0.0, pr = 0.0;
  std::uint8_t state = kOpen;
};

// The exact local solution of row c at the current velocities (contact_law.hpp): the impulses
// the row must carry when all others are held. Its distance from the row's impulses is the
// row's residual (natural map of the contact law, M11b).
[[gnu::always_inline]] inline LocalSolution local_solution(const SolverRow& c,
                                                           const BodyVelocity& bi,
                                                           const BodyVelocity& bj, double ri,
                                                           double rj,
                                                           const FrozenBounds* frozen = nullptr) {
  const Vec2 n = c.n;
  const Vec2 t = perp(n);
  const Vec2 dv = bj.v - bi.v;
  const double un = dot(dv, n);
  // Shifted Signorini (M9): P_n = max((−h/Δt − u_free,n)/W_nn, −F_c Δt).
  const double pn_closed = c.pn + c.target - un * c.inv_wnn;
  const double open_bound = -c.cohesion_impulse;
  LocalSolution s;
  s.pn = std::max(pn_closed, open_bound);
  s.state = pn_closed > open_bound ? kClosed : kOpen;
  const double phat = s.pn + c.cohesion_impulse;
  if (phat > 0.0) {
    const double ut = dot(dv, t) - rj * bj.w - ri * bi.w;
    const double ur = bj.w - bi.w;
    const double free_t = ut - (c.w_tt * c.pt + c.w_tr * c.pr);
    const double free_r = ur - (c.w_tr * c.pt + c.w_rr * c.pr);
    const double bt = frozen ? frozen->t : c.mu * phat;
    const double br = frozen ? frozen->r : rolling_bound(c, phat);
    const TangentialSolution tr = tangential(c, free_t, free_r, bt, br);
    s.pt = tr.t;
    s.pr = tr.r;
    if (s.state & kClosed) s.state = static_cast<std::uint8_t>(s.state | tr.state);
  }
  return s;
}

// Applies the impulse change (dn, dt, dr) of row c to its bodies.
template <bool WriteI>
[[gnu::always_inline]] inline void apply_impulse(const SolverRow& c, BodyVelocity& bi,
                                                 BodyVelocity& bj, const BodyMass& mi,
                                                 const BodyMass& mj, double dn, double dt,
                                                 double dr) {
  const Vec2 dp = dn * c.n + dt * perp(c.n);
  bj.v += hadamard(mj.inv_mass, dp);
  bj.w += mj.inv_inertia * (dr - mj.radius * dt);
  if constexpr (WriteI) {
    bi.v -= hadamard(mi.inv_mass, dp);
    bi.w -= mi.inv_inertia * (dr + mi.radius * dt);
  }
}

// The hooks of the shared core (solver_kernel.hpp, update_row and the residuals).
template <bool WriteI>
[[gnu::always_inline]] inline void apply_impulse(const SolverRow& c, BodyVelocity& bi,
                                                 BodyVelocity& bj, const BodyMass& mi,
                                                 const BodyMass& mj, const LocalSolution& d) {
  apply_impulse<WriteI>(c, bi, bj, mi, mj, d.pn, d.pt, d.pr);
}
// The impulses of the row now.
[[gnu::always_inline]] inline LocalSolution impulses(const SolverRow& c) {
  return {c.pn, c.pt, c.pr, kOpen};
}
[[gnu::always_inline]] inline LocalSolution difference(const LocalSolution& a,
                                                       const LocalSolution& b) {
  return {a.pn - b.pn, a.pt - b.pt, a.pr - b.pr, kOpen};
}
// |P_n| + |P_t| + |P_r|/r_j: the sums of the stopping rule (M11), torques over r_j.
[[gnu::always_inline]] inline double magnitude(const LocalSolution& p, double torque_scale) {
  return std::abs(p.pn) + std::abs(p.pt) + std::abs(p.pr) * torque_scale;
}
[[gnu::always_inline]] inline void store(SolverRow& c, const LocalSolution& s) {
  c.pn = s.pn;
  c.pt = s.pt;
  c.pr = s.pr;
}
// No tangential impulse: with P_n at its open bound the row carries nothing.
[[gnu::always_inline]] inline bool tangential_zero(const SolverRow& c) {
  return c.pt == 0.0 && c.pr == 0.0;
}
// The velocities of the row's bodies, |v_i|₁ + |v_j|₁ + r_i|ω_i| + r_j|ω_j| (the round-off
// floor of the stopping rule, solver_kernel.hpp).
[[gnu::always_inline]] inline double velocity_l1(const BodyVelocity& bi, const BodyVelocity& bj,
                                                 double ri, double rj) {
  return std::abs(bi.v.x) + std::abs(bi.v.y) + std::abs(bj.v.x) + std::abs(bj.v.y) +
         ri * std::abs(bi.w) + rj * std::abs(bj.w);
}

}  // namespace compacta
