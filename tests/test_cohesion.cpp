// Cohesion: a neck carries the attraction F_c until its gap reaches d_c (PHYSICS.md §4).
//
// With a neck the normal law is the shifted Signorini condition R̂_n = R_n + F_c ≥ 0, h' ≥ 0,
// R̂_n h' = 0, and the friction and rolling cones are shifted as well: |R_t| ≤ μ R̂_n,
// |T_r| ≤ μ_r r̄ R̂_n. So a neck holds any tension up to F_c, and a contact with R_n = 0 still
// resists shear up to μ F_c and bending up to μ_r r̄ F_c. A neck is carried in a step whose
// start gap is h < d_c; the first step that starts with h ≥ d_c has none (it broke there).
//
// Conventions (world.hpp): normal n from body a to body b (a is the wall for a wall contact),
// force_n > 0 compressive, so a tensile contact has force_n < 0; force_t along t = ẑ × n and
// torque_r act on b. Under constant forces implicit Euler gives v_k = v_0 + k Δt a exactly and
// x_k = x_0 + v_0 k Δt + a Δt² k(k+1)/2, so an opening gap is h_k = a Δt² k(k+1)/2: with
// N(a) = min{k : a Δt² k(k+1)/2 ≥ d_c} the neck acts in steps 1..N and breaks in step N + 1.
//
// Units: r = 0.5 and ρ = 2 (m = π/2), so a missing factor r or m shows; forces are given in
// units of the weight m g or of F_c.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 0.5;
constexpr double kDensity = 2.0;
constexpr double kMass = kDensity * std::numbers::pi * kRadius * kRadius;  // m = ρπr²
constexpr double kWeight = kMass * kG;
constexpr double kRange = 1e-3;  // d_c, the default cohesion range
constexpr double kTimeSteps[] = {1e-2, 1e-3};
// Tolerances, relative to the scene's scale (force, g Δt, length). The solver stops at a relative
// impulse change of 1e-12, which leaves errors of ~1e-10 in slowly converging chains, and gaps
// closed to round-off (~1e-16) feed back as forces m h/Δt² ~ 1e-10 m g: far below any error of
// the physics (a factor, a sign, a step), which is O(1).
constexpr double kForceTol = 1e-8;
constexpr double kMotionTol = 1e-9;

WorldSettings make_settings(double dt, Vec2 gravity, const Material& particles,
                            NeckFormation formation = NeckFormation::on_contact) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = gravity;
  ws.particle_material = particles;
  ws.neck_formation = formation;
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 5000;  // the cantilever's first step (from rest) needs ~2300
  return ws;
}

DiskDef disk_at(Vec2 x, Vec2 v = {}) {
  return {.position = x, .radius = kRadius, .density = kDensity, .velocity = v};
}

// The contact of the last step between a and b (in either order), if the pair was a candidate.
std::optional<ContactView> contact_between(const World& w, BodyId a, BodyId b) {
  for (const ContactView& c : w.contacts()) {
    if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) return c;
  }
  return std::nullopt;
}

// N(a): the number of steps during which a neck opening from h = 0 with the constant relative
// acceleration a is still carried (its start gap h_{k−1} < d_c); it breaks in step N + 1.
int steps_with_neck(double a, double dt) {
  double k = 0.0;
  while (a * dt * dt * k * (k + 1.0) / 2.0 < kRange) k += 1.0;
  // The threshold must not be a round-off question.
  EXPECT_GT(a * dt * dt * k * (k + 1.0) / 2.0, (1.0 + 1e-9) * kRange);
  return static_cast<int>(k);
}

// ---------------------------------------------------------------------------------------------
// Hanging chain: a cohesive ceiling y = 0 (normal −ŷ) and n touching disks hanging below it,
// centres at y_k = −r (2k + 1), necked at t = 0. Contact k (k = 0: ceiling–disk 0; k ≥ 1:
// disk k−1 – disk k) carries the weight below it: R_n = −(n − k) m g.

constexpr double kChainCohesion = 4.5 * kWeight;  // F_c/(m g) = 4.5 ⇒ n_c = ⌊4.5⌋ = 4
constexpr int kChainCritical = 4;

struct Chain {
  Chain(double dt, int n, double wall_cohesion)
      : world(make_settings(dt, {0.0, -kG}, {.cohesion_force = kChainCohesion})) {
    ceiling = world.add_wall({.point = {0.0, 0.0},
                              .normal = {0.0, -1.0},
                              .material = {.cohesion_force = wall_cohesion}});
    for (int k = 0; k < n; ++k) disks.push_back(world.add_disk(disk_at({0.0, y0(k)})));
    EXPECT_EQ(world.form_necks(1e-9), static_cast<std::uint64_t>(n));
  }
  static double y0(int k) { return -kRadius * (2.0 * k + 1.0); }
  // Contact k from the top: k = 0 the ceiling, k ≥ 1 between disks k−1 and k.
  ContactView contact(int k) const {
    const auto c = k == 0 ? contact_between(world, ceiling, disks[0])
                          : contact_between(world, disks[k - 1], disks[k]);
    EXPECT_TRUE(c.has_value()) << "contact " << k;
    return c.value_or(ContactView{});
  }
  int size() const { return static_cast<int>(disks.size()); }

  World world;
  BodyId ceiling;
  std::vector<BodyId> disks;
};

// Steps a chain that must hold: no motion, and contact k carries R_n = −(n − k) m g.
void expect_chain_holds(Chain& s, int steps) {
  const int n = s.size();
  const double dt = s.world.settings().time_step;
  int failures = 0;
  for (int step = 1; step <= steps && failures < 5; ++step) {
    s.world.step();
    bool ok = s.world.last_step().converged && s.world.last_step().necks_broken == 0;
    for (int k = 0; k < n; ++k) {
      const ContactView c = s.contact(k);
      ok = ok && std::abs(c.force_n + (n - k) * kWeight) <= kForceTol * n * kWeight && c.neck &&
           (c.state & kClosed) != 0;
      ok = ok && std::abs(s.world.position(s.disks[k]).y - Chain::y0(k)) <= kMotionTol * kRadius &&
           std::abs(s.world.velocity(s.disks[k]).y) <= kMotionTol * kG * dt;
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "n = " << n << ", step " << step
                    << ": ceiling R_n = " << s.contact(0).force_n << " (expected " << -n * kWeight
                    << "), bottom y = " << s.world.position(s.disks[n - 1]).y << " (expected "
                    << Chain::y0(n - 1) << "), bottom v = " << s.world.velocity(s.disks[n - 1]).y;
    }
  }
  EXPECT_EQ(s.world.run_stats().necks_broken, 0u);
  EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
}

// Steps a chain whose contact `breaking` is critical: the disks below it (M = (n − breaking) m)
// fall away with a = g − F_c/M while that neck still pulls (steps 1..N), the neck breaks in step
// N + 1, then they fall freely (a = g). The disks above stay put. Inside the falling part the
// tensions are R_n = −(n − k) m (g − a) = −(n − k) F_c/(n − breaking) while the neck pulls, and
// 0 in free fall; at the breaking contact R_n = −F_c (open at the cohesive bound), then 0.
void expect_chain_breaks_at(Chain& s, int breaking, int free_fall_steps) {
  const int n = s.size();
  const double dt = s.world.settings().time_step;
  const double below = (n - breaking) * kMass;
  const double a = kG - kChainCohesion / below;
  ASSERT_GT(a, 0.0);
  const int n_neck = steps_with_neck(a, dt);
  int failures = 0;
  for (int step = 1; step <= n_neck + free_fall_steps && failures < 5; ++step) {
    s.world.step();
    const bool pulling = step <= n_neck;
    const double v = pulling ? -step * a * dt : -n_neck * a * dt - (step - n_neck) * kG * dt;
    const std::uint64_t broken = step == n_neck + 1 ? 1u : 0u;
    // (Free-fall steps are not asked to converge here: see
    // NeckedChainInFreeFallConvergesWithoutSweepingToTheCap.)
    bool ok =
        (!pulling || s.world.last_step().converged) && s.world.last_step().necks_broken == broken;
    for (int k = 0; k < n; ++k) {
      const double vk = k < breaking ? 0.0 : v;
      ok = ok && std::abs(s.world.velocity(s.disks[k]).y - vk) <= kMotionTol * kG * dt * step;
    }
    for (int k = breaking + 1; k < n; ++k) {
      const double tension = pulling ? (n - k) * kChainCohesion / (n - breaking) : 0.0;
      ok = ok && std::abs(s.contact(k).force_n + tension) <= kForceTol * kChainCohesion &&
           s.contact(k).neck;
    }
    // Above the break the disks hang still: contact k carries the (breaking − k) disks below
    // it, plus F_c while the torn neck still pulls.
    for (int k = 0; k < breaking; ++k) {
      const double tension = (breaking - k) * kWeight + (pulling ? kChainCohesion : 0.0);
      ok = ok && std::abs(s.contact(k).force_n + tension) <= kForceTol * kChainCohesion &&
           s.contact(k).neck;
    }
    if (pulling || step == n_neck + 1) {
      const ContactView c = s.contact(breaking);
      ok = ok && c.neck == pulling && c.state == kOpen &&
           std::abs(c.force_n + (pulling ? kChainCohesion : 0.0)) <= kForceTol * kChainCohesion;
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "n = " << n << ", step " << step << " (neck expected to break in step "
                    << n_neck + 1 << "): bottom v = " << s.world.velocity(s.disks[n - 1]).y
                    << " (expected " << v << "), necks broken " << s.world.last_step().necks_broken
                    << ", breaking contact R_n = " << s.contact(breaking).force_n;
    }
  }
  // The torn contact has opened beyond d_c without a neck; every other neck remains.
  const double gap = breaking == 0 ? -s.world.position(s.disks[0]).y - kRadius
                                   : s.world.position(s.disks[breaking - 1]).y -
                                         s.world.position(s.disks[breaking]).y - 2.0 * kRadius;
  EXPECT_GT(gap, kRange);
  EXPECT_EQ(s.world.run_stats().necks_broken, 1u);
  for (const ContactView& c : s.world.contacts()) {
    const bool torn =
        breaking == 0 ? c.a == s.ceiling : c.a == s.disks[breaking - 1] && c.b == s.disks[breaking];
    EXPECT_EQ(c.neck, !torn);
    if (torn) {
      EXPECT_GE(c.gap, kRange);
    }
  }
}

// F_c on the ceiling = F_c between disks, F_c/(m g) = 4.5: every contact holds its weight below,
// |R_n| = (n − k) m g ≤ n m g ≤ F_c, for all n ≤ n_c = 4; the chain does not move.
TEST(HangingChain, HoldsUpToCriticalLengthWithTensionOfTheWeightBelow) {
  for (const double dt : kTimeSteps) {
    for (int n = 1; n <= kChainCritical; ++n) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", n " << n);
      Chain s(dt, n, kChainCohesion);
      expect_chain_holds(s, 300);
    }
  }
}

// n = n_c + 1 = 5: the ceiling contact would need 5 m g > F_c = 4.5 m g and tears; the whole
// chain falls with a = g − F_c/(5 m) = 0.1 g while the ceiling neck pulls, its disk–disk necks
// carrying −(5 − k) F_c/5, the ceiling neck breaks in step N(a) + 1, then free fall, and the
// chain stays whole (4 necks left).
TEST(HangingChain, OneDiskBeyondCriticalTearsOffAtTheCeiling) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Chain s(dt, kChainCritical + 1, kChainCohesion);
    expect_chain_breaks_at(s, 0, static_cast<int>(std::lround(0.05 / dt)));
  }
}

// Ceiling F_c = 3 F_c of the disks: the first disk–disk contact, tension (n − 1) m g, is the
// critical one; the ceiling carries n m g ≤ 3 F_c. n = 5 (4 m g ≤ 4.5 m g) holds; n = 6 tears
// exactly at contact 1: disks 1..5 fall with a = g − F_c/(5 m) = 0.1 g, disk 0 stays attached
// with the ceiling tension m g + F_c while the torn neck pulls, m g afterwards.
TEST(HangingChain, StrongCeilingMovesTheBreakToTheFirstDiskNeck) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Chain s(dt, kChainCritical + 1, 3.0 * kChainCohesion);
      expect_chain_holds(s, 300);
    }
    Chain s(dt, kChainCritical + 2, 3.0 * kChainCohesion);
    expect_chain_breaks_at(s, 1, static_cast<int>(std::lround(0.05 / dt)));
    EXPECT_NEAR(s.contact(0).force_n, -kWeight, kForceTol * kWeight);
    EXPECT_TRUE(s.contact(0).neck);
    EXPECT_NEAR(s.world.position(s.disks[0]).y, Chain::y0(0), kMotionTol * kRadius);
  }
}

// A torn chain in free fall (here 5 necked disks, no ceiling) carries no force: every disk falls
// freely, y_k = y_0 − g Δt² k(k+1)/2, and every impulse is zero up to round-off. That is a
// converged solution, and the solver must stop on it instead of sweeping to the cap: the relative
// stopping rule Σ|ΔR| ≤ ε Σ|R| needs an absolute floor when Σ|R| is round-off (PHYSICS.md §5).
TEST(HangingChain, NeckedChainInFreeFallConvergesWithoutSweepingToTheCap) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    World w(make_settings(dt, {0.0, -kG}, {.cohesion_force = kChainCohesion}));
    std::vector<BodyId> disks;
    for (int k = 0; k < 5; ++k) disks.push_back(w.add_disk(disk_at({0.0, Chain::y0(k)})));
    EXPECT_EQ(w.form_necks(1e-9), 4u);
    const int steps = 10;
    for (int step = 1; step <= steps; ++step) {
      w.step();
      for (const ContactView& c : w.contacts()) {
        ASSERT_TRUE(c.neck) << "step " << step;
        ASSERT_NEAR(c.force_n, 0.0, kForceTol * kChainCohesion) << "step " << step;
      }
    }
    const double fall = kG * dt * dt * steps * (steps + 1.0) / 2.0;
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(w.position(disks[k]).y, Chain::y0(k) - fall, kMotionTol * kRadius);
    }
    EXPECT_EQ(w.run_stats().steps_at_cap, 0u)
        << "of " << steps << " steps; largest residual " << w.run_stats().max_residual;
    EXPECT_LT(w.run_stats().max_sweeps_in_a_step, 100);
  }
}

// ---------------------------------------------------------------------------------------------
// Horizontal cantilever: a cohesive wall x = 0 (normal +x̂) and n touching disks in a row, centres
// at x_j = r (2j + 1), y = 0, under gravity; wall and disks share one material. All normals are
// +x̂, so t = +ŷ. Statics of the part beyond contact k (contact point x = 2 r k; k = 0 the wall):
//   Σ F_y = 0:            R_t = (n − k) m g                        (shear, upward on the part),
//   Σ M about the point:  T_r = m g Σ_{j≥k} (x_j − 2 r k) = m g r Σ_{i<n−k} (2i + 1)
//                             = (n − k)² m g r                     (bending moment),
//   Σ F_x = 0:            R_n = 0, so R̂_n = F_c:
// the cantilever stands only through the shifted cones, and the wall contact is critical:
// stable while n m g ≤ μ F_c and n² m g r ≤ μ_r r F_c (r̄ = r for the wall and for equal disks).

// Rolling-critical: μ F_c = 10 m g, μ_r r F_c = 12 m g r ⇒ n_c = 3 (9 ≤ 12 < 16).
constexpr Material kBending{
    .friction = 1.0, .rolling_friction = 1.2, .cohesion_force = 10.0 * kWeight};
// Shear-critical: μ F_c = 3.5 m g, μ_r r F_c = 20 m g r ⇒ n_c = 3 (3 ≤ 3.5 < 4).
constexpr Material kShear{
    .friction = 0.35, .rolling_friction = 2.0, .cohesion_force = 10.0 * kWeight};
constexpr int kCantileverCritical = 3;

struct Cantilever {
  Cantilever(double dt, int n, const Material& m) : world(make_settings(dt, {0.0, -kG}, m)) {
    wall = world.add_wall({.point = {0.0, 0.0}, .normal = {1.0, 0.0}, .material = m});
    for (int j = 0; j < n; ++j) disks.push_back(world.add_disk(disk_at({x0(j), 0.0})));
    const std::uint64_t necks = m.cohesion_force > 0.0 ? static_cast<std::uint64_t>(n) : 0u;
    EXPECT_EQ(world.form_necks(1e-9), necks);
  }
  static double x0(int j) { return kRadius * (2.0 * j + 1.0); }
  ContactView contact(int k) const {
    const auto c = k == 0 ? contact_between(world, wall, disks[0])
                          : contact_between(world, disks[k - 1], disks[k]);
    EXPECT_TRUE(c.has_value()) << "contact " << k;
    return c.value_or(ContactView{});
  }
  int size() const { return static_cast<int>(disks.size()); }
  BodyId tip() const { return disks.back(); }

  World world;
  BodyId wall;
  std::vector<BodyId> disks;
};

// n = n_c = 3, for both materials: no motion over 500 steps, and at contact k the forces of
// statics, R_n = 0, R_t = (n − k) m g, T_r = (n − k)² m g r, stick and locked.
TEST(Cantilever, HoldsAtCriticalLengthWithShearAndMomentOfStatics) {
  for (const double dt : kTimeSteps) {
    for (const Material& m : {kBending, kShear}) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", mu " << m.friction);
      Cantilever s(dt, kCantileverCritical, m);
      const int n = s.size();
      int failures = 0;
      for (int step = 1; step <= 500 && failures < 5; ++step) {
        s.world.step();
        bool ok = s.world.last_step().converged;
        for (int k = 0; k < n; ++k) {
          const ContactView c = s.contact(k);
          const double shear = (n - k) * kWeight;
          const double moment = (n - k) * (n - k) * kWeight * kRadius;
          const double tol = kForceTol * n * n * kWeight;
          ok = ok && std::abs(c.force_n) <= tol && std::abs(c.force_t - shear) <= tol &&
               std::abs(c.torque_r - moment) <= tol * kRadius && c.neck && c.state == kClosed;
          const BodyId d = s.disks[k];
          ok = ok && std::abs(s.world.position(d).x - Cantilever::x0(k)) <= kMotionTol * kRadius &&
               std::abs(s.world.position(d).y) <= kMotionTol * kRadius &&
               std::abs(s.world.angle(d)) <= kMotionTol;
        }
        if (!ok) {
          ++failures;
          const ContactView c = s.contact(0);
          ADD_FAILURE() << "step " << step << ": wall R_n = " << c.force_n
                        << ", R_t = " << c.force_t << " (expected " << n * kWeight
                        << "), T_r = " << c.torque_r << " (expected " << n * n * kWeight * kRadius
                        << "), state " << int{c.state}
                        << ", tip y = " << s.world.position(s.tip()).y;
        }
      }
      EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
    }
  }
}

// n = n_c + 1 = 4 with the rolling-critical material: the wall would need T_r = 16 m g r >
// μ_r r F_c = 12 m g r, so the wall contact rolls at its bound while sticking (u_t = 0). From rest
// the locked row turns about the wall contact point P: with I_P = m r² Σ_j (1/2 + (2j+1)²) = 86 m
// r²,
//   I_P α = μ_r r F_c − n² m g r  ⇒  α = −4 g/(86 r),
// so after the first step ω_j = α Δt and v_y,j = α (2j + 1) r Δt, v_x = 0 (no centripetal term
// yet), with T_r = μ_r r F_c and R_t = n m g + m Σ_j a_y,j at the wall. Then the tip falls
// noticeably (by more than r within t = 0.8).
TEST(Cantilever, OneDiskLongerRollsOffTheWall) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Cantilever s(dt, kCantileverCritical + 1, kBending);
    const int n = s.size();
    double inertia_p = 0.0;  // I_P / (m r²)
    double lever = 0.0;      // Σ_j (2j + 1) = n²
    for (int j = 0; j < n; ++j) {
      inertia_p += 0.5 + (2.0 * j + 1.0) * (2.0 * j + 1.0);
      lever += 2.0 * j + 1.0;
    }
    ASSERT_DOUBLE_EQ(inertia_p, 86.0);
    const double bound = kBending.rolling_friction * kRadius * kBending.cohesion_force;
    const double alpha =
        (bound - lever * kWeight * kRadius) / (inertia_p * kMass * kRadius * kRadius);
    ASSERT_LT(alpha, 0.0);
    s.world.step();
    EXPECT_TRUE(s.world.last_step().converged);
    for (int j = 0; j < n; ++j) {
      SCOPED_TRACE(j);
      const double scale = kG * dt * n;
      EXPECT_NEAR(s.world.velocity(s.disks[j]).y, alpha * (2.0 * j + 1.0) * kRadius * dt,
                  kMotionTol * scale);
      EXPECT_NEAR(s.world.velocity(s.disks[j]).x, 0.0, kMotionTol * scale);
      EXPECT_NEAR(s.world.angular_velocity(s.disks[j]), alpha * dt, kMotionTol * scale / kRadius);
    }
    const ContactView c = s.contact(0);
    EXPECT_NEAR(c.torque_r, bound, kForceTol * bound);
    EXPECT_NEAR(c.force_t, n * kWeight + kMass * alpha * kRadius * lever, kForceTol * n * kWeight);
    EXPECT_NEAR(c.force_n, 0.0, kForceTol * n * kWeight);
    EXPECT_EQ(c.state, kClosed | kRolling);
    const int steps = static_cast<int>(std::lround(0.8 / dt));
    for (int step = 2; step <= steps; ++step) s.world.step();
    EXPECT_LT(s.world.position(s.tip()).y, -kRadius);
  }
}

// The same rolling-critical cantilever at n = n_c but with F_c = 0: no neck, R̂_n = R_n = 0, so
// neither friction nor rolling friction can act, and every disk falls freely from the first step:
// y_k = −g Δt² k(k+1)/2 exactly.
TEST(Cantilever, WithoutCohesionFallsFreely) {
  Material m = kBending;
  m.cohesion_force = 0.0;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Cantilever s(dt, kCantileverCritical, m);
    const int steps = 50;
    for (int step = 1; step <= steps; ++step) s.world.step();
    const double y = -kG * dt * dt * steps * (steps + 1.0) / 2.0;
    for (int j = 0; j < s.size(); ++j) {
      EXPECT_NEAR(s.world.position(s.disks[j]).y, y, 1e-12 * std::abs(y));
      EXPECT_NEAR(s.world.position(s.disks[j]).x, Cantilever::x0(j), 1e-12);
      EXPECT_NEAR(s.world.angular_velocity(s.disks[j]), 0.0, 1e-12);
    }
    EXPECT_EQ(s.world.run_stats().necks_formed, 0u);
  }
}

// n = n_c + 1 = 4 with the shear-critical material: the wall would need R_t = 4 m g > μ F_c =
// 3.5 m g. The row slides down the wall as one block, R_t = μ R̂_n = μ F_c (the cone shifted by
// cohesion, R_n = 0): a = g − μ F_c/(n m) = g/8, v_k = −k a Δt, without turning, since the
// moment n² m (g − a) r = 14 m g r stays below μ_r r F_c = 20 m g r.
TEST(Cantilever, SlidesDownTheWallWhenShearExceedsShiftedFrictionCone) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Cantilever s(dt, kCantileverCritical + 1, kShear);
    const int n = s.size();
    const double a = kG - kShear.friction * kShear.cohesion_force / (n * kMass);
    const int steps = static_cast<int>(std::lround(0.3 / dt));
    int failures = 0;
    for (int step = 1; step <= steps && failures < 5; ++step) {
      s.world.step();
      const double v = -step * a * dt;
      bool ok = s.world.last_step().converged;
      for (int j = 0; j < n; ++j) {
        const BodyId d = s.disks[j];
        ok = ok && std::abs(s.world.velocity(d).y - v) <= kMotionTol * kG * dt * step &&
             std::abs(s.world.velocity(d).x) <= kMotionTol * kG * dt &&
             std::abs(s.world.angular_velocity(d)) <= kMotionTol * kG * dt * step / kRadius;
      }
      const ContactView c = s.contact(0);
      const double moment = n * n * kMass * (kG - a) * kRadius;
      const double tol = kForceTol * n * n * kWeight;
      ok = ok && std::abs(c.force_t - kShear.friction * kShear.cohesion_force) <= tol &&
           std::abs(c.torque_r - moment) <= tol * kRadius && std::abs(c.force_n) <= tol &&
           c.state == (kClosed | kSliding) && c.neck;
      if (!ok) {
        ++failures;
        ADD_FAILURE() << "step " << step << ": tip v_y = " << s.world.velocity(s.tip()).y
                      << " (expected " << v << "), w = " << s.world.angular_velocity(s.tip())
                      << ", wall R_t = " << c.force_t << " (expected "
                      << kShear.friction * kShear.cohesion_force << "), T_r = " << c.torque_r
                      << " (expected " << moment << "), state " << int{c.state};
      }
    }
    const double y = -a * dt * dt * steps * (steps + 1.0) / 2.0;
    EXPECT_NEAR(s.world.position(s.tip()).y, y, 1e-9 * std::abs(y));
  }
}

// ---------------------------------------------------------------------------------------------
// A disk necked to a cohesive floor y = 0 (normal +ŷ, F_c = 1), no gravity, pulled up by a
// constant force F.

constexpr double kFloorCohesion = 1.0;

struct Pull {
  Pull(double dt, double pull) : world(make_settings(dt, {}, {})), force(pull) {
    floor = world.add_wall({.point = {0.0, 0.0},
                            .normal = {0.0, 1.0},
                            .material = {.cohesion_force = kFloorCohesion}});
    disk = world.add_disk(disk_at({0.0, kRadius}));
    EXPECT_EQ(world.form_necks(1e-9), 1u);
    world.set_external_force(disk, {0.0, force});
  }
  ContactView contact() const {
    const auto c = contact_between(world, floor, disk);
    EXPECT_TRUE(c.has_value());
    return c.value_or(ContactView{});
  }

  World world;
  BodyId floor, disk;
  double force;
};

// F = 0.9 F_c < F_c: the neck holds, the disk stays on the floor, R_n = −F every step.
TEST(CohesivePull, BelowCohesionForceHoldsWithTensionEqualToPull) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Pull s(dt, 0.9 * kFloorCohesion);
    for (int step = 1; step <= 500; ++step) {
      s.world.step();
      const ContactView c = s.contact();
      ASSERT_NEAR(c.force_n, -s.force, 1e-12 * s.force) << "step " << step;
      ASSERT_TRUE(c.neck && c.state == kClosed) << "step " << step;
      ASSERT_NEAR(s.world.position(s.disk).y, kRadius, 1e-14) << "step " << step;
    }
    EXPECT_EQ(s.world.run_stats().necks_broken, 0u);
  }
}

// F = 1.5 F_c > F_c: while the neck pulls (start gap < d_c) the disk accelerates with
// a = (F − F_c)/m, v_k = k a Δt, y_k = r + a Δt² k(k+1)/2, the contact open at the bound
// R_n = −F_c; the neck breaks in step N(a) + 1 (necks_broken = 1 in that step only), then
// a = F/m with R_n = 0. The tension never exceeds F_c.
TEST(CohesivePull, AboveCohesionForceAcceleratesByExcessThenBreaksAtRange) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Pull s(dt, 1.5 * kFloorCohesion);
    const double a_neck = (s.force - kFloorCohesion) / kMass;
    const double a_free = s.force / kMass;
    const int n_neck = steps_with_neck(a_neck, dt);
    const int steps = n_neck + 50;
    double max_tension = 0.0;
    for (int step = 1; step <= steps; ++step) {
      s.world.step();
      const bool pulling = step <= n_neck;
      // Once the disk is beyond the alert distance the pair leaves the contact list.
      const auto found = contact_between(s.world, s.floor, s.disk);
      ASSERT_TRUE(found.has_value() || step > n_neck + 1) << "step " << step;
      const ContactView c = found.value_or(ContactView{});
      max_tension = std::max(max_tension, -c.force_n);
      const double v =
          pulling ? step * a_neck * dt : n_neck * a_neck * dt + (step - n_neck) * a_free * dt;
      const double j = step - n_neck;  // steps after the break
      const double y = pulling ? kRadius + a_neck * dt * dt * step * (step + 1.0) / 2.0
                               : kRadius + a_neck * dt * dt * n_neck * (n_neck + 1.0) / 2.0 +
                                     n_neck * a_neck * dt * dt * j +
                                     a_free * dt * dt * j * (j + 1.0) / 2.0;
      ASSERT_NEAR(s.world.velocity(s.disk).y, v, 1e-12 * a_free * dt * step) << "step " << step;
      ASSERT_NEAR(s.world.position(s.disk).y, y, 1e-13) << "step " << step;
      ASSERT_EQ(s.world.last_step().necks_broken, step == n_neck + 1 ? 1u : 0u) << "step " << step;
      ASSERT_EQ(c.neck, pulling) << "step " << step;
      ASSERT_EQ(c.state, kOpen) << "step " << step;
      ASSERT_NEAR(c.force_n, pulling ? -kFloorCohesion : 0.0, 1e-12 * kFloorCohesion)
          << "step " << step;
    }
    EXPECT_LE(max_tension, kFloorCohesion * (1.0 + 1e-12));
    EXPECT_EQ(s.world.run_stats().necks_broken, 1u);
  }
}

// ---------------------------------------------------------------------------------------------
// Neck formation (NeckFormation::on_contact): two free disks of F_c = 1 in the particle material,
// no gravity, along the x axis.

constexpr double kParticleCohesion = 1.0;

// Disks approaching at ±v_0 = ±0.01 from a gap of 0.012345: the perfectly inelastic impact stops
// both (momentum 0) and, the pair being held closed under compression, forms a neck. Then pulls
// F = 0.9 F_c apart: the neck holds, R_n = −F, no separation; with F = 1.1 F_c it opens, each
// disk accelerating outward with (F − F_c)/m.
TEST(NeckFormation, ImpactFormsNeckThatResistsPullBelowCohesionForce) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    World w(make_settings(dt, {}, {.cohesion_force = kParticleCohesion}));
    const double v0 = 0.01;
    const BodyId left = w.add_disk(disk_at({0.0, 0.0}, {v0, 0.0}));
    const BodyId right = w.add_disk(disk_at({2.0 * kRadius + 0.012345, 0.0}, {-v0, 0.0}));
    EXPECT_EQ(w.form_necks(1e-9), 0u);  // apart: no neck yet
    const int approach = static_cast<int>(std::ceil(0.012345 / (2.0 * v0 * dt)));
    for (int step = 1; step < approach; ++step) {
      w.step();
      ASSERT_EQ(w.run_stats().necks_formed, 0u) << "step " << step;
      ASSERT_NEAR(w.velocity(left).x, v0, 1e-15) << "step " << step;
    }
    // Impact step (closes the gap, R_n > 0) and one more (stops the remainder).
    w.step();
    w.step();
    EXPECT_EQ(w.run_stats().necks_formed, 1u);
    const std::optional<ContactView> c = contact_between(w, left, right);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->neck);
    EXPECT_NEAR(c->gap, 0.0, 1e-12);
    EXPECT_NEAR(w.velocity(left).x, 0.0, kMotionTol * v0);
    EXPECT_NEAR(w.velocity(right).x, 0.0, kMotionTol * v0);
    const double x_left = w.position(left).x;

    const double hold = 0.9 * kParticleCohesion;
    w.set_external_force(left, {-hold, 0.0});
    w.set_external_force(right, {hold, 0.0});
    for (int step = 1; step <= 300; ++step) {
      w.step();
      const ContactView p = contact_between(w, left, right).value_or(ContactView{});
      ASSERT_TRUE(p.neck) << "step " << step;
      ASSERT_NEAR(p.force_n, -hold, kForceTol * hold) << "step " << step;
      ASSERT_NEAR(w.position(right).x - w.position(left).x, 2.0 * kRadius, 1e-12);
    }
    EXPECT_NEAR(w.position(left).x, x_left, kMotionTol * kRadius);

    const double tear = 1.1 * kParticleCohesion;
    w.set_external_force(left, {-tear, 0.0});
    w.set_external_force(right, {tear, 0.0});
    w.step();
    const double dv = (tear - kParticleCohesion) * dt / kMass;
    EXPECT_NEAR(w.velocity(left).x, -dv, kMotionTol * dv);
    EXPECT_NEAR(w.velocity(right).x, dv, kMotionTol * dv);
    EXPECT_NEAR(contact_between(w, left, right).value_or(ContactView{}).force_n, -kParticleCohesion,
                kForceTol * kParticleCohesion);
  }
}

// A near miss: the right disk approaches the resting left one at v_0 = 0.01 from a gap of 0.0105,
// decelerated by a constant outward force F = m a, a = v_0²/(2 · 0.01), so that it turns back at
// a gap of about d_c/2 < d_c without touching (discretely min gap d_c/2 + v_0 Δt/2).
struct NearMiss {
  static constexpr double kV0 = 0.01;
  static constexpr double kGap0 = 0.0105;
  static constexpr double kDecel = kV0 * kV0 / (2.0 * 0.01);

  NearMiss(double dt, NeckFormation formation)
      : world(make_settings(dt, {}, {.cohesion_force = kParticleCohesion}, formation)) {
    left = world.add_disk(disk_at({0.0, 0.0}));
    right = world.add_disk(disk_at({2.0 * kRadius + kGap0, 0.0}, {-kV0, 0.0}));
    world.set_external_force(right, {kMass * kDecel, 0.0});
  }
  double gap() const { return world.position(right).x - world.position(left).x - 2.0 * kRadius; }
  // The unperturbed trajectory: x_k = x_0 − v_0 k Δt + a Δt² k(k+1)/2.
  double free_x(int k) const {
    const double dt = world.settings().time_step;
    return 2.0 * kRadius + kGap0 - kV0 * k * dt + kDecel * dt * dt * k * (k + 1.0) / 2.0;
  }

  World world;
  BodyId left, right;
};

// on_contact: the pair comes within d_c but never touches, so it gets no neck and feels no force:
// the right disk follows the force-free trajectory exactly and the left one never moves.
TEST(NeckFormation, NearMissWithinRangeFeelsNoForceWithoutContact) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    NearMiss s(dt, NeckFormation::on_contact);
    EXPECT_EQ(s.world.form_necks(1e-9), 0u);
    const int steps = static_cast<int>(std::lround(4.0 / dt));  // turns back at t = 2
    double min_gap = s.gap();
    for (int step = 1; step <= steps; ++step) {
      s.world.step();
      min_gap = std::min(min_gap, s.gap());
      ASSERT_NEAR(s.world.position(s.right).x, s.free_x(step), 1e-12) << "step " << step;
      ASSERT_EQ(s.world.velocity(s.left).x, 0.0) << "step " << step;
      const auto c = contact_between(s.world, s.left, s.right);
      if (c) {
        ASSERT_FALSE(c->neck) << "step " << step;
        ASSERT_EQ(c->force_n, 0.0) << "step " << step;
      }
    }
    EXPECT_GT(min_gap, 0.0);
    EXPECT_LT(min_gap, 0.6 * kRange);
    EXPECT_EQ(s.world.run_stats().necks_formed, 0u);
    EXPECT_EQ(s.world.position(s.left).x, 0.0);
  }
}

// within_range: the same near miss is cohesive as soon as the start gap is below d_c. In that step
// F_c pulls the still open pair together: the left disk gains v = F_c Δt/m (toward the right
// one); the right one (F_c ≫ m a) is captured, and the pair ends touching, necked, in tension
// below F_c (the outward force m a is shared).
TEST(NeckFormation, WithinRangeModeCapturesNearMiss) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    NearMiss s(dt, NeckFormation::within_range);
    const int steps = static_cast<int>(std::lround(4.0 / dt));
    bool entered = false;
    for (int step = 1; step <= steps; ++step) {
      const bool in_range = s.gap() < kRange;
      s.world.step();
      if (in_range && !entered) {
        entered = true;
        EXPECT_NEAR(s.world.velocity(s.left).x, kParticleCohesion * dt / kMass, 1e-12)
            << "step " << step;
        const std::optional<ContactView> c = contact_between(s.world, s.left, s.right);
        ASSERT_TRUE(c.has_value());
        EXPECT_TRUE(c->neck);
        EXPECT_EQ(c->state, kOpen);
        EXPECT_NEAR(c->force_n, -kParticleCohesion, 1e-12);
      } else if (!entered) {
        ASSERT_EQ(s.world.velocity(s.left).x, 0.0) << "step " << step;
      }
    }
    ASSERT_TRUE(entered);
    const std::optional<ContactView> c = contact_between(s.world, s.left, s.right);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->neck);
    EXPECT_NEAR(s.gap(), 0.0, 1e-12);
    EXPECT_TRUE(c->state & kClosed);
    EXPECT_GE(c->force_n, -kParticleCohesion);
    EXPECT_NEAR(c->force_n, -0.5 * kMass * NearMiss::kDecel, 1e-9);
  }
}

}  // namespace
}  // namespace compacta
