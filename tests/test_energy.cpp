// Energy (PHYSICS.md §2, §4): the contact law is dissipative. Per step the kinetic energy changes
// by ΔKE = Σ_c P_c·u'_c − ½ |Δv|²_M, and every term P·u' of the shifted law is ≤ 0 except the
// cohesive part −F_c Δt u_n' of a neck, which is the change of the neck's potential F_c h with the
// scheme's linearised gap h' = h + Δt u_n'. Hence:
//   * without cohesion the kinetic energy never increases;
//   * with necks formed on contact, E = KE + Σ_necks F_c max(h, 0) never increases, up to the
//     difference between the true end-of-step gap and the linearised one (a chord effect,
//     O(Δt² u_t²/(r_a + r_b)) per neck, see CohesiveEnergyOfOpenedNecksBoundsKineticEnergyRises);
//   * with NeckFormation::within_range an approaching pair in range is pulled together and gains
//     kinetic energy (at most F_c d_c) before it touches.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "world.hpp"

#include "support.hpp"

namespace compacta {
namespace {

using test::kinetic_energy;

// Gas of the energy tests: 6 × 4 polydisperse disks (r ∈ [0.4, 0.6], ρ ∈ [0.5, 2]) on a jittered
// grid of pitch 1.6 in a periodic box L_x = 9.6 between a frictional floor y = 0 and a
// frictional ceiling y = 6.4, random velocities in [−1, 1]² and spins in [−2, 2]; no gravity.
struct Gas {
  double period = 0.0;
  std::vector<BodyId> disks;
};

constexpr int kCols = 6;
constexpr int kRows = 4;
constexpr double kPitch = 1.6;

WorldSettings gas_settings(double dt, const Material& m, NeckFormation necks) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.periodic_x = true;
  ws.period_x = kCols * kPitch;
  ws.particle_material = m;
  ws.neck_formation = necks;
  ws.solver.tolerance = 1e-9;
  ws.solver.max_sweeps = 500;
  return ws;
}

Gas make_gas(World& w, std::uint64_t seed) {
  w.add_wall({.point = {0.0, 0.0},
              .normal = {0.0, 1.0},
              .material = {.friction = 0.3, .rolling_friction = 0.05}});
  w.add_wall(
      {.point = {0.0, kRows * kPitch}, .normal = {0.0, -1.0}, .material = {.friction = 0.3}});
  Gas g;
  g.period = w.settings().period_x;
  Rng rng(seed);
  for (int row = 0; row < kRows; ++row) {
    for (int col = 0; col < kCols; ++col) {
      const Vec2 x{(col + 0.5) * kPitch + rng.uniform(-0.15, 0.15),
                   (row + 0.5) * kPitch + rng.uniform(-0.15, 0.15)};
      g.disks.push_back(w.add_disk({.position = x,
                                    .radius = rng.uniform(0.4, 0.6),
                                    .density = rng.uniform(0.5, 2.0),
                                    .velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1)},
                                    .angular_velocity = rng.uniform(-2, 2)}));
    }
  }
  return g;
}

// Centre-to-centre vector from a to the minimum image of b.
Vec2 separation(const World& w, BodyId a, BodyId b, double period) {
  Vec2 d = w.position(b) - w.position(a);
  d.x -= period * std::round(d.x / period);
  return d;
}

// Prediction: with friction, rolling friction and no cohesion, every contact impulse does
// non-positive work (P̂_n u_n' ≤ 0, R_t u_t' ≤ 0, T_r ω_rel' ≤ 0), so
// KE_{n+1} ≤ KE_n at every step (to round-off: KE_n (1 + 1e-12) + 1e-14 KE_0), and the
// inelastic collisions dissipate: KE falls below half its initial value.
TEST(Energy, KineticEnergyNeverIncreasesWithoutCohesion) {
  const Material m{.friction = 0.5, .rolling_friction = 0.1};
  for (const double dt : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "dt=" << dt);
    World w(gas_settings(dt, m, NeckFormation::on_contact));
    const Gas g = make_gas(w, 2);
    const double ke0 = kinetic_energy(w, g.disks);
    double ke = ke0;
    double max_rise = 0.0;
    std::uint64_t closed_steps = 0;
    const int steps = static_cast<int>(std::lround((dt > 5e-3 ? 10.0 : 2.0) / dt));
    for (int k = 0; k < steps; ++k) {
      w.step();
      closed_steps += w.last_step().closed;
      const double next = kinetic_energy(w, g.disks);
      max_rise = std::max(max_rise, next - ke);
      ASSERT_LE(next, ke * (1.0 + 1e-12) + 1e-14 * ke0) << "step " << k;
      ke = next;
    }
    RecordProperty(dt > 5e-3 ? "max_ke_rise_dt1e-2" : "max_ke_rise_dt1e-3",
                   testing::PrintToString(max_rise));
    EXPECT_LT(ke, 0.5 * ke0) << "the test must not pass trivially";
    EXPECT_GT(closed_steps, 50u) << "collisions must happen";
  }
}

// Prediction: with cohesion and necks formed on contact, the energy
//   E = KE + Σ_necks F_c max(h, 0)
// (h the gap at the end of the step, from the positions: the necks of the next step are those
// with h < d_c; ContactView::gap is the gap at the start of the step, one step behind, and with
// it an opening neck shows a spurious rise ½ W (F_c Δt)² per step, measured 2e-4 at F_c = 1,
// Δt = 1e-2) obeys
//   E_{n+1} − E_n ≤ G_n,  G_n = Σ_necks F_c (max(h_true', 0) − max(h_lin', 0)) ≥ 0,
// where h_lin' = h + Δt u_n' is the gap the scheme enforces, in the frame frozen at the start of
// the step (PHYSICS.md §2), and h_true' the gap of the new positions. G_n is the chord effect
// h_true' − h_lin' = |d + Δt Δv| − |d| − Δt Δv·n ≤ Δt² (Δv·t)²/(2 (r_a + r_b)): zero for head-on
// motion, O(Δt²) for pairs that roll or spin about each other. Round-off: 1e-12 absolute.
// Measured (max E_{n+1} − E_n over all steps, i.e. the violation of the strict statement):
// seed 12: 2.0e-5 at Δt = 1e-2, 2.0e-7 at Δt = 1e-3 (E_0 = 7.5; Δt² scaling); seed 13: 0.
// E_{n+1} − E_n − G_n ≤ 0 exactly in every measured step. The kinetic energy alone does rise
// (opened necks pulling back), and necks open.
TEST(Energy, CohesiveEnergyOfOpenedNecksBoundsKineticEnergyRises) {
  const double fc = 1.0;
  const double dc = 0.05;
  const Material m{
      .friction = 0.5, .rolling_friction = 0.1, .cohesion_force = fc, .cohesion_range = dc};
  for (const double dt : {1e-2, 1e-3}) {
    int ke_rises = 0;
    double max_potential = 0.0;
    for (const std::uint64_t seed : {12u, 13u}) {
      SCOPED_TRACE(testing::Message() << "dt=" << dt << " seed=" << seed);
      World w(gas_settings(dt, m, NeckFormation::on_contact));
      const Gas g = make_gas(w, seed);
      // Potential and chord excess of the necks of the last step, evaluated at its end.
      auto necks = [&](double& potential, double& excess, double& chord_bound) {
        potential = excess = chord_bound = 0.0;
        for (const ContactView& c : w.contacts()) {
          if (!c.neck) continue;
          const Vec2 d = separation(w, c.a, c.b, g.period);
          const double h_true = length(d) - w.radius(c.a) - w.radius(c.b);
          if (h_true >= dc) continue;  // breaks at the start of the next step
          const Vec2 dv = w.velocity(c.b) - w.velocity(c.a);
          const double h_lin = c.gap + dt * dot(dv, c.normal);
          const double dvt = dot(dv, perp(c.normal));
          potential += fc * std::max(h_true, 0.0);
          excess += fc * (std::max(h_true, 0.0) - std::max(h_lin, 0.0));
          chord_bound += fc * dt * dt * dvt * dvt / (2.0 * (w.radius(c.a) + w.radius(c.b)));
        }
      };
      double ke = kinetic_energy(w, g.disks);
      double e = ke;
      double max_violation = 0.0;
      const int steps = static_cast<int>(std::lround((dt > 5e-3 ? 5.0 : 2.0) / dt));
      for (int k = 0; k < steps; ++k) {
        w.step();
        double potential = 0.0, excess = 0.0, chord_bound = 0.0;
        necks(potential, excess, chord_bound);
        const double ke_next = kinetic_energy(w, g.disks);
        const double e_next = ke_next + potential;
        ASSERT_LE(e_next - e, excess + 1e-12) << "step " << k;
        ASSERT_LE(excess, chord_bound + 1e-12) << "step " << k;
        max_violation = std::max(max_violation, e_next - e);
        max_potential = std::max(max_potential, potential);
        if (ke_next > ke * (1.0 + 1e-12) + 1e-12) ++ke_rises;
        ke = ke_next;
        e = e_next;
      }
      RecordProperty(
          "max_violation_seed" + std::to_string(seed) + (dt > 5e-3 ? "_dt1e-2" : "_dt1e-3"),
          testing::PrintToString(max_violation));
      EXPECT_GT(w.run_stats().necks_formed, 10u);
    }
    EXPECT_GT(ke_rises, 0) << "dt=" << dt << ": opened necks must pull back (KE alone rises)";
    EXPECT_GT(max_potential, 0.1 * fc * dc) << "dt=" << dt << ": necks must open";
  }
}

// Discrete prediction for a head-on pair of equal disks (r = 1, μ = m/2, W = 2/m) with initial
// gap h_0 < d_c and relative normal velocity u_0 ≤ 0, and no other force. Per step, with neck
// (within_range: h < d_c; on_contact: never, the pair has not touched):
//   P = max((−h/Δt − u)/W, −F_c Δt [neck]),  u' = u + W P,  h' = h + Δt u'.
// within_range: u_k = u_0 − k W F_c Δt until the step that closes the gap, so the kinetic energy
// ½ μ u² rises, by ½ μ (u_k² − u_0²) = F_c (h_0 − h_k) − ½ W (F_c Δt)² k ≤ F_c d_c. on_contact:
// KE stays ½ μ u_0² until the impact. In both the impact is inelastic and the pair ends at rest.
TEST(Energy, WithinRangeNecksPullAnApproachingPairTogether) {
  const double fc = 1.0;
  const double dc = 0.01;
  const double h0 = 0.8 * dc;
  const double u0 = -0.0113;  // the gap closes 0.96 of a step before a step boundary
  for (const double dt : {1e-2, 1e-3}) {
    for (const NeckFormation mode : {NeckFormation::within_range, NeckFormation::on_contact}) {
      const bool within = mode == NeckFormation::within_range;
      SCOPED_TRACE(testing::Message() << "dt=" << dt << " within_range=" << within);
      WorldSettings ws;
      ws.time_step = dt;
      ws.particle_material = {.cohesion_force = fc, .cohesion_range = dc};
      ws.neck_formation = mode;
      ws.solver.tolerance = 1e-12;
      World w(ws);
      const BodyId a = w.add_disk({.position = {-1.0 - 0.5 * h0, 0.0}, .velocity = {-0.5 * u0, 0}});
      const BodyId b = w.add_disk({.position = {1.0 + 0.5 * h0, 0.0}, .velocity = {0.5 * u0, 0}});
      const double mass = w.mass(a);
      const double wnn = 2.0 / mass;
      const double mu_red = 0.5 * mass;
      const double ke0 = 0.5 * mu_red * u0 * u0;
      ASSERT_NEAR(kinetic_energy(w, {a, b}), ke0, 1e-15);

      double h = h0;
      double u = u0;
      double ke_max = ke0;
      int touched_at = -1;
      const int steps = static_cast<int>(std::lround(1.0 / dt));
      for (int k = 1; k <= steps; ++k) {
        const double cohesion = (within && h < dc) ? fc * dt : 0.0;
        const double p = std::max((-h / dt - u) / wnn, -cohesion);
        u += wnn * p;
        h += dt * u;
        if (touched_at < 0 && p > -cohesion) touched_at = k;
        w.step();
        const double un = w.velocity(b).x - w.velocity(a).x;
        // Round-off: each position update x += Δt v rounds by up to ½ ulp(x) ≈ 1.1e-16 (the
        // same way every step), and the impact step divides the gap's error by Δt.
        const double u_tol = 1e-12 + 5e-16 * k / dt;
        ASSERT_NEAR(un, u, u_tol) << "step " << k;
        const double ke = kinetic_energy(w, {a, b});
        ASSERT_NEAR(ke, 0.5 * mu_red * u * u, mu_red * std::abs(u) * u_tol + 1e-15);
        ke_max = std::max(ke_max, ke);
        if (touched_at < 0) {
          // Energy balance of the discrete approach.
          const double work = (within ? fc * (h0 - h) - 0.5 * wnn * fc * fc * dt * dt * k : 0.0);
          ASSERT_NEAR(ke - ke0, work, 1e-14) << "step " << k;
        }
      }
      ASSERT_GT(touched_at, 1) << "the pair must touch within the run";
      if (within) {
        EXPECT_GT(ke_max, 2.0 * ke0) << "attraction before contact raises the kinetic energy";
        EXPECT_LE(ke_max - ke0, fc * h0) << "by at most F_c h_0 < F_c d_c";
      } else {
        EXPECT_LE(ke_max - ke0, 1e-18) << "no attraction before contact";
      }
      EXPECT_NEAR(w.velocity(a).x, 0.0, 1e-12);
      EXPECT_NEAR(w.velocity(b).x, 0.0, 1e-12);
      EXPECT_TRUE(w.contacts().at(0).neck) << "touching pairs carry a neck in both modes";
    }
  }
}

}  // namespace
}  // namespace compacta
