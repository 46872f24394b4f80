// Scenes defined once and used by the tests, the benchmarks and the demo (STYLE.md §14).
#pragma once

#include <cstdint>
#include <vector>

#include "world.hpp"

namespace compacta::scenes {

// Ballistic deposit (PHYSICS.md §6; Vold 1959), packings.hpp: equal disks fall one at a time
// along vertical lines at seeded uniform random x in a periodic box [0, L_x) and stick where they
// first touch a deposited disk (periodic images included) or the floor y = 0.
struct BallisticDepositSettings {
  int count = 400;         // N [1]
  double radius = 1.0;     // r [length]
  double period_x = 40.0;  // L_x [length]
  std::uint64_t seed = 1;
};

// Disk centres of the deposit, in deposition order.
std::vector<Vec2> ballistic_deposit(const BallisticDepositSettings& s);

// A periodic compaction box around given disk centres: a fixed frictionless floor at y = 0 and a
// piston resting on the highest disk (PHYSICS.md §1, §6). Necks join the disks that touch.
struct CompactionBox {
  std::vector<BodyId> disks;
  BodyId floor;
  BodyId piston;
};
struct CompactionBoxSettings {
  double radius = 1.0;
  double density = 1.0;
  double piston_mass = 1.0;    // M_p [mass]
  double piston_stress = 1.0;  // σ: force per length on the piston [force/length]
  double touch_gap = 1e-9;     // pairs closer than this get a neck at t = 0 [length]
};
CompactionBox make_compaction_box(World& world, const std::vector<Vec2>& centres,
                                  const CompactionBoxSettings& s);

// Solid fraction ν of the disks between the floor (y = 0) and the piston (2D).
double solid_fraction(const World& world, const CompactionBox& box);

}  // namespace compacta::scenes
