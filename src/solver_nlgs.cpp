#include "solver_nlgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace compacta {

namespace {

struct SweepSums {
  double change = 0.0;    // Σ|ΔR| Δt
  double total = 0.0;     // Σ|R| Δt
  double cohesion = 0.0;  // Σ F_c Δt over necked rows: the force scale when Σ|R| is ~0
  double roundoff = 0.0;  // Σ (speed scale)/W_nn: impulses below ε_mach times it are round-off
  bool state_changed = false;
};

// One Gauss–Seidel update of contact c (contact_law.hpp).
// A change of state counts against convergence only where the contact carries a force above
// `negligible` (ε Σ|R|/M, an impulse): at zero force, round-off decides between open and
// closed ...
inline void update_contact(ContactRow& c, std::span<BodyVelocity> vel,
                           std::span<const BodyMass> mass, double negligible, SweepSums& sums) {
  BodyVelocity& bi = vel[c.i];
  BodyVelocity& bj = vel[c.j];
  const BodyMass& mi = mass[c.i];
  const BodyMass& mj = mass[c.j];
  const Vec2 n = c.n;
  const Vec2 t = perp(n);

  // Contact velocities now, and without this contact's own impulse (u_free).
  const Vec2 dv = bj.v - bi.v;
  const double un = dot(dv, n);
  const double ut = dot(dv, t) - c.rj * bj.w - c.ri * bi.w;
  const double ur = bj.w - bi.w;
  const double free_n = un - c.w_nn * c.pn;
  const double free_t = ut - (c.w_tt * c.pt + c.w_tr * c.pr);
  const double free_r = ur - (c.w_tr * c.pt + c.w_rr * c.pr);

  // Shifted Signorini: the clamp at −F_c Δt is the cohesive bound.
  const double pn_closed = (c.un_target - free_n) / c.w_nn;
  const double pn = std::max(pn_closed, -c.cohesion_impulse);
  const double phat = pn + c.cohesion_impulse;
  std::uint8_t state = pn_closed > -c.cohesion_impulse ? kClosed : kOpen;

  TangentialSolution tr;
  if (phat > 0.0) {
    tr = solve_tangential(c.w_tt, c.w_tr, c.w_rr, free_t, free_r, c.mu * phat, c.roll_arm * phat);
    if (state & kClosed) state = static_cast<std::uint8_t>(state | tr.state);
  }

  const double dn = pn - c.pn;
  const double dt = tr.t - c.pt;
  const double dr = tr.r - c.pr;
  const Vec2 dp = dn * n + dt * t;
  bj.v += hadamard(mj.inv_mass, dp);
  bj.w += mj.inv_inertia * (dr - c.rj * dt);
  bi.v -= hadamard(mi.inv_mass, dp);
  bi.w -= mi.inv_inertia * (dr + c.ri * dt);

  const double torque_scale = 1.0 / c.rj;
  const double change = std::abs(dn) + std::abs(dt) + std::abs(dr) * torque_scale;
  sums.change += change;
  sums.total += std::abs(pn) + std::abs(tr.t) + std::abs(tr.r) * torque_scale;
  sums.cohesion += c.cohesion_impulse;
  sums.roundoff += (std::abs(bi.v.x) + std::abs(bi.v.y) + std::abs(bj.v.x) + std::abs(bj.v.y) +
                    c.ri * std::abs(bi.w) + c.rj * std::abs(bj.w) + std::abs(c.un_target)) /
                   c.w_nn;
  // ... and where this update moved the contact's impulse by more than ε Σ|R|/M (the same
  // rule as solver_colored.cpp): a contact held at a Coulomb or rolling bound flips between
  // sticking and sliding on changes far below the tolerance, and a resting dense packing would
  // never stop (seen: 1000-sweep cap every other step at residual 3e-5 < ε = 1e-4).
  const double phat_old = c.pn + c.cohesion_impulse;
  sums.state_changed |=
      state != c.state && std::max(phat, phat_old) > negligible && change > negligible;
  c.pn = pn;
  c.pt = tr.t;
  c.pr = tr.r;
  c.state = state;
}

}  // namespace

SolveStats solve_nlgs(SolverContext& ctx) {
  SolveStats stats;
  const auto m = static_cast<std::uint32_t>(ctx.rows.size());
  if (m == 0) return stats;
  auto& order = ctx.order;
  order.resize(m);
  std::iota(order.begin(), order.end(), 0u);
  const SolverSettings& s = ctx.settings;
  if (s.order == SweepOrder::random_each_step) ctx.rng.shuffle(std::span(order));
  stats.converged = false;
  double negligible = 0.0;  // every state change counts in the first sweep
  while (stats.sweeps < s.max_sweeps) {
    if (s.order == SweepOrder::random_each_sweep) ctx.rng.shuffle(std::span(order));
    SweepSums sums;
    for (const auto k : order) {
      update_contact(ctx.rows[k], ctx.velocity, ctx.mass, negligible, sums);
    }
    ++stats.sweeps;
    // Relative to Σ|R|, or to the cohesive force scale where necks carry (almost) no force, as
    // in a necked cluster in free flight. Bodies moving on together after an impact carry
    // impulses of round-off size only, which a relative rule never settles: changes below
    // 64 ε_mach Σ (speed/W_nn), the resolution of the impulses, count as none.
    const double scale = std::max(sums.total, sums.cohesion);
    stats.residual = scale > 0.0 ? sums.change / scale : 0.0;
    const double floor = 64.0 * std::numeric_limits<double>::epsilon() * sums.roundoff;
    const bool small = sums.change <= s.tolerance * scale + floor;
    negligible = s.tolerance * scale / m;
    if (stats.sweeps >= s.min_sweeps && small && !sums.state_changed) {
      stats.converged = true;
      break;
    }
  }
  return stats;
}

}  // namespace compacta
