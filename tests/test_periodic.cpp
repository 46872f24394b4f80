// Periodic x boundary (PHYSICS.md §1): positions live in [0, L_x) and pairs interact through the
// seam with the minimum image, so the seam is invisible to the dynamics. Translating a scene by
// any amount along x changes nothing but the positions (mod L_x), and pair impulses conserve the
// total momentum exactly as in an unbounded system.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "world.hpp"

#include "support.hpp"

namespace compacta {
namespace {

constexpr double kPeriod = 12.0;
constexpr double kMassMax = 1.5 * std::numbers::pi * 0.8 * 0.8;  // heaviest disk of the seam scene

using test::momentum;

using test::kinetic_energy;

// Difference of two x coordinates modulo L, in [−L/2, L/2].
double periodic_dx(double x1, double x2, double period) {
  return std::remainder(x1 - x2, period);
}

WorldSettings seam_settings(double dt) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.periodic_x = true;
  ws.period_x = kPeriod;
  ws.particle_material = {
      .friction = 0.5, .rolling_friction = 0.1, .cohesion_force = 0.5, .cohesion_range = 1e-2};
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 10000;
  return ws;
}

Vec2 unit(double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  return {std::cos(a), std::sin(a)};
}

// A small cluster around x0 colliding obliquely, with friction, rolling friction and cohesion: a
// pair A, B approaching each other (their contact at x = x0), a heavier disk C hitting A from
// the upper left with spin, a smaller disk D hitting B from below; everything drifts with
// v_d = 0.8 x̂ so that disks cross the seam. The contact graph stays a tree, so the contact
// impulses are unique (no static indeterminacy) and can be compared: in a pair resting on a
// frictional floor the forces are hyperstatic, and two copies agreeing to 1e-12 in velocity differ
// by 5e-3 in force. Same creation order (same body ids) for every x0, hence the same contact list
// order and, with the same number of rows, the same seeded sweep permutations.
std::vector<BodyId> build_seam_scene(World& w, double x0) {
  const Vec2 drift{0.8, 0.0};
  const Vec2 a{x0 - 1.0, 5.0};
  const Vec2 b{x0 + 1.0, 5.0};
  const Vec2 ec = unit(115.0);
  const Vec2 ed = unit(-60.0);
  std::vector<BodyId> disks;
  disks.push_back(w.add_disk({.position = a, .velocity = drift + Vec2{0.2, 0.1}}));
  disks.push_back(w.add_disk({.position = b, .velocity = drift + Vec2{-0.2, 0.1}}));
  disks.push_back(w.add_disk({.position = a + 2.2 * ec,
                              .radius = 0.8,
                              .density = 1.5,
                              .velocity = drift - 1.2 * ec + 0.4 * perp(ec),
                              .angular_velocity = 2.0}));
  disks.push_back(w.add_disk({.position = b + 2.0 * ed,
                              .radius = 0.6,
                              .velocity = drift - 1.0 * ed + 0.3 * perp(ed),
                              .angular_velocity = -1.0}));
  return disks;
}

// Prediction: the dynamics is invariant under x → x + L_x/2 (mod L_x). The scene built at
// x0 = L_x/2 (all contacts inside the box) and at x0 = 0 (the A–B contact on the seam x = 0, A
// crossing it) gives the same contact states, velocities, spins, contact forces and positions
// modulo L_x, to round-off amplified by the dynamics: 1e-10 (forces: see force_tol below).
TEST(Periodic, ContactAcrossTheSeamBehavesLikeOneInside) {
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    World inside(seam_settings(dt));
    World seam(seam_settings(dt));
    const std::vector<BodyId> d1 = build_seam_scene(inside, 0.5 * kPeriod);
    const std::vector<BodyId> d2 = build_seam_scene(seam, 0.0);
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    int straddling_steps = 0;
    std::uint32_t max_closed = 0;
    for (int k = 0; k < steps; ++k) {
      inside.step();
      seam.step();
      const auto c1 = inside.contacts();
      const auto c2 = seam.contacts();
      ASSERT_EQ(c1.size(), c2.size()) << "k=" << k;
      max_closed = std::max(max_closed, seam.last_step().closed);
      // The solver resolves the impulses of a step to ε relative to their sum (PHYSICS.md §5),
      // and a closed contact's impulse carries its gap as m h/Δt, so a position round-off δx
      // shows in its force as m δx/Δt² (δx = 1e-12: the measured position difference stays
      // below 1.4e-12; the measured force difference is 3e-10 at Δt = 1e-2, 2.4e-7 at 1e-3).
      double force_tol = 1e-12 * kMassMax / (dt * dt);
      for (const ContactView& c : c1)
        force_tol += 1e-10 * (std::abs(c.force_n) + std::abs(c.force_t));
      for (std::size_t c = 0; c < c1.size(); ++c) {
        SCOPED_TRACE(testing::Message()
                     << "k=" << k << " contact " << c1[c].a.index << "-" << c1[c].b.index);
        ASSERT_EQ(c1[c].a, c2[c].a);
        ASSERT_EQ(c1[c].b, c2[c].b);
        ASSERT_EQ(c1[c].state, c2[c].state);
        ASSERT_EQ(c1[c].neck, c2[c].neck);
        ASSERT_NEAR(c1[c].normal.x, c2[c].normal.x, 1e-10);
        ASSERT_NEAR(c1[c].normal.y, c2[c].normal.y, 1e-10);
        ASSERT_NEAR(c1[c].gap, c2[c].gap, 1e-10);
        ASSERT_NEAR(c1[c].force_n, c2[c].force_n, force_tol);
        ASSERT_NEAR(c1[c].force_t, c2[c].force_t, force_tol);
        ASSERT_NEAR(c1[c].torque_r, c2[c].torque_r, force_tol);
        // A closed contact whose two centres lie on either side of x = 0.
        if ((c2[c].state & kClosed) &&
            std::abs(seam.position(c2[c].a).x - seam.position(c2[c].b).x) > 0.5 * kPeriod) {
          ++straddling_steps;
        }
      }
    }
    EXPECT_GT(straddling_steps, steps / 2) << "a closed contact must straddle the seam";
    EXPECT_GE(max_closed, 2u) << "the scene must be a multi-contact scene";
    for (std::size_t k = 0; k < d1.size(); ++k) {
      SCOPED_TRACE(testing::Message() << "disk " << k);
      const Vec2 x1 = inside.position(d1[k]);
      const Vec2 x2 = seam.position(d2[k]);
      EXPECT_NEAR(periodic_dx(x1.x, x2.x + 0.5 * kPeriod, kPeriod), 0.0, 1e-10);
      EXPECT_NEAR(x1.y, x2.y, 1e-10);
      EXPECT_NEAR(inside.velocity(d1[k]).x, seam.velocity(d2[k]).x, 1e-10);
      EXPECT_NEAR(inside.velocity(d1[k]).y, seam.velocity(d2[k]).y, 1e-10);
      EXPECT_NEAR(inside.angular_velocity(d1[k]), seam.angular_velocity(d2[k]), 1e-10);
      EXPECT_NEAR(inside.angle(d1[k]), seam.angle(d2[k]), 1e-10);
      EXPECT_GE(x2.x, 0.0);
      EXPECT_LT(x2.x, kPeriod);
    }
    EXPECT_GT(seam.position(d2[0]).x, 0.0) << "A crossed the seam from x < 0";
    EXPECT_LT(seam.position(d2[0]).x, 0.5 * kPeriod) << "A crossed the seam from x < 0";
  }
}

// Prediction: every impulse acts with opposite signs on the two bodies of a pair, also across the
// seam, and nothing else acts (no walls, no gravity), so P = Σ m v is conserved to round-off,
// |P(t) − P(0)| ≤ 1e-12 Σ m|v(0)|, over 1000 steps of a dense polydisperse gas with friction,
// rolling friction and cohesion, while many collisions and necks happen.
TEST(Periodic, FullyPeriodicGasConservesMomentum) {
  constexpr int kCols = 12;
  constexpr int kRows = 5;
  const double period = 20.0;
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    WorldSettings ws;
    ws.time_step = dt;
    ws.periodic_x = true;
    ws.period_x = period;
    ws.particle_material = {.friction = 0.4, .rolling_friction = 0.05, .cohesion_force = 0.2};
    ws.solver.tolerance = 1e-10;
    World w(ws);
    Rng rng(7);
    std::vector<BodyId> disks;
    const double cell_x = period / kCols;
    const double cell_y = 1.6;
    for (int row = 0; row < kRows; ++row) {
      for (int col = 0; col < kCols; ++col) {
        const Vec2 x{(col + 0.5) * cell_x + rng.uniform(-0.15, 0.15),
                     (row + 0.5) * cell_y + rng.uniform(-0.15, 0.15)};
        disks.push_back(w.add_disk({.position = x,
                                    .radius = rng.uniform(0.4, 0.6),
                                    .density = rng.uniform(0.5, 2.0),
                                    .velocity = {0.3 + rng.uniform(-1, 1), rng.uniform(-1, 1)},
                                    .angular_velocity = rng.uniform(-2, 2)}));
      }
    }
    const Vec2 p0 = momentum(w, disks);
    double scale = 0.0;
    for (const BodyId b : disks) scale += w.mass(b) * length(w.velocity(b));
    const double ke0 = kinetic_energy(w, disks);
    double max_dev = 0.0;
    std::uint64_t closed_steps = 0;
    for (int k = 0; k < 1000; ++k) {
      w.step();
      closed_steps += w.last_step().closed;
      const Vec2 p = momentum(w, disks);
      max_dev = std::max({max_dev, std::abs(p.x - p0.x), std::abs(p.y - p0.y)});
    }
    RecordProperty(dt > 5e-3 ? "max_rel_dev_dt1e-2" : "max_rel_dev_dt1e-3",
                   testing::PrintToString(max_dev / scale));
    EXPECT_LE(max_dev, 1e-12 * scale) << "max |ΔP| / Σm|v| = " << max_dev / scale;
    EXPECT_GT(w.run_stats().necks_formed, 20u) << "collisions must have happened";
    EXPECT_GT(closed_steps, 1000u);
    EXPECT_LT(kinetic_energy(w, disks), 0.8 * ke0) << "inelastic collisions dissipate";
    EXPECT_GT(std::abs(p0.x), 0.1 * scale) << "a non-zero total momentum is conserved";
  }
}

// Prediction: disks at x = L − 0.55 and x = 0.5 (radius 0.5, Δy = 0.2) are 1.05 apart through
// the seam, gap h = √(1.05² + 0.2²) − 1, and the contact normal from a to b points across the seam
// (n = (±1.05, 0.2)/√(1.05² + 0.2²)), not across the box; the contact point lies on the segment
// from a's centre to b's image at r_a + h/2.
TEST(Periodic, PairStraddlingTheSeamIsFoundWithNormalAcrossTheSeam) {
  const double dist = std::hypot(1.05, 0.2);
  for (const double dt : {1e-2, 1e-3}) {
    for (const bool a_left_of_seam : {true, false}) {
      SCOPED_TRACE(testing::Message() << "dt=" << dt << " a_left_of_seam=" << a_left_of_seam);
      WorldSettings ws;
      ws.time_step = dt;
      ws.periodic_x = true;
      ws.period_x = kPeriod;
      World w(ws);
      const Vec2 left{kPeriod - 0.55, 3.0};
      const Vec2 right{0.5, 3.2};
      const BodyId a = w.add_disk({.position = a_left_of_seam ? left : right, .radius = 0.5});
      const BodyId b = w.add_disk({.position = a_left_of_seam ? right : left, .radius = 0.5});
      w.step();
      const auto contacts = w.contacts();
      ASSERT_EQ(contacts.size(), 1u);
      const ContactView& c = contacts[0];
      EXPECT_EQ(c.a, a);
      EXPECT_EQ(c.b, b);
      const double sign = a_left_of_seam ? 1.0 : -1.0;
      const Vec2 n{sign * 1.05 / dist, sign * 0.2 / dist};
      EXPECT_NEAR(c.normal.x, n.x, 1e-12);
      EXPECT_NEAR(c.normal.y, n.y, 1e-12);
      EXPECT_NEAR(c.gap, dist - 1.0, 1e-12);
      const Vec2 point = w.position(a) + (0.5 + 0.5 * c.gap) * n;
      EXPECT_NEAR(c.point.x, point.x, 1e-12);
      EXPECT_NEAR(c.point.y, point.y, 1e-12);
      EXPECT_EQ(c.force_n, 0.0) << "an open pair at rest carries no force";
    }
  }
}

// Prediction: two equal disks approaching each other through the seam at ±v collide
// inelastically there: after the impact both are at rest (common velocity 0), and they touch
// across the seam, |x_a − x_b| mod L = 2r.
TEST(Periodic, HeadOnImpactThroughTheSeamIsInelastic) {
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    WorldSettings ws;
    ws.time_step = dt;
    ws.periodic_x = true;
    ws.period_x = kPeriod;
    ws.solver.tolerance = 1e-12;
    World w(ws);
    const BodyId a = w.add_disk({.position = {kPeriod - 1.2, 2.0}, .velocity = {1.0, 0.0}});
    const BodyId b = w.add_disk({.position = {1.2, 2.0}, .velocity = {-1.0, 0.0}});
    for (int k = 0; k < static_cast<int>(std::lround(1.0 / dt)); ++k) w.step();
    EXPECT_NEAR(w.velocity(a).x, 0.0, 1e-12);
    EXPECT_NEAR(w.velocity(b).x, 0.0, 1e-12);
    const double dx = periodic_dx(w.position(b).x, w.position(a).x, kPeriod);
    EXPECT_NEAR(dx, 2.0, 1e-12) << "touching through the seam, b to the right of a";
    ASSERT_EQ(w.contacts().size(), 1u);
    EXPECT_NEAR(w.contacts()[0].normal.x, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace compacta
