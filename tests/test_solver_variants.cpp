// The solver variants (SolverSettings: method, order, acceleration) solve the same contact
// problem: on the statically determinate cases with exact forces every variant finds them, and
// the contact-law residual of SolveStats bounds the error of the forces (docs/physics.md M11b).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 0.5;

struct Variant {
  SolverMethod method;
  SweepOrder order;
  SolverAcceleration acceleration;
  std::string name;
};

std::vector<Variant> all_variants() {
  std::vector<Variant> v;
  const std::pair<SweepOrder, const char*> orders[] = {
      {SweepOrder::random_each_sweep, "random_each_sweep"},
      {SweepOrder::random_each_step, "random_each_step"},
      {SweepOrder::fixed, "fixed"},
      {SweepOrder::symmetric_y, "symmetric_y"}};
  const std::pair<SolverAcceleration, const char*> accelerations[] = {
      {SolverAcceleration::none, "none"},
      {SolverAcceleration::anderson, "anderson"},
      {SolverAcceleration::tresca, "tresca"},
      {SolverAcceleration::mprgp, "mprgp"},
      {SolverAcceleration::newton, "newton"}};
  for (const auto& [method, mname] : {std::pair{SolverMethod::sequential, "sequential"},
                                      std::pair{SolverMethod::strips, "strips"}}) {
    for (const auto& [order, oname] : orders) {
      for (const auto& [acc, aname] : accelerations) {
        v.push_back({method, order, acc, std::string(mname) + "/" + oname + "/" + aname});
      }
    }
  }
  return v;
}

WorldSettings settings(const Variant& v, double dt, const Material& particles) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = {0.0, -kG};
  ws.particle_material = particles;
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 100000;
  ws.solver.method = v.method;
  ws.solver.order = v.order;
  ws.solver.acceleration = v.acceleration;
  ws.solver.seed = 7;
  return ws;
}

double normal_force(const World& w, BodyId a, BodyId b) {
  for (const ContactView& c : w.contacts()) {
    if (c.a == a && c.b == b) return c.force_n;
  }
  return std::nan("");
}

// A column of n touching disks with friction and rolling friction on a frictional floor: contact
// k from the bottom carries (n − k) m g and no tangential force or torque, the disks stay put.
TEST(SolverVariants, EveryVariantFindsTheExactForcesOfAFrictionalColumn) {
  const int n = 8;
  for (const Variant& v : all_variants()) {
    SCOPED_TRACE(v.name);
    World w(settings(v, 1e-2, {.friction = 0.3, .rolling_friction = 0.1}));
    const BodyId floor = w.add_wall({.point = {0, 0},
                                     .normal = {0, 1},
                                     .material = {.friction = 0.3, .rolling_friction = 0.1}});
    std::vector<BodyId> disks;
    for (int k = 0; k < n; ++k) {
      disks.push_back(
          w.add_disk({.position = {0.0, (2.0 * k + 1.0) * kRadius}, .radius = kRadius}));
    }
    for (int s = 0; s < 100; ++s) {
      w.step();
      ASSERT_TRUE(w.last_step().converged) << "step " << s;
    }
    const double weight = w.mass(disks[0]) * kG;
    for (int k = 0; k < n; ++k) {
      const BodyId below = k == 0 ? floor : disks[static_cast<std::size_t>(k - 1)];
      EXPECT_NEAR(normal_force(w, below, disks[static_cast<std::size_t>(k)]), (n - k) * weight,
                  1e-8 * n * weight)
          << "contact " << k;
      EXPECT_NEAR(w.position(disks[static_cast<std::size_t>(k)]).y, (2.0 * k + 1.0) * kRadius,
                  1e-10);
    }
    for (const ContactView& c : w.contacts()) {
      EXPECT_NEAR(c.force_t, 0.0, 1e-8 * n * weight);
      EXPECT_NEAR(c.torque_r, 0.0, 1e-8 * n * weight * kRadius);
    }
  }
}

// A chain of n necked disks hanging from a cohesive ceiling (F_c = 4.5 m g > n m g): contact k
// from the top carries the tension of the n − k disks below it, R_n = −(n − k) m g.
TEST(SolverVariants, EveryVariantHoldsAHangingChainWithTheTensionOfTheWeightBelow) {
  const int n = 4;
  for (const Variant& v : all_variants()) {
    SCOPED_TRACE(v.name);
    const double mass = M_PI * kRadius * kRadius;
    const double cohesion = 4.5 * mass * kG;
    World w(
        settings(v, 1e-2, {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = cohesion}));
    const BodyId ceiling =
        w.add_wall({.point = {0, 0}, .normal = {0, -1}, .material = {.cohesion_force = cohesion}});
    std::vector<BodyId> disks;
    for (int k = 0; k < n; ++k) {
      disks.push_back(
          w.add_disk({.position = {0.0, -(2.0 * k + 1.0) * kRadius}, .radius = kRadius}));
    }
    ASSERT_EQ(w.form_necks(1e-9), static_cast<std::uint64_t>(n));
    for (int s = 0; s < 100; ++s) {
      w.step();
      ASSERT_TRUE(w.last_step().converged) << "step " << s;
      ASSERT_EQ(w.last_step().necks_broken, 0u) << "step " << s;
    }
    const double weight = w.mass(disks[0]) * kG;
    for (int k = 0; k < n; ++k) {
      const BodyId above = k == 0 ? ceiling : disks[static_cast<std::size_t>(k - 1)];
      // The contact's normal points from the body of lower index (the ceiling or the disk above).
      EXPECT_NEAR(normal_force(w, above, disks[static_cast<std::size_t>(k)]), -(n - k) * weight,
                  1e-8 * n * weight)
          << "contact " << k;
      EXPECT_NEAR(w.position(disks[static_cast<std::size_t>(k)]).y, -(2.0 * k + 1.0) * kRadius,
                  1e-10);
    }
  }
}

// A frictionless column of n disks on the floor, solved in one step from zero impulses (no warm
// start) to ε = 10⁻¹⁰ with the given solver settings: checks the exact impulses (n − k) m g Δt
// and returns the sweeps the step took.
int sweeps_for_a_frictionless_column(int n, const SolverSettings& solver) {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.gravity = {0.0, -kG};
  ws.solver = solver;
  ws.solver.warm_start = false;
  ws.solver.tolerance = 1e-10;
  ws.solver.max_sweeps = 100000;
  ws.solver.order = SweepOrder::fixed;
  World w(ws);
  const BodyId floor = w.add_wall({.point = {0, 0}, .normal = {0, 1}});
  std::vector<BodyId> disks;
  for (int k = 0; k < n; ++k) {
    disks.push_back(w.add_disk({.position = {0.0, (2.0 * k + 1.0) * kRadius}, .radius = kRadius}));
  }
  const StepStats st = w.step();
  EXPECT_TRUE(st.converged);
  const double weight = w.mass(disks[0]) * kG;
  for (int k = 0; k < n; ++k) {
    const BodyId below = k == 0 ? floor : disks[static_cast<std::size_t>(k - 1)];
    EXPECT_NEAR(normal_force(w, below, disks[static_cast<std::size_t>(k)]), (n - k) * weight,
                1e-7 * n * weight)
        << "contact " << k;
  }
  return st.sweeps;
}

// Conjugate gradients where Gauss–Seidel crawls: the column's Delassus matrix is the 1D
// Laplacian (condition number ~ n²): the sweeps need of the order of n² iterations, while MPRGP
// on the n free normal rows (the frictionless tangential rows are fixed at zero) ends in at most
// n conjugate-gradient products in exact arithmetic. Both give the exact impulses.
TEST(SolverVariants, MprgpSolvesAFrictionlessColumnInAboutOneProductPerContact) {
  const int n = 20;
  SolverSettings mprgp;
  mprgp.acceleration = SolverAcceleration::mprgp;
  mprgp.tresca_sweeps = 1000;
  const int plain = sweeps_for_a_frictionless_column(n, {});
  const int accelerated = sweeps_for_a_frictionless_column(n, mprgp);
  // one sweep, at most n products (plus round-off slack), and the closing sweeps
  EXPECT_LE(accelerated, 1 + n + 5 + 3);
  EXPECT_GT(plain, 10 * accelerated);
}

// The Newton correction (M11d) on the same column: the n normal rows are the active set from
// the first sweep on, W_AA is the column's whole normal problem, so one correction after
// `newton_interval` = 2 sweeps lands on the exact impulses (to the regularisation δ = 10⁻¹², far
// below ε) and the next sweep confirms them: 3 sweeps, against thousands of plain Gauss–Seidel.
TEST(SolverVariants, NewtonCorrectionSolvesAFrictionlessColumnInOneStep) {
  const int n = 20;
  SolverSettings newton;
  newton.acceleration = SolverAcceleration::newton;
  newton.newton_interval = 2;
  newton.newton_regularisation = 1e-12;
  const int plain = sweeps_for_a_frictionless_column(n, {});
  const int accelerated = sweeps_for_a_frictionless_column(n, newton);
  EXPECT_LE(accelerated, 4);
  EXPECT_GT(plain, 100 * accelerated);
}

// The contact-law residual bounds the force error. A frictionless column of n disks resting on
// the floor, solved in one step from zero impulses (no warm start) with a fixed number of sweeps:
// the exact impulses are P_k = (n − k) m g Δt. Every contact stays compressive, so the iterate's
// residual is the natural map r = D⁻¹ (W P − b) of the linear problem W P = b (D = diag W) and
// the error obeys e = W⁻¹ D r: ‖e‖_∞ ≤ ‖W⁻¹ D‖_∞ ‖r‖_∞, with ‖W⁻¹ D‖_∞ computed here from the
// column's Delassus matrix. The change per sweep (SolveStats::residual) carries no such bound:
// after a few sweeps it is far below the relative force error.
// A column of n disks of radius kRadius standing on a floor at y = 0.
struct Column {
  BodyId floor;
  std::vector<BodyId> disks;
  // The normal force under disk k (from the floor or from disk k − 1).
  double load(const World& w, int k) const {
    const auto i = static_cast<std::size_t>(k);
    return normal_force(w, k == 0 ? floor : disks[i - 1], disks[i]);
  }
};
Column add_column(World& w, int n) {
  Column c{w.add_wall({.point = {0, 0}, .normal = {0, 1}}), {}};
  for (int k = 0; k < n; ++k) {
    c.disks.push_back(
        w.add_disk({.position = {0.0, (2.0 * k + 1.0) * kRadius}, .radius = kRadius}));
  }
  return c;
}

TEST(ContactLawResidual, BoundsTheForceErrorOfAColumnAtEverySweepCount) {
  const int n = 20;
  const double dt = 1e-2;
  // Delassus matrix of the column (rows: floor–disk 0, disk k−1 – disk k), in units of 1/m:
  // W_00 = 1, W_kk = 2 (k ≥ 1), W_k,k±1 = −1; D = diag(W). Solve W X = D column by column.
  std::vector<std::vector<double>> wd(n, std::vector<double>(n, 0.0));
  {
    std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
    for (int k = 0; k < n; ++k) {
      a[k][k] = k == 0 ? 1.0 : 2.0;
      if (k > 0) a[k][k - 1] = -1.0;
      if (k + 1 < n) a[k][k + 1] = -1.0;
    }
    for (int col = 0; col < n; ++col) {
      std::vector<std::vector<double>> m = a;
      std::vector<double> b(n, 0.0);
      b[col] = a[col][col];
      for (int c = 0; c < n; ++c) {
        for (int r = c + 1; r < n; ++r) {
          const double f = m[r][c] / m[c][c];
          for (int k = c; k < n; ++k) m[r][k] -= f * m[c][k];
          b[r] -= f * b[c];
        }
      }
      for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < n; ++k) s -= m[r][k] * wd[k][col];
        wd[r][col] = s / m[r][r];
      }
    }
  }
  double bound = 0.0;  // ‖W⁻¹ D‖_∞
  for (int r = 0; r < n; ++r) {
    double s = 0.0;
    for (int c = 0; c < n; ++c) s += std::abs(wd[r][c]);
    bound = std::max(bound, s);
  }
  double last_residual = 1e300;
  bool change_underestimates = false;
  for (const int sweeps : {1, 3, 10, 30, 100, 300, 1000}) {
    SCOPED_TRACE(sweeps);
    WorldSettings ws;
    ws.time_step = dt;
    ws.gravity = {0.0, -kG};
    ws.solver.warm_start = false;
    ws.solver.min_sweeps = ws.solver.max_sweeps = sweeps;
    ws.solver.order = SweepOrder::fixed;
    World w(ws);
    const Column col = add_column(w, n);
    const StepStats st = w.step();
    const double weight = w.mass(col.disks[0]) * kG;
    double error = 0.0, total = 0.0;
    for (int k = 0; k < n; ++k) {
      const double rn = col.load(w, k);
      error = std::max(error, std::abs(rn - (n - k) * weight));
      total += std::abs(rn);
    }
    // The residual is relative to the mean force of the step's rows.
    const double mean_force = total / n;
    const double residual_max = st.law_residual_max * mean_force;
    EXPECT_LE(error, bound * residual_max * (1.0 + 1e-9) + 1e-12 * weight);
    EXPECT_LE(st.law_residual_max, last_residual);
    last_residual = st.law_residual_max;
    if (error / mean_force > 100.0 * st.residual) change_underestimates = true;
  }
  EXPECT_TRUE(change_underestimates);
  EXPECT_LT(last_residual, 1e-3);  // Gauss–Seidel on a 20-disk column converges slowly
}

// solver.law_tolerance: a step that meets the change rule (M11) at a loose ε ends only once the
// contact-law residual (M11b) is within the law tolerance too, for every acceleration, and the
// force error of the column is then that of the law tolerance; without it the change rule stops
// the same step with a law residual above it.
TEST(ContactLawResidual, LawToleranceHoldsTheStepUntilTheResidualIsWithinIt) {
  const int n = 20;
  const double tau = 1e-4;
  for (const SolverAcceleration acc :
       {SolverAcceleration::none, SolverAcceleration::anderson, SolverAcceleration::tresca,
        SolverAcceleration::mprgp, SolverAcceleration::newton}) {
    SCOPED_TRACE(static_cast<int>(acc));
    double law_mean[2] = {0.0, 0.0};
    double force_error[2] = {0.0, 0.0};
    for (const int with_law : {0, 1}) {
      WorldSettings ws;
      ws.time_step = 1e-2;
      ws.gravity = {0.0, -kG};
      ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1};
      ws.solver.warm_start = false;
      ws.solver.tolerance = 1e-2;
      ws.solver.max_sweeps = 100000;
      ws.solver.order = SweepOrder::random_each_step;
      ws.solver.acceleration = acc;
      ws.solver.law_tolerance = with_law ? tau : 0.0;
      World w(ws);
      const Column col = add_column(w, n);
      const StepStats st = w.step();
      ASSERT_TRUE(st.converged);
      const double weight = w.mass(col.disks[0]) * kG;
      double error = 0.0;
      for (int k = 0; k < n; ++k) {
        const double rn = col.load(w, k);
        error = std::max(error, std::abs(rn - (n - k) * weight) / ((n - k) * weight));
      }
      law_mean[with_law] = st.law_residual_mean;
      force_error[with_law] = error;
    }
    EXPECT_GT(law_mean[0], tau);  // the change rule at ε = 10⁻² alone stops short of τ
    EXPECT_LE(law_mean[1], tau);
    EXPECT_LT(force_error[1], force_error[0]);
    EXPECT_LT(force_error[1], 0.05);
  }
}

// Same seed, same bits, for any thread count, with the accelerators too.
TEST(SolverVariants, AcceleratedStripsGiveTheSameBitsForAnyThreadCount) {
  for (const SolverAcceleration acc : {SolverAcceleration::anderson, SolverAcceleration::tresca,
                                       SolverAcceleration::mprgp, SolverAcceleration::newton}) {
    std::vector<std::vector<double>> ys;
    for (const int threads : {1, 2, 3}) {
      WorldSettings ws;
      ws.time_step = 1e-2;
      ws.gravity = {0.0, -kG};
      ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0};
      ws.solver.tolerance = 1e-6;
      ws.solver.method = SolverMethod::strips;
      ws.solver.acceleration = acc;
      ws.solver.threads = threads;
      ws.solver.rows_per_thread = 1;
      ws.solver.strip_rows = 8;
      World w(ws);
      w.add_wall({.point = {0, 0}, .normal = {0, 1}});
      std::vector<BodyId> disks;
      for (int k = 0; k < 30; ++k) {
        const double x = 1.1 * (k % 10) + 0.05 * (k / 10);
        const double y = 1.0 + 1.05 * (k / 10);
        disks.push_back(w.add_disk({.position = {x, y}, .radius = 0.5}));
      }
      for (int s = 0; s < 60; ++s) w.step();
      std::vector<double> y;
      for (const BodyId d : disks) y.push_back(w.position(d).y);
      ys.push_back(y);
    }
    EXPECT_EQ(ys[0], ys[1]);
    EXPECT_EQ(ys[0], ys[2]);
  }
}

}  // namespace
}  // namespace compacta
