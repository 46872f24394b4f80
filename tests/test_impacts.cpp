// Impacts: Moreau–Jean with the predicted-gap constraint h' = h + Δt u_n' ≥ 0 (PHYSICS.md §2)
// makes every impact perfectly inelastic (restitution 0), with no event handling. In the step in
// which the free motion would close the gap the pair is given u_n' = −h/Δt (the gap closes
// exactly at the end of the step); in the next step u_n' = 0, so the pair moves on with the
// common normal velocity. Momentum is conserved by every pair impulse.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include "world.hpp"

#include "support.hpp"

namespace compacta {
namespace {

struct DiskSpec {
  double radius = 1.0;
  double density = 1.0;
};

using test::momentum;

using test::kinetic_energy;

double gap(const World& w, BodyId a, BodyId b) {
  return length(w.position(b) - w.position(a)) - w.radius(a) - w.radius(b);
}

WorldSettings impact_settings(double dt) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.solver.tolerance = 1e-13;
  ws.solver.max_sweeps = 20000;
  return ws;
}

// Two disks approach head-on along e with relative normal velocity u0 < 0 from the gap h0.
// Discrete prediction: free flight h_k = h0 + k Δt u0 until the first step k* with
// h_{k*−1} + Δt u0 < 0; in step k* the relative velocity becomes −h_{k*−1}/Δt, from step k*+1 on
// both move with V = (m1 v1 + m2 v2)/(m1 + m2), touching (h = 0), and the kinetic energy lost is
// the analytic ½ μ (v1 − v2)² with μ = m1 m2/(m1 + m2). The centre of mass moves uniformly,
// x_cm(n) = x_cm(0) + n Δt V.
TEST(Impacts, HeadOnPairMovesOnWithCommonVelocityAndLosesReducedMassEnergy) {
  const double h0 = 0.3125;  // closes 0.625 or 0.25 of a step into the impact step
  const double v1 = 1.5;
  const double v2 = -0.5;
  const Vec2 e{std::cos(0.4), std::sin(0.4)};
  const std::vector<std::pair<DiskSpec, DiskSpec>> pairs = {
      {{1.0, 1.0}, {1.0, 1.0}},  // equal masses
      {{1.0, 1.0}, {1.0, 3.0}},  // unequal density
      {{1.0, 1.0}, {0.5, 1.0}},  // unequal radius
  };
  for (const double dt : {1e-2, 1e-3}) {
    for (const auto& [s1, s2] : pairs) {
      SCOPED_TRACE(testing::Message()
                   << "dt=" << dt << " r2=" << s2.radius << " rho2=" << s2.density);
      World w(impact_settings(dt));
      const Vec2 x1{0.3, -0.2};
      const Vec2 x2 = x1 + (s1.radius + s2.radius + h0) * e;
      const BodyId a = w.add_disk(
          {.position = x1, .radius = s1.radius, .density = s1.density, .velocity = v1 * e});
      const BodyId b = w.add_disk(
          {.position = x2, .radius = s2.radius, .density = s2.density, .velocity = v2 * e});
      const std::vector<BodyId> disks = {a, b};
      const double m1 = w.mass(a);
      const double m2 = w.mass(b);
      const double mt = m1 + m2;
      const double u0 = v2 - v1;
      const Vec2 p0 = momentum(w, disks);
      const double p_scale = m1 * std::abs(v1) + m2 * std::abs(v2);
      const double ke0 = kinetic_energy(w, disks);
      const Vec2 xcm0 = (m1 * x1 + m2 * x2) * (1.0 / mt);
      const double vcm = (m1 * v1 + m2 * v2) / mt;

      int k_star = 1;
      while (h0 + k_star * dt * u0 >= 0.0) ++k_star;
      const double h_before = h0 + (k_star - 1) * dt * u0;

      const int steps = static_cast<int>(std::lround(0.5 / dt));
      ASSERT_GT(steps, k_star + 2);
      for (int k = 1; k <= steps; ++k) {
        w.step();
        const Vec2 p = momentum(w, disks);
        EXPECT_NEAR(p.x, p0.x, 1e-14 * p_scale);
        EXPECT_NEAR(p.y, p0.y, 1e-14 * p_scale);
        const Vec2 xcm = (m1 * w.position(a) + m2 * w.position(b)) * (1.0 / mt);
        EXPECT_NEAR(length(xcm - (xcm0 + (k * dt * vcm) * e)), 0.0, 1e-12);
        const double un = dot(w.velocity(b) - w.velocity(a), e);
        if (k < k_star) {
          ASSERT_NEAR(un, u0, 1e-13) << "free flight before the impact step, k=" << k;
        } else if (k == k_star) {
          ASSERT_NEAR(un, -h_before / dt, 1e-10) << "impact step closes the gap exactly";
          ASSERT_NEAR(gap(w, a, b), 0.0, 1e-12);
        }
      }
      const Vec2 vc = vcm * e;
      EXPECT_NEAR(length(w.velocity(a) - vc), 0.0, 1e-12);
      EXPECT_NEAR(length(w.velocity(b) - vc), 0.0, 1e-12);
      EXPECT_NEAR(dot(w.velocity(b) - w.velocity(a), e), 0.0, 1e-12);
      EXPECT_NEAR(w.angular_velocity(a), 0.0, 1e-14);
      EXPECT_NEAR(w.angular_velocity(b), 0.0, 1e-14);
      EXPECT_NEAR(gap(w, a, b), 0.0, 1e-12);
      const double mu_red = m1 * m2 / mt;
      const double loss = 0.5 * mu_red * u0 * u0;
      EXPECT_NEAR(ke0 - kinetic_energy(w, disks), loss, 1e-12 * ke0);
    }
  }
}

// A disk of velocity v0 hits a resting chain of N touching equal disks (N = 5) across a gap h0.
// The inelastic solution with all N + 1 contacts held closed is unique (the Delassus matrix of the
// chain is positive definite). Impact step k*: the chain moves as one body with
// v_c = (v0 − h/Δt)/(N + 1) and the striker with v_c + h/Δt, h = h0 − (k* − 1) Δt v0; from step
// k* + 1 on all N + 1 disks move with v0/(N + 1), momentum m v0 conserved.
TEST(Impacts, DiskHittingRestingChainSharesItsMomentumWithAllDisks) {
  constexpr int kChain = 5;
  const double v0 = 1.0;
  const double h0 = 0.0625;
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    World w(impact_settings(dt));
    std::vector<BodyId> disks;
    disks.push_back(w.add_disk({.position = {-h0, 0.0}, .velocity = {v0, 0.0}}));
    for (int k = 1; k <= kChain; ++k) disks.push_back(w.add_disk({.position = {2.0 * k, 0.0}}));
    const double m = w.mass(disks[0]);
    const Vec2 p0 = momentum(w, disks);

    int k_star = 1;
    while (h0 - k_star * dt * v0 >= 0.0) ++k_star;
    const double h_before = h0 - (k_star - 1) * dt * v0;
    const double v_chain = (v0 - h_before / dt) / (kChain + 1);
    const double v_common = v0 / (kChain + 1);

    for (int k = 1; k <= k_star + 50; ++k) {
      w.step();
      const Vec2 p = momentum(w, disks);
      EXPECT_NEAR(p.x, p0.x, 1e-14 * m * v0);
      EXPECT_NEAR(p.y, 0.0, 1e-14 * m * v0);
      if (k == k_star - 1) {
        EXPECT_EQ(w.velocity(disks[0]).x, v0) << "striker in free flight before the impact";
        for (int j = 1; j <= kChain; ++j) EXPECT_EQ(w.velocity(disks[j]).x, 0.0);
      } else if (k == k_star) {
        EXPECT_NEAR(w.velocity(disks[0]).x, v_chain + h_before / dt, 1e-11 * v0);
        for (int j = 1; j <= kChain; ++j) EXPECT_NEAR(w.velocity(disks[j]).x, v_chain, 1e-11 * v0);
      }
    }
    for (const BodyId d : disks) {
      EXPECT_NEAR(w.velocity(d).x, v_common, 1e-11 * v0);
      EXPECT_NEAR(w.velocity(d).y, 0.0, 1e-14);
      EXPECT_NEAR(w.angular_velocity(d), 0.0, 1e-14);
    }
    for (int j = 0; j < kChain; ++j) EXPECT_NEAR(gap(w, disks[j], disks[j + 1]), 0.0, 1e-11);
  }
}

// Oblique impact of frictionless disks touching at t = 0 (gap 0, so the frame of the impact step
// is the line of centres n): the impulse acts along n only, so the normal velocity components are
// equalised to (m1 v1·n + m2 v2·n)/(m1 + m2) while the tangential components and the spins are
// unchanged. Afterwards the tangential relative motion opens the gap (|d + Δt u| > |d|) and no
// further impulse acts.
TEST(Impacts, ObliqueFrictionlessImpactEqualisesOnlyTheNormalVelocity) {
  const Vec2 n{std::cos(0.3), std::sin(0.3)};
  const Vec2 t = perp(n);
  const DiskSpec s1{1.0, 1.0};
  const DiskSpec s2{0.7, 2.0};
  const double v1n = 1.0, v1t = 0.8, v2n = -0.4, v2t = -0.5;
  const double w1 = 0.7, w2 = -1.1;
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    World w(impact_settings(dt));
    const Vec2 x1{1.0, 2.0};
    const BodyId a = w.add_disk({.position = x1,
                                 .radius = s1.radius,
                                 .density = s1.density,
                                 .velocity = v1n * n + v1t * t,
                                 .angular_velocity = w1});
    const BodyId b = w.add_disk({.position = x1 + (s1.radius + s2.radius) * n,
                                 .radius = s2.radius,
                                 .density = s2.density,
                                 .velocity = v2n * n + v2t * t,
                                 .angular_velocity = w2});
    const double m1 = w.mass(a);
    const double m2 = w.mass(b);
    const double vn = (m1 * v1n + m2 * v2n) / (m1 + m2);
    const Vec2 p0 = momentum(w, {a, b});
    for (int k = 1; k <= 50; ++k) {
      w.step();
      for (const auto& [body, vt, om] : {std::tuple{a, v1t, w1}, std::tuple{b, v2t, w2}}) {
        EXPECT_NEAR(dot(w.velocity(body), n), vn, 1e-12) << "k=" << k;
        EXPECT_NEAR(dot(w.velocity(body), t), vt, 1e-12) << "k=" << k;
        EXPECT_NEAR(w.angular_velocity(body), om, 1e-14) << "k=" << k;
      }
      const Vec2 p = momentum(w, {a, b});
      EXPECT_NEAR(length(p - p0), 0.0, 1e-14 * (m1 + m2));
    }
    EXPECT_GT(gap(w, a, b), 0.0) << "the pair slides past and separates";
  }
}

// After an inelastic impact the bodies move on together and their contacts carry only round-off
// impulses (|P| ~ 1e-16 m v). The solver must recognise such a step as converged (PHYSICS.md §5:
// stop when the relative change is below ε and no state changed) rather than sweep to the cap:
// prediction, at the default ε = 1e-6 and cap, no step of the head-on pair or the chain impact
// of the tests above hits the cap.
TEST(Impacts, BodiesMovingOnTogetherDoNotRunTheSolverToTheSweepCap) {
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    WorldSettings ws;
    ws.time_step = dt;
    const int steps = static_cast<int>(std::lround(0.5 / dt));
    {
      World w(ws);
      const Vec2 e{std::cos(0.4), std::sin(0.4)};
      w.add_disk({.position = {0.3, -0.2}, .velocity = 1.5 * e});
      w.add_disk({.position = Vec2{0.3, -0.2} + 2.3125 * e, .velocity = -0.5 * e});
      for (int k = 0; k < steps; ++k) w.step();
      EXPECT_EQ(w.run_stats().steps_at_cap, 0u)
          << "head-on pair; largest sweep count " << w.run_stats().max_sweeps_in_a_step;
    }
    {
      World w(ws);
      w.add_disk({.position = {-0.0625, 0.0}, .velocity = {1.0, 0.0}});
      for (int k = 1; k <= 5; ++k) w.add_disk({.position = {2.0 * k, 0.0}});
      for (int k = 0; k < steps; ++k) w.step();
      EXPECT_EQ(w.run_stats().steps_at_cap, 0u)
          << "chain; largest sweep count " << w.run_stats().max_sweeps_in_a_step;
    }
  }
}

}  // namespace
}  // namespace compacta
