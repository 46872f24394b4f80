// The hot row of the 3D solver (spheres) and its local solution: the dimension-specific half of
// the solver core for D = 3 (solver_kernel.hpp holds the half both dimensions share; the 2D half
// is solver_row_2d.hpp). The law is that of contact_law_3d.hpp (docs/physics.md M12–M13).
#pragma once

#include <cmath>
#include <cstdint>

#include "bodies_3d.hpp"
#include "contact_law_3d.hpp"
#include "contact_row_3d.hpp"
#include "solver_bounds.hpp"

namespace compacta {

// Hot row of the 3D sweep, packed from ContactRow3 once per step.
struct SolverRow3 {
  std::uint32_t i = 0, j = 0;
  Vec3 n{};
  Delassus3 w{};
  double inv_wnn = 0.0;
  double target = 0.0;  // (−h/Δt)/W_nn: the impulse that closes the gap
  double cohesion_impulse = 0.0, mu = 0.0;
  double roll_arm = 0.0, torsion_arm = 0.0;  // signed as in solver_bounds.hpp
  double pn = 0.0;
  Vec3 pt{}, pr{};
  double po = 0.0;
};

inline SolverRow3 pack_row(const ContactRow3& r) {
  SolverRow3 q;
  q.i = r.i;
  q.j = r.j;
  q.n = r.n;
  q.w = r.w;
  q.inv_wnn = 1.0 / r.w.w_nn;
  q.target = r.un_target * q.inv_wnn;
  q.cohesion_impulse = r.cohesion_impulse;
  q.mu = r.mu;
  q.roll_arm = r.roll_arm;
  q.torsion_arm = r.torsion_arm;
  q.pn = r.pn;
  q.pt = r.pt;
  q.pr = r.pr;
  q.po = r.po;
  return q;
}

inline void unpack_row(const SolverRow3& q, ContactRow3& r) {
  r.pn = q.pn;
  r.pt = q.pt;
  r.pr = q.pr;
  r.po = q.po;
}

// The exact local solution of row c at the current velocities: the free velocities of the
// contact (its own impulses removed, through the Delassus block of contact_law_3d.hpp), then
// shifted Signorini, the Coulomb and rolling cones and the torsion clamp. `frozen` holds the
// Coulomb and rolling bounds fixed (the Tresca problem); the torsion bound stays live.
inline LocalSolution3 local_solution(const SolverRow3& c, const BodyVelocity3& bi,
                                     const BodyVelocity3& bj, double ri, double rj,
                                     const FrozenBounds* frozen = nullptr) {
  const Vec3 n = c.n;
  const Vec3 dv = bj.v - bi.v;
  const double un = dot(dv, n);
  const double pn_closed = c.pn + c.target - un * c.inv_wnn;
  const double open_bound = -c.cohesion_impulse;
  LocalSolution3 s;
  s.pn = std::max(pn_closed, open_bound);
  s.state = pn_closed > open_bound ? kClosed : kOpen;
  const double phat = s.pn + c.cohesion_impulse;
  if (phat > 0.0) {
    const Vec3 ut = tangential_part(dv, n) - cross(rj * bj.w + ri * bi.w, n);
    const Vec3 dw = bj.w - bi.w;
    // Projected onto the tangent plane: the block solver's elimination holds there only
    // (n × (n × x) = −x), and a component along n left by round-off would grow by w_tt/schur
    // (3.5 for a sphere on a plane) in every sweep of a locked contact.
    const Vec3 free_t = tangential_part(ut - (c.w.w_tt * c.pt + c.w.c * cross(n, c.pr)), n);
    const Vec3 free_r = tangential_part(dw - (c.w.w_rr * c.pr - c.w.c * cross(n, c.pt)), n);
    const double free_o = dot(dw, n) - c.w.w_rr * c.po;
    const double bt = frozen ? frozen->t : c.mu * phat;
    const double br = frozen ? frozen->r : moment_bound(c.roll_arm, phat, c.cohesion_impulse);
    const double bo = moment_bound(c.torsion_arm, phat, c.cohesion_impulse);
    const Tangential3 tr = solve_tangential_3d(c.w, n, free_t, free_r, bt, br);
    s.t = tr.t;
    s.r = tr.r;
    s.o = c.w.w_rr > 0.0 ? std::clamp(-free_o / c.w.w_rr, -bo, bo) : 0.0;
    if (s.state & kClosed) {
      s.state = static_cast<std::uint8_t>(s.state | tr.state |
                                          (bo > 0.0 && std::abs(s.o) >= bo ? kTwisting : 0));
    }
  }
  return s;
}

// Applies the impulse change d of row c: P_n n + P_t on j at its contact point −r_j n, the
// torques P_r + P_o n on j; the opposite on i at +r_i n.
template <bool WriteI>
[[gnu::always_inline]] inline void apply_impulse(const SolverRow3& c, BodyVelocity3& bi,
                                                 BodyVelocity3& bj, const BodyMass3& mi,
                                                 const BodyMass3& mj, const LocalSolution3& d) {
  const Vec3 dp = d.pn * c.n + d.t;
  const Vec3 torque = d.r + d.o * c.n;
  const Vec3 arm = cross(c.n, d.t);  // n × P_t
  bj.v += hadamard(mj.inv_mass, dp);
  bj.w += mj.inv_inertia * (torque - mj.radius * arm);
  if constexpr (WriteI) {
    bi.v -= hadamard(mi.inv_mass, dp);
    bi.w -= mi.inv_inertia * (torque + mi.radius * arm);
  }
}

// The hooks of the shared core (solver_kernel.hpp), as for 2D in solver_row_2d.hpp.
[[gnu::always_inline]] inline LocalSolution3 impulses(const SolverRow3& c) {
  return {c.pn, c.pt, c.pr, c.po, kOpen};
}
[[gnu::always_inline]] inline LocalSolution3 difference(const LocalSolution3& a,
                                                        const LocalSolution3& b) {
  return {a.pn - b.pn, a.t - b.t, a.r - b.r, a.o - b.o, kOpen};
}
// |P_n| + |P_t| + (|P_r| + |P_o|)/r_j: the sums of the stopping rule (M11), torques over r_j.
[[gnu::always_inline]] inline double magnitude(const LocalSolution3& p, double torque_scale) {
  return std::abs(p.pn) + norm(p.t) + (norm(p.r) + std::abs(p.o)) * torque_scale;
}
[[gnu::always_inline]] inline void store(SolverRow3& c, const LocalSolution3& s) {
  c.pn = s.pn;
  c.pt = s.t;
  c.pr = s.r;
  c.po = s.o;
}
[[gnu::always_inline]] inline bool tangential_zero(const SolverRow3& c) {
  return c.pt == Vec3{} && c.pr == Vec3{} && c.po == 0.0;
}
[[gnu::always_inline]] inline double velocity_l1(const BodyVelocity3& bi, const BodyVelocity3& bj,
                                                 double ri, double rj) {
  const auto l1 = [](Vec3 a) { return std::abs(a.x) + std::abs(a.y) + std::abs(a.z); };
  return l1(bi.v) + l1(bj.v) + ri * l1(bi.w) + rj * l1(bj.w);
}

}  // namespace compacta
