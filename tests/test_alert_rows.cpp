// The per-pair alert distance (PHYSICS.md §2, M3): pairs far apart get no row, and yet no contact
// that can close in a step is missed. Each scene is stepped twice, with the engine's per-pair
// alert and with an alert distance so wide that every pair of the scene has a row (the contact
// problem over all pairs); the two must agree, and every pair must obey the predicted-gap
// condition h + Δt u_n' ≥ 0 (M2) at the end of every step, rows or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

WorldSettings converged(double dt, double alert_distance) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.alert_distance = alert_distance;
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 100000;
  ws.solver.order = SweepOrder::fixed;
  return ws;
}

// min over all disk pairs and disk–wall pairs of h + Δt u_n', h and n from the positions at the
// start of the step (`before`), u_n' from the velocities after it; relative to the scale `v Δt`.
double min_predicted_gap(const World& w, const std::vector<Vec2>& before) {
  const Bodies& b = w.bodies();
  const double dt = w.settings().time_step;
  double m = 1e300;
  for (std::uint32_t i = 0; i < b.size(); ++i) {
    for (std::uint32_t j = i + 1; j < b.size(); ++j) {
      if (!b.is_disk(j)) continue;
      double h;
      Vec2 n;
      if (b.is_disk(i)) {
        const Vec2 d = before[j] - before[i];
        const double dist = length(d);
        n = d * (1.0 / dist);
        h = dist - b.mass[i].radius - b.mass[j].radius;
      } else {
        n = b.info[i].normal;
        h = dot(before[j] - before[i], n) - b.mass[j].radius;
      }
      m = std::min(m, h + dt * dot(b.velocity[j].v - b.velocity[i].v, n));
    }
  }
  return m;
}

std::vector<Vec2> positions(const World& w) {
  std::vector<Vec2> x;
  for (std::uint32_t k = 0; k < w.body_count(); ++k) x.push_back(w.position({k}));
  return x;
}

// Two disks meet head on at relative speed 2v from a gap that closes within the first step
// (fraction f of 2vΔt). Whatever the speed, the step they touch ends with h' = 0 and the next
// holds them together (perfectly inelastic, no restitution).
TEST(AlertRows, FastHeadOnApproachesAreCaughtInTheStepTheyTouch) {
  const double dt = 1e-2;
  for (const double v : {0.5, 5.0, 50.0, 500.0}) {
    for (const double f : {0.05, 0.5, 0.95, 0.999}) {
      const double gap = f * 2.0 * v * dt;
      World w(converged(dt, 0.01));
      const BodyId a = w.add_disk({.position = {0.0, 0.0}, .velocity = {v, 0.0}});
      const BodyId b = w.add_disk({.position = {2.0 + gap, 0.0}, .velocity = {-v, 0.0}});
      const StepStats s = w.step();
      EXPECT_EQ(s.contacts, 1u) << "v " << v << " f " << f;
      EXPECT_EQ(s.closed, 1u) << "v " << v << " f " << f;
      // Closed on the predicted gap: the step ends touching, the approach cut to −h/Δt ...
      EXPECT_NEAR(w.velocity(b).x - w.velocity(a).x, -gap / dt, 1e-9 * v);
      EXPECT_NEAR(length(w.position(b) - w.position(a)) - 2.0, 0.0, 1e-9 * v * dt);
      // ... and the next step holds them together, at rest (zero total momentum).
      w.step();
      EXPECT_NEAR(w.velocity(a).x, 0.0, 1e-9 * v);
      EXPECT_NEAR(w.velocity(b).x, 0.0, 1e-9 * v);
    }
    // Far apart: no row, free flight.
    World w(converged(dt, 0.01));
    w.add_disk({.position = {0.0, 0.0}, .velocity = {v, 0.0}});
    w.add_disk({.position = {2.0 + 4.5 * v * dt + 0.02, 0.0}, .velocity = {-v, 0.0}});
    EXPECT_EQ(w.step().contacts, 0u) << "v " << v;
  }
}

// A striker hits a resting chain of touching disks; the last disk of the chain has a resting
// neighbour at a gap above the alert distance, which nothing approaches at the start of the step.
// The impact sets the chain moving within the step: the check after the solve finds that the
// chain closes the gap, gives the pair a row and resumes the solve. The result is that of the
// problem with a row for every pair.
TEST(AlertRows, PairsSetMovingWithinTheStepAreCaught) {
  const double dt = 1e-2;
  const double v0 = 30.0;
  for (const double far_gap : {0.02, 0.05, 0.07}) {
    std::vector<Vec2> end_per_pair, end_all;
    for (const double alert : {0.01, 100.0}) {
      World w(converged(dt, alert));
      w.add_disk({.position = {-2.0 - 0.001, 0.0}, .velocity = {v0, 0.0}});
      for (int k = 0; k < 3; ++k) w.add_disk({.position = {2.0 * k, 0.0}});
      w.add_disk({.position = {4.0 + 2.0 + far_gap, 0.0}});
      const auto before = positions(w);
      w.step();
      EXPECT_GE(min_predicted_gap(w, before), -1e-9 * v0 * dt) << "alert " << alert;
      auto& end = alert < 1.0 ? end_per_pair : end_all;
      for (std::uint32_t k = 0; k < w.body_count(); ++k) end.push_back(w.velocity({k}));
    }
    // The last disk is hit in this step (it moves: the chain would close the gap at v0/4 = 7.5 >
    // h/Δt), with the velocity of the full problem.
    EXPECT_GT(end_per_pair.back().x, 0.0) << "far gap " << far_gap;
    for (std::size_t k = 0; k < end_all.size(); ++k) {
      EXPECT_NEAR(end_per_pair[k].x, end_all[k].x, 1e-8 * v0) << "disk " << k;
      EXPECT_NEAR(end_per_pair[k].y, end_all[k].y, 1e-8 * v0) << "disk " << k;
    }
  }
}

// A jittered grid falls onto a floor under gravity and collapses (disks fall together, so their
// relative velocities are small until the bottom row stops); fast disks are shot into it. Every
// step, every pair obeys (M2) to the solver's tolerance, and the per-pair alert builds fewer rows
// than the global 4 v_max Δt would.
TEST(AlertRows, CollapsingPileObeysPredictedGapForEveryPair) {
  const double dt = 1.0 / 60.0;
  WorldSettings ws = converged(dt, 0.05);
  ws.solver.tolerance = 1e-10;
  ws.gravity = {0.0, -10.0};
  ws.particle_material.friction = 0.5;
  World w(ws);
  std::uint64_t z = 12345;
  const auto uniform = [&z] {
    z += 0x9e3779b97f4a7c15ull;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((x ^ (x >> 31)) >> 11) * 0x1.0p-53;
  };
  for (int row = 0; row < 8; ++row) {
    for (int col = 0; col < 8; ++col) {
      w.add_disk({.position = {1.1 * col + 0.08 * uniform(), 0.55 + 1.1 * row + 0.08 * uniform()},
                  .radius = 0.5});
    }
  }
  w.add_disk({.position = {-6.0, 4.0}, .radius = 0.5, .velocity = {40.0, 0.0}});
  w.add_disk({.position = {4.0, 20.0}, .radius = 0.5, .velocity = {0.0, -40.0}});
  w.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = {.friction = 0.5}});
  std::size_t rows = 0, global_rows = 0;
  for (int k = 0; k < 90; ++k) {
    const auto before = positions(w);
    // Rows that the global alert max(a, 4 v_max Δt) would give, counted by brute force.
    double v_max = 0.0;
    for (std::uint32_t b = 0; b < w.body_count(); ++b) {
      v_max = std::max(v_max, length(w.velocity({b})) + 10.0 * dt);
    }
    const double global = std::max(0.05, 4.0 * v_max * dt);
    const Bodies& b = w.bodies();
    for (std::uint32_t i = 0; i < b.size(); ++i) {
      for (std::uint32_t j = i + 1; j < b.size(); ++j) {
        if (!b.is_disk(i) || !b.is_disk(j)) continue;
        global_rows += length(before[j] - before[i]) - 1.0 < global ? 1u : 0u;
      }
    }
    const StepStats s = w.step();
    ASSERT_TRUE(s.converged) << "step " << k;
    rows += s.contacts;
    EXPECT_GE(min_predicted_gap(w, before), -1e-7) << "step " << k;
  }
  EXPECT_LT(rows, global_rows);
}

// A checkpoint taken mid-collapse continues bit-identically: the per-pair alert keeps no state
// of its own between steps.
TEST(AlertRows, CheckpointMidCollapseContinuesBitIdentically) {
  WorldSettings ws;
  ws.time_step = 1.0 / 60.0;
  ws.alert_distance = 0.05;
  ws.gravity = {0.0, -10.0};
  ws.solver.max_sweeps = 8;
  ws.solver.min_sweeps = 8;
  const auto build = [&ws] {
    World w(ws);
    for (int k = 0; k < 30; ++k) {
      w.add_disk(
          {.position = {1.1 * (k % 6), 0.55 + 1.1 * (k / 6) + 0.01 * (k % 3)}, .radius = 0.5});
    }
    w.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}});
    return w;
  };
  World a = build();
  for (int k = 0; k < 40; ++k) a.step();
  std::stringstream snapshot;
  a.write_state(snapshot);
  World b = build();
  b.read_state(snapshot);
  for (int k = 0; k < 40; ++k) {
    a.step();
    b.step();
  }
  for (std::uint32_t k = 0; k < a.body_count(); ++k) {
    EXPECT_EQ(a.position({k}).x, b.position({k}).x);
    EXPECT_EQ(a.position({k}).y, b.position({k}).y);
    EXPECT_EQ(a.velocity({k}).x, b.velocity({k}).x);
  }
}

}  // namespace
}  // namespace compacta
