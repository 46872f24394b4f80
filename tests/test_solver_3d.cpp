// The solver core in 3D (docs/physics.md §7b): the strip sweep is the one of 2D over the 3D row
// (solver_strips.cpp): the same bits for any thread count, and the same solution as the
// sequential sweep where the contact problem has a unique one.
#include <gtest/gtest.h>

#include <cmath>

#include "packings_3d.hpp"
#include "world_3d.hpp"

namespace compacta {
namespace {

// A cohesive frictional ballistic deposit of spheres under a force-driven piston.
World3 deposit_under_piston(const SolverSettings& solver) {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.periodic_x = true;
  ws.period_x = 10.0;
  ws.particle_material = {.friction = 0.3,
                          .rolling_friction = 1.0,
                          .torsion_friction = 0.1,
                          .cohesion_force = 1.0,
                          .rolling_law = RollingLaw::neck};
  ws.solver = solver;
  World3 w(ws, 10.0);
  const Packing3 p = ballistic_deposit_3d(
      {.count = 250, .radius = 1.0, .period_x = 10.0, .period_z = 10.0, .seed = 4});
  double top = 0.0;
  for (const Vec3 x : p.centres) {
    w.add_sphere({.position = x});
    top = std::max(top, x.y + 1.0);
  }
  w.add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}});
  w.add_piston({.y = top, .mass = 50.0, .force = 100.0});
  w.form_necks(1e-9);
  return w;
}

TEST(Solver3D, StripSweepGivesTheSameBitsOnOneAndTwoThreads) {
  SolverSettings s;
  s.method = SolverMethod::strips;
  s.tolerance = 1e-4;
  s.strip_rows = 16;      // many strips, so that two threads share the work
  s.rows_per_thread = 1;  // two threads even on this small problem
  s.threads = 1;
  World3 one = deposit_under_piston(s);
  s.threads = 2;
  World3 two = deposit_under_piston(s);
  int sweeps = 0;
  for (int k = 0; k < 60; ++k) {
    sweeps += one.step().sweeps;
    two.step();
  }
  EXPECT_GT(sweeps, 60) << "the steps must solve something";
  EXPECT_GT(one.last_step().closed, 100u);
  for (std::uint32_t b = 0; b < one.body_count(); ++b) {
    ASSERT_EQ(one.position({b}), two.position({b})) << b;
    ASSERT_EQ(one.angular_velocity({b}), two.angular_velocity({b})) << b;
  }
}

// Frictionless spheres stacked in a column on the floor under gravity: the contact problem
// of a step has one solution (the normal rows of a chain), which both sweeps must find.
TEST(Solver3D, StripAndSequentialSweepsFindTheSameUniqueSolution) {
  const auto column = [](SolverMethod method) {
    WorldSettings ws;
    ws.time_step = 1e-3;
    ws.gravity = {0.0, -1.0};
    ws.solver.method = method;
    ws.solver.tolerance = 1e-13;
    ws.solver.max_sweeps = 100000;
    ws.solver.strip_rows = 2;
    World3 w(ws);
    w.add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}});
    for (int k = 0; k < 12; ++k) w.add_sphere({.position = {0.0, 1.0 + 2.0 * k, 0.0}});
    w.step();
    return w;
  };
  const World3 seq = column(SolverMethod::sequential);
  const World3 str = column(SolverMethod::strips);
  const double g_dt = 1e-3;
  for (std::uint32_t b = 1; b < seq.body_count(); ++b) {
    // At rest on the floor: every sphere keeps v = 0 (to the solver's tolerance).
    EXPECT_NEAR(seq.velocity({b}).y, 0.0, 1e-9 * g_dt) << b;
    EXPECT_NEAR(str.velocity({b}).y, seq.velocity({b}).y, 1e-9 * g_dt) << b;
  }
  // The floor carries the weight of the column, 12 m g.
  const double weight = 12.0 * seq.mass({1}) * 1.0;
  EXPECT_NEAR(seq.contact_force_on({0}).y, -weight, 1e-8 * weight);
  EXPECT_NEAR(str.contact_force_on({0}).y, -weight, 1e-8 * weight);
}

}  // namespace
}  // namespace compacta
