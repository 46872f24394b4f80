// The one solver core of stage 5 (PHYSICS.md §5, docs/physics.md M9–M11): the hot contact row,
// the one Gauss–Seidel update of a row, the sums of a sweep and the one stopping rule. Every
// solver (solver_sequential.cpp, solver_strips.cpp) and every accelerator (solver_anderson.cpp)
// is an ordering of, or a wrapper around, these.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "bodies.hpp"
#include "contact_law.hpp"
#include "contact_set.hpp"
#include "settings.hpp"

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

// The bound on |P_r| of row c at the shifted normal impulse phat = P̂_n ≥ 0: μ_r r̄ P̂_n under
// RollingLaw::load (M8), μ_r r̄ min(P̂_n, F_c Δt) under RollingLaw::neck (M8b; 0 without a neck,
// whose cohesion_impulse is 0). The law travels in the sign of roll_arm (ContactRow), so that the
// row stays 128 bytes. The one place the rolling bound is computed: the sweep, the Anderson
// projection and the frozen Tresca bounds all call it.
[[gnu::always_inline]] inline double rolling_bound(const SolverRow& c, double phat) {
  return c.roll_arm >= 0.0 ? c.roll_arm * phat : -c.roll_arm * std::min(phat, c.cohesion_impulse);
}

// Sums of one sweep for the stopping rule (M11). All terms are impulses (torques divided by r_j).
struct SweepSums {
  double change = 0.0;    // Σ|ΔP|
  double total = 0.0;     // Σ|P|
  double cohesion = 0.0;  // Σ F_c Δt over necked rows: the force scale when Σ|P| is ~0
  bool state_changed = false;

  void add(const SweepSums& o) {
    change += o.change;
    total += o.total;
    cohesion += o.cohesion;
    state_changed |= o.state_changed;
  }
  double scale() const { return std::max(total, cohesion); }
};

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

// The exact local solution of row c at the current velocities (contact_law.hpp): the impulses
// the row must carry when all others are held. Its distance from the row's impulses is the
// row's residual (natural map of the contact law, M11b).
struct LocalSolution {
  double pn = 0.0, pt = 0.0, pr = 0.0;
  std::uint8_t state = kOpen;
};

// Friction bounds held fixed (the Tresca problem of the threshold fixed point,
// SolverAcceleration::tresca): |P_t| ≤ t, |P_r| ≤ r while the contact is closed.
struct FrozenBounds {
  double t = 0.0, r = 0.0;
};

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

// One Gauss–Seidel update of row c: its exact local solution, applied to both bodies.
// WriteI = false for rows whose body i has infinite mass (never written: the parallel sweep
// relies on it). Sums: add the terms of the stopping rule.
// A change of state counts against convergence only where the contact carries a force and the
// update moved its impulse by more than `negligible` (ε Σ|P|/M): at zero force, or within
// round-off of a friction bound, the flags flip without the solution changing.
template <bool WriteI, bool Sums>
[[gnu::always_inline]] inline void update_row(SolverRow& c, std::uint8_t& state_io,
                                              BodyVelocity* vel, const BodyMass* mass,
                                              double negligible, SweepSums& sums,
                                              const FrozenBounds* frozen = nullptr) {
  BodyVelocity& bi = vel[c.i];
  BodyVelocity& bj = vel[c.j];
  const BodyMass& mi = mass[c.i];
  const BodyMass& mj = mass[c.j];
  // Open before and after, with no tangential impulse: the update changes nothing.
  if (c.pn == -c.cohesion_impulse && c.pt == 0.0 && c.pr == 0.0 &&
      c.pn + c.target - dot(bj.v - bi.v, c.n) * c.inv_wnn <= -c.cohesion_impulse) {
    if constexpr (Sums) {
      sums.total += c.cohesion_impulse;
      sums.cohesion += c.cohesion_impulse;
    }
    state_io = kOpen;
    return;
  }
  const LocalSolution s = local_solution(c, bi, bj, mi.radius, mj.radius, frozen);
  const double dn = s.pn - c.pn;
  const double dt = s.pt - c.pt;
  const double dr = s.pr - c.pr;
  apply_impulse<WriteI>(c, bi, bj, mi, mj, dn, dt, dr);
  if constexpr (Sums) {
    const double torque_scale = 1.0 / mj.radius;
    const double change = std::abs(dn) + std::abs(dt) + std::abs(dr) * torque_scale;
    sums.change += change;
    sums.total += std::abs(s.pn) + std::abs(s.pt) + std::abs(s.pr) * torque_scale;
    sums.cohesion += c.cohesion_impulse;
    const double phat_old = c.pn + c.cohesion_impulse;
    const double phat = s.pn + c.cohesion_impulse;
    sums.state_changed |=
        s.state != state_io && std::max(phat, phat_old) > negligible && change > negligible;
  }
  c.pn = s.pn;
  c.pt = s.pt;
  c.pr = s.pr;
  state_io = s.state;
}

// The resolution of the impulses at the current velocities, Σ_c (|v_i|₁ + |v_j|₁ + r_i|ω_i| +
// r_j|ω_j|)/W_nn + |h/Δt|/W_nn (docs/physics.md, after M11): changes below 64 ε_mach times it
// are round-off.
inline double roundoff_sum(std::span<const SolverRow> rows, const BodyVelocity* vel,
                           const BodyMass* mass) {
  double sum = 0.0;
  for (const SolverRow& c : rows) {
    const BodyVelocity& bi = vel[c.i];
    const BodyVelocity& bj = vel[c.j];
    sum += (std::abs(bi.v.x) + std::abs(bi.v.y) + std::abs(bj.v.x) + std::abs(bj.v.y) +
            mass[c.i].radius * std::abs(bi.w) + mass[c.j].radius * std::abs(bj.w)) *
               c.inv_wnn +
           std::abs(c.target);
  }
  return sum;
}

// The contact-law residual of the current iterate (M11b): for every row, the distance of its
// impulses from its exact local solution at the current velocities, |P − P_loc(u)|₁ (torques
// over r_j). It vanishes exactly at a solution of the contact problem. Relative to the force
// scale max(Σ|P|, Σ F_c Δt)/M of the step: `max` the worst row, `mean` the average.
struct LawResidual {
  double max = 0.0;
  double mean = 0.0;
};

inline LawResidual law_residual(std::span<const SolverRow> rows, const BodyVelocity* vel,
                                const BodyMass* mass) {
  LawResidual r;
  if (rows.empty()) return r;
  double total = 0.0, cohesion = 0.0, sum = 0.0, worst = 0.0;
  for (const SolverRow& c : rows) {
    const BodyMass& mj = mass[c.j];
    const LocalSolution s = local_solution(c, vel[c.i], vel[c.j], mass[c.i].radius, mj.radius);
    const double torque_scale = 1.0 / mj.radius;
    const double d =
        std::abs(s.pn - c.pn) + std::abs(s.pt - c.pt) + std::abs(s.pr - c.pr) * torque_scale;
    sum += d;
    worst = std::max(worst, d);
    total += std::abs(c.pn) + std::abs(c.pt) + std::abs(c.pr) * torque_scale;
    cohesion += c.cohesion_impulse;
  }
  const double m = static_cast<double>(rows.size());
  const double scale = std::max(total, cohesion) / m;
  if (scale > 0.0) {
    r.max = worst / scale;
    r.mean = sum / m / scale;
  }
  return r;
}

// The one stopping rule (M11): after sweep `sweeps`, converged when the relative change of the
// impulses over the sweep is below ε — changes below the round-off floor count as none — and no
// contact changed state by more than the negligible impulse. `floor` is called only when needed.
template <class Floor>
bool sweep_converged(const SweepSums& sums, int sweeps, const SolverSettings& s, Floor&& floor) {
  if (sweeps < s.min_sweeps || sums.state_changed) return false;
  const double limit = s.tolerance * sums.scale();
  if (sums.change <= limit) return true;
  return sums.change <= limit + 64.0 * std::numeric_limits<double>::epsilon() * floor();
}

}  // namespace compacta
