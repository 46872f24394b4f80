// The rolling-resistance law (docs/physics.md, M8 and M8b; Material::rolling_law).
//
//   load:  |T_r| ≤ μ_r r̄ R̂_n,               R̂_n = R_n + F_c                          (M8)
//   neck:  |T_r| ≤ μ_r r̄ min(R̂_n, F_c)       on necked contacts, 0 on the others      (M8b)
//
// Scenes (no gravity unless said): (1) a disk on a cohesive incline, the floor a wall (r̄ = r),
// under gravity g(sin θ, −cos θ); (2) two equal disks pressed together along x by ±P and twisted
// by opposite torques ±T (r̄ = r): by symmetry ω_i = −ω_j, so u_t = 0 and R_t = 0, and the
// contact holds the pair locked exactly while T ≤ the rolling bound, T_r = T. Above it the
// contact rolls at its bound and implicit Euler gives, after one step, ω_j = (T − T_r*) Δt / I.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 0.5;   // r ≠ 1 and m ≠ 1, so a missing factor r or m shows
constexpr double kDensity = 2.0;  // m = ρπr² = π/2
constexpr double kTol = 1e-9;     // relative: the predictions are exact up to the solver's ε
constexpr double kTimeSteps[] = {1e-2, 1e-3};

WorldSettings settings(double dt, Vec2 gravity) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = gravity;
  ws.solver.tolerance = 1e-12;
  return ws;
}

// The rolling bound of a law at the normal force R_n of a contact with or without a neck.
double predicted_bound(RollingLaw law, double mu_r, double rbar, double force_n, double fc,
                       bool neck) {
  const double fc_neck = neck ? fc : 0.0;
  const double shifted = force_n + fc_neck;
  return law == RollingLaw::load ? mu_r * rbar * shifted : mu_r * rbar * std::min(shifted, fc_neck);
}

// (1) A disk on a necked incline of angle θ.
struct Incline {
  Incline(double dt, double theta, const Material& floor_material)
      : world(settings(dt, {kG * std::sin(theta), -kG * std::cos(theta)})) {
    floor = world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = floor_material});
    disk = world.add_disk({.position = {0.0, kRadius}, .radius = kRadius, .density = kDensity});
    necks = world.form_necks(1e-9);
    m = world.mass(disk);
    g_sin = kG * std::sin(theta);
    g_cos = kG * std::cos(theta);
  }
  World world;
  BodyId floor, disk;
  std::uint64_t necks = 0;
  double m = 0.0, g_sin = 0.0, g_cos = 0.0;
};

// Critical angle of a disk held by its rolling bound alone (μ large): at rest the contact needs
// T_r = r m g sin θ (torque balance about the centre with R_t = m g sin θ), against the bound at
// N = m g cos θ. load: sin θ ≤ μ_r (m g cos θ + F_c)/(m g); neck: sin θ ≤ μ_r F_c/(m g).
double critical_angle(RollingLaw law, double mu_r, double fc, double m) {
  const double w = m * kG;
  if (law == RollingLaw::neck) return std::asin(mu_r * fc / w);
  // sin θ − μ_r cos θ = μ_r F_c/W ⇒ θ = asin(μ_r F_c/(W √(1 + μ_r²))) + atan μ_r.
  return std::asin(mu_r * fc / (w * std::sqrt(1.0 + mu_r * mu_r))) + std::atan(mu_r);
}

// Both laws, F_c = m g/2, μ_r = 0.2, μ = 1 (Coulomb never binds: tan θ < 1 < μ R̂_n/N):
// 1 % below the critical angle the disk stays where it is for 1000 steps with T_r = r m g sin θ,
// locked; 1 % above it rolls without slipping against the bound T_r* = μ_r r N̂ of (M8)/(M8b),
// (m + I/r²) a = m g sin θ − T_r*/r, so v_n = n Δt a = (2/3) n Δt (g sin θ − T_r*/(m r)), kRolling.
TEST(RollingLaw, DiskOnNeckedInclineRestsBelowAndRollsAboveTheCriticalAngleOfEachLaw) {
  const double mu_r = 0.2;
  for (const RollingLaw law : {RollingLaw::load, RollingLaw::neck}) {
    for (const double dt : kTimeSteps) {
      const double m = kDensity * M_PI * kRadius * kRadius;
      const double fc = 0.5 * m * kG;
      const Material mat{
          .friction = 1.0, .rolling_friction = mu_r, .cohesion_force = fc, .rolling_law = law};
      const double theta_c = critical_angle(law, mu_r, fc, m);
      SCOPED_TRACE(::testing::Message()
                   << "law " << int(law) << ", dt " << dt << ", theta_c " << theta_c);
      {
        Incline s(dt, 0.99 * theta_c, mat);
        ASSERT_EQ(s.necks, 1u);
        for (int n = 0; n < 1000; ++n) s.world.step();
        const ContactView c = s.world.contacts().at(0);
        EXPECT_NEAR(s.world.position(s.disk).x, 0.0, 1e-12);
        EXPECT_NEAR(s.world.angle(s.disk), 0.0, 1e-12);
        EXPECT_NEAR(c.force_n, s.m * s.g_cos, kTol * s.m * kG);
        EXPECT_NEAR(std::abs(c.torque_r), kRadius * s.m * s.g_sin, kTol * s.m * kG * kRadius);
        EXPECT_EQ(c.state, kClosed);
      }
      {
        Incline s(dt, 1.01 * theta_c, mat);
        const double bound = predicted_bound(law, mu_r, kRadius, s.m * s.g_cos, fc, true);
        const double a = (2.0 / 3.0) * (s.g_sin - bound / (s.m * kRadius));
        ASSERT_GT(a, 0.0);
        const int steps = static_cast<int>(std::lround(0.2 / dt));
        for (int n = 1; n <= steps; ++n) {
          s.world.step();
          const ContactView c = s.world.contacts().at(0);
          ASSERT_NEAR(s.world.velocity(s.disk).x, n * dt * a, kTol * n * dt * kG) << "step " << n;
          ASSERT_NEAR(std::abs(c.torque_r), bound, kTol * s.m * kG * kRadius) << "step " << n;
          ASSERT_EQ(c.state, kClosed | kRolling) << "step " << n;
        }
      }
    }
  }
}

// The neck law without a neck (non-cohesive floor, F_c = 0): no rolling resistance at all, so the
// disk rolls down even a 1 % slope freely, a = (2/3) g sin θ, with T_r = 0 (μ_r = 0.5 ≫ tan θ,
// which under the load law would hold it at rest).
TEST(RollingLaw, NeckLawGivesNoRollingResistanceWithoutANeck) {
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    const Material mat{.friction = 1.0, .rolling_friction = 0.5, .rolling_law = RollingLaw::neck};
    Incline s(dt, std::atan(0.01), mat);
    ASSERT_EQ(s.necks, 0u);
    const double a = (2.0 / 3.0) * s.g_sin;
    const int steps = static_cast<int>(std::lround(0.5 / dt));
    for (int n = 1; n <= steps; ++n) {
      s.world.step();
      const ContactView c = s.world.contacts().at(0);
      ASSERT_NEAR(s.world.velocity(s.disk).x, n * dt * a, kTol * n * dt * kG) << "step " << n;
      ASSERT_EQ(c.torque_r, 0.0) << "step " << n;
      ASSERT_FALSE(c.neck);
    }
    // The same slope under the load law: held at rest by μ_r r N.
    Incline held(dt, std::atan(0.01), {.friction = 1.0, .rolling_friction = 0.5});
    for (int n = 0; n < steps; ++n) held.world.step();
    EXPECT_NEAR(held.world.velocity(held.disk).x, 0.0, 1e-12);
  }
}

// (2) Two equal disks pressed together by ±P along x, twisted by ±T.
struct TwistedPair {
  TwistedPair(double dt, const Material& mat, double load, double torque,
              SolverAcceleration acc = SolverAcceleration::none)
      : world(pair_settings(dt, mat, acc)) {
    a = world.add_disk({.position = {-kRadius, 0.0}, .radius = kRadius, .density = kDensity});
    b = world.add_disk({.position = {kRadius, 0.0}, .radius = kRadius, .density = kDensity});
    necks = world.form_necks(1e-9);
    world.set_external_force(a, {load, 0.0}, -torque);
    world.set_external_force(b, {-load, 0.0}, torque);
  }
  static WorldSettings pair_settings(double dt, const Material& mat, SolverAcceleration acc) {
    WorldSettings ws = settings(dt, {});
    ws.particle_material = mat;
    ws.solver.acceleration = acc;
    return ws;
  }
  World world;
  BodyId a, b;
  std::uint64_t necks = 0;
};

// A necked pair (F_c = 1, μ_r = 0.3, r̄ = r) under the loads P = 0, F_c, 10 F_c, 100 F_c: the
// largest torque T the contact resists, found as the bound it rolls at under T = 2 (μ_r r (P +
// F_c)) + 1, is T_r* = μ_r r (P + F_c) under the load law (growing with P without end) and
// μ_r r min(P + F_c, F_c) = μ_r r F_c under the neck law, the same at every load. The spin after
// one step is ω_b = (T − T_r*) Δt/I; at T = 0.99 T_r* the pair stays locked for 200 steps. The
// same with the Anderson, Tresca and MPRGP accelerations, which project on the same bound.
TEST(RollingLaw, NeckedPairRollingThresholdSaturatesAtTheNeckStrengthUnderIncreasingLoad) {
  const double fc = 1.0, mu_r = 0.3, dt = 1e-3;
  for (const auto acc : {SolverAcceleration::none, SolverAcceleration::anderson,
                         SolverAcceleration::tresca, SolverAcceleration::mprgp}) {
    for (const RollingLaw law : {RollingLaw::load, RollingLaw::neck}) {
      const Material mat{
          .friction = 1.0, .rolling_friction = mu_r, .cohesion_force = fc, .rolling_law = law};
      for (const double load : {0.0, 1.0, 10.0, 100.0}) {
        SCOPED_TRACE(::testing::Message()
                     << "acceleration " << int(acc) << ", law " << int(law) << ", P " << load);
        const double bound = predicted_bound(law, mu_r, kRadius, load, fc, true);
        const double expected =
            law == RollingLaw::load ? mu_r * kRadius * (load + fc) : mu_r * kRadius * fc;
        ASSERT_DOUBLE_EQ(bound, expected);
        const double torque = 2.0 * mu_r * kRadius * (load + fc) + 1.0;
        {
          TwistedPair s(dt, mat, load, torque, acc);
          ASSERT_EQ(s.necks, 1u);
          s.world.step();
          const ContactView c = s.world.contacts().at(0);
          EXPECT_NEAR(c.force_n, load, kTol * (load + fc));
          EXPECT_NEAR(std::abs(c.torque_r), bound, kTol * torque);
          EXPECT_EQ(c.state, kClosed | kRolling);
          const double inertia = s.world.inertia(s.b);
          EXPECT_NEAR(s.world.angular_velocity(s.b), (torque - bound) * dt / inertia,
                      kTol * torque * dt / inertia);
          EXPECT_NEAR(s.world.angular_velocity(s.a), -(torque - bound) * dt / inertia,
                      kTol * torque * dt / inertia);
        }
        {
          TwistedPair s(dt, mat, load, 0.99 * bound, acc);
          for (int n = 0; n < 200; ++n) s.world.step();
          const ContactView c = s.world.contacts().at(0);
          EXPECT_NEAR(s.world.angular_velocity(s.b), 0.0, kTol * bound * dt / s.world.inertia(s.b));
          EXPECT_NEAR(std::abs(c.torque_r), 0.99 * bound, kTol * torque);
          EXPECT_EQ(c.state, kClosed);
        }
      }
    }
  }
}

}  // namespace
}  // namespace compacta
