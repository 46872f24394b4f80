// The piston: a horizontal wall of mass M_p moving along y, driven by a force F (stress control)
// or a prescribed velocity (strain control), PHYSICS.md §1 and §6.
//
// Discrete predictions are those of implicit Euler (PHYSICS.md §2) with a constant acceleration
// a from rest: v_k = k Δt a, y_k = y_0 + a Δt² k(k+1)/2, exact up to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scenes.hpp"
#include "world.hpp"

#include "support.hpp"

namespace compacta {
namespace {

constexpr double kDts[] = {1e-2, 1e-3};

using test::kinetic_energy;

// Shock compaction of a small cohesive ballistic deposit (friction, rolling friction, necks) by
// a piston with force F = σ L_x, no gravity, until everything is at rest. At rest the momentum
// balance of the particles and of the piston, with v' = v = 0, leaves
//     force on the floor = −F ŷ,   force on the piston from the particles = +F ŷ,
// whatever the (indeterminate) force network inside: internal contact forces, tensile necks
// included, cancel in pairs. Both walls are frictionless, so the horizontal forces are 0.
TEST(Piston, ForceDrivenPistonAtRestIsBalancedByTheFloor) {
  for (const double dt : {1e-2, 2e-2}) {
    const double lx = 10.0;
    const double sigma = 1.0;
    const double f = sigma * lx;
    WorldSettings ws;
    ws.time_step = dt;
    ws.periodic_x = true;
    ws.period_x = lx;
    ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0};
    ws.solver.tolerance = 1e-10;
    ws.solver.max_sweeps = 1000;
    World w(ws);
    const auto centres = scenes::ballistic_deposit({.count = 16, .period_x = lx, .seed = 3});
    const auto box = scenes::make_compaction_box(w, centres, {.piston_stress = sigma});
    const double nu0 = scenes::solid_fraction(w, box);
    // Run until at rest: ten converged steps in a row with kinetic energy and piston speed at
    // the solver's round-off level (the packing compacts from ν ≈ 0.37 to ≈ 0.66 in about 13
    // time units).
    const int max_steps = static_cast<int>(30.0 / dt);
    int s = 0;
    for (int quiet = 0; s < max_steps && quiet < 10; ++s) {
      w.step();
      const bool rest = w.last_step().converged && kinetic_energy(w, box.disks) < 1e-20 &&
                        std::abs(w.velocity(box.piston).y) < 1e-10;
      quiet = rest ? quiet + 1 : 0;
    }
    ASSERT_LT(s, max_steps) << "dt " << dt << ": not at rest";
    // Stay at rest for a while; the balance holds at every step.
    for (int k = 0; k < 100; ++k) {
      w.step();
      const Vec2 floor = w.contact_force_on(box.floor);
      const Vec2 piston = w.contact_force_on(box.piston);
      EXPECT_NEAR(floor.y, -f, 1e-8 * f) << "dt " << dt << " step " << k;
      EXPECT_EQ(floor.x, 0.0);
      EXPECT_NEAR(piston.y, f, 1e-8 * f) << "dt " << dt << " step " << k;
      EXPECT_EQ(piston.x, 0.0);
      EXPECT_LT(std::abs(w.velocity(box.piston).y), 1e-10);
    }
    EXPECT_LT(kinetic_energy(w, box.disks), 1e-18) << "dt " << dt;
    // The packing did compact: the balance is not that of the initial, untouched deposit.
    EXPECT_GT(scenes::solid_fraction(w, box), nu0 + 0.2) << "dt " << dt;
  }
}

// A force-driven piston with nothing below it accelerates at a = −F/M_p (+ g_y if it feels
// gravity): v_k = k Δt a, y_k = y_0 + a Δt² k(k+1)/2.
TEST(Piston, ForceDrivenPistonInFreeFlightAcceleratesAtForceOverMass) {
  const double g = -9.81;
  for (const double dt : kDts) {
    for (const bool feels_gravity : {true, false}) {
      WorldSettings ws;
      ws.time_step = dt;
      ws.gravity = {0.0, g};
      World w(ws);
      const double f = 3.0;
      const double mp = 0.7;
      const double y0 = 5.0;
      const BodyId p =
          w.add_piston({.y = y0, .mass = mp, .force = f, .feels_gravity = feels_gravity});
      const double a = -f / mp + (feels_gravity ? g : 0.0);
      const int steps = static_cast<int>(std::lround(1.0 / dt));
      for (int k = 1; k <= steps; ++k) {
        w.step();
        const double kk = static_cast<double>(k);
        ASSERT_NEAR(w.velocity(p).y, kk * dt * a, 1e-12 * kk * dt * std::abs(a)) << "step " << k;
        ASSERT_NEAR(w.position(p).y, y0 + a * dt * dt * kk * (kk + 1.0) / 2.0, 1e-11)
            << "step " << k;
      }
      EXPECT_EQ(w.velocity(p).x, 0.0);
      EXPECT_EQ(w.position(p).x, 0.0);
    }
  }
}

// A velocity-driven piston moves at exactly the prescribed velocity v_p (infinite mass along y):
// y_k = y_0 + k Δt v_p. A heavy disk thrown up at it, then held against it by a constant
// force f_up, cannot change v_p by a single bit; after the perfectly inelastic impact the disk
// moves with the piston, v_disk = v_p, and the piston pushes it with R_n = f_up.
TEST(Piston, VelocityDrivenPistonIsNotPushedBackByParticles) {
  for (const double dt : kDts) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.solver.tolerance = 1e-12;
    World w(ws);
    const double vp = -0.5;
    const double y0 = 4.0;
    const BodyId p =
        w.add_piston({.y = y0, .mass = 1.0, .drive = PistonDrive::velocity, .velocity = vp});
    const BodyId d = w.add_disk({.position = {0.0, 2.0}, .density = 100.0, .velocity = {0.0, 1.0}});
    const double f_up = 50.0;
    w.set_external_force(d, {0.0, f_up});
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    bool touched = false;
    for (int k = 1; k <= steps; ++k) {
      w.step();
      ASSERT_EQ(w.velocity(p).y, vp) << "step " << k;  // bit for bit
      ASSERT_EQ(w.velocity(p).x, 0.0);
      ASSERT_NEAR(w.position(p).y, y0 + static_cast<double>(k) * dt * vp, 1e-12) << "step " << k;
      if (w.contact_force_on(p).y > 0.0) touched = true;
    }
    ASSERT_TRUE(touched) << "dt " << dt;
    EXPECT_NEAR(w.velocity(d).y, vp, 1e-9) << "dt " << dt;
    EXPECT_NEAR(w.position(p).y - w.position(d).y, 1.0, 1e-9) << "dt " << dt;
    EXPECT_NEAR(w.contact_force_on(p).y, f_up, 1e-9 * f_up) << "dt " << dt;
  }
}

// A force-driven piston resting on a column of n touching disks with no floor and no gravity:
// piston and column accelerate together, a = F/(M_p + Σ m_j) downwards, and the contact above
// disk j (counted from the bottom) carries R_n = a Σ_{i ≤ j} m_i, the force that accelerates the
// disks below it. Unequal masses make the order of the sum visible.
TEST(Piston, PistonPushesFreeColumnWithCommonAccelerationForceOverTotalMass) {
  for (const double dt : kDts) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.solver.tolerance = 1e-12;
    ws.solver.max_sweeps = 100000;
    World w(ws);
    const std::vector<double> densities{1.0, 3.0, 0.5, 2.0};
    std::vector<BodyId> disks;
    for (std::size_t j = 0; j < densities.size(); ++j) {
      const double y = 2.0 * static_cast<double>(j) + 1.0;
      disks.push_back(w.add_disk({.position = {0.0, y}, .density = densities[j]}));
    }
    const double f = 5.0;
    const double mp = 2.0;
    const double y0 = 2.0 * static_cast<double>(densities.size());
    const BodyId p = w.add_piston({.y = y0, .mass = mp, .force = f});
    double total = mp;
    for (const BodyId d : disks) total += w.mass(d);
    const double a = -f / total;
    const int steps = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 1; k <= steps; ++k) {
      w.step();
      ASSERT_TRUE(w.last_step().converged);
      const double kk = static_cast<double>(k);
      const double v = kk * dt * a;
      const double dy = a * dt * dt * kk * (kk + 1.0) / 2.0;
      ASSERT_NEAR(w.velocity(p).y, v, 1e-9 * std::abs(v)) << "step " << k;
      ASSERT_NEAR(w.position(p).y, y0 + dy, 1e-10) << "step " << k;
      for (std::size_t j = 0; j < disks.size(); ++j) {
        ASSERT_NEAR(w.velocity(disks[j]).y, v, 1e-9 * std::abs(v)) << "step " << k;
        ASSERT_NEAR(w.position(disks[j]).y, 2.0 * static_cast<double>(j) + 1.0 + dy, 1e-10);
      }
    }
    // Contact forces of the last step.
    double below = 0.0;
    for (std::size_t j = 0; j < disks.size(); ++j) {
      below += w.mass(disks[j]);
      const BodyId above = j + 1 < disks.size() ? disks[j + 1] : p;
      bool found = false;
      for (const ContactView& c : w.contacts()) {
        // Disk pairs have a = lower index (the disk below); a wall pair has a = the piston.
        const bool match = (c.a == disks[j] && c.b == above) || (c.a == above && c.b == disks[j]);
        if (!match) continue;
        found = true;
        EXPECT_NEAR(c.force_n, -a * below, 1e-9 * f) << "dt " << dt << " contact above " << j;
      }
      EXPECT_TRUE(found) << "contact above disk " << j;
    }
  }
}

// A force-driven piston falls freely (a = −F/M_p) onto a disk at rest a gap h below it, with no
// floor and no gravity. The impact is perfectly inelastic (the predicted-gap law closes the gap
// exactly, then holds it closed), so from the step after the impact on, piston and disk move
// together. Contact impulses are internal, so the total momentum is the impulse of F at every
// step: M_p v_p + m v_d = −F k Δt, and once together v_p = v_d = −F k Δt/(M_p + m).
TEST(Piston, PistonAndDiskMoveTogetherAfterInelasticImpact) {
  for (const double dt : kDts) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.solver.tolerance = 1e-12;
    World w(ws);
    const double f = 2.0;
    const double mp = 1.0;
    const double h = 0.3;
    const BodyId d = w.add_disk({.position = {0.0, 1.0}});
    const BodyId p = w.add_piston({.y = 2.0 + h, .mass = mp, .force = f});
    const double m = w.mass(d);
    const int steps = static_cast<int>(std::lround(1.5 / dt));
    int impact = -1;  // first step with a contact force
    for (int k = 1; k <= steps; ++k) {
      w.step();
      const double kk = static_cast<double>(k);
      const double momentum = mp * w.velocity(p).y + m * w.velocity(d).y;
      ASSERT_NEAR(momentum, -f * kk * dt, 1e-10 * f * kk * dt) << "step " << k;
      const double gap = w.position(p).y - w.position(d).y - 1.0;
      ASSERT_GT(gap, -1e-12) << "step " << k;
      if (impact < 0 && w.contact_force_on(d).y < 0.0) {
        impact = k;
        EXPECT_NEAR(gap, 0.0, 1e-12) << "the impact step closes the gap exactly";
      }
      if (impact < 0) {
        // Free flight of the piston before the impact; the disk has not moved.
        ASSERT_NEAR(w.velocity(p).y, -f / mp * kk * dt, 1e-12) << "step " << k;
        ASSERT_EQ(w.velocity(d).y, 0.0);
      } else if (k > impact) {
        const double v = -f * kk * dt / (mp + m);
        ASSERT_NEAR(w.velocity(p).y, v, 1e-10 * std::abs(v)) << "step " << k;
        ASSERT_NEAR(w.velocity(d).y, v, 1e-10 * std::abs(v)) << "step " << k;
        ASSERT_NEAR(gap, 0.0, 1e-12) << "step " << k;
      }
    }
    // Free flight reaches the gap at t = √(2 h M_p/F), i.e. at step ⌈t/Δt⌉ or one before it
    // (implicit Euler travels a Δt² k(k+1)/2 in k steps, a bit more than ½ a t²).
    const int expected = static_cast<int>(std::ceil(std::sqrt(2.0 * h * mp / f) / dt));
    EXPECT_GE(impact, expected - 1) << "dt " << dt;
    EXPECT_LE(impact, expected) << "dt " << dt;
  }
}

}  // namespace
}  // namespace compacta
