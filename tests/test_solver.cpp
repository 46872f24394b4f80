// The nonlinear Gauss–Seidel solver (PHYSICS.md §5): its stopping rule, its per-step report and
// the exact local solver of the tangential and rolling rows (contact_law.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact_law.hpp"
#include "rng.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {
namespace {

constexpr double kDts[] = {1e-2, 1e-3};
constexpr double kG = 0.01;  // weak gravity: every neck of the deposit below holds

// A cohesive ballistic deposit of 30 disks (a tree: each disk hangs on the one it first
// touched) on a floor that is frictional, rolling-resistant and cohesive too, all joints
// necked. Under weak gravity no threshold is reached, so the exact solution of a step from rest
// is static, v' = 0, and it needs tensile necks, tangential forces and rolling torques.
struct Deposit {
  World world;
  std::vector<BodyId> disks;
};

WorldSettings deposit_settings(double dt, double tolerance, int max_sweeps) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = {0.0, -kG};
  ws.periodic_x = true;
  ws.period_x = 24.0;
  ws.particle_material = {.friction = 0.5, .rolling_friction = 0.5, .cohesion_force = 1.0};
  ws.solver.tolerance = tolerance;
  ws.solver.max_sweeps = max_sweeps;
  return ws;
}

void build_deposit(Deposit& d) {
  const WorldSettings& ws = d.world.settings();
  for (const Vec2 c :
       scenes::ballistic_deposit({.count = 30, .period_x = ws.period_x, .seed = 5})) {
    d.disks.push_back(d.world.add_disk({.position = c}));
  }
  d.world.add_wall({.point = {0, 0}, .normal = {0, 1}, .material = ws.particle_material});
  d.world.form_necks(1e-9);
}

struct Balance {
  double force = 0.0;   // max over disks of |Σ contact forces + m g|
  double torque = 0.0;  // max over disks of |Σ contact torques| / r
  double max_rt = 0.0;  // largest |R_t| and |T_r|/r̄ of a contact: the torques are not trivial
};

// Per-disk balance from the contacts of the last step. Signs (solver_kernel.hpp, update_row):
// the impulse (P_n n + P_t t, P_r) acts on b, its opposite on a; the angular velocities change
// by I_b⁻¹ (P_r − r_b P_t) on b and −I_a⁻¹ (P_r + r_a P_t) on a. So the torque on b is
// T_r − r_b R_t and on a −T_r − r_a R_t (r_a = 0 for a wall).
Balance balance(const World& w, const std::vector<BodyId>& disks) {
  std::vector<Vec2> force(w.body_count());
  std::vector<double> torque(w.body_count(), 0.0);
  Balance out;
  for (const ContactView& c : w.contacts()) {
    const Vec2 f = c.force_n * c.normal + c.force_t * perp(c.normal);
    const double ra = w.bodies().is_disk(c.a.index) ? w.radius(c.a) : 0.0;
    const double rb = w.radius(c.b);
    force[c.b.index] += f;
    force[c.a.index] -= f;
    torque[c.b.index] += c.torque_r - rb * c.force_t;
    torque[c.a.index] += -c.torque_r - ra * c.force_t;
    out.max_rt = std::max({out.max_rt, std::abs(c.force_t), std::abs(c.torque_r) / rb});
  }
  for (const BodyId d : disks) {
    const Vec2 residual = force[d.index] + w.mass(d) * w.settings().gravity;
    out.force = std::max(out.force, length(residual));
    out.torque = std::max(out.torque, std::abs(torque[d.index]) / w.radius(d));
  }
  return out;
}

// Force scale of the stopping rule (solver_kernel.hpp): Σ|R| over the contacts, or the cohesive
// scale Σ F_c Δt of the necks where the contact forces are weaker than the necks. Per contact:
// F_typ = max(mean |R_n|, F_c). Here F_c = 1 dominates (mean |R_n| ≈ 0.1, m g ≈ 0.03).
double typical_force(const World& w) {
  double sum = 0.0;
  int n = 0;
  for (const ContactView& c : w.contacts()) {
    if (!(c.state & kClosed)) continue;
    sum += std::abs(c.force_n);
    ++n;
  }
  return std::max(n > 0 ? sum / n : 0.0, w.settings().particle_material.cohesion_force);
}

// The stopping rule (relative change of the impulses over a sweep below ε, no state change)
// ends the sweeps of a step from rest with every disk in force and torque balance up to a
// multiple of ε times the typical force:
//     max_i |Σ_c F_ic + m g| ≤ K ε F_typ,    max_i |Σ_c T_ic| / r ≤ K ε F_typ,
// and, since the exact solution is static, |v_i'| ≤ K ε F_typ Δt/m. K is set by how slowly
// Gauss–Seidel converges on this tree-like packing: the last sweep's change underestimates the
// remaining error by 1/(1 − ρ), ρ the contraction per sweep (measured: K ≈ 800 at ε = 1e-4 and
// at ε = 1e-8; the bound uses K = 5e3). A rule that stopped early (after min_sweeps, on an
// absolute tolerance, on one contact's change, or against a scale a 1/Δt too large) leaves far
// more at ε = 1e-8, and the imbalance must fall at least 100-fold from ε = 1e-4 to ε = 1e-8
// (measured: about 1000-fold). The balance is scale-free, so it is the same at both Δt.
TEST(Solver, StoppingRuleLeavesForceAndTorqueImbalanceOfOrderTolerance) {
  constexpr double kK = 5e3;
  for (const double dt : kDts) {
    Balance coarse_fine[2];
    const double eps[2] = {1e-4, 1e-8};
    for (int k = 0; k < 2; ++k) {
      Deposit d{World(deposit_settings(dt, eps[k], 1000000)), {}};
      build_deposit(d);
      const StepStats s = d.world.step();
      ASSERT_TRUE(s.converged);
      const double weight = d.world.mass(d.disks[0]) * kG;
      const double f_typ = typical_force(d.world);
      const Balance b = balance(d.world, d.disks);
      coarse_fine[k] = b;
      EXPECT_LE(b.force, kK * eps[k] * f_typ) << "dt " << dt << " eps " << eps[k];
      EXPECT_LE(b.torque, kK * eps[k] * f_typ) << "dt " << dt << " eps " << eps[k];
      EXPECT_GT(b.max_rt, 0.1 * weight) << "tangential forces and rolling torques take part";
      for (const BodyId disk : d.disks) {
        EXPECT_LE(length(d.world.velocity(disk)), kK * eps[k] * f_typ * dt / d.world.mass(disk));
      }
    }
    EXPECT_LT(coarse_fine[1].force, 1e-2 * coarse_fine[0].force) << "dt " << dt;
    EXPECT_LT(coarse_fine[1].torque, 1e-2 * coarse_fine[0].torque) << "dt " << dt;
  }
}

// The same packing kept stepping with warm start stays in balance and where it was: each step
// starts from the last step's forces, so the error of the first (cold) step is not repeated,
// and the disks creep by less than 1e-8 in 50 steps (measured: 2e-9 at Δt = 1e-2).
TEST(Solver, ConvergedStaticPackingStaysInBalanceOverManySteps) {
  for (const double dt : kDts) {
    const double eps = 1e-8;
    Deposit d{World(deposit_settings(dt, eps, 1000000)), {}};
    build_deposit(d);
    std::vector<Vec2> x0;
    for (const BodyId disk : d.disks) x0.push_back(d.world.position(disk));
    for (int s = 0; s < 50; ++s) ASSERT_TRUE(d.world.step().converged);
    const double f_typ = typical_force(d.world);
    const Balance b = balance(d.world, d.disks);
    EXPECT_LE(b.force, 5e3 * eps * f_typ) << "dt " << dt;
    EXPECT_LE(b.torque, 5e3 * eps * f_typ) << "dt " << dt;
    for (std::size_t k = 0; k < d.disks.size(); ++k) {
      EXPECT_LT(length(d.world.position(d.disks[k]) - x0[k]), 1e-8) << "dt " << dt;
    }
  }
}

// A step that stops at the sweep cap says so: converged = false, sweeps = max_sweeps, a
// residual above ε, and the run totals count it (steps_at_cap, sweeps, max_sweeps_in_a_step,
// max_residual), PHYSICS.md §5 "never hidden".
TEST(Solver, StepAtSweepCapIsReportedAndCounted) {
  for (const double dt : kDts) {
    const double eps = 1e-8;
    const int cap = 2;
    Deposit d{World(deposit_settings(dt, eps, cap)), {}};
    build_deposit(d);
    double max_residual = 0.0;
    const int steps = 3;
    for (int s = 0; s < steps; ++s) {
      const StepStats st = d.world.step();
      EXPECT_FALSE(st.converged) << "step " << s;
      EXPECT_FALSE(d.world.last_step().converged);
      EXPECT_EQ(st.sweeps, cap);
      EXPECT_GT(st.residual, eps);
      EXPECT_EQ(d.world.last_step().residual, st.residual);
      max_residual = std::max(max_residual, st.residual);
    }
    const RunStats& run = d.world.run_stats();
    EXPECT_EQ(run.steps, 3u);
    EXPECT_EQ(run.steps_at_cap, 3u);
    EXPECT_EQ(run.sweeps, 3u * cap);
    EXPECT_EQ(run.max_sweeps_in_a_step, cap);
    EXPECT_EQ(run.max_residual, max_residual);
  }
}

// A well-posed step converges within the cap and reports sweeps ≤ cap and residual ≤ ε; the run
// totals are the sums and maxima of the per-step reports. A resting column of three disks on a
// floor; after the first step the warm start leaves a handful of sweeps. With min_sweeps
// the solver sweeps at least that often; with no contact at all it does not sweep.
TEST(Solver, ConvergedStepReportsSweepsWithinCapAndResidualBelowTolerance) {
  for (const double dt : kDts) {
    for (const int min_sweeps : {1, 7}) {
      WorldSettings ws;
      ws.time_step = dt;
      ws.gravity = {0.0, -9.81};
      ws.solver.tolerance = 1e-10;
      ws.solver.max_sweeps = 500;
      ws.solver.min_sweeps = min_sweeps;
      World w(ws);
      w.add_wall({});
      for (int k = 0; k < 3; ++k) w.add_disk({.position = {0.0, 1.0 + 2.0 * k}});
      std::uint64_t sweeps = 0;
      int max_sweeps = 0;
      double max_residual = 0.0;
      for (int s = 0; s < 20; ++s) {
        const StepStats st = w.step();
        EXPECT_TRUE(st.converged);
        EXPECT_GE(st.sweeps, min_sweeps);
        EXPECT_LE(st.sweeps, ws.solver.max_sweeps);
        EXPECT_LE(st.residual, ws.solver.tolerance);
        EXPECT_EQ(st.contacts, 3u);
        EXPECT_EQ(st.closed, 3u);
        if (s > 0) {
          // Warm started at rest: a handful of sweeps (a cold start of this column takes ~95).
          EXPECT_LE(st.sweeps, std::max(min_sweeps, 10)) << "step " << s;
        }
        sweeps += static_cast<std::uint64_t>(st.sweeps);
        max_sweeps = std::max(max_sweeps, st.sweeps);
        max_residual = std::max(max_residual, st.residual);
      }
      const RunStats& run = w.run_stats();
      EXPECT_EQ(run.steps, 20u);
      EXPECT_EQ(run.steps_at_cap, 0u);
      EXPECT_EQ(run.sweeps, sweeps);
      EXPECT_EQ(run.max_sweeps_in_a_step, max_sweeps);
      EXPECT_EQ(run.max_residual, max_residual);
    }
    WorldSettings ws;
    ws.time_step = dt;
    World lone(ws);
    lone.add_disk({});
    const StepStats st = lone.step();
    EXPECT_EQ(st.sweeps, 0);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.contacts, 0u);
  }
}

// Reference minimiser of q(x) = ½ xᵀ W x + bᵀ x on |x_t| ≤ bt, |x_r| ≤ br, by a method unlike
// the active-set test of solve_tangential: for fixed x_t the best x_r is the clamp
// x_r*(x_t) = clamp(−(b_r + W_tr x_t)/W_rr, ±br), and φ(x_t) = q(x_t, x_r*(x_t)) is convex with
// the nondecreasing derivative φ'(x_t) = W_tt x_t + W_tr x_r* + b_t; bisect on its sign.
TangentialSolution reference_minimiser(double wtt, double wtr, double wrr, double b_t, double b_r,
                                       double bt, double br) {
  const auto best_r = [&](double xt) { return std::clamp(-(b_r + wtr * xt) / wrr, -br, br); };
  const auto slope = [&](double xt) { return wtt * xt + wtr * best_r(xt) + b_t; };
  double lo = -bt;
  double hi = bt;
  if (slope(lo) >= 0.0) {
    hi = lo;
  } else if (slope(hi) <= 0.0) {
    lo = hi;
  } else {
    for (int k = 0; k < 200 && lo < hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (slope(mid) < 0.0 ? lo : hi) = mid;
    }
  }
  const double xt = 0.5 * (lo + hi);
  return {xt, best_r(xt), 0};
}

double objective(double wtt, double wtr, double wrr, double b_t, double b_r, double xt, double xr) {
  return 0.5 * (wtt * xt * xt + 2.0 * wtr * xt * xr + wrr * xr * xr) + b_t * xt + b_r * xr;
}

// solve_tangential returns the exact minimiser of the box-constrained quadratic program that
// encodes stick/slide and locked/rolling (contact_law.hpp): on 3000 seeded random cases (SPD W
// with condition numbers up to ~1e4, random velocities b, random bounds including zero ones, as
// for μ = 0 or μ_r = 0) it satisfies the KKT conditions with g = W x + b,
//     |x_k| < B_k ⇒ g_k = 0,   x_k = B_k ⇒ g_k ≤ 0,   x_k = −B_k ⇒ g_k ≥ 0,
// agrees with a bisection minimiser to 1e-9, and its state flags say which bounds are active.
TEST(Solver, TangentialLocalSolverIsTheExactBoxConstrainedMinimiser) {
  Rng rng(2024);
  int at_bound_t = 0;
  int at_bound_r = 0;
  int interior = 0;
  for (int n = 0; n < 3000; ++n) {
    // W = A Aᵀ + δ I with random A: symmetric positive definite.
    const double a11 = rng.uniform(-2, 2), a12 = rng.uniform(-2, 2);
    const double a21 = rng.uniform(-2, 2), a22 = rng.uniform(-2, 2);
    const double delta = std::pow(10.0, rng.uniform(-3.0, 0.0));
    const double wtt = a11 * a11 + a12 * a12 + delta;
    const double wtr = a11 * a21 + a12 * a22;
    const double wrr = a21 * a21 + a22 * a22 + delta;
    const double b_t = rng.uniform(-5, 5);
    const double b_r = rng.uniform(-5, 5);
    double bt = rng.uniform(0, 2);
    double br = rng.uniform(0, 2);
    if (n % 10 == 1) bt = 0.0;
    if (n % 10 == 2) br = 0.0;
    const TangentialSolution s = solve_tangential(wtt, wtr, wrr, b_t, b_r, bt, br);
    const TangentialSolution ref = reference_minimiser(wtt, wtr, wrr, b_t, b_r, bt, br);
    SCOPED_TRACE(testing::Message()
                 << "case " << n << " W = [" << wtt << ", " << wtr << "; " << wtr << ", " << wrr
                 << "] b = (" << b_t << ", " << b_r << ") bounds (" << bt << ", " << br << ")");
    ASSERT_LE(std::abs(s.t), bt);
    ASSERT_LE(std::abs(s.r), br);
    const double scale = 1.0 + std::abs(b_t) + std::abs(b_r);
    const double g[2] = {wtt * s.t + wtr * s.r + b_t, wtr * s.t + wrr * s.r + b_r};
    const double x[2] = {s.t, s.r};
    const double bound[2] = {bt, br};
    for (int k = 0; k < 2; ++k) {
      if (bound[k] > 0.0 && x[k] == bound[k]) {
        EXPECT_LE(g[k], 1e-12 * scale);
      } else if (bound[k] > 0.0 && x[k] == -bound[k]) {
        EXPECT_GE(g[k], -1e-12 * scale);
      } else if (bound[k] > 0.0) {
        EXPECT_NEAR(g[k], 0.0, 1e-9 * scale);
      }
    }
    EXPECT_NEAR(s.t, ref.t, 1e-9);
    EXPECT_NEAR(s.r, ref.r, 1e-9);
    EXPECT_LE(objective(wtt, wtr, wrr, b_t, b_r, s.t, s.r),
              objective(wtt, wtr, wrr, b_t, b_r, ref.t, ref.r) + 1e-12 * scale * scale);
    // The flags: kSliding exactly when x_t sits on a nonzero bound, kRolling when x_r does (a
    // zero bound, μ = 0 or μ_r = 0, is never reported as active).
    EXPECT_EQ((s.state & kSliding) != 0, bt > 0.0 && std::abs(s.t) == bt);
    EXPECT_EQ((s.state & kRolling) != 0, br > 0.0 && std::abs(s.r) == br);
    at_bound_t += std::abs(s.t) == bt ? 1 : 0;
    at_bound_r += std::abs(s.r) == br ? 1 : 0;
    interior += std::abs(s.t) < bt && std::abs(s.r) < br ? 1 : 0;
  }
  // Every active set occurs often.
  EXPECT_GT(at_bound_t, 300);
  EXPECT_GT(at_bound_r, 300);
  EXPECT_GT(interior, 100);
}

// Closed forms for the Delassus block of a disk (mass m, I = m r²/2) on a wall (PHYSICS.md §3):
// W_tt = 1/m + r²/I = 3/m, W_tr = −r/I, W_rr = 1/I, for a disk sliding at u_t > 0 without spin.
//  - μ_r = 0 (no rolling torque, x_r = 0), large μ: the tangential row sticks, x_t = −u_t/W_tt =
//    −m u_t/3, so the disk leaves rolling without slip at 2u_t/3 (the classic result).
//  - Large μ and μ_r: both rows locked, W x + b = 0, x = (−m u_t, −m r u_t): the disk stops dead,
//    translation and spin.
//  - Small μ, large μ_r: it slides on the bound against u_t, x_t = −μ P̂_n, and the rolling row
//    absorbs the friction torque, x_r = −W_tr x_t/W_rr = r x_t.
TEST(Solver, TangentialLocalSolverMatchesClosedFormsForDiskOnWall) {
  const double m = 2.0;
  const double r = 0.5;
  const double inertia = 0.5 * m * r * r;
  const double wtt = 1.0 / m + r * r / inertia;
  const double wtr = -r / inertia;
  const double wrr = 1.0 / inertia;
  const double ut = 1.5;
  {
    const TangentialSolution s = solve_tangential(wtt, wtr, wrr, ut, 0.0, 10.0, 0.0);
    EXPECT_NEAR(s.t, -m * ut / 3.0, 1e-14);
    EXPECT_NEAR(ut + s.t / m, 2.0 * ut / 3.0, 1e-14);
    EXPECT_EQ(s.r, 0.0);
    EXPECT_EQ(s.state, 0) << "sticks; the zero rolling bound is not reported as rolling";
  }
  {
    const TangentialSolution s = solve_tangential(wtt, wtr, wrr, ut, 0.0, 100.0, 100.0);
    EXPECT_NEAR(s.t, -m * ut, 1e-12);
    EXPECT_NEAR(s.r, -m * r * ut, 1e-12);
    EXPECT_EQ(s.state, 0);
  }
  {
    const double bt = 0.1;
    const TangentialSolution s = solve_tangential(wtt, wtr, wrr, ut, 0.0, bt, 100.0);
    EXPECT_EQ(s.t, -bt);
    EXPECT_NEAR(s.r, r * s.t, 1e-14);
    EXPECT_EQ(s.state, kSliding);
  }
}

}  // namespace
}  // namespace compacta
