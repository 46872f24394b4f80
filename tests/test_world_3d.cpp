// The physics of the 3D engine World3 (src/world_3d.hpp): a sphere on an incline (rolling
// without slipping, sliding, rolling resistance, the isotropy of the cones), torsion friction,
// perfectly inelastic impacts, the momentum and energy books of a colliding cloud, statics of a
// pile, periodicity in x and z, and the solver methods refused in 3D. Cohesion (necks, chains,
// cantilevers) is in test_world_3d_cohesion.cpp.
//
// Conventions (world_3d.hpp, contact_law_3d.hpp): y is vertical, WorldSettings::gravity = (0, −g)
// acts as (0, −g, 0). Spheres: m = 4/3 π ρ r³, I = 2/5 m r². A contact's normal points from a to
// b, R_n > 0 is compressive, and R_t, T_r (tangent plane) and T_o (about n) act on b, the
// opposite on a. A sphere on a plane has the rolling radius r̄ = r, two spheres
// r̄ = 2 r_i r_j/(r_i + r_j). Bounds: |R_t| ≤ μ R_n, |T_r| ≤ μ_r r̄ R_n, |T_o| ≤ μ_o r̄ R_n
// (no cohesion here), disks in the tangent plane, not boxes.
//
// Under constant forces implicit Euler (v_{n+1} = v_n + Δt a, x_{n+1} = x_n + Δt v_{n+1}) is
// exact at the step times for velocities, v_n = v_0 + n Δt a, and gives
// x_n = x_0 + v_0 n Δt + a Δt² n(n+1)/2 for positions. With one contact the local solution is
// exact (contact_law_3d.hpp), so the predictions below hold to round-off, not to a discretisation
// error: the tolerances (kTol, relative to the scene's own scale g t, m g, …) are 1e-9, far above
// round-off and the solver's ε = 1e-10, and far below any error of the physics (a factor 5/7 vs
// 2/3, a missing r, a sign), which is O(1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rng.hpp"
#include "world_3d.hpp"
#include "world_3d_support.hpp"

namespace compacta {
namespace {

using namespace test3;

constexpr double kTol = 1e-9;
constexpr double kTimeSteps[] = {1e-2, 1e-3};
constexpr Vec3 kPlanePoint{0.3, -0.2, 0.7};  // off the origin, so a plane offset error shows

// ---------------------------------------------------------------------------------------------
// A sphere on an incline of angle θ whose downhill direction is turned by φ about the vertical:
// the plane through kPlanePoint with the unit normal
//     n = (−sin θ cos φ, cos θ, −sin θ sin φ),
// downhill s = −(cos θ cos φ, sin θ, cos θ sin φ) (s·n = 0, |s| = 1, g·s = g sin θ), and the
// axis e = n × s about which a sphere rolling down spins: rolling without slipping is
// v + ω × (−r n) = 0 ⇒ ω = (n × v)/r, i.e. ω = (v/r) e for v = v s. The sphere starts at rest
// touching the plane (gap 0), centre x_0 = P + r n. With N = m g cos θ and F the friction force
// up the slope (the contact force on the sphere N n − F s), T the rolling torque against the
// rolling (−T e):
//     m a = m g sin θ − F,     I α = r F − T,     (a along s, α along e).
struct Incline3 {
  Incline3(double dt, double theta, double phi, const Material& plane_material, Vec3 v_start = {},
           Vec3 w_start = {})
      : world(settings_3d(dt, -kG)), v0(v_start), w0(w_start) {
    n = {-std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
    s = {-std::cos(theta) * std::cos(phi), -std::sin(theta), -std::cos(theta) * std::sin(phi)};
    e = cross(n, s);
    plane = world.add_plane({.point = kPlanePoint, .normal = n, .material = plane_material});
    x0 = kPlanePoint + kRadius * n;
    sphere = world.add_sphere(sphere_at(x0, v_start, w_start));
    g_sin = kG * std::sin(theta);
    g_cos = kG * std::cos(theta);
  }

  ContactView3 contact() const {
    const std::vector<ContactView3> cs = world.contacts();
    EXPECT_EQ(cs.size(), 1u);
    const std::optional<ContactView3> c = contact_between(world, plane, sphere);
    EXPECT_TRUE(c.has_value());
    return c.value_or(ContactView3{});
  }

  World3 world;
  BodyId plane, sphere;
  Vec3 n{}, s{}, e{}, x0{};
  Vec3 v0{}, w0{};
  double g_sin = 0.0, g_cos = 0.0;
};

// A regime of constant accelerations and contact forces of the sphere on the incline.
struct Regime {
  double a = 0.0;       // along s
  double alpha = 0.0;   // along e
  double friction = 0;  // F, up the slope
  double rolling = 0;   // T, against the rolling
  bool sliding = false;
  bool rolling_flag = false;
};

// Rolling without slipping (a = r α) with T at its bound μ_r r N (μ_r = 0: free rolling):
// (m + I/r²) a = m g sin θ − μ_r N ⇒ a = 5/7 g (sin θ − μ_r cos θ), F = m (g sin θ − a).
Regime rolling(const Incline3& s, double mu_r) {
  Regime p;
  p.a = 5.0 / 7.0 * (s.g_sin - mu_r * s.g_cos);
  p.alpha = p.a / kRadius;
  p.friction = kMass * (s.g_sin - p.a);
  p.rolling = mu_r * kRadius * kMass * s.g_cos;
  p.rolling_flag = mu_r > 0.0;
  return p;
}

// Sliding down (the contact point slips downhill, so F = μ N up the slope), μ_r = 0:
// a = g (sin θ − μ cos θ), I α = r μ N ⇒ α = 5 μ g cos θ/(2 r).
Regime sliding(const Incline3& s, double mu) {
  Regime p;
  p.a = s.g_sin - mu * s.g_cos;
  p.alpha = 5.0 * mu * s.g_cos / (2.0 * kRadius);
  p.friction = mu * kMass * s.g_cos;
  p.sliding = true;
  return p;
}

// At rest, stick and locked: F = m g sin θ and T = r F = r m g sin θ (inside the bounds while
// tan θ ≤ μ and tan θ ≤ μ_r).
Regime at_rest(const Incline3& s) {
  Regime p;
  p.friction = kMass * s.g_sin;
  p.rolling = kRadius * kMass * s.g_sin;
  return p;
}

// Steps the incline and checks every step against the regime: v_n = n Δt a s, ω_n = n Δt α e,
// the contact force on the sphere N n − F s, the rolling torque −T e, no torsion, the state
// bits; at the end x_N = x_0 + a Δt² N(N+1)/2 s (the sphere started at rest).
void expect_regime(Incline3& s, const Regime& p, int steps) {
  const double dt = s.world.settings().time_step;
  const double force = kWeight;
  const double speed = kG * dt * steps;
  const double spin = speed / kRadius;
  int failures = 0;
  for (int k = 1; k <= steps && failures < 5; ++k) {
    s.world.step();
    const Vec3 v = (k * dt * p.a) * s.s;
    const Vec3 w = (k * dt * p.alpha) * s.e;
    const ContactView3 c = s.contact();
    const Vec3 f_t = -p.friction * s.s;
    const Vec3 t_r = -p.rolling * s.e;
    const std::uint8_t state = static_cast<std::uint8_t>(kClosed | (p.sliding ? kSliding : 0) |
                                                         (p.rolling_flag ? kRolling : 0));
    const bool ok = distance_inf(s.world.velocity(s.sphere), v) <= kTol * speed &&
                    distance_inf(s.world.angular_velocity(s.sphere), w) <= kTol * spin &&
                    std::abs(c.force_n - kMass * s.g_cos) <= kTol * force &&
                    distance_inf(c.force_t, f_t) <= kTol * force &&
                    distance_inf(c.torque_r, t_r) <= kTol * force * kRadius &&
                    std::abs(c.torque_o) <= kTol * force * kRadius && c.state == state &&
                    distance_inf(c.normal, s.n) <= 1e-12 && s.world.last_step().converged;
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "step " << k << ": v = " << str(s.world.velocity(s.sphere)) << " (expected "
                    << str(v) << "), w = " << str(s.world.angular_velocity(s.sphere))
                    << " (expected " << str(w) << "), R_n = " << c.force_n << " (expected "
                    << kMass * s.g_cos << "), R_t = " << str(c.force_t) << " (expected " << str(f_t)
                    << "), T_r = " << str(c.torque_r) << " (expected " << str(t_r)
                    << "), T_o = " << c.torque_o << ", state " << int{c.state} << " (expected "
                    << int{state} << "), normal " << str(c.normal);
    }
  }
  // The balance of the sphere as the engine sums it: force N n − F s, torque about the centre
  // (−r n) × (−F s) − T e = (r F − T) e = I α e.
  expect_near(s.world.contact_force_on(s.sphere), (kMass * s.g_cos) * s.n - p.friction * s.s,
              kTol * force, "contact force");
  expect_near(s.world.contact_torque_on(s.sphere), (kInertia * p.alpha) * s.e,
              kTol * force * kRadius, "contact torque");
  const double ramp = 0.5 * dt * dt * steps * (steps + 1.0);
  expect_near(s.world.position(s.sphere), s.x0 + (p.a * ramp) * s.s, kTol * speed * steps * dt,
              "position");
  EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
}

int steps_for(double t, double dt) {
  return static_cast<int>(std::lround(t / dt));
}

// μ = 0.3 ≥ 2/7 tan θ (tan θ = 1): the friction rolling needs, F = 2/7 m g sin θ, is inside the
// cone μ N, so the sphere rolls without slipping with a = 5/7 g sin θ (not 2/3 as a disk), ω = v/r
// about e, stick (state kClosed only).
TEST(World3Incline, SphereRollsWithoutSlippingAtFiveSeventhsGSinThetaWhenMuAboveTwoSeventhsTan) {
  const double theta = std::atan(1.0);
  const double mu = 0.3;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline3 s(dt, theta, 0.0, {.friction = mu});
    const Regime p = rolling(s, 0.0);
    ASSERT_LT(p.friction, mu * kMass * s.g_cos);
    expect_regime(s, p, steps_for(0.5, dt));
    const Vec3 v = s.world.velocity(s.sphere);
    expect_near(s.world.angular_velocity(s.sphere), (1.0 / kRadius) * cross(s.n, v),
                1e-12 * kG / kRadius, "omega = n x v / r");
    const double t = s.world.time();
    EXPECT_NEAR(norm(v), 5.0 / 7.0 * kG * std::sin(theta) * t, kTol * kG * t);
  }
}

// μ = 0.2 < 2/7 tan θ (tan θ = 1): the sphere slides, a = g (sin θ − μ cos θ),
// α = 5 μ g cos θ/(2 r), friction μ N up the slope, kSliding. (The slip rate
// a − r α = g (sin θ − 7/2 μ cos θ) > 0 stays positive: it never starts rolling.)
TEST(World3Incline, SphereSlidesWithCoulombFrictionWhenMuBelowTwoSeventhsTan) {
  const double theta = std::atan(1.0);
  const double mu = 0.2;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline3 s(dt, theta, 0.0, {.friction = mu});
    const Regime p = sliding(s, mu);
    ASSERT_GT(p.a - kRadius * p.alpha, 0.0);
    expect_regime(s, p, steps_for(0.5, dt));
  }
}

// The slip threshold is tan θ = 7/2 μ: 1 % below arctan(7/2 μ) the sphere rolls, 1 % above it
// slides.
TEST(World3Incline, SlipOnsetIsAtTanThetaEqualsSevenHalvesMu) {
  const double mu = 0.25;
  const double critical = std::atan(3.5 * mu);
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    {
      Incline3 s(dt, 0.99 * critical, 0.0, {.friction = mu});
      expect_regime(s, rolling(s, 0.0), 20);
    }
    {
      Incline3 s(dt, 1.01 * critical, 0.0, {.friction = mu});
      expect_regime(s, sliding(s, mu), 20);
    }
  }
}

// Isotropy: the same incline turned about the vertical by φ gives the same motion, turned with
// it: rolling (μ = 0.3) and sliding (μ = 0.2) at tan θ = 1, for downhill directions in the
// x–z plane off every axis. The sliding case loads the Coulomb cone at its bound, where a box
// |R_t,1|, |R_t,2| ≤ μ R_n in some tangent basis would give up to √2 μ R_n and a friction force
// not opposed to the slip.
TEST(World3Incline, InclineTurnedAboutTheVerticalGivesTheSameMotionTurnedWithIt) {
  const double theta = std::atan(1.0);
  const double dt = 1e-3;
  for (const double phi : {0.3, std::numbers::pi / 4.0, 1.2, std::numbers::pi / 2.0, 2.5, -2.0}) {
    SCOPED_TRACE(phi);
    {
      Incline3 s(dt, theta, phi, {.friction = 0.3});
      expect_regime(s, rolling(s, 0.0), 200);
    }
    {
      Incline3 s(dt, theta, phi, {.friction = 0.2});
      expect_regime(s, sliding(s, 0.2), 200);
      EXPECT_NEAR(norm(s.world.velocity(s.sphere)),
                  200 * dt * kG * (std::sin(theta) - 0.2 * std::cos(theta)), kTol * kG);
    }
  }
}

// The bowling ball: a sphere thrown flat on a horizontal plane (μ = 0.2) with v_0 in direction ψ
// in the x–z plane and no spin. While it slips, the friction μ m g is exactly opposed to the
// slip, so the velocity keeps its direction: v_k = (v_0 − k Δt μ g) v̂_0, ω_k = k Δt (5 μ g/(2 r))
// (ŷ × v̂_0), and the slip v − r ω falls at 7/2 μ g. In the step k* in which it would reverse
// the contact sticks, and from then on the sphere rolls at v = 5/7 v_0 (the angular momentum
// about the contact point, m r v_0, is kept: m r v + I v/r = 7/5 m r v), with no friction.
// A box-shaped cone would turn the velocity towards a diagonal of its basis.
TEST(World3Incline, ThrownSphereSlidesAgainstItsVelocityThenRollsAtFiveSevenths) {
  const double mu = 0.2;
  const double v0 = 2.0;
  for (const double dt : kTimeSteps) {
    for (const double psi : {0.0, 0.4, std::numbers::pi / 4.0, 2.0}) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", psi " << psi);
      const Vec3 dir{std::cos(psi), 0.0, std::sin(psi)};
      const Vec3 spin_axis = cross({0.0, 1.0, 0.0}, dir);
      Incline3 s(dt, 0.0, 0.0, {.friction = mu}, v0 * dir);
      const double t_roll = 2.0 * v0 / (7.0 * mu * kG);
      const int k_roll = static_cast<int>(std::ceil(t_roll / dt));
      ASSERT_GT(k_roll * dt - t_roll, 1e-3 * dt);  // not at a step boundary
      const int steps = k_roll + steps_for(0.2, dt);
      int failures = 0;
      for (int k = 1; k <= steps && failures < 5; ++k) {
        s.world.step();
        const bool slipping = k < k_roll;
        const double v = slipping ? v0 - k * dt * mu * kG : 5.0 / 7.0 * v0;
        const double w = slipping ? k * dt * 2.5 * mu * kG / kRadius : 5.0 / 7.0 * v0 / kRadius;
        const ContactView3 c = s.contact();
        const std::uint8_t state =
            static_cast<std::uint8_t>(slipping ? kClosed | kSliding : kClosed);
        bool ok = distance_inf(s.world.velocity(s.sphere), v * dir) <= kTol * v0 &&
                  distance_inf(s.world.angular_velocity(s.sphere), w * spin_axis) <=
                      kTol * v0 / kRadius &&
                  std::abs(c.force_n - kWeight) <= kTol * kWeight && c.state == state;
        if (slipping) {
          ok = ok && distance_inf(c.force_t, (-mu * kWeight) * dir) <= kTol * kWeight;
        } else if (k > k_roll) {
          ok = ok && norm(c.force_t) <= kTol * kWeight;
        }
        if (!ok) {
          ++failures;
          ADD_FAILURE() << "step " << k << " (rolling from step " << k_roll
                        << "): v = " << str(s.world.velocity(s.sphere)) << " (expected "
                        << str(v * dir) << "), w = " << str(s.world.angular_velocity(s.sphere))
                        << " (expected " << str(w * spin_axis) << "), R_t = " << str(c.force_t)
                        << ", state " << int{c.state};
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Rolling resistance (M8, r̄ = r on a plane), μ = 1 (Coulomb never binds).

// tan θ < μ_r = 0.1 (half and 99 % of it), incline turned by φ = 0 and 0.7: the sphere stays at
// rest for 1000 steps, the contact holding F = m g sin θ and T = r m g sin θ ≤ μ_r r N, locked,
// no drift.
TEST(World3RollingResistance, SphereRestsOnInclineWhileTanThetaBelowMuR) {
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    for (const double tan_theta : {0.5 * mu_r, 0.99 * mu_r}) {
      for (const double phi : {0.0, 0.7}) {
        SCOPED_TRACE(::testing::Message()
                     << "dt " << dt << ", tan theta " << tan_theta << ", phi " << phi);
        Incline3 s(dt, std::atan(tan_theta), phi, {.friction = 1.0, .rolling_friction = mu_r});
        expect_regime(s, at_rest(s), 1000);
        expect_near(s.world.position(s.sphere), s.x0, 1e-12, "position");
        expect_near(s.world.velocity(s.sphere), {}, 1e-12, "velocity");
      }
    }
  }
}

// tan θ > μ_r (1 % above, and 2 μ_r): the sphere rolls without slipping against T = μ_r r N,
// a = 5/7 g (sin θ − μ_r cos θ), kRolling and not kSliding (F = m g (2/7 sin θ + 5/7 μ_r cos θ)
// < μ N).
TEST(World3RollingResistance, SphereRollsWithReducedAccelerationWhenTanThetaAboveMuR) {
  const double mu_r = 0.1;
  for (const double dt : kTimeSteps) {
    for (const double tan_theta : {1.01 * mu_r, 2.0 * mu_r}) {
      for (const double phi : {0.0, 0.7}) {
        SCOPED_TRACE(::testing::Message()
                     << "dt " << dt << ", tan theta " << tan_theta << ", phi " << phi);
        Incline3 s(dt, std::atan(tan_theta), phi, {.friction = 1.0, .rolling_friction = mu_r});
        const Regime p = rolling(s, mu_r);
        ASSERT_GT(p.a, 0.0);
        expect_regime(s, p, steps_for(0.5, dt));
      }
    }
  }
}

// A locked contact (at rest on an incline, tan θ = 0.05 < μ_r = 0.1, turned by φ = 0.7, 2000
// steps at Δt = 1e-3) keeps its friction force in the tangent plane: |R_t·n| stays at round-off
// (1e-12 m g), and R_n = m g cos θ. (The free minimiser of the coupled tangential/rolling block
// is found in the tangent plane, where n × (n × x) = −x; a component of P_t along n is outside
// that plane and must not be carried from sweep to sweep or from step to step.)
TEST(World3RollingResistance, LockedContactKeepsItsFrictionForceInTheTangentPlane) {
  Incline3 s(1e-3, std::atan(0.05), 0.7, {.friction = 1.0, .rolling_friction = 0.1});
  for (int k = 1; k <= 2000; ++k) {
    s.world.step();
    const ContactView3 c = s.contact();
    ASSERT_LE(std::abs(dot(c.force_t, c.normal)), 1e-12 * kWeight)
        << "step " << k << ": R_t = " << str(c.force_t) << ", n = " << str(c.normal)
        << ", R_n = " << c.force_n;
    ASSERT_NEAR(c.force_n, kMass * s.g_cos, 1e-9 * kWeight) << "step " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Torsion friction (M12): |T_o| ≤ μ_o r̄ R_n about the normal.

// A sphere resting on a horizontal plane (μ = 0.5, μ_o = 0.1), spinning at ω_0 = 5 about the
// vertical: T_o = −μ_o r m g about ŷ decelerates it at dω/dt = −μ_o r m g/I = −5 μ_o g/(2 r),
// state kClosed | kTwisting, ω_k = ω_0 − k Δt |dω/dt| until the step k* = ⌈ω_0/(|dω/dt| Δt)⌉ in
// which the clamp no longer binds and stops it exactly; then it stays at rest (no reversal),
// T_o = 0. The spin along the normal makes no slip (ω ∥ n), so the centre never moves.
TEST(World3Torsion, TorsionFrictionStopsASpinningSphereAtOmegaOverDecelerationWithoutReversal) {
  const double mu_o = 0.1;
  const double w0 = 5.0;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    Incline3 s(dt, 0.0, 0.0, {.friction = 0.5, .torsion_friction = mu_o}, {}, {0.0, w0, 0.0});
    const double decel = mu_o * kRadius * kWeight / kInertia;
    ASSERT_NEAR(decel, 2.5 * mu_o * kG / kRadius, 1e-12 * decel);
    const double t_stop = w0 / decel;
    const int k_stop = static_cast<int>(std::ceil(t_stop / dt));
    ASSERT_GT(k_stop * dt - t_stop, 1e-3 * dt);
    const int steps = k_stop + steps_for(0.5, dt);
    int failures = 0;
    for (int k = 1; k <= steps && failures < 5; ++k) {
      s.world.step();
      const double w = k < k_stop ? w0 - k * dt * decel : 0.0;
      const ContactView3 c = s.contact();
      bool ok = distance_inf(s.world.angular_velocity(s.sphere), {0.0, w, 0.0}) <= kTol * w0 &&
                distance_inf(s.world.velocity(s.sphere), {}) <= kTol * kG * dt &&
                std::abs(c.force_n - kWeight) <= kTol * kWeight &&
                norm(c.force_t) <= kTol * kWeight && norm(c.torque_r) <= kTol * kWeight * kRadius;
      if (k < k_stop) {
        ok = ok && std::abs(c.torque_o + mu_o * kRadius * kWeight) <= kTol * kWeight * kRadius &&
             c.state == (kClosed | kTwisting);
      } else if (k > k_stop) {
        ok = ok && std::abs(c.torque_o) <= kTol * kWeight * kRadius && c.state == kClosed;
      }
      if (!ok) {
        ++failures;
        ADD_FAILURE() << "step " << k << " (stop expected in step " << k_stop
                      << "): w = " << str(s.world.angular_velocity(s.sphere)) << " (expected " << w
                      << "), T_o = " << c.torque_o << " (expected "
                      << (k < k_stop ? -mu_o * kRadius * kWeight : 0.0) << "), state "
                      << int{c.state};
      }
    }
    expect_near(s.world.position(s.sphere), s.x0, 1e-12, "position");
    EXPECT_EQ(s.world.run_stats().steps_at_cap, 0u);
  }
}

// μ_o = 0 (and μ = 0.5): nothing resists a spin about the normal; ω stays ω_0 to round-off over
// 1000 steps, T_o = 0, no kTwisting.
TEST(World3Torsion, WithoutTorsionFrictionTheSphereSpinsForever) {
  const double w0 = 5.0;
  Incline3 s(1e-3, 0.0, 0.0, {.friction = 0.5}, {}, {0.0, w0, 0.0});
  for (int k = 1; k <= 1000; ++k) {
    s.world.step();
    const ContactView3 c = s.contact();
    ASSERT_NEAR(s.world.angular_velocity(s.sphere).y, w0, 1e-12 * w0) << "step " << k;
    ASSERT_EQ(c.torque_o, 0.0) << "step " << k;
    ASSERT_EQ(c.state, kClosed) << "step " << k;
  }
}

// Two unequal spheres (r_i = 0.5, r_j = 1) pressed together along x̂ by ±P (no gravity) and
// spinning about their common normal at ω_i = 3, ω_j = −2: the torsion torque ±μ_o r̄ P with the
// harmonic rolling radius r̄ = 2 r_i r_j/(r_i + r_j) = 2/3 (not r_i, r_j, nor their mean) acts
// on the relative spin, dω_j/dt = +μ_o r̄ P/I_j, dω_i/dt = −μ_o r̄ P/I_i, until the relative spin
// vanishes in step k*; then both turn together at the common ω_c = (I_i ω_i + I_j ω_j)/(I_i + I_j)
// (the spin about x̂ is conserved by the pair torque).
TEST(World3Torsion, TorsionBetweenUnequalSpheresActsWithTheHarmonicRollingRadius) {
  const double mu_o = 0.2;
  const double push = 10.0;
  const double ri = 0.5, rj = 1.0;
  const double rbar = 2.0 * ri * rj / (ri + rj);
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    World3 w(settings_3d(dt, 0.0, {.friction = 0.5, .torsion_friction = mu_o}));
    const BodyId a = w.add_sphere({.position = {1.0, 2.0, 3.0},
                                   .radius = ri,
                                   .density = kDensity,
                                   .angular_velocity = {3.0, 0.0, 0.0}});
    const BodyId b = w.add_sphere({.position = {1.0 + ri + rj, 2.0, 3.0},
                                   .radius = rj,
                                   .density = kDensity,
                                   .angular_velocity = {-2.0, 0.0, 0.0}});
    w.set_external_force(a, {push, 0.0, 0.0});
    w.set_external_force(b, {-push, 0.0, 0.0});
    const double ii = w.inertia(a), ij = w.inertia(b);
    ASSERT_NEAR(ii, 0.4 * w.mass(a) * ri * ri, 1e-12 * ii);
    const double torque = mu_o * rbar * push;
    const double rate = torque * (1.0 / ii + 1.0 / ij);
    const double t_stop = 5.0 / rate;
    const int k_stop = static_cast<int>(std::ceil(t_stop / dt));
    ASSERT_GT(k_stop * dt - t_stop, 1e-3 * dt);
    const double wc = (ii * 3.0 + ij * -2.0) / (ii + ij);
    int failures = 0;
    for (int k = 1; k <= k_stop + 50 && failures < 5; ++k) {
      w.step();
      const bool twisting = k < k_stop;
      const double wi = twisting ? 3.0 - k * dt * torque / ii : wc;
      const double wj = twisting ? -2.0 + k * dt * torque / ij : wc;
      const ContactView3 c = contact_between(w, a, b).value_or(ContactView3{});
      bool ok = std::abs(w.angular_velocity(a).x - wi) <= kTol * 3.0 &&
                std::abs(w.angular_velocity(b).x - wj) <= kTol * 3.0 &&
                std::abs(c.force_n - push) <= kTol * push;
      if (twisting) {
        ok = ok && std::abs(c.torque_o - torque) <= kTol * torque &&
             c.state == (kClosed | kTwisting);
      }
      if (!ok) {
        ++failures;
        ADD_FAILURE() << "step " << k << " (stop in step " << k_stop
                      << "): w_i = " << w.angular_velocity(a).x << " (expected " << wi
                      << "), w_j = " << w.angular_velocity(b).x << " (expected " << wj
                      << "), T_o = " << c.torque_o << " (expected " << torque << "), state "
                      << int{c.state};
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Impacts: the predicted-gap constraint h' = h + Δt u_n' ≥ 0 makes every impact perfectly
// inelastic. In the step k* in which the free motion would close the gap the pair gets
// u_n' = −h/Δt (the gap closes exactly at the end of the step); from then on u_n' = 0.

double gap(const World3& w, BodyId a, BodyId b) {
  return norm(w.position(b) - w.position(a)) - w.radius(a) - w.radius(b);
}

// Two spheres (equal; then unequal radius, unequal density) head-on along e = (0.3, −0.5, 0.8)/|·|
// at v_1 = 1.5 e, v_2 = −0.5 e from the gap h_0, frictionless, no cohesion, no gravity: free
// flight until step k*, u_n = −h_{k*−1}/Δt in it, then both move with the common velocity
// V = (m_1 v_1 + m_2 v_2)/(m_1 + m_2) touching; momentum is conserved to round-off in every step
// (1e-14 of Σ m|v|), and the energy lost is ½ m_1 m_2/(m_1 + m_2) (v_1 − v_2)².
TEST(World3Impacts, HeadOnPairEndsWithZeroRelativeNormalVelocityAndConservesMomentum) {
  const double h0 = 0.3125;
  const double v1 = 1.5, v2 = -0.5;
  const Vec3 e = unit({0.3, -0.5, 0.8});
  struct Spec {
    double r, rho;
  };
  const std::pair<Spec, Spec> pairs[] = {
      {{0.5, 2.0}, {0.5, 2.0}}, {{0.5, 2.0}, {1.0, 2.0}}, {{0.5, 2.0}, {0.5, 5.0}}};
  for (const double dt : kTimeSteps) {
    for (const auto& [s1, s2] : pairs) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", r2 " << s2.r << ", rho2 " << s2.rho);
      World3 w(settings_3d(dt, 0.0));
      const Vec3 x1{0.3, -0.2, 0.1};
      const Vec3 x2 = x1 + (s1.r + s2.r + h0) * e;
      const BodyId a =
          w.add_sphere({.position = x1, .radius = s1.r, .density = s1.rho, .velocity = v1 * e});
      const BodyId b =
          w.add_sphere({.position = x2, .radius = s2.r, .density = s2.rho, .velocity = v2 * e});
      const std::vector<BodyId> both = {a, b};
      const double m1 = w.mass(a), m2 = w.mass(b);
      ASSERT_NEAR(m1, 4.0 / 3.0 * std::numbers::pi * s1.rho * s1.r * s1.r * s1.r, 1e-14 * m1);
      const Vec3 p0 = momentum(w, both);
      const double p_scale = m1 * std::abs(v1) + m2 * std::abs(v2);
      const double ke0 = kinetic_energy(w, both);
      const double u0 = v2 - v1;
      int k_star = 1;
      while (h0 + k_star * dt * u0 >= 0.0) ++k_star;
      const double h_before = h0 + (k_star - 1) * dt * u0;
      const int steps = steps_for(0.5, dt);
      for (int k = 1; k <= steps; ++k) {
        w.step();
        ASSERT_LE(distance_inf(momentum(w, both), p0), 1e-14 * p_scale) << "step " << k;
        const double un = dot(w.velocity(b) - w.velocity(a), e);
        if (k < k_star) {
          ASSERT_NEAR(un, u0, 1e-13) << "free flight, step " << k;
        } else if (k == k_star) {
          ASSERT_NEAR(un, -h_before / dt, 1e-10) << "the impact step closes the gap exactly";
          ASSERT_NEAR(gap(w, a, b), 0.0, 1e-12);
        } else {
          ASSERT_NEAR(un, 0.0, 1e-12) << "perfectly inelastic, step " << k;
        }
      }
      const Vec3 vc = ((m1 * v1 + m2 * v2) / (m1 + m2)) * e;
      expect_near(w.velocity(a), vc, 1e-12, "v_a");
      expect_near(w.velocity(b), vc, 1e-12, "v_b");
      expect_near(w.angular_velocity(a), {}, 1e-14, "w_a");
      EXPECT_NEAR(gap(w, a, b), 0.0, 1e-12);
      const double loss = 0.5 * m1 * m2 / (m1 + m2) * u0 * u0;
      EXPECT_NEAR(ke0 - kinetic_energy(w, both), loss, 1e-12 * ke0);
    }
  }
}

// A sphere hits a frictionless horizontal plane obliquely, v = (0.7, −1.3, −0.4), spinning at
// (1, 2, 3): the impact stops the normal component only; the tangential velocity (0.7, 0, −0.4)
// and the spin are kept exactly (no friction, no torque), and the sphere slides on touching the
// plane.
TEST(World3Impacts, ObliqueFrictionlessImpactOnAPlaneKeepsTheTangentialVelocityAndSpin) {
  const Vec3 v0{0.7, -1.3, -0.4};
  const Vec3 w0{1.0, 2.0, 3.0};
  const double h0 = 0.05;
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    World3 w(settings_3d(dt, 0.0));
    const BodyId floor = w.add_plane({.point = {0.0, 0.0, 0.0}, .normal = {0.0, 1.0, 0.0}});
    const BodyId s = w.add_sphere(sphere_at({0.2, kRadius + h0, -0.3}, v0, w0));
    int k_star = 1;
    while (h0 + k_star * dt * v0.y >= 0.0) ++k_star;
    const double h_before = h0 + (k_star - 1) * dt * v0.y;
    for (int k = 1; k <= k_star + 20; ++k) {
      w.step();
      const Vec3 v = w.velocity(s);
      // Frictionless: the tangential impulses are zero, not merely small (1e-14: round-off).
      ASSERT_NEAR(v.x, v0.x, 1e-14) << "step " << k;
      ASSERT_NEAR(v.z, v0.z, 1e-14) << "step " << k;
      ASSERT_LE(distance_inf(w.angular_velocity(s), w0), 1e-14) << "step " << k;
      // −h/Δt of the impact step carries the round-off of h amplified by 1/Δt: 1e-10.
      const double vy = k < k_star ? v0.y : k == k_star ? -h_before / dt : 0.0;
      ASSERT_NEAR(v.y, vy, k == k_star ? 1e-10 : 1e-12) << "step " << k;
    }
    EXPECT_NEAR(w.position(s).y, kRadius, 1e-12);
    const std::optional<ContactView3> c = contact_between(w, floor, s);
    ASSERT_TRUE(c.has_value());
    // Touching at zero normal velocity: no force but round-off (a gap of 1e-16 is m h/Δt² ~ 1e-10).
    EXPECT_NEAR(c->force_n, 0.0, 1e-8);
  }
}

// ---------------------------------------------------------------------------------------------
// Books of a colliding cloud.

// 4 × 3 × 4 polydisperse spheres (r ∈ [0.4, 0.6], ρ ∈ [0.5, 2]) on a jittered grid of pitch 1.6
// in x–z periodic box L_x = L_z = 6.4 (no walls, no gravity, free in y), random velocities in
// [−1, 1]³ plus a drift, random spins in [−2, 2]³.
struct Cloud {
  std::vector<BodyId> spheres;
};
constexpr int kCloudNx = 4, kCloudNy = 3, kCloudNz = 4;
constexpr double kCloudPitch = 1.6;
constexpr double kCloudPeriod = kCloudNx * kCloudPitch;

Cloud make_cloud(World3& w, std::uint64_t seed, bool spins = true) {
  Rng rng(seed);
  Cloud c;
  for (int i = 0; i < kCloudNx; ++i) {
    for (int j = 0; j < kCloudNy; ++j) {
      for (int k = 0; k < kCloudNz; ++k) {
        const Vec3 x{(i + 0.5) * kCloudPitch + rng.uniform(-0.15, 0.15),
                     (j + 0.5) * kCloudPitch + rng.uniform(-0.15, 0.15),
                     (k + 0.5) * kCloudPitch + rng.uniform(-0.15, 0.15)};
        const Vec3 v{0.3 + rng.uniform(-1, 1), rng.uniform(-1, 1), -0.2 + rng.uniform(-1, 1)};
        const Vec3 om{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
        c.spheres.push_back(w.add_sphere({.position = x,
                                          .radius = rng.uniform(0.4, 0.6),
                                          .density = rng.uniform(0.5, 2.0),
                                          .velocity = v,
                                          .angular_velocity = spins ? om : Vec3{}}));
      }
    }
  }
  return c;
}

WorldSettings cloud_settings(double dt, const Material& m, bool periodic) {
  WorldSettings ws = settings_3d(dt, 0.0, m);
  ws.solver.tolerance = 1e-9;
  ws.solver.max_sweeps = 2000;
  ws.periodic_x = periodic;
  ws.period_x = periodic ? kCloudPeriod : 0.0;
  return ws;
}

// Every impulse acts with opposite signs on the two bodies of a pair, through the seams too, and
// nothing else acts, so P = Σ m v is conserved to round-off (1e-12 of Σ m|v|, against O(1)
// changes of single momenta) over 2 time units, with friction, rolling and torsion friction; and
// without cohesion every contact impulse does non-positive work, so the kinetic energy (with the
// spins) never increases: KE_{k+1} ≤ KE_k (1 + 1e-12) + 1e-14 KE_0 (round-off and the solver's
// ε = 1e-9 on the work of the impulses). The collisions must happen: closed contacts in many
// steps, and KE falls.
TEST(World3Books, PeriodicCloudConservesMomentumAndNeverGainsKineticEnergy) {
  const Material m{.friction = 0.4, .rolling_friction = 0.05, .torsion_friction = 0.05};
  for (const double dt : kTimeSteps) {
    SCOPED_TRACE(dt);
    World3 w(cloud_settings(dt, m, true), kCloudPeriod);
    ASSERT_TRUE(w.box().x && w.box().z);
    const Cloud c = make_cloud(w, 3);
    const Vec3 p0 = momentum(w, c.spheres);
    double scale = 0.0;
    for (const BodyId b : c.spheres) scale += w.mass(b) * norm(w.velocity(b));
    const double ke0 = kinetic_energy(w, c.spheres);
    double ke = ke0;
    double max_dev = 0.0;
    std::uint64_t closed_steps = 0;
    const int steps = steps_for(dt > 5e-3 ? 10.0 : 2.0, dt);
    for (int k = 1; k <= steps; ++k) {
      w.step();
      closed_steps += w.last_step().closed;
      max_dev = std::max(max_dev, distance_inf(momentum(w, c.spheres), p0));
      const double next = kinetic_energy(w, c.spheres);
      ASSERT_LE(next, ke * (1.0 + 1e-12) + 1e-14 * ke0) << "step " << k;
      ke = next;
      for (const BodyId b : c.spheres) {
        const Vec3 x = w.position(b);
        ASSERT_TRUE(x.x >= 0.0 && x.x < kCloudPeriod && x.z >= 0.0 && x.z < kCloudPeriod)
            << "step " << k << ": sphere " << b.index << " at " << str(x);
      }
    }
    EXPECT_LE(max_dev, 1e-12 * scale) << "max |dP| / sum m|v| = " << max_dev / scale;
    RecordProperty(dt > 5e-3 ? "closed_rows_dt1e-2" : "closed_rows_dt1e-3",
                   testing::PrintToString(closed_steps));
    RecordProperty(dt > 5e-3 ? "ke_ratio_dt1e-2" : "ke_ratio_dt1e-3",
                   testing::PrintToString(ke / ke0));
    EXPECT_GT(closed_steps, 30u) << "collisions must happen";
    EXPECT_LT(ke, 0.8 * ke0) << "inelastic collisions dissipate";
    EXPECT_GT(norm(p0), 0.1 * scale) << "a non-zero total momentum is conserved";
  }
}

// The same books with cohesion (F_c = 0.2, necks on contact): momentum is still conserved to
// round-off (the kinetic energy may rise as opened necks pull back).
TEST(World3Books, CohesivePeriodicCloudConservesMomentum) {
  const Material m{.friction = 0.4,
                   .rolling_friction = 0.05,
                   .torsion_friction = 0.05,
                   .cohesion_force = 0.2,
                   .cohesion_range = 0.02};
  const double dt = 1e-3;
  World3 w(cloud_settings(dt, m, true), kCloudPeriod);
  const Cloud c = make_cloud(w, 5);
  const Vec3 p0 = momentum(w, c.spheres);
  double scale = 0.0;
  for (const BodyId b : c.spheres) scale += w.mass(b) * norm(w.velocity(b));
  double max_dev = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    w.step();
    max_dev = std::max(max_dev, distance_inf(momentum(w, c.spheres), p0));
  }
  EXPECT_LE(max_dev, 1e-12 * scale) << "max |dP| / sum m|v| = " << max_dev / scale;
  EXPECT_GT(w.run_stats().necks_formed, 5u) << "collisions must form necks";
}

// Without friction every impulse is central, P_n n along the line of centres at the start of the
// step, and implicit Euler keeps Σ m x × v exactly under central pair impulses
// (x_{k+1} × v_{k+1} = x_k × v_{k+1}, and Σ (x_b − x_a) × P n = 0): in a free cloud (not
// periodic, where positions jump at the seams) the orbital angular momentum about the origin is
// conserved to round-off and every spin is untouched.
TEST(World3Books, FrictionlessFreeCloudConservesAngularMomentum) {
  const double dt = 1e-3;
  World3 w(cloud_settings(dt, {}, false));
  const Cloud c = make_cloud(w, 11);
  const auto orbital = [&] {
    Vec3 l{};
    for (const BodyId b : c.spheres) l += w.mass(b) * cross(w.position(b), w.velocity(b));
    return l;
  };
  const Vec3 l0 = orbital();
  double scale = 0.0;
  for (const BodyId b : c.spheres) scale += w.mass(b) * norm(w.position(b)) * norm(w.velocity(b));
  std::vector<Vec3> spins;
  for (const BodyId b : c.spheres) spins.push_back(w.angular_velocity(b));
  std::uint64_t closed_steps = 0;
  double max_dev = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    w.step();
    closed_steps += w.last_step().closed;
    max_dev = std::max(max_dev, distance_inf(orbital(), l0));
  }
  EXPECT_LE(max_dev, 1e-12 * scale) << "max |dL| / sum m|x||v| = " << max_dev / scale;
  for (std::size_t i = 0; i < c.spheres.size(); ++i) {
    EXPECT_LE(distance_inf(w.angular_velocity(c.spheres[i]), spins[i]), 1e-14) << "sphere " << i;
  }
  RecordProperty("closed_rows", testing::PrintToString(closed_steps));
  EXPECT_GT(closed_steps, 20u) << "collisions must happen";
}

// ---------------------------------------------------------------------------------------------
// Statics.

// A tetrahedral pile of four equal spheres on a frictional horizontal plane (μ = 0.5 everywhere,
// μ_r = 0.05): three touching in an equilateral triangle of side 2r, the fourth in their pocket
// at height r + 2r √(2/3). The pile is statically indeterminate, but at rest the momentum balance
// of the whole pile fixes the total force of the plane: 4 m g up, nothing sideways, and no
// sphere moves. The solver's ε = 1e-10 leaves force errors ~1e-10 m g: checked at 1e-8. Without
// friction the same pile collapses (the top sphere wedges the others apart), which shows that
// friction is what holds it.
TEST(World3Statics, TetrahedralPilePlaneForceEqualsTotalWeight) {
  for (const double dt : kTimeSteps) {
    for (const double mu : {0.5, 0.0}) {
      SCOPED_TRACE(::testing::Message() << "dt " << dt << ", mu " << mu);
      const Material m{.friction = mu, .rolling_friction = mu > 0.0 ? 0.05 : 0.0};
      World3 w(settings_3d(dt, -kG, m));
      const BodyId floor = w.add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}, .material = m});
      const Vec3 centre{1.0, 0.0, 2.0};
      std::vector<Vec3> x0;
      const double ring = 2.0 * kRadius / std::sqrt(3.0);
      for (int k = 0; k < 3; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 3.0 + 0.3;
        x0.push_back(centre + Vec3{ring * std::cos(a), kRadius, ring * std::sin(a)});
      }
      x0.push_back(centre + Vec3{0.0, kRadius + 2.0 * kRadius * std::sqrt(2.0 / 3.0), 0.0});
      std::vector<BodyId> spheres;
      for (const Vec3& x : x0) spheres.push_back(w.add_sphere(sphere_at(x)));
      for (int k = 0; k < steps_for(1.0, dt); ++k) w.step();
      EXPECT_EQ(w.run_stats().steps_at_cap, 0u);
      if (mu > 0.0) {
        const double weight = 4.0 * kWeight;
        expect_near(w.contact_force_on(floor), {0.0, -weight, 0.0}, 1e-8 * weight,
                    "force on the plane");
        // The same from the contact list: the forces on the spheres from the plane.
        Vec3 sum{};
        int plane_contacts = 0;
        for (const BodyId b : spheres) {
          const std::optional<ContactView3> c = contact_between(w, floor, b);
          if (!c || c->force_n == 0.0) continue;
          ++plane_contacts;
          sum += c->force_n * c->normal + c->force_t;
        }
        EXPECT_EQ(plane_contacts, 3);
        expect_near(sum, {0.0, weight, 0.0}, 1e-8 * weight, "sum over the plane contacts");
        for (std::size_t i = 0; i < spheres.size(); ++i) {
          expect_near(w.position(spheres[i]), x0[i], 1e-9, "position");
          expect_near(w.velocity(spheres[i]), {}, 1e-9, "velocity");
        }
      } else {
        EXPECT_LT(w.position(spheres[3]).y, x0[3].y - 0.1 * kRadius);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Periodicity in x and z (L_x = L_z = 6): pairs through the seams.

constexpr double kPeriod = 6.0;

WorldSettings periodic_settings(double dt) {
  WorldSettings ws = settings_3d(dt, 0.0);
  ws.periodic_x = true;
  ws.period_x = kPeriod;
  return ws;
}

// Spheres 0.05 apart (gap) through the x seam, the z seam and the corner, with a sideways offset
// of 0.2 in y: the contact is found with the normal across the seam from a to b's nearest image
// (d = (±1.05, 0.2, 0)-like, not across the box), the gap |d| − 2r, and the point midway across
// the gap, a's centre + (r + h/2) n.
TEST(World3Periodic, PairsThroughTheSeamsAreFoundWithTheNormalAcrossTheSeam) {
  struct Case {
    Vec3 a, b, d;  // d: b's nearest image minus a
  };
  const Case cases[] = {
      {{kPeriod - 0.55, 3.0, 2.0}, {0.5, 3.2, 2.0}, {1.05, 0.2, 0.0}},
      {{0.5, 3.2, 2.0}, {kPeriod - 0.55, 3.0, 2.0}, {-1.05, -0.2, 0.0}},
      {{2.0, 3.0, kPeriod - 0.55}, {2.0, 3.2, 0.5}, {0.0, 0.2, 1.05}},
      {{2.0, 3.0, 0.5}, {2.0, 3.2, kPeriod - 0.55}, {0.0, 0.2, -1.05}},
      {{kPeriod - 0.4, 3.0, kPeriod - 0.4}, {0.35, 3.1, 0.35}, {0.75, 0.1, 0.75}},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(::testing::Message() << "a " << str(k.a) << ", b " << str(k.b));
    World3 w(periodic_settings(1e-3), kPeriod);
    const BodyId a = w.add_sphere(sphere_at(k.a));
    const BodyId b = w.add_sphere(sphere_at(k.b));
    w.step();
    const std::vector<ContactView3> cs = w.contacts();
    ASSERT_EQ(cs.size(), 1u);
    const ContactView3 c = contact_between(w, a, b).value_or(ContactView3{});
    const Vec3 n = unit(k.d);
    expect_near(c.normal, n, 1e-12, "normal");
    EXPECT_NEAR(c.gap, norm(k.d) - 2.0 * kRadius, 1e-12);
    expect_near(c.point, k.a + (kRadius + 0.5 * c.gap) * n, 1e-12, "point");
    EXPECT_EQ(c.force_n, 0.0) << "an open pair at rest carries no force";
  }
}

// A sphere moving at v = 1 along x̂, ẑ or the diagonal (x̂ + ẑ)/√2 crosses the seam(s) and hits
// an equal sphere resting just beyond them: the impact is the inelastic one of a pair inside
// the box (both end at v/2, touching through the seam, momentum m v kept), and every position
// stays wrapped into [0, L).
TEST(World3Periodic, ImpactThroughTheSeamsIsTheInelasticOneInsideTheBox) {
  const Vec3 dirs[] = {{1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, unit({1.0, 0.0, 1.0})};
  for (const Vec3& dir : dirs) {
    SCOPED_TRACE(str(dir));
    const double dt = 1e-3;
    World3 w(periodic_settings(dt), kPeriod);
    // b rests at 0.3 beyond the seam(s) along dir; a starts 1.5 + 2r before b, moving along dir.
    const Vec3 xb = Vec3{0.3 * (dir.x > 0 ? 1.0 : 0.0), 2.0, 0.3 * (dir.z > 0 ? 1.0 : 0.0)} +
                    Vec3{dir.x > 0 ? 0.0 : 2.0, 0.0, dir.z > 0 ? 0.0 : 2.0};
    Vec3 xa = xb - (1.5 + 2.0 * kRadius) * dir;
    xa.x -= kPeriod * std::floor(xa.x / kPeriod);
    xa.z -= kPeriod * std::floor(xa.z / kPeriod);
    const BodyId a = w.add_sphere(sphere_at(xa, dir));
    const BodyId b = w.add_sphere(sphere_at(xb));
    const std::vector<BodyId> both = {a, b};
    const Vec3 p0 = momentum(w, both);
    for (int k = 1; k <= 2500; ++k) {
      w.step();
      ASSERT_LE(distance_inf(momentum(w, both), p0), 1e-14 * kMass) << "step " << k;
      for (const BodyId s : both) {
        const Vec3 x = w.position(s);
        ASSERT_TRUE(x.x >= 0.0 && x.x < kPeriod && x.z >= 0.0 && x.z < kPeriod)
            << "step " << k << ": " << str(x);
      }
    }
    // 1.5 of free flight at v = 1 (1500 steps), then together at v/2.
    expect_near(w.velocity(a), 0.5 * dir, 1e-12, "v_a");
    expect_near(w.velocity(b), 0.5 * dir, 1e-12, "v_b");
    const std::optional<ContactView3> c = contact_between(w, a, b);
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->gap, 0.0, 1e-12);
    expect_near(c->normal, dir, 1e-9, "normal through the seam");
  }
}

// ---------------------------------------------------------------------------------------------
// The accelerations are not done in 3D: refused at construction (the strip sweep is done:
// tests/test_solver_3d.cpp).
TEST(World3Settings, AcceleratedSolversAreRefused) {
  for (const SolverAcceleration acc :
       {SolverAcceleration::anderson, SolverAcceleration::tresca, SolverAcceleration::mprgp}) {
    WorldSettings ws;
    ws.solver.acceleration = acc;
    EXPECT_THROW({ World3 w(ws); }, std::invalid_argument) << int(acc);
  }
  EXPECT_NO_THROW({ World3 w(WorldSettings{}); });
}

}  // namespace
}  // namespace compacta
