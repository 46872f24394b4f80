// The strips Gauss–Seidel solver (src/solver_strips.hpp): the same contact problem as
// the sequential solver, solved to the same tolerance, with results that do not depend on the
// number of threads. No test here depends on timing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "scenes.hpp"
#include "world.hpp"

namespace compacta {
namespace {

// Shock compaction of a cohesive ballistic deposit (friction, rolling friction, necks that form
// and break, the floor and a force-driven piston shared by many contacts).
struct Compaction {
  std::unique_ptr<World> world;
  scenes::CompactionBox box;
};

Compaction make_compaction(SolverMethod method, int threads, int count, int strip_rows = 384) {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.periodic_x = true;
  ws.period_x = 16.0;
  ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0};
  ws.solver.tolerance = 1e-5;
  ws.solver.max_sweeps = 3000;
  ws.solver.method = method;
  ws.solver.threads = threads;
  ws.solver.rows_per_thread = 1;  // threads even on this small scene
  ws.solver.strip_rows = strip_rows;
  Compaction c{std::make_unique<World>(ws), {}};
  const auto centres = scenes::ballistic_deposit({.count = count, .period_x = 16.0, .seed = 3});
  c.box =
      scenes::make_compaction_box(*c.world, centres, {.piston_mass = 10.0, .piston_stress = 3.0});
  return c;
}

std::vector<double> state_of(const World& w) {
  std::vector<double> s;
  for (std::uint32_t b = 0; b < w.body_count(); ++b) {
    const BodyId id{b};
    s.insert(s.end(), {w.position(id).x, w.position(id).y, w.angle(id), w.velocity(id).x,
                       w.velocity(id).y, w.angular_velocity(id)});
  }
  for (const ContactView& c : w.contacts()) {
    s.insert(s.end(), {c.force_n, c.force_t, c.torque_r, static_cast<double>(c.state)});
  }
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// For a given thread count the run is deterministic, and since the strips of one phase share
// no movable body, each strip is done in one order by one thread and the stopping-rule sums are
// added in fixed blocks, it is also the same for every thread count: 1, 2 and 3 threads give
// the same bits after every step (states, contact forces, sweeps and residuals). Strips of at
// least 6 rows, so that this small scene has many (about 15) and the threads share each phase.
// Stepped in lockstep, which would also expose state shared between worlds.
TEST(ParallelSolver, BitIdenticalForAGivenThreadCountAndAcrossThreadCounts) {
  constexpr int kSteps = 30;
  constexpr int kCount = 40;
  constexpr int kStripRows = 6;
  Compaction one = make_compaction(SolverMethod::strips, 1, kCount, kStripRows);
  Compaction two_a = make_compaction(SolverMethod::strips, 2, kCount, kStripRows);
  Compaction two_b = make_compaction(SolverMethod::strips, 2, kCount, kStripRows);
  Compaction three = make_compaction(SolverMethod::strips, 3, kCount, kStripRows);
  const double y0 = one.world->position(one.box.piston).y;
  for (int k = 0; k < kSteps; ++k) {
    const StepStats s1 = one.world->step();
    const StepStats s2a = two_a.world->step();
    const StepStats s2b = two_b.world->step();
    const StepStats s3 = three.world->step();
    ASSERT_TRUE(same_bits(state_of(*two_a.world), state_of(*two_b.world))) << "step " << k;
    ASSERT_TRUE(same_bits(state_of(*one.world), state_of(*two_a.world))) << "step " << k;
    ASSERT_TRUE(same_bits(state_of(*one.world), state_of(*three.world))) << "step " << k;
    ASSERT_EQ(s1.sweeps, s2a.sweeps);
    ASSERT_EQ(s1.sweeps, s2b.sweeps);
    ASSERT_EQ(s1.sweeps, s3.sweeps);
    ASSERT_EQ(std::memcmp(&s1.residual, &s3.residual, sizeof(double)), 0);
  }
  EXPECT_LT(one.world->position(one.box.piston).y, y0 - 0.05) << "the piston moved";
  EXPECT_GT(one.world->run_stats().sweeps, 2u * kSteps) << "the steps needed several sweeps";
}

// A column of n equal disks resting on a floor under gravity: the exact contact forces are the
// weights above each contact, R_k = (n − k) m g for the k-th contact from the bottom (floor
// contact k = 0), no tangential force. Converged to ε = 1e-10 from rest, the coloured solver
// with two threads gives them to 1e-6 relative, like the sequential solver; the disks
// alternate between two colour classes and the floor contact is on a fixed body.
TEST(ParallelSolver, ColumnOfDisksCarriesTheWeightAboveEachContact) {
  constexpr int kDisks = 12;
  constexpr double kG = 9.81;
  for (const SolverMethod method : {SolverMethod::sequential, SolverMethod::strips}) {
    WorldSettings ws;
    ws.time_step = 1e-2;
    ws.gravity = {0.0, -kG};
    ws.particle_material = {.friction = 0.5};
    ws.solver.tolerance = 1e-10;
    ws.solver.max_sweeps = 100000;
    ws.solver.method = method;
    ws.solver.threads = 2;
    World w(ws);
    std::vector<BodyId> disks;
    for (int k = 0; k < kDisks; ++k)
      disks.push_back(w.add_disk({.position = {0.0, 1.0 + 2.0 * k}}));
    const BodyId floor = w.add_wall({.material = {.friction = 0.5}});
    const StepStats s = w.step();
    ASSERT_TRUE(s.converged);
    const double weight = w.mass(disks[0]) * kG;
    int checked = 0;
    for (const ContactView& c : w.contacts()) {
      // Contact below disk k: with the floor (k = 0) or with disk k − 1.
      const int k = c.a == floor ? 0 : static_cast<int>(c.b.index);
      if (c.a != floor && c.b.index != c.a.index + 1) continue;  // not a touching pair
      EXPECT_NEAR(c.force_n, (kDisks - k) * weight, 1e-6 * kDisks * weight) << "contact " << k;
      EXPECT_NEAR(c.force_t, 0.0, 1e-6 * weight);
      ++checked;
    }
    EXPECT_EQ(checked, kDisks);
  }
}

// The same shock compaction solved by the sequential and by the coloured solver: each step is
// converged to ε, so the two runs are two solutions of the same contact problem (the visiting
// orders differ, and frictional packings are indeterminate, so not the same bits). Their
// compaction agrees: the piston descends by the same amount within 2 % of the descent, every
// step converged, and the disks stay out of each other (no gap below −1e-3 r).
TEST(ParallelSolver, SameCompactionAsTheSequentialSolver) {
  constexpr int kSteps = 250;
  // One thread: the test above shows that the thread count does not change the bits.
  Compaction seq = make_compaction(SolverMethod::sequential, 1, 80);
  Compaction par = make_compaction(SolverMethod::strips, 1, 80);
  const double y0 = seq.world->position(seq.box.piston).y;
  ASSERT_EQ(y0, par.world->position(par.box.piston).y);
  for (int k = 0; k < kSteps; ++k) {
    seq.world->step();
    par.world->step();
  }
  EXPECT_EQ(seq.world->run_stats().steps_at_cap, 0u);
  EXPECT_EQ(par.world->run_stats().steps_at_cap, 0u);
  const double drop_seq = y0 - seq.world->position(seq.box.piston).y;
  const double drop_par = y0 - par.world->position(par.box.piston).y;
  EXPECT_GT(drop_seq, 1.0) << "the deposit was compacted";
  EXPECT_NEAR(drop_par, drop_seq, 0.02 * drop_seq);
  for (const ContactView& c : par.world->contacts()) EXPECT_GT(c.gap, -1e-3);
}

// Physically equivalent whatever the strips: the strip size changes the order of the sweep
// (and so the bits), not the solution. Three strip sizes (one strip; strips of 24 and of 6
// rows), each on two threads: every step converged, the same descent of the piston within 2 %,
// and no gap below −1e-3 r.
TEST(ParallelSolver, SameCompactionWhateverTheStrips) {
  constexpr int kSteps = 250;
  Compaction one_strip = make_compaction(SolverMethod::strips, 2, 80, 1 << 20);
  Compaction medium = make_compaction(SolverMethod::strips, 2, 80, 24);
  Compaction small = make_compaction(SolverMethod::strips, 2, 80, 6);
  const double y0 = one_strip.world->position(one_strip.box.piston).y;
  for (int k = 0; k < kSteps; ++k) {
    one_strip.world->step();
    medium.world->step();
    small.world->step();
  }
  const double drop = y0 - one_strip.world->position(one_strip.box.piston).y;
  EXPECT_GT(drop, 1.0) << "the deposit was compacted";
  for (const Compaction* c : {&one_strip, &medium, &small}) {
    EXPECT_EQ(c->world->run_stats().steps_at_cap, 0u);
    EXPECT_NEAR(y0 - c->world->position(c->box.piston).y, drop, 0.02 * drop);
    for (const ContactView& v : c->world->contacts()) EXPECT_GT(v.gap, -1e-3);
  }
}

}  // namespace
}  // namespace compacta
