// Cohesion in the 3D engine World3 (src/world_3d.hpp): a neck carries the attraction F_c until
// its gap reaches d_c, and shifts the cones, |R_t| ≤ μ R̂_n, |T_r| ≤ μ_r r̄ R̂_n,
// |T_o| ≤ μ_o r̄ R̂_n with R̂_n = R_n + F_c; RollingLaw::neck bounds T_r (and T_o) by
// μ r̄ min(R̂_n, F_c) on necked contacts, 0 without a neck. Scenes: a sphere pulled off a plane,
// a neck formed by an impact, a hanging chain, a horizontal cantilever (also along z and a
// diagonal, the bending axis turning with it), and a pushed cantilever that tells the two
// rolling laws apart.
//
// Conventions (world_3d.hpp): the normal points from a to b, R_n > 0 is compressive (a tensile
// neck has R_n < 0), R_t, T_r and T_o act on b. Under constant forces implicit Euler gives
// v_k = v_0 + k Δt a exactly and x_k = x_0 + v_0 k Δt + a Δt² k(k+1)/2, so an opening gap is
// h_k = a Δt² k(k+1)/2: with N(a) = min{k : a Δt² k(k+1)/2 ≥ d_c} the neck acts in steps 1..N
// and breaks in step N + 1.
//
// Tolerances, relative to the scene's scale (force m g or F_c, g Δt, r): the solver stops at a
// relative impulse change of 1e-12, which leaves errors ~1e-9 in the slowly converging chains;
// gaps closed to round-off (~1e-16) feed back as forces m h/Δt² ~ 1e-10 m g. Both are far below
// any error of the physics (a factor, a sign, a step), which is O(1).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "world_3d.hpp"
#include "world_3d_support.hpp"

namespace compacta {
namespace {

using namespace test3;

constexpr double kRange = 1e-3;  // d_c, the default cohesion range
constexpr double kTimeSteps[] = {1e-2, 1e-3};
constexpr double kForceTol = 1e-7;
constexpr double kMotionTol = 1e-8;

// ε = 1e-12 (as the 2D cohesion tests): the chains converge slowly (a rate close to 1 per sweep),
// and the stopping rule Σ|ΔR| ≤ ε Σ|R| leaves errors ~ε/(1 − rate): at ε = 1e-10 the sliding
// cantilever's velocities were off by 3e-7 relative, at 1e-12 by ~1e-9.
WorldSettings cohesive_settings(double dt, double gravity_y, const Material& particles) {
  WorldSettings ws = settings_3d(dt, gravity_y, particles);
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 50000;
  return ws;
}

// N(a): the steps during which a neck opening from h = 0 with the constant relative
// acceleration a is still carried (its start gap h_{k−1} < d_c); it breaks in step N + 1.
int steps_with_neck(double a, double dt) {
  double k = 0.0;
  while (a * dt * dt * k * (k + 1.0) / 2.0 < kRange) k += 1.0;
  EXPECT_GT(a * dt * dt * k * (k + 1.0) / 2.0, (1.0 + 1e-9) * kRange);  // not a round-off call
  return static_cast<int>(k);
}

// ---------------------------------------------------------------------------------------------
// A sphere necked to a cohesive horizontal plane (F_c = 1), no gravity, pulled up by F.

constexpr double kFloorCohesion = 1.0;

struct Pull {
  explicit Pull(double dt, double pull) : world(cohesive_settings(dt, 0.0, {})), force(pull) {
    floor = world.add_plane({.point = {0.0, 0.0, 0.0},
                             .normal = {0.0, 1.0, 0.0},
                             .material = {.cohesion_force = kFloorCohesion}});
    sphere = world.add_sphere(sphere_at({0.4, kRadius, -0.3}));
    EXPECT_EQ(world.form_necks(1e-9), 1u);
    world.set_external_force(sphere, {0.0, force, 0.0});
  }
  World3 world;
  BodyId floor, sphere;
  double force;
};

// F = 0.9 F_c: the neck holds, R_n = −F every step, the sphere stays on the plane.
TEST(World3Cohesion, PullBelowCohesionForceIsHeldWithTensionEqualToThePull) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Pull s(dt, 0.9 * kFloorCohesion);
    for (int k = 1; k <= 500; ++k) {
      s.world.step();
      const ContactView3 c = contact_between(s.world, s.floor, s.sphere).value_or(ContactView3{});
      ASSERT_NEAR(c.force_n, -s.force, 1e-12 * s.force) << "step " << k;
      ASSERT_TRUE(c.neck && c.state == kClosed) << "step " << k << ", state " << int{c.state};
      ASSERT_NEAR(s.world.position(s.sphere).y, kRadius, 1e-14) << "step " << k;
    }
    EXPECT_EQ(s.world.run_stats().necks_broken, 0u);
  }
}

// F = 1.5 F_c: while the neck pulls the sphere accelerates with a = (F − F_c)/m, the contact open
// at the bound R_n = −F_c; the neck breaks in step N(a) + 1 (necks_broken = 1 in that step only),
// then a = F/m with R_n = 0.
TEST(World3Cohesion, PullAboveCohesionForceAcceleratesByTheExcessThenBreaksAtTheRange) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Pull s(dt, 1.5 * kFloorCohesion);
    const double a_neck = (s.force - kFloorCohesion) / kMass;
    const double a_free = s.force / kMass;
    const int n_neck = steps_with_neck(a_neck, dt);
    for (int k = 1; k <= n_neck + 20; ++k) {
      s.world.step();
      const bool pulling = k <= n_neck;
      const std::optional<ContactView3> found = contact_between(s.world, s.floor, s.sphere);
      ASSERT_TRUE(found.has_value() || k > n_neck + 1) << "step " << k;
      const ContactView3 c = found.value_or(ContactView3{});
      const double v =
          pulling ? k * a_neck * dt : n_neck * a_neck * dt + (k - n_neck) * a_free * dt;
      ASSERT_NEAR(s.world.velocity(s.sphere).y, v, 1e-12 * a_free * dt * k) << "step " << k;
      ASSERT_EQ(s.world.last_step().necks_broken, k == n_neck + 1 ? 1u : 0u) << "step " << k;
      ASSERT_EQ(c.neck, pulling) << "step " << k;
      ASSERT_EQ(c.state, kOpen) << "step " << k;
      ASSERT_NEAR(c.force_n, pulling ? -kFloorCohesion : 0.0, 1e-12 * kFloorCohesion)
          << "step " << k;
    }
    EXPECT_EQ(s.world.run_stats().necks_broken, 1u);
  }
}

// NeckFormation::on_contact: two spheres (F_c = 1 in the particle material, no gravity)
// approaching at ±0.01 along (1, 0, 1)/√2 get no neck before they touch; the inelastic impact
// stops both and, the pair being held closed under compression, forms a neck, which then holds
// a pull of 0.9 F_c apart (R_n = −F, no separation).
TEST(World3Cohesion, ImpactFormsANeckThatHoldsAPullBelowTheCohesionForce) {
  const double dt = 1e-3;
  World3 w(cohesive_settings(dt, 0.0, {.cohesion_force = 1.0}));
  const Vec3 e = unit({1.0, 0.0, 1.0});
  const double v0 = 0.01, h0 = 0.012345;
  const BodyId a = w.add_sphere(sphere_at({1.0, 1.0, 1.0}, v0 * e));
  const BodyId b = w.add_sphere(sphere_at(Vec3{1.0, 1.0, 1.0} + (2.0 * kRadius + h0) * e, -v0 * e));
  EXPECT_EQ(w.form_necks(1e-9), 0u);
  const int approach = static_cast<int>(std::ceil(h0 / (2.0 * v0 * dt)));
  for (int k = 1; k < approach; ++k) {
    w.step();
    ASSERT_EQ(w.run_stats().necks_formed, 0u) << "step " << k;
    ASSERT_LE(distance_inf(w.velocity(a), v0 * e), 1e-15) << "no attraction before touching";
  }
  w.step();  // the impact step closes the gap under compression
  w.step();
  EXPECT_EQ(w.run_stats().necks_formed, 1u);
  const std::optional<ContactView3> c = contact_between(w, a, b);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->neck);
  EXPECT_NEAR(c->gap, 0.0, 1e-12);
  expect_near(w.velocity(a), {}, kMotionTol * v0, "v_a");
  expect_near(w.velocity(b), {}, kMotionTol * v0, "v_b");
  const double hold = 0.9;
  w.set_external_force(a, -hold * e);
  w.set_external_force(b, hold * e);
  for (int k = 1; k <= 300; ++k) {
    w.step();
    const ContactView3 p = contact_between(w, a, b).value_or(ContactView3{});
    ASSERT_TRUE(p.neck) << "step " << k;
    ASSERT_NEAR(p.force_n, -hold, kForceTol * hold) << "step " << k;
    ASSERT_NEAR(norm(w.position(b) - w.position(a)), 2.0 * kRadius, 1e-12) << "step " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// The moment bounds of a necked sphere on a plane under gravity (R_n = m g cos θ):
//   load: |T_r| ≤ μ_r r (R_n + F_c),   |T_o| ≤ μ_o r (R_n + F_c);
//   neck: |T_r| ≤ μ_r r min(R_n + F_c, F_c) = μ_r r F_c, and likewise T_o (R_n > 0 here).

// A sphere necked to a cohesive plane through the origin with normal n = (−sin θ, cos θ, 0)
// (downhill s = −(cos θ, sin θ, 0), rolling axis e = n × s).
struct NeckedIncline {
  NeckedIncline(double dt, double theta, const Material& m, Vec3 w_start = {})
      : world(cohesive_settings(dt, -kG, {})) {
    n = {-std::sin(theta), std::cos(theta), 0.0};
    s = {-std::cos(theta), -std::sin(theta), 0.0};
    e = cross(n, s);
    plane = world.add_plane({.point = {}, .normal = n, .material = m});
    sphere = world.add_sphere(sphere_at(kRadius * n, {}, w_start));
    EXPECT_EQ(world.form_necks(1e-9), 1u);
  }
  World3 world;
  Vec3 n{}, s{}, e{};
  BodyId plane, sphere;
};

// F_c = m g/2, μ_r = 0.2, μ = 1, sin θ = 1.05 μ_r F_c/(m g) (5 % above the neck law's critical
// angle, where r m g sin θ = μ_r r F_c): under the neck law the sphere rolls without slipping
// against T_r = μ_r r F_c, a = 5/7 (g sin θ − μ_r F_c/m), kRolling; under the load law the
// bound μ_r r (m g cos θ + F_c) ≈ 3 μ_r r F_c holds it at rest (locked, T_r = r m g sin θ).
TEST(World3RollingLaw, NeckedSphereRollsAboveTheNeckBoundUnderTheNeckLawAndRestsUnderTheLoadLaw) {
  const double fc = 0.5 * kWeight;
  const double mu_r = 0.2;
  const double theta = std::asin(1.05 * mu_r * fc / kWeight);
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      NeckedIncline s(dt, theta,
                      {.friction = 1.0,
                       .rolling_friction = mu_r,
                       .cohesion_force = fc,
                       .rolling_law = RollingLaw::neck});
      const double a = 5.0 / 7.0 * (kG * std::sin(theta) - mu_r * fc / kMass);
      ASSERT_GT(a, 0.0);
      for (int k = 1; k <= static_cast<int>(std::lround(0.2 / dt)); ++k) {
        s.world.step();
        const ContactView3 c = contact_between(s.world, s.plane, s.sphere).value_or(ContactView3{});
        ASSERT_LE(distance_inf(s.world.velocity(s.sphere), (k * dt * a) * s.s), 1e-9 * kG * k * dt)
            << "step " << k << ": v = " << str(s.world.velocity(s.sphere));
        ASSERT_LE(distance_inf(c.torque_r, (-mu_r * kRadius * fc) * s.e), 1e-9 * kWeight * kRadius)
            << "step " << k << ": T_r = " << str(c.torque_r);
        ASSERT_EQ(c.state, kClosed | kRolling) << "step " << k;
      }
    }
    {
      NeckedIncline s(dt, theta,
                      {.friction = 1.0,
                       .rolling_friction = mu_r,
                       .cohesion_force = fc,
                       .rolling_law = RollingLaw::load});
      for (int k = 1; k <= 500; ++k) s.world.step();
      const ContactView3 c = contact_between(s.world, s.plane, s.sphere).value_or(ContactView3{});
      expect_near(s.world.position(s.sphere), kRadius * s.n, 1e-12, "position");
      expect_near(c.torque_r, (-kRadius * kWeight * std::sin(theta)) * s.e, 1e-9 * kWeight, "T_r");
      EXPECT_EQ(c.state, kClosed);
    }
  }
}

// Torsion on a necked sphere resting on a horizontal cohesive plane (F_c = 2 m g, μ_o = 0.1,
// μ = 1), spinning at ω_0 = 5 about ŷ: the torsion bound is shifted by the neck, so the spin
// decelerates at μ_o r B/I with B = m g + F_c = 3 m g under the load law, and B = min(m g + F_c,
// F_c) = F_c = 2 m g under the neck law (which bounds T_o as it bounds T_r), kTwisting; checked
// over the first 0.2 time units (the stop comes at ω_0 I/(μ_o r B) ≥ 0.34).
TEST(World3RollingLaw, TorsionOfANeckedSphereIsBoundedByTheShiftedLoadOrByTheNeckStrength) {
  const double fc = 2.0 * kWeight;
  const double mu_o = 0.1;
  const double w0 = 5.0;
  for (const RollingLaw law : {RollingLaw::load, RollingLaw::neck}) {
    for (const double dt : kTimeSteps) {
      SCOPED_TRACE(::testing::Message() << "law " << int(law) << ", dt " << dt);
      NeckedIncline s(
          dt, 0.0,
          {.friction = 1.0, .torsion_friction = mu_o, .cohesion_force = fc, .rolling_law = law},
          {0.0, w0, 0.0});
      const double bound = mu_o * kRadius * (law == RollingLaw::load ? kWeight + fc : fc);
      const double decel = bound / kInertia;
      ASSERT_GT(w0 / decel, 0.3);
      for (int k = 1; k <= static_cast<int>(std::lround(0.2 / dt)); ++k) {
        s.world.step();
        const ContactView3 c = contact_between(s.world, s.plane, s.sphere).value_or(ContactView3{});
        ASSERT_NEAR(s.world.angular_velocity(s.sphere).y, w0 - k * dt * decel, 1e-9 * w0)
            << "step " << k;
        ASSERT_NEAR(c.torque_o, -bound, 1e-9 * bound) << "step " << k;
        ASSERT_EQ(c.state, kClosed | kTwisting) << "step " << k;
        ASSERT_TRUE(c.neck) << "step " << k;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Hanging chain: a cohesive ceiling y = 0 (normal −ŷ) and n touching spheres hanging below it,
// centres at (0.4, −r (2k + 1), −0.3), necked at t = 0 by form_necks. Contact k (k = 0: ceiling
// – sphere 0; k ≥ 1: sphere k−1 – sphere k) carries the weight below it in tension:
// R_n = −(n − k) m g. F_c/(m g) = 4.5 ⇒ the critical length n_c = 4.

constexpr double kChainCohesion = 4.5 * kWeight;
constexpr int kChainCritical = 4;

struct Chain {
  Chain(double dt, int n, double ceiling_cohesion)
      : world(cohesive_settings(dt, -kG, {.cohesion_force = kChainCohesion})) {
    ceiling = world.add_plane({.point = {0.0, 0.0, 0.0},
                               .normal = {0.0, -1.0, 0.0},
                               .material = {.cohesion_force = ceiling_cohesion}});
    for (int k = 0; k < n; ++k) spheres.push_back(world.add_sphere(sphere_at(x0(k))));
    EXPECT_EQ(world.form_necks(1e-9), static_cast<std::uint64_t>(n));
  }
  static Vec3 x0(int k) { return {0.4, -kRadius * (2.0 * k + 1.0), -0.3}; }
  ContactView3 contact(int k) const {
    const auto c = k == 0 ? contact_between(world, ceiling, spheres[0])
                          : contact_between(world, spheres[k - 1], spheres[k]);
    EXPECT_TRUE(c.has_value()) << "contact " << k;
    return c.value_or(ContactView3{});
  }
  int size() const { return static_cast<int>(spheres.size()); }

  World3 world;
  BodyId ceiling;
  std::vector<BodyId> spheres;
};

// Steps a chain that must hold: no motion, contact k carries R_n = −(n − k) m g, necked, closed.
void expect_chain_holds(Chain& s, int steps) {
  const int n = s.size();
  const double dt = s.world.settings().time_step;
  int failures = 0;
  for (int step = 1; step <= steps && failures < 5; ++step) {
    s.world.step();
    bool ok = s.world.last_step().converged && s.world.last_step().necks_broken == 0;
    for (int k = 0; k < n; ++k) {
      const ContactView3 c = s.contact(k);
      ok = ok && std::abs(c.force_n + (n - k) * kWeight) <= kForceTol * n * kWeight && c.neck &&
           (c.state & kClosed) != 0;
      ok = ok &&
           distance_inf(s.world.position(s.spheres[k]), Chain::x0(k)) <= kMotionTol * kRadius &&
           norm(s.world.velocity(s.spheres[k])) <= kMotionTol * kG * dt;
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "n = " << n << ", step " << step
                    << ": ceiling R_n = " << s.contact(0).force_n << " (expected " << -n * kWeight
                    << "), bottom x = " << str(s.world.position(s.spheres[n - 1])) << " (expected "
                    << str(Chain::x0(n - 1)) << ")";
    }
  }
  EXPECT_EQ(s.world.run_stats().necks_broken, 0u);
  EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
}

// Steps a chain whose contact `breaking` is critical: the spheres below it (M = (n − breaking) m)
// fall with a = g − F_c/M while that neck still pulls (steps 1..N), the neck breaks in step
// N + 1, then they fall freely. The spheres above stay put, carrying (breaking − k) m g plus F_c
// while the torn neck pulls; inside the falling part R_n = −(n − k) F_c/(n − breaking) while the
// neck pulls, 0 in free fall; the breaking contact is open at R_n = −F_c, then 0.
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
    bool ok =
        (!pulling || s.world.last_step().converged) && s.world.last_step().necks_broken == broken;
    for (int k = 0; k < n; ++k) {
      const double vk = k < breaking ? 0.0 : v;
      ok = ok && distance_inf(s.world.velocity(s.spheres[k]), {0.0, vk, 0.0}) <=
                     kMotionTol * kG * dt * step;
    }
    for (int k = breaking + 1; k < n; ++k) {
      const double tension = pulling ? (n - k) * kChainCohesion / (n - breaking) : 0.0;
      ok = ok && std::abs(s.contact(k).force_n + tension) <= kForceTol * kChainCohesion &&
           s.contact(k).neck;
    }
    for (int k = 0; k < breaking; ++k) {
      const double tension = (breaking - k) * kWeight + (pulling ? kChainCohesion : 0.0);
      ok = ok && std::abs(s.contact(k).force_n + tension) <= kForceTol * kChainCohesion &&
           s.contact(k).neck;
    }
    if (pulling || step == n_neck + 1) {
      const ContactView3 c = s.contact(breaking);
      ok = ok && c.neck == pulling && c.state == kOpen &&
           std::abs(c.force_n + (pulling ? kChainCohesion : 0.0)) <= kForceTol * kChainCohesion;
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "n = " << n << ", step " << step << " (neck expected to break in step "
                    << n_neck + 1 << "): bottom v = " << str(s.world.velocity(s.spheres[n - 1]))
                    << " (expected v_y " << v << "), necks broken "
                    << s.world.last_step().necks_broken
                    << ", breaking contact R_n = " << s.contact(breaking).force_n << ", state "
                    << int{s.contact(breaking).state};
    }
  }
  EXPECT_EQ(s.world.run_stats().necks_broken, 1u);
  for (const ContactView3& c : s.world.contacts()) {
    const bool torn = breaking == 0
                          ? c.a == s.ceiling || c.b == s.ceiling
                          : (c.a == s.spheres[breaking - 1] && c.b == s.spheres[breaking]) ||
                                (c.b == s.spheres[breaking - 1] && c.a == s.spheres[breaking]);
    EXPECT_EQ(c.neck, !torn) << "contact " << c.a.index << "-" << c.b.index;
  }
}

// F_c on the ceiling = F_c between spheres = 4.5 m g: every contact holds the weight below it,
// |R_n| = (n − k) m g ≤ n m g ≤ F_c, for all n ≤ n_c = 4; the chain does not move.
TEST(World3HangingChain, HoldsUpToCriticalLengthWithTensionOfTheWeightBelow) {
  for (const double dt : kTimeSteps) {
    for (int n = 1; n <= kChainCritical; ++n) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", n " << n);
      Chain s(dt, n, kChainCohesion);
      expect_chain_holds(s, 300);
    }
  }
}

// n = n_c + 1 = 5: the total weight 5 m g exceeds F_c = 4.5 m g, so the top neck (the ceiling,
// which carries the whole chain) tears first: the whole chain falls with a = g − F_c/(5 m) while
// it pulls, breaks in step N(a) + 1, then falls freely and stays whole (4 necks left).
TEST(World3HangingChain, OneSphereBeyondCriticalTearsOffAtTheCeiling) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Chain s(dt, kChainCritical + 1, kChainCohesion);
    expect_chain_breaks_at(s, 0, static_cast<int>(std::lround(0.05 / dt)));
  }
}

// Ceiling F_c = 3 F_c of the spheres: the first sphere–sphere neck, tension (n − 1) m g, is the
// critical one. n = 5 (4 m g ≤ 4.5 m g) holds; n = 6 tears exactly there: spheres 1..5 fall with
// a = g − F_c/(5 m), sphere 0 stays on the ceiling.
TEST(World3HangingChain, StrongCeilingMovesTheBreakToTheFirstSphereNeck) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Chain s(dt, kChainCritical + 1, 3.0 * kChainCohesion);
      expect_chain_holds(s, 300);
    }
    Chain s(dt, kChainCritical + 2, 3.0 * kChainCohesion);
    expect_chain_breaks_at(s, 1, static_cast<int>(std::lround(0.05 / dt)));
    EXPECT_NEAR(s.contact(0).force_n, -kWeight, kForceTol * kWeight);
    expect_near(s.world.position(s.spheres[0]), Chain::x0(0), kMotionTol * kRadius, "sphere 0");
  }
}

// ---------------------------------------------------------------------------------------------
// Horizontal cantilever: a cohesive vertical plane through the origin with the horizontal normal
// d (x̂, ẑ or (x̂ + ẑ)/√2) and n touching spheres in a row along d, centres x_j = r (2j + 1) d,
// under gravity; plane and spheres share one material. Every normal is d. Statics of the part
// beyond contact k (contact point 2 r k d; k = 0 the plane), with the bending axis b = d × ŷ:
//   Σ F = 0:                 R_t = (n − k) m g ŷ                           (shear),
//   Σ M about the point:     T_r = m g Σ_{j≥k} (x_j − 2 r k) b = (n − k)² m g r b   (bending),
//   along d:                 R_n = 0, so R̂_n = F_c,
// (the gravity moment of the part is (x − 2rk) d × (−m g ŷ) = −m g (x − 2rk) b). The cantilever
// stands only through the shifted cones; the plane contact is critical: it holds while
// n m g ≤ μ F_c and n² m g r ≤ μ_r r̄ F_c (r̄ = r for the plane and for equal spheres; under
// RollingLaw::neck the bound is μ_r r̄ min(R̂_n, F_c) = μ_r r F_c too, R_n being 0).

// Bending-critical: μ F_c = 10 m g, μ_r r F_c = 12 m g r ⇒ n_c = 3 (9 ≤ 12 < 16).
constexpr Material kBending{.friction = 1.0,
                            .rolling_friction = 1.2,
                            .cohesion_force = 10.0 * kWeight,
                            .rolling_law = RollingLaw::neck};
// Shear-critical: μ F_c = 3.5 m g, μ_r r F_c = 20 m g r ⇒ n_c = 3 (3 ≤ 3.5 < 4).
constexpr Material kShear{.friction = 0.35,
                          .rolling_friction = 2.0,
                          .cohesion_force = 10.0 * kWeight,
                          .rolling_law = RollingLaw::neck};
constexpr int kCantileverCritical = 3;

Material with_law(Material m, RollingLaw law) {
  m.rolling_law = law;
  return m;
}

const Vec3 kDirections[] = {
    {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.7071067811865476, 0.0, 0.7071067811865476}};

struct Cantilever {
  Cantilever(double dt, int n, const Material& m, Vec3 dir)
      : world(cohesive_settings(dt, -kG, m)), d(dir), axis(cross(dir, {0.0, 1.0, 0.0})) {
    wall = world.add_plane({.point = {0.0, 0.0, 0.0}, .normal = d, .material = m});
    for (int j = 0; j < n; ++j) spheres.push_back(world.add_sphere(sphere_at(x0(j))));
    const std::uint64_t necks = m.cohesion_force > 0.0 ? static_cast<std::uint64_t>(n) : 0u;
    EXPECT_EQ(world.form_necks(1e-9), necks);
  }
  Vec3 x0(int j) const { return (kRadius * (2.0 * j + 1.0)) * d; }
  ContactView3 contact(int k) const {
    const auto c = k == 0 ? contact_between(world, wall, spheres[0])
                          : contact_between(world, spheres[k - 1], spheres[k]);
    EXPECT_TRUE(c.has_value()) << "contact " << k;
    return c.value_or(ContactView3{});
  }
  int size() const { return static_cast<int>(spheres.size()); }
  BodyId tip() const { return spheres.back(); }

  World3 world;
  Vec3 d, axis;
  BodyId wall;
  std::vector<BodyId> spheres;
};

// n = n_c = 3, both materials, both rolling laws, three directions: no motion over 500 steps,
// and at contact k the forces of statics on the part beyond: R_n = 0, R_t = (n − k) m g ŷ,
// T_r = (n − k)² m g r (d × ŷ), stick and locked (state kClosed), no torsion.
TEST(World3Cantilever, HoldsAtCriticalLengthWithTheShearAndBendingMomentOfStatics) {
  const double dt = 1e-3;
  for (const Vec3& dir : kDirections) {
    for (const Material& base : {kBending, kShear}) {
      for (const RollingLaw law : {RollingLaw::neck, RollingLaw::load}) {
        SCOPED_TRACE(::testing::Message()
                     << "dir " << str(dir) << ", mu " << base.friction << ", law " << int(law));
        Cantilever s(dt, kCantileverCritical, with_law(base, law), dir);
        const int n = s.size();
        int failures = 0;
        for (int step = 1; step <= 500 && failures < 3; ++step) {
          s.world.step();
          bool ok = s.world.last_step().converged;
          for (int k = 0; k < n; ++k) {
            const ContactView3 c = s.contact(k);
            const Vec3 shear = ((n - k) * kWeight) * Vec3{0.0, 1.0, 0.0};
            const Vec3 moment = ((n - k) * (n - k) * kWeight * kRadius) * s.axis;
            const double tol = kForceTol * n * n * kWeight;
            ok = ok && std::abs(c.force_n) <= tol && distance_inf(c.force_t, shear) <= tol &&
                 distance_inf(c.torque_r, moment) <= tol * kRadius &&
                 std::abs(c.torque_o) <= tol * kRadius && c.neck && c.state == kClosed;
            const BodyId b = s.spheres[k];
            // Rotation angle 2 |q_v| of the sphere: no turning.
            ok = ok && distance_inf(s.world.position(b), s.x0(k)) <= kMotionTol * kRadius &&
                 2.0 * norm(s.world.orientation(b).v) <= kMotionTol;
          }
          if (!ok) {
            ++failures;
            const ContactView3 c = s.contact(0);
            ADD_FAILURE() << "step " << step << ": wall R_n = " << c.force_n
                          << ", R_t = " << str(c.force_t) << " (expected " << n * kWeight
                          << " along y), T_r = " << str(c.torque_r) << " (expected "
                          << n * n * kWeight * kRadius << " along " << str(s.axis) << "), state "
                          << int{c.state} << ", tip at " << str(s.world.position(s.tip()));
          }
        }
        EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
      }
    }
  }
}

// n = n_c + 1 = 4 with the bending-critical material: the plane would need T_r = 16 m g r >
// μ_r r F_c = 12 m g r, so the plane contact rolls at its bound while sticking. From rest the
// locked row turns about the plane contact point P: with
//     I_P = Σ_j (2/5 m r² + m (2j+1)² r²) = (8/5 + 84) m r² = 85.6 m r²,
//     I_P α = μ_r r F_c − n² m g r  ⇒  α = −4 g/(85.6 r)   (about b = d × ŷ),
// after the first step ω_j = α Δt b and v_j = α (2j + 1) r Δt ŷ (no centripetal term yet), with
// T_r = μ_r r F_c b, R_n = 0 at the plane, state kClosed | kRolling; then the tip falls by more
// than r within t = 0.8.
TEST(World3Cantilever, OneSphereLongerRollsOffThePlaneAtTheNeckBendingBound) {
  for (const double dt : kTimeSteps) {
    for (const Vec3& dir : kDirections) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", dir " << str(dir));
      Cantilever s(dt, kCantileverCritical + 1, kBending, dir);
      const int n = s.size();
      double inertia_p = 0.0;  // I_P/(m r²)
      double lever = 0.0;      // Σ_j (2j + 1) = n²
      for (int j = 0; j < n; ++j) {
        inertia_p += 0.4 + (2.0 * j + 1.0) * (2.0 * j + 1.0);
        lever += 2.0 * j + 1.0;
      }
      ASSERT_NEAR(inertia_p, 85.6, 1e-12);
      const double bound = kBending.rolling_friction * kRadius * kBending.cohesion_force;
      const double alpha =
          (bound - lever * kWeight * kRadius) / (inertia_p * kMass * kRadius * kRadius);
      ASSERT_LT(alpha, 0.0);
      s.world.step();
      EXPECT_TRUE(s.world.last_step().converged);
      const double scale = kG * dt * n;
      for (int j = 0; j < n; ++j) {
        SCOPED_TRACE(j);
        expect_near(s.world.velocity(s.spheres[j]),
                    (alpha * (2.0 * j + 1.0) * kRadius * dt) * Vec3{0.0, 1.0, 0.0},
                    kMotionTol * scale, "v");
        expect_near(s.world.angular_velocity(s.spheres[j]), (alpha * dt) * s.axis,
                    kMotionTol * scale / kRadius, "w");
      }
      const ContactView3 c = s.contact(0);
      expect_near(c.torque_r, bound * s.axis, kForceTol * bound, "T_r");
      EXPECT_NEAR(c.force_n, 0.0, kForceTol * n * kWeight);
      EXPECT_EQ(c.state, kClosed | kRolling);
      const int steps = static_cast<int>(std::lround(0.8 / dt));
      for (int step = 2; step <= steps; ++step) s.world.step();
      EXPECT_LT(s.world.position(s.tip()).y, -kRadius);
    }
  }
}

// n = 4, bending-critical material, pushed against the plane by P = 5 m g on the tip (along −d,
// through the axis of the row: no moment about P). Every contact carries R_n = P, R̂_n = F_c + P.
//   load: the plane's bending bound μ_r r (F_c + P) = 18 m g r ≥ 16 m g r: it holds, with the
//         forces of statics (R_n = P, R_t = 4 m g ŷ, T_r = 16 m g r b), locked;
//   neck: the bound saturates at μ_r r min(F_c + P, F_c) = 12 m g r < 16 m g r: it rolls off
//         as unpushed, the tip falling by more than r within t = 0.8.
TEST(World3Cantilever, PushedCantileverHoldsUnderTheLoadLawButRollsOffUnderTheNeckLaw) {
  const double dt = 1e-3;
  const double push = 5.0 * kWeight;
  const int n = kCantileverCritical + 1;
  for (const RollingLaw law : {RollingLaw::load, RollingLaw::neck}) {
    SCOPED_TRACE(int(law));
    Cantilever s(dt, n, with_law(kBending, law), {1.0, 0.0, 0.0});
    s.world.set_external_force(s.tip(), -push * s.d);
    if (law == RollingLaw::load) {
      int failures = 0;
      for (int step = 1; step <= 500 && failures < 3; ++step) {
        s.world.step();
        const ContactView3 c = s.contact(0);
        const double tol = kForceTol * n * n * kWeight;
        const bool ok =
            std::abs(c.force_n - push) <= tol &&
            distance_inf(c.force_t, {0.0, n * kWeight, 0.0}) <= tol &&
            distance_inf(c.torque_r, (n * n * kWeight * kRadius) * s.axis) <= tol * kRadius &&
            c.state == kClosed &&
            distance_inf(s.world.position(s.tip()), s.x0(n - 1)) <= kMotionTol;
        if (!ok) {
          ++failures;
          ADD_FAILURE() << "step " << step << ": R_n = " << c.force_n << " (expected " << push
                        << "), T_r = " << str(c.torque_r) << ", state " << int{c.state}
                        << ", tip at " << str(s.world.position(s.tip()));
        }
      }
    } else {
      for (int step = 1; step <= 800; ++step) s.world.step();
      EXPECT_LT(s.world.position(s.tip()).y, -kRadius);
    }
  }
}

// The bending-critical cantilever at n = n_c without cohesion (F_c = 0): no neck, R̂_n = R_n = 0,
// so neither friction nor rolling friction can act and every sphere falls freely from the first
// step, y_k = −g Δt² k(k+1)/2.
TEST(World3Cantilever, WithoutCohesionFallsFreely) {
  Material m = kBending;
  m.cohesion_force = 0.0;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Cantilever s(dt, kCantileverCritical, m, {1.0, 0.0, 0.0});
    const int steps = 50;
    for (int step = 1; step <= steps; ++step) s.world.step();
    const double y = -kG * dt * dt * steps * (steps + 1.0) / 2.0;
    for (int j = 0; j < s.size(); ++j) {
      expect_near(s.world.position(s.spheres[j]), s.x0(j) + Vec3{0.0, y, 0.0}, 1e-12, "x");
      expect_near(s.world.angular_velocity(s.spheres[j]), {}, 1e-12, "w");
    }
    EXPECT_EQ(s.world.run_stats().necks_formed, 0u);
  }
}

// n = n_c + 1 = 4 with the shear-critical material: the plane would need R_t = 4 m g >
// μ F_c = 3.5 m g. The row slides down the plane as one block, R_t = μ F_c (the cone shifted by
// cohesion, R_n = 0): a = g − μ F_c/(n m) = g/8, v_k = −k a Δt ŷ, without turning (the moment
// n² m (g − a) r = 14 m g r stays below μ_r r F_c = 20 m g r), state kClosed | kSliding.
TEST(World3Cantilever, SlidesDownThePlaneWhenTheShearExceedsTheShiftedFrictionCone) {
  for (const double dt : kTimeSteps) {
    for (const Vec3& dir : kDirections) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", dir " << str(dir));
      Cantilever s(dt, kCantileverCritical + 1, kShear, dir);
      const int n = s.size();
      const double a = kG - kShear.friction * kShear.cohesion_force / (n * kMass);
      const int steps = static_cast<int>(std::lround(0.3 / dt));
      int failures = 0;
      for (int step = 1; step <= steps && failures < 3; ++step) {
        s.world.step();
        const double v = -step * a * dt;
        bool ok = s.world.last_step().converged;
        for (int j = 0; j < n; ++j) {
          const BodyId b = s.spheres[j];
          ok = ok &&
               distance_inf(s.world.velocity(b), {0.0, v, 0.0}) <= kMotionTol * kG * dt * step &&
               norm(s.world.angular_velocity(b)) <= kMotionTol * kG * dt * step / kRadius;
        }
        const ContactView3 c = s.contact(0);
        const double moment = n * n * kMass * (kG - a) * kRadius;
        const double tol = kForceTol * n * n * kWeight;
        ok = ok &&
             distance_inf(c.force_t, {0.0, kShear.friction * kShear.cohesion_force, 0.0}) <= tol &&
             distance_inf(c.torque_r, moment * s.axis) <= tol * kRadius &&
             std::abs(c.force_n) <= tol && c.state == (kClosed | kSliding) && c.neck;
        if (!ok) {
          ++failures;
          ADD_FAILURE() << "step " << step << ": tip v = " << str(s.world.velocity(s.tip()))
                        << " (expected v_y " << v << "), wall R_t = " << str(c.force_t)
                        << " (expected " << kShear.friction * kShear.cohesion_force
                        << " along y), T_r = " << str(c.torque_r) << " (expected " << moment
                        << "), state " << int{c.state};
        }
      }
    }
  }
}

}  // namespace
}  // namespace compacta
