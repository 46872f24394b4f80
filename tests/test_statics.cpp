// Statics: contact forces of resting bodies equal the weight above them, with no drift.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "world.hpp"

namespace compacta {
namespace {

TEST(Statics, RestingDiskCarriesItsWeightWithoutDrift) {
  for (const double dt : {1e-2, 1e-3}) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.gravity = {0.0, -9.81};
    ws.solver.tolerance = 1e-10;
    World w(ws);
    const BodyId floor = w.add_wall({.point = {0, 0}, .normal = {0, 1}});
    const BodyId d = w.add_disk({.position = {0.0, 1.0}});
    for (int k = 0; k < 200; ++k) w.step();
    const double weight = w.mass(d) * 9.81;
    EXPECT_NEAR(w.contact_force_on(floor).y, -weight, 1e-9 * weight);
    EXPECT_NEAR(w.position(d).y, 1.0, 1e-12);
    EXPECT_NEAR(w.velocity(d).y, 0.0, 1e-12);
  }
}

// Normal force of the contact between bodies a and b in the last step (−1 if there is none).
double normal_force(const World& w, BodyId a, BodyId b) {
  for (const ContactView& c : w.contacts()) {
    if (c.a == a && c.b == b) return c.force_n;
  }
  return -1.0;
}

// A vertical column of touching disks k = 0..n−1 (bottom to top) on a floor under gravity g.
// Contact k from the bottom (k = 0: floor–disk 0; k ≥ 1: disk k−1–disk k) carries the weight of
// the disks above it, R_n(k) = Σ_{j ≥ k} m_j g; for equal disks (n − k) m g. A column is
// statically determinate, so this is the unique solution, and the disks do not move:
// x_k = (2k + 1) r for ever.
void check_column(const std::vector<double>& densities, double dt) {
  const double g = 9.81;
  const double r = 0.5;
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = {0.0, -g};
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 100000;
  World w(ws);
  const BodyId floor = w.add_wall({.point = {0, 0}, .normal = {0, 1}});
  std::vector<BodyId> disks;
  for (std::size_t k = 0; k < densities.size(); ++k) {
    const double y = (2.0 * static_cast<double>(k) + 1.0) * r;
    disks.push_back(w.add_disk({.position = {0.0, y}, .radius = r, .density = densities[k]}));
  }
  const std::size_t n = disks.size();
  for (int s = 0; s < 500; ++s) {
    w.step();
    ASSERT_TRUE(w.last_step().converged) << "step " << s;
  }
  double total = 0.0;
  for (const BodyId d : disks) total += w.mass(d) * g;
  for (std::size_t k = 0; k < n; ++k) {
    double above = 0.0;
    for (std::size_t j = k; j < n; ++j) above += w.mass(disks[j]) * g;
    const BodyId below = k == 0 ? floor : disks[k - 1];
    EXPECT_NEAR(normal_force(w, below, disks[k]), above, 1e-9 * total)
        << "dt " << dt << " contact " << k;
    const double y = (2.0 * static_cast<double>(k) + 1.0) * r;
    EXPECT_NEAR(w.position(disks[k]).y, y, 1e-10) << "dt " << dt << " disk " << k;
    EXPECT_NEAR(w.position(disks[k]).x, 0.0, 1e-10) << "dt " << dt << " disk " << k;
    EXPECT_NEAR(w.velocity(disks[k]).y, 0.0, 1e-10) << "dt " << dt << " disk " << k;
  }
  EXPECT_NEAR(w.contact_force_on(floor).y, -total, 1e-9 * total) << "dt " << dt;
}

TEST(Statics, ColumnContactCarriesWeightOfDisksAboveWithoutDrift) {
  for (const double dt : {1e-2, 1e-3}) check_column(std::vector<double>(6, 1.0), dt);
}

TEST(Statics, ColumnOfUnequalMassesCarriesWeightOfDisksAbove) {
  // Densities chosen so that a force counted from the wrong end of the column, or with the
  // mass of the wrong disk, differs by far more than the tolerance.
  for (const double dt : {1e-2, 1e-3}) check_column({4.0, 1.0, 7.0, 0.5, 2.0}, dt);
}

// Three equal disks stacked in a triangle on a floor, all contacts frictional (μ = 0.5 between
// disks and with the floor). The pile is statically indeterminate, but at rest the momentum
// balance of the whole pile fixes the total floor force: Σ R_floor = 3 m g vertically and 0
// horizontally, and no disk moves. Without friction the same pile collapses (the top disk
// wedges the bottom ones apart), which shows that friction is what holds it.
TEST(Statics, FrictionalPileFloorForceEqualsTotalWeight) {
  const double g = 9.81;
  for (const double dt : {1e-2, 1e-3}) {
    for (const double mu : {0.5, 0.0}) {
      WorldSettings ws;
      ws.time_step = dt;
      ws.gravity = {0.0, -g};
      // ε = 1e-10: the pile is statically indeterminate, and at ε = 1e-12 the impulses keep
      // wandering at the round-off level (Σ|ΔR|/Σ|R| ≈ 3e-12) along the null space.
      ws.solver.tolerance = 1e-10;
      ws.solver.max_sweeps = 10000;
      ws.particle_material.friction = mu;
      World w(ws);
      const BodyId floor =
          w.add_wall({.point = {0, 0}, .normal = {0, 1}, .material = {.friction = mu}});
      const Vec2 left{-1.0, 1.0};
      const Vec2 right{1.0, 1.0};
      const Vec2 top{0.0, 1.0 + std::sqrt(3.0)};
      const BodyId a = w.add_disk({.position = left});
      const BodyId b = w.add_disk({.position = right});
      const BodyId c = w.add_disk({.position = top});
      const int steps = static_cast<int>(std::lround(1.0 / dt));  // one unit of time
      for (int s = 0; s < steps; ++s) w.step();
      EXPECT_EQ(w.run_stats().steps_at_cap, 0u) << "dt " << dt << " mu " << mu;
      if (mu > 0.0) {
        const double weight = 3.0 * w.mass(a) * g;
        const Vec2 f = w.contact_force_on(floor);
        EXPECT_NEAR(f.y, -weight, 1e-9 * weight) << "dt " << dt;
        EXPECT_NEAR(f.x, 0.0, 1e-9 * weight) << "dt " << dt;
        for (const auto& [id, x0] : {std::pair{a, left}, std::pair{b, right}, std::pair{c, top}}) {
          EXPECT_NEAR(w.position(id).x, x0.x, 1e-10) << "dt " << dt;
          EXPECT_NEAR(w.position(id).y, x0.y, 1e-10) << "dt " << dt;
          EXPECT_NEAR(w.angular_velocity(id), 0.0, 1e-10) << "dt " << dt;
        }
      } else {
        // Frictionless: the top disk has fallen by a visible amount.
        EXPECT_LT(w.position(c).y, top.y - 0.1) << "dt " << dt;
      }
    }
  }
}

}  // namespace
}  // namespace compacta
