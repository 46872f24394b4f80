// Friction: a solid disk on an incline (Coulomb friction μ and rolling friction μ_r of the floor).
//
// The incline is a horizontal floor wall (normal n = +ŷ) under tilted gravity g(sin θ, −cos θ), so
// "down the incline" is +x. The wall is body a, the disk body b: t = ẑ × n = −x̂, the force on the
// disk is (−R_t, R_n), the torque on it T_r − r R_t, and u_t = −v_x − r ω; rolling without
// slipping down the incline is ω = −v_x/r. With m the disk mass, I = m r²/2, N = m g cos θ:
//   m dv/dt = m g sin θ − R_t,   I dω/dt = T_r − r R_t,   |R_t| ≤ μ N,   |T_r| ≤ μ_r r N.
// Under constant forces implicit Euler is exact at the step times for velocities,
// v_n = v_0 + n Δt a, and gives x_n = x_0 + v_0 n Δt + a Δt² n(n+1)/2 for positions, so every
// prediction below is checked to round-off, step by step, at two time steps.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 0.5;   // r ≠ 1 and m ≠ 1, so a missing factor r or m shows
constexpr double kDensity = 2.0;  // m = ρπr² = π/2
constexpr double kTol = 1e-10;    // relative: the predictions are exact up to round-off
constexpr double kTimeSteps[] = {1e-2, 1e-3};

// One disk resting on the floor of an incline of angle θ (tilted gravity).
struct Incline {
  Incline(double dt, double theta, const Material& floor_material, double v_start = 0.0,
          double w_start = 0.0)
      : world(settings(dt, theta)), x0{0.0, kRadius}, v0(v_start), w0(w_start) {
    floor = world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = floor_material});
    disk = world.add_disk({.position = x0,
                           .radius = kRadius,
                           .density = kDensity,
                           .velocity = {v_start, 0.0},
                           .angular_velocity = w_start});
    m = world.mass(disk);
    g_sin = kG * std::sin(theta);
    g_cos = kG * std::cos(theta);
  }

  static WorldSettings settings(double dt, double theta) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.gravity = {kG * std::sin(theta), -kG * std::cos(theta)};
    ws.solver.tolerance = 1e-12;
    return ws;
  }

  // The floor contact of the last step.
  ContactView contact() const {
    const std::vector<ContactView> cs = world.contacts();
    EXPECT_EQ(cs.size(), 1u);
    if (cs.empty()) return {};
    EXPECT_EQ(cs.front().a, floor);
    EXPECT_EQ(cs.front().b, disk);
    return cs.front();
  }

  World world;
  BodyId floor, disk;
  Vec2 x0;
  double v0, w0;
  double m = 0.0;
  double g_sin = 0.0, g_cos = 0.0;  // components of g along and normal to the incline
};

// A regime of constant accelerations and contact forces on the disk.
struct Regime {
  double a = 0.0;      // dv_x/dt (down the incline)
  double alpha = 0.0;  // dω/dt
  double force_t = 0.0;
  double torque_r = 0.0;
  bool sliding = false;                 // kSliding: |R_t| = μ R_n
  std::optional<bool> rolling = false;  // kRolling: |T_r| = μ_r r R_n (unchecked if empty)
};

// Rolling without slipping (ω = −v/r) with the rolling torque at its bound T_r = μ_r r N
// (μ_r = 0: free rolling): (m + I/r²) a = m g sin θ − μ_r N ⇒ a = (2/3) g (sin θ − μ_r cos θ),
// and the friction it needs is R_t = m g sin θ − m a = (1/3) m g sin θ + (2/3) μ_r N.
Regime rolling(const Incline& s, double mu_r) {
  Regime p;
  p.a = (2.0 / 3.0) * (s.g_sin - mu_r * s.g_cos);
  p.alpha = -p.a / kRadius;
  p.force_t = s.m * (s.g_sin - p.a);
  p.torque_r = mu_r * kRadius * s.m * s.g_cos;
  p.sliding = false;
  p.rolling = mu_r > 0.0 ? std::optional<bool>(true) : std::nullopt;
  return p;
}

// Sliding down the incline (u_t < 0, so R_t = +μ N) while rolling against T_r = +μ_r r N:
//   a = g (sin θ − μ cos θ),   I dω/dt = −(μ − μ_r) r N ⇒ dω/dt = −2 (μ − μ_r) g cos θ / r.
Regime sliding(const Incline& s, double mu, double mu_r) {
  Regime p;
  p.a = s.g_sin - mu * s.g_cos;
  p.alpha = -2.0 * (mu - mu_r) * s.g_cos / kRadius;
  p.force_t = mu * s.m * s.g_cos;
  p.torque_r = mu_r * kRadius * s.m * s.g_cos;
  p.sliding = true;
  p.rolling = mu_r > 0.0 ? std::optional<bool>(true) : std::nullopt;
  return p;
}

// At rest, stick and locked: R_t = m g sin θ, and torque balance T_r − r R_t = 0 gives
// T_r = r m g sin θ, inside the bounds while tan θ ≤ μ and tan θ ≤ μ_r.
Regime at_rest(const Incline& s) {
  Regime p;
  p.force_t = s.m * s.g_sin;
  p.torque_r = kRadius * s.m * s.g_sin;
  return p;
}

bool near(double value, double expected, double scale) {
  return std::abs(value - expected) <= kTol * scale;
}

// Steps the scene and checks every step against the regime: v_n = v_0 + n Δt a,
// ω_n = ω_0 + n Δt α, the disk stays on the floor with R_n = N, the contact forces and state are
// the regime's; at the end x_N = x_0 + v_0 N Δt + a Δt² N(N+1)/2, and likewise the angle.
// The local problem of the single contact, with its tangential and rolling rows coupled through
// W_tr = −r/I, is solved exactly, so each step converges in at most two sweeps (one to solve,
// one to confirm); a local solve that ignored W_tr would still converge, but only
// geometrically, in tens of sweeps.
void expect_regime(Incline& s, const Regime& p, int steps) {
  const double dt = s.world.settings().time_step;
  const double force = s.m * kG;
  const double speed = std::abs(s.v0) + kG * dt * steps;
  const double spin = std::abs(s.w0) + kG * dt * steps / kRadius;
  int failures = 0;
  for (int n = 1; n <= steps && failures < 5; ++n) {
    s.world.step();
    const double v = s.v0 + n * dt * p.a;
    const double w = s.w0 + n * dt * p.alpha;
    const ContactView c = s.contact();
    const bool ok = near(s.world.velocity(s.disk).x, v, speed) &&
                    near(s.world.velocity(s.disk).y, 0.0, speed) &&
                    near(s.world.angular_velocity(s.disk), w, spin) &&
                    near(c.force_n, s.m * s.g_cos, force) && near(c.force_t, p.force_t, force) &&
                    near(c.torque_r, p.torque_r, force * kRadius) && (c.state & kClosed) != 0 &&
                    ((c.state & kSliding) != 0) == p.sliding &&
                    (!p.rolling || ((c.state & kRolling) != 0) == *p.rolling) &&
                    s.world.last_step().converged && s.world.last_step().sweeps <= 2;
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "step " << n << ": v = " << s.world.velocity(s.disk).x << " (expected " << v
                    << "), v_y = " << s.world.velocity(s.disk).y
                    << ", w = " << s.world.angular_velocity(s.disk) << " (expected " << w
                    << "), R_n = " << c.force_n << " (expected " << s.m * s.g_cos
                    << "), R_t = " << c.force_t << " (expected " << p.force_t
                    << "), T_r = " << c.torque_r << " (expected " << p.torque_r
                    << "), state = " << int{c.state} << ", sliding expected " << p.sliding
                    << ", sweeps " << s.world.last_step().sweeps;
    }
  }
  const double tn = steps * dt;
  const double ramp = 0.5 * dt * dt * steps * (steps + 1.0);
  EXPECT_NEAR(s.world.position(s.disk).x, s.x0.x + s.v0 * tn + p.a * ramp, kTol * speed * tn);
  EXPECT_NEAR(s.world.position(s.disk).y, kRadius, kTol * speed * tn);
  EXPECT_NEAR(s.world.angle(s.disk), s.w0 * tn + p.alpha * ramp, kTol * spin * tn);
  EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
}

// tan θ > 3μ: the stick force (1/3) m g sin θ exceeds μ N, the disk slides with
// a = g (sin θ − μ cos θ), dω/dt = −2 μ g cos θ / r, R_n = m g cos θ, R_t = μ R_n, kSliding.
// The contact force on the disk is (−μ N, N).
TEST(Friction, InclineSlidesWhenTanThetaExceedsThreeMu) {
  const double mu = 0.2;
  const double theta = std::atan(1.0);  // tan θ = 1 > 3μ = 0.6
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline s(dt, theta, {.friction = mu});
    const Regime p = sliding(s, mu, 0.0);
    expect_regime(s, p, static_cast<int>(std::lround(0.5 / dt)));
    const Vec2 f = s.world.contact_force_on(s.disk);
    EXPECT_NEAR(f.x, -mu * s.m * s.g_cos, kTol * s.m * kG);
    EXPECT_NEAR(f.y, s.m * s.g_cos, kTol * s.m * kG);
  }
}

// tan θ < 3μ: rolling without slipping, a = (2/3) g sin θ, ω = −v/r exactly, the friction
// R_t = (1/3) m g sin θ < μ R_n, stick (no kSliding).
TEST(Friction, InclineRollsWithoutSlippingWhenTanThetaBelowThreeMu) {
  const double mu = 0.5;
  const double theta = std::atan(1.0);  // tan θ = 1 < 3μ = 1.5
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline s(dt, theta, {.friction = mu});
    const Regime p = rolling(s, 0.0);
    EXPECT_NEAR(p.force_t, s.m * s.g_sin / 3.0, 1e-14 * s.m * kG);
    EXPECT_LT(p.force_t, mu * s.m * s.g_cos);
    expect_regime(s, p, static_cast<int>(std::lround(0.5 / dt)));
    EXPECT_NEAR(s.world.angular_velocity(s.disk), -s.world.velocity(s.disk).x / kRadius,
                1e-12 * kG / kRadius);
  }
}

// The slip threshold is tan θ = 3μ: 1 % below arctan(3μ) the disk rolls (a = (2/3) g sin θ),
// 1 % above it slides (a = g (sin θ − μ cos θ)).
TEST(Friction, SlipOnsetIsAtTanThetaEqualsThreeMu) {
  const double mu = 0.3;
  const double critical = std::atan(3.0 * mu);
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Incline s(dt, 0.99 * critical, {.friction = mu});
      expect_regime(s, rolling(s, 0.0), 20);
    }
    {
      Incline s(dt, 1.01 * critical, {.friction = mu});
      expect_regime(s, sliding(s, mu, 0.0), 20);
    }
  }
}

// μ = 1, μ_r = 0.1, tan θ < μ_r (r̄ = r for a disk on a wall): the disk stays at rest with
// R_t = m g sin θ and the rolling torque T_r = r m g sin θ ≤ μ_r r N (torque balance), no slide
// and no roll flag, and no drift over many steps, even 1 % below the threshold.
TEST(Friction, RollingFrictionHoldsDiskAtRestWhileTanThetaBelowMuR) {
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    for (const double tan_theta : {0.5 * mu_r, 0.99 * mu_r}) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", tan theta " << tan_theta);
      Incline s(dt, std::atan(tan_theta), {.friction = 1.0, .rolling_friction = mu_r});
      const Regime p = at_rest(s);
      expect_regime(s, p, 1000);
      const ContactView c = s.contact();
      EXPECT_LE(std::abs(c.torque_r), mu_r * kRadius * c.force_n);
      EXPECT_NEAR(s.world.position(s.disk).x, s.x0.x, 1e-12);
      EXPECT_NEAR(s.world.angle(s.disk), 0.0, 1e-12);
    }
  }
}

// μ = 1, tan θ > μ_r (1 % above, and 2 μ_r): the disk rolls without slipping against the
// resisting torque T_r = μ_r r N: (m + I/r²) a = m g sin θ − μ_r m g cos θ ⇒
// a = (2/3) g (sin θ − μ_r cos θ), ω = −v/r, R_t = m g sin θ − m a; kRolling, no kSliding.
TEST(Friction, DiskRollsWithResistingTorqueWhenTanThetaExceedsMuR) {
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    for (const double tan_theta : {1.01 * mu_r, 2.0 * mu_r}) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", tan theta " << tan_theta);
      Incline s(dt, std::atan(tan_theta), {.friction = 1.0, .rolling_friction = mu_r});
      expect_regime(s, rolling(s, mu_r), static_cast<int>(std::lround(0.5 / dt)));
      EXPECT_NEAR(s.world.angular_velocity(s.disk), -s.world.velocity(s.disk).x / kRadius,
                  1e-12 * kG / kRadius);
    }
  }
}

// Flat floor (θ = 0), rolling start v_0 = 1, ω_0 = −v_0/r, μ_r = 0.1, μ = 1: the rolling torque
// μ_r r N decelerates the rolling disk at a = −(2/3) μ_r g (v_n = v_0 + n Δt a, ω = −v/r,
// R_t = −m a, T_r = μ_r r N) until the step n* = ⌈v_0/(|a| Δt)⌉, in which the locked contact
// (needing less than the bound) stops it exactly: t* = v_0/|a| lies in ((n*−1)Δt, n*Δt]. Then it
// stays at rest with no reversal, having rolled Δt Σ_{k<n*} v_k.
TEST(Friction, RollingFrictionStopsRollingDiskOnFlatFloorWithoutReversal) {
  const double mu_r = 0.1;
  const double v0 = 1.0;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline s(dt, 0.0, {.friction = 1.0, .rolling_friction = mu_r}, v0, -v0 / kRadius);
    const double decel = (2.0 / 3.0) * mu_r * kG;
    const double t_stop = v0 / decel;
    const int n_stop = static_cast<int>(std::ceil(t_stop / dt));
    ASSERT_GT(n_stop * dt - t_stop, 1e-3 * dt);  // the stop is not at a step boundary
    const int steps = n_stop + static_cast<int>(std::lround(1.0 / dt));
    const double force = s.m * kG;
    int failures = 0;
    for (int n = 1; n <= steps && failures < 5; ++n) {
      s.world.step();
      const double v = s.world.velocity(s.disk).x;
      const double w = s.world.angular_velocity(s.disk);
      const ContactView c = s.contact();
      bool ok = near(c.force_n, force, force) && (c.state & kClosed) != 0 &&
                (c.state & kSliding) == 0 && s.world.last_step().converged &&
                s.world.last_step().sweeps <= 2;
      if (n < n_stop) {
        const double expected = v0 - n * dt * decel;
        ok = ok && near(v, expected, v0) && near(w, -expected / kRadius, v0 / kRadius) &&
             near(c.force_t, s.m * decel, force) &&
             near(c.torque_r, mu_r * kRadius * force, force * kRadius) && (c.state & kRolling) != 0;
      } else {
        ok = ok && near(v, 0.0, v0) && near(w, 0.0, v0 / kRadius);
        if (n > n_stop) {
          ok = ok && near(c.force_t, 0.0, force) && near(c.torque_r, 0.0, force * kRadius) &&
               (c.state & kRolling) == 0;
        }
      }
      if (!ok) {
        ++failures;
        ADD_FAILURE() << "step " << n << " (stop expected at step " << n_stop << "): v = " << v
                      << ", w = " << w << ", R_t = " << c.force_t << ", T_r = " << c.torque_r
                      << ", state = " << int{c.state};
      }
    }
    const double rolled =
        dt * (n_stop - 1.0) * v0 - decel * dt * dt * 0.5 * (n_stop - 1.0) * n_stop;
    EXPECT_NEAR(s.world.position(s.disk).x, rolled, kTol * v0 * t_stop);
    EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
  }
}

// Coupled rows (W_tr = −r/I for a disk on a wall): rolling friction raises the friction that
// rolling without slipping needs to R_t = m g sin θ − m a = (1/3) m g sin θ + (2/3) μ_r N, so
// slipping starts at tan θ = 3μ − 2μ_r. μ = 0.3, μ_r = 0.1, tan θ = 0.6 < 0.7: it rolls with
// a = (2/3) g (sin θ − μ_r cos θ), R_t = (1/3 · 0.6 + 2/3 · 0.1) N < μ N, T_r = μ_r r N.
TEST(Friction, RollingFrictionRaisesFrictionNeededToRollWithoutSlipping) {
  const double mu = 0.3;
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline s(dt, std::atan(0.6), {.friction = mu, .rolling_friction = mu_r});
    const Regime p = rolling(s, mu_r);
    EXPECT_NEAR(p.force_t, (0.6 / 3.0 + 2.0 / 3.0 * mu_r) * s.m * s.g_cos, 1e-14 * s.m * kG);
    EXPECT_LT(p.force_t, mu * s.m * s.g_cos);
    expect_regime(s, p, static_cast<int>(std::lround(0.5 / dt)));
  }
}

// Both bounds active: μ = 0.3, μ_r = 0.1, tan θ = 0.8 — below 3μ (it would roll without rolling
// friction) but above 3μ − 2μ_r. The disk slides with R_t = μ N, a = g (sin θ − μ cos θ), and
// rolls against T_r = μ_r r N: I dω/dt = μ_r r N − μ r N ⇒ dω/dt = −2 (μ − μ_r) g cos θ / r;
// the slip u_t = −g t cos θ (tan θ − 3μ + 2μ_r) < 0 is consistent. kSliding | kRolling.
TEST(Friction, DiskSlidesAndRollsAgainstBothBoundsAboveThreeMuMinusTwoMuR) {
  const double mu = 0.3;
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline s(dt, std::atan(0.8), {.friction = mu, .rolling_friction = mu_r});
    expect_regime(s, sliding(s, mu, mu_r), static_cast<int>(std::lround(0.5 / dt)));
  }
}

// The slip threshold with rolling friction is tan θ = 3μ − 2μ_r: 1 % below arctan(3μ − 2μ_r)
// the disk rolls without slipping against T_r = μ_r r N, 1 % above it slides and rolls.
TEST(Friction, SlipOnsetWithRollingFrictionIsAtTanThetaEqualsThreeMuMinusTwoMuR) {
  const double mu = 0.3;
  const double mu_r = 0.1;
  const double critical = std::atan(3.0 * mu - 2.0 * mu_r);
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Incline s(dt, 0.99 * critical, {.friction = mu, .rolling_friction = mu_r});
      expect_regime(s, rolling(s, mu_r), 20);
    }
    {
      Incline s(dt, 1.01 * critical, {.friction = mu, .rolling_friction = mu_r});
      expect_regime(s, sliding(s, mu, mu_r), 20);
    }
  }
}

// μ_r > μ: the rolling torque can balance the whole friction torque, T_r = r R_t = μ r N ≤ μ_r r N,
// so for μ < tan θ < μ_r the disk slides without turning like a block: a = g (sin θ − μ cos θ),
// ω = 0, R_t = μ N; kSliding, no kRolling. Below tan θ = μ it rests.
TEST(Friction, DiskSlidesWithoutTurningWhenRollingFrictionExceedsFriction) {
  const double mu = 0.2;
  const double mu_r = 0.5;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Incline s(dt, std::atan(0.4), {.friction = mu, .rolling_friction = mu_r});
      Regime p = sliding(s, mu, mu_r);
      p.alpha = 0.0;
      p.torque_r = kRadius * p.force_t;
      p.rolling = false;
      expect_regime(s, p, static_cast<int>(std::lround(0.5 / dt)));
    }
    {
      Incline s(dt, std::atan(0.99 * mu), {.friction = mu, .rolling_friction = mu_r});
      expect_regime(s, at_rest(s), 100);
    }
  }
}

}  // namespace
}  // namespace compacta
