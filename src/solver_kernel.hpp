// The one solver core of stage 5 (PHYSICS.md §5, docs/physics.md M9–M11), for both dimensions:
// the one Gauss–Seidel update of a row, the sums of a sweep, the contact-law residual and the one
// stopping rule. What differs between disks and spheres — the hot row, its exact local solution
// and how an impulse moves the bodies — is the dimension's half (solver_row_2d.hpp,
// solver_row_3d.hpp), found here by overloading: impulses, local_solution, difference,
// apply_impulse, magnitude, store, tangential_zero, velocity_l1. Every solver
// (solver_sequential.cpp, solver_strips.cpp) and every accelerator (solver_anderson.cpp) is an
// ordering of, or a wrapper around, these.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "settings.hpp"
#include "solver_bounds.hpp"
#include "solver_row_2d.hpp"
#include "solver_row_3d.hpp"

namespace compacta {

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

// One Gauss–Seidel update of row c: its exact local solution, applied to both bodies.
// WriteI = false for rows whose body i has infinite mass (never written: the parallel sweep
// relies on it). Sums: add the terms of the stopping rule.
// A change of state counts against convergence only where the contact carries a force and the
// update moved its impulse by more than `negligible` (ε Σ|P|/M): at zero force, or within
// round-off of a friction bound, the flags flip without the solution changing.
template <bool WriteI, bool Sums, class Row, class Velocity, class Mass>
[[gnu::always_inline]] inline void update_row(Row& c, std::uint8_t& state_io, Velocity* vel,
                                              const Mass* mass, double negligible, SweepSums& sums,
                                              const FrozenBounds* frozen = nullptr) {
  Velocity& bi = vel[c.i];
  Velocity& bj = vel[c.j];
  const Mass& mi = mass[c.i];
  const Mass& mj = mass[c.j];
  // Open before and after, with no tangential impulse: the update changes nothing.
  if (c.pn == -c.cohesion_impulse && tangential_zero(c) &&
      c.pn + c.target - dot(bj.v - bi.v, c.n) * c.inv_wnn <= -c.cohesion_impulse) {
    if constexpr (Sums) {
      sums.total += c.cohesion_impulse;
      sums.cohesion += c.cohesion_impulse;
    }
    state_io = kOpen;
    return;
  }
  const auto s = local_solution(c, bi, bj, mi.radius, mj.radius, frozen);
  const auto d = difference(s, impulses(c));
  apply_impulse<WriteI>(c, bi, bj, mi, mj, d);
  if constexpr (Sums) {
    const double torque_scale = 1.0 / mj.radius;
    const double change = magnitude(d, torque_scale);
    sums.change += change;
    sums.total += magnitude(s, torque_scale);
    sums.cohesion += c.cohesion_impulse;
    const double phat_old = c.pn + c.cohesion_impulse;
    const double phat = s.pn + c.cohesion_impulse;
    sums.state_changed |=
        s.state != state_io && std::max(phat, phat_old) > negligible && change > negligible;
  }
  store(c, s);
  state_io = s.state;
}

// The resolution of the impulses at the current velocities, Σ_c (|v_i|₁ + |v_j|₁ + r_i|ω_i|₁ +
// r_j|ω_j|₁)/W_nn + |h/Δt|/W_nn (docs/physics.md, after M11): changes below 64 ε_mach times it
// are round-off. (Row may be const.)
template <class Row, class Velocity, class Mass>
double roundoff_sum(std::span<Row> rows, const Velocity* vel, const Mass* mass) {
  double sum = 0.0;
  for (const auto& c : rows) {
    sum += velocity_l1(vel[c.i], vel[c.j], mass[c.i].radius, mass[c.j].radius) * c.inv_wnn +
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

template <class Row, class Velocity, class Mass>
LawResidual law_residual(std::span<Row> rows, const Velocity* vel, const Mass* mass) {
  LawResidual r;
  if (rows.empty()) return r;
  double total = 0.0, cohesion = 0.0, sum = 0.0, worst = 0.0;
  for (const auto& c : rows) {
    const Mass& mj = mass[c.j];
    const auto s = local_solution(c, vel[c.i], vel[c.j], mass[c.i].radius, mj.radius);
    const double torque_scale = 1.0 / mj.radius;
    const double d = magnitude(difference(s, impulses(c)), torque_scale);
    sum += d;
    worst = std::max(worst, d);
    total += magnitude(impulses(c), torque_scale);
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

// The change half of the stopping rule (M11): the relative change of the impulses over the
// sweep is below ε; changes below the round-off floor count as none. `floor` is called only
// when needed. The state half and the law residual are tested by the caller
// (solver_sweep.cpp, stop_rule).
template <class Floor>
bool change_within(const SweepSums& sums, const SolverSettings& s, Floor&& floor) {
  const double limit = s.tolerance * sums.scale();
  if (sums.change <= limit) return true;
  return sums.change <= limit + 64.0 * std::numeric_limits<double>::epsilon() * floor();
}

}  // namespace compacta
