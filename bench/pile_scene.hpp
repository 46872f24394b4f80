// The 'pile' scene of the Box2D and Siconos peers (shared/peers/box2d/bench_pile.cpp), rebuilt
// from its documented generator so that compacta starts from the identical state:
//   * a box of inner width W = 100 (ground y = 0, walls x = ±50), friction 0.5 everywhere;
//   * N disks of radius 0.5 and density 1 (mass π/4), gravity (0, −10), no cohesion, no
//     rolling friction, restitution 0 (Contact Dynamics is perfectly inelastic);
//   * a jittered grid of pitch 1.1 with 89 columns, row-major from the bottom left:
//       x = −50 + 0.55 + 1.1 col + jx,  y = 0.55 + 1.1 row + jy,
//     jx, jy uniform in [−0.04, 0.04] from SplitMix64 seed 12345 (x first; u = (z >> 11) 2⁻⁵³);
//   * Δt = 1/60 and a fixed 8 sweeps per step (Box2D's 8 velocity iterations).
// compacta's own numerical parameters: the alert distance below, and the solver.
// The walls are the infinite lines of compacta's WallDef; the peers' finite boxes reach above
// every disk, so no disk meets their ends.
#pragma once

#include <cstdint>
#include <vector>

#include "world.hpp"

namespace compacta::bench {

struct PileSettings {
  int count = 10000;  // N [1]
  double width = 100.0;
  double radius = 0.5;
  double pitch = 1.1;
  double jitter = 0.04;
  double friction = 0.5;
  double gravity = 10.0;
  double time_step = 1.0 / 60.0;
  int sweeps = 8;  // fixed sweeps per step
  // Lower bound of the alert distance [length]: the engine's default 0.1 is for r = 1, and the
  // pile's disks have r = 0.5 (0.1 r either way); the step widens it to 4 v_max Δt as needed.
  double alert_distance = 0.05;
  SolverMethod method = SolverMethod::sequential;
  int threads = 1;
  SweepOrder order = SweepOrder::random_each_sweep;
};

// Centres of the initial jittered grid, in the peers' order.
std::vector<Vec2> pile_centres(const PileSettings& s);

WorldSettings pile_world_settings(const PileSettings& s);

// A World holding the pile at t = 0: the disks (indices 0 … N−1), then the ground and the walls.
void build_pile(World& world, const PileSettings& s);

}  // namespace compacta::bench
