// Determinism (STYLE.md §12): the same settings and seed give the same bits. The sweep order is
// the only random input of a step (PHYSICS.md §5); it comes from the World's own seeded
// generator, and nothing else (addresses, a clock, shared scratch) may reach the results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "scenes.hpp"
#include "world.hpp"

namespace compacta {
namespace {

constexpr double kDts[] = {1e-2, 2e-2};
constexpr int kSteps = 200;

// Shock compaction of a small cohesive ballistic deposit (20 disks, friction, rolling friction,
// necks that form and break) by a force-driven piston: a few hundred steps with every kind of
// contact event.
struct Compaction {
  std::unique_ptr<World> world;
  scenes::CompactionBox box;
};

Compaction make_compaction(double dt, std::uint64_t seed, SweepOrder order) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.periodic_x = true;
  ws.period_x = 10.0;
  ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0};
  ws.solver.tolerance = 1e-6;
  ws.solver.seed = seed;
  ws.solver.order = order;
  Compaction c{std::make_unique<World>(ws), {}};
  const auto centres = scenes::ballistic_deposit({.count = 20, .period_x = 10.0, .seed = 7});
  c.box = scenes::make_compaction_box(*c.world, centres, {.piston_stress = 1.0});
  return c;
}

// Every state variable of every body and every contact force, as raw bytes.
std::vector<double> state_of(const World& w) {
  std::vector<double> s;
  for (std::uint32_t b = 0; b < w.body_count(); ++b) {
    const BodyId id{b};
    s.insert(s.end(), {w.position(id).x, w.position(id).y, w.angle(id), w.velocity(id).x,
                       w.velocity(id).y, w.angular_velocity(id)});
  }
  for (const ContactView& c : w.contacts()) {
    s.insert(s.end(),
             {static_cast<double>(c.a.index), static_cast<double>(c.b.index), c.gap, c.force_n,
              c.force_t, c.torque_r, static_cast<double>(c.state), c.neck ? 1.0 : 0.0});
  }
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Two worlds built alike and stepped in lockstep in one process are bit-identical after every
// step: positions, angles, velocities, contact lists and contact forces (memcmp, no tolerance),
// and so are their solver reports. Interleaving the steps would expose any state shared between
// worlds (static scratch, a global generator).
TEST(Determinism, SameSettingsAndSeedGiveBitIdenticalRuns) {
  for (const double dt : kDts) {
    Compaction a = make_compaction(dt, 1, SweepOrder::random_each_sweep);
    Compaction b = make_compaction(dt, 1, SweepOrder::random_each_sweep);
    for (int s = 0; s < kSteps; ++s) {
      const StepStats sa = a.world->step();
      const StepStats sb = b.world->step();
      ASSERT_TRUE(same_bits(state_of(*a.world), state_of(*b.world)))
          << "dt " << dt << " step " << s;
      ASSERT_EQ(sa.sweeps, sb.sweeps);
      ASSERT_EQ(std::memcmp(&sa.residual, &sb.residual, sizeof(double)), 0);
    }
    const RunStats& ra = a.world->run_stats();
    const RunStats& rb = b.world->run_stats();
    EXPECT_EQ(ra.sweeps, rb.sweeps);
    EXPECT_EQ(ra.necks_formed, rb.necks_formed);
    EXPECT_EQ(ra.necks_broken, rb.necks_broken);
    // The run is not trivial: the packing compacted and necks broke.
    EXPECT_GT(ra.necks_broken, 0u) << "dt " << dt;
  }
}

// The stage clocks (World::set_profile) observe the step without changing it: a profiled world
// and a plain one stay bit-identical, the clocks sum to a positive time in which the solve has
// its share, and stage 5b's record is that of the last step.
TEST(Determinism, StageProfileLeavesTheStepBitIdenticalAndTimesEveryStage) {
  Compaction a = make_compaction(kDts[0], 1, SweepOrder::random_each_sweep);
  Compaction b = make_compaction(kDts[0], 1, SweepOrder::random_each_sweep);
  StepProfile profile;
  b.world->set_profile(&profile);
  for (int s = 0; s < kSteps; ++s) {
    const StepStats sa = a.world->step();
    const StepStats sb = b.world->step();
    ASSERT_TRUE(same_bits(state_of(*a.world), state_of(*b.world))) << "step " << s;
    ASSERT_EQ(sa.sweeps, sb.sweeps);
    ASSERT_LE(profile.last_resolve.sweeps, sb.sweeps);
  }
  EXPECT_GT(profile.solve, 0.0);
  EXPECT_GT(profile.search, 0.0);
  EXPECT_GT(profile.integrate, 0.0);
  EXPECT_GE(profile.total(), profile.solve + profile.search + profile.integrate);
  b.world->set_profile(nullptr);
  const double before = profile.total();
  b.world->step();
  EXPECT_EQ(profile.total(), before);  // off again: no clock is read
}

// A different solver seed permutes the sweeps differently, so the converged impulses differ at
// the level of the tolerance ε = 1e-6 and the bits differ; the physics does not: the solid
// fraction agrees to 1e-4 (measured: 1e-9 or better). With the fixed sweep order the seed is
// never drawn from, and the runs are bit-identical.
TEST(Determinism, DifferentSeedGivesCloseButNotIdenticalRun) {
  for (const double dt : kDts) {
    Compaction a = make_compaction(dt, 1, SweepOrder::random_each_sweep);
    Compaction b = make_compaction(dt, 2, SweepOrder::random_each_sweep);
    const double nu0 = scenes::solid_fraction(*a.world, a.box);
    for (int s = 0; s < kSteps; ++s) {
      a.world->step();
      b.world->step();
    }
    const double nu_a = scenes::solid_fraction(*a.world, a.box);
    const double nu_b = scenes::solid_fraction(*b.world, b.box);
    EXPECT_GT(nu_a, nu0 + 0.01) << "dt " << dt << ": the packing compacted";
    EXPECT_NEAR(nu_b, nu_a, 1e-4) << "dt " << dt;
    EXPECT_FALSE(same_bits(state_of(*a.world), state_of(*b.world))) << "dt " << dt;
  }
  Compaction a = make_compaction(kDts[0], 1, SweepOrder::fixed);
  Compaction b = make_compaction(kDts[0], 2, SweepOrder::fixed);
  for (int s = 0; s < kSteps; ++s) {
    a.world->step();
    b.world->step();
  }
  EXPECT_TRUE(same_bits(state_of(*a.world), state_of(*b.world)));
}

// The other seeded order, one permutation per step, is deterministic too.
TEST(Determinism, RandomEachStepOrderIsDeterministic) {
  Compaction a = make_compaction(kDts[1], 3, SweepOrder::random_each_step);
  Compaction b = make_compaction(kDts[1], 3, SweepOrder::random_each_step);
  for (int s = 0; s < kSteps; ++s) {
    a.world->step();
    b.world->step();
  }
  EXPECT_TRUE(same_bits(state_of(*a.world), state_of(*b.world)));
}

}  // namespace
}  // namespace compacta
