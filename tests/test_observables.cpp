// Observables of a compaction state (PHYSICS.md §7): the mean stress, its kinetic part, the
// exact solid-fraction and velocity profiles, coordination with and without rattlers.
#include "observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "integrate.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {
namespace {

constexpr double kPi = std::numbers::pi;

WorldSettings periodic_settings(double period_x) {
  WorldSettings ws;
  ws.periodic_x = true;
  ws.period_x = period_x;
  return ws;
}

// ---- Stress at rest ----------------------------------------------------------------------------

// Mean stress theorem: at rest every disk is in force balance, so the contact part reduces to
// the boundary forces, V σ_yy = F (y_piston − y_floor), i.e. σ_yy = F/L_x whatever the packing;
// the frictionless floor and piston carry no shear, so σ_yx = 0, and with no rolling friction at
// the walls the torque balance gives σ_xy = σ_yx. A cohesive, frictional ballistic deposit
// (rolling friction on) is compacted by the piston until it is at rest: first with a loose
// solver tolerance (cheap), then from that state (checkpoint) with ε = 1e-9 until no body moves
// (|v| + r|ω| < 1e-9 and a converged solve for 20 steps).
TEST(Stress, MeanVerticalStressAtRestEqualsPistonStress) {
  const double lx = 12.0;
  const double sigma = 1.0;  // σ̃ = 1 with r = F_c = 1
  WorldSettings ws = periodic_settings(lx);
  ws.time_step = 5e-3;
  ws.particle_material = {.friction = 0.3, .rolling_friction = 0.1, .cohesion_force = 1.0};
  ws.solver.tolerance = 1e-3;
  ws.solver.max_sweeps = 2000;
  World loose(ws);
  const auto centres = scenes::ballistic_deposit({.count = 60, .period_x = lx, .seed = 3});
  const scenes::CompactionBox box =
      scenes::make_compaction_box(loose, centres, {.piston_stress = sigma});
  const double nu0 = solid_fraction(loose, box);
  for (int s = 0; s < 20000; ++s) {
    loose.step();
    if (s > 10 && max_speed(loose.bodies()) < 1e-3) break;
  }
  ASSERT_LT(max_speed(loose.bodies()), 1e-3) << "the deposit did not settle";

  std::stringstream state;
  loose.write_state(state);
  ws.solver.tolerance = 1e-9;
  World world(ws);
  world.read_state(state);
  int quiet = 0;
  for (int s = 0; s < 2000 && quiet < 20; ++s) {
    const StepStats st = world.step();
    quiet = st.converged && max_speed(world.bodies()) < 1e-9 ? quiet + 1 : 0;
  }
  ASSERT_EQ(quiet, 20) << "not at rest";
  ASSERT_GT(solid_fraction(world, box), nu0 + 0.2) << "the piston did not compact the deposit";

  const StressTensor st = stress_tensor(world, box);
  EXPECT_DOUBLE_EQ(piston_stress(world, box), sigma);
  EXPECT_NEAR(piston_contact_stress(world, box), sigma, 1e-8 * sigma);
  EXPECT_NEAR(st.contact.yy, sigma, 1e-6 * sigma);
  EXPECT_NEAR(st.sigma_y(), sigma, 1e-6 * sigma);
  EXPECT_LT(std::abs(st.kinetic.yy) + std::abs(st.kinetic.xx) + std::abs(st.kinetic.xy),
            1e-15 * sigma);
  EXPECT_NEAR(st.contact.xy, 0.0, 1e-6 * sigma);
  EXPECT_NEAR(st.contact.yx, 0.0, 1e-6 * sigma);
  // Lateral stress: compressive, below the vertical one (no lateral confinement but the period).
  EXPECT_GT(st.sigma_x(), 0.0);
  EXPECT_LT(st.sigma_x(), sigma);
}

// Normal force of the contact (a, b) in the last step; −1 if the pair is not in the list.
double normal_force(const World& w, BodyId a, BodyId b) {
  for (const ContactView& c : w.contacts()) {
    if (c.a == a && c.b == b) return c.force_n;
  }
  return -1.0;
}

// Aligned columns of touching frictionless disks (square lattice, spacing 2r) between floor and
// piston: each column carries F/n_columns through its m − 1 disk pairs (branch 2r) and its two
// wall contacts (arm r), so V σ_yy = n (2r(m − 1) + 2r) F/n = F·2rm = F H: σ_yy = F/L_x exactly.
// (How F splits among the columns is indeterminate for rigid disks; σ_yy does not depend on it.)
// The horizontal neighbours touch but carry nothing: σ_xx = σ_xy = σ_yx = 0 exactly.
TEST(Stress, SquareColumnStackCarriesPistonStressWithoutLateralStress) {
  const int columns = 4, rows = 5;
  const double r = 1.0, lx = 2.0 * r * columns, sigma = 2.5;
  WorldSettings ws = periodic_settings(lx);
  ws.solver.tolerance = 1e-12;  // positions exact in binary: no round-off floor
  ws.solver.max_sweeps = 100000;
  World world(ws);
  std::vector<Vec2> centres;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) centres.push_back({(2.0 * i + 1.0) * r, (2.0 * j + 1.0) * r});
  }
  const scenes::CompactionBox box =
      scenes::make_compaction_box(world, centres, {.radius = r, .piston_stress = sigma});
  // One step from rest: the forces are solved in the exact initial frame, every impulse is
  // vertical, so no disk gets a horizontal velocity. (Later steps start from positions moved by
  // Δt times the solver's round-off velocities, ~1e-13, and lose the exact zeros.)
  world.step();
  ASSERT_TRUE(world.last_step().converged);
  ASSERT_EQ(normal_force(world, box.disks[0], box.disks[1]), 0.0);  // a touching row pair
  ASSERT_NEAR(piston_contact_stress(world, box), sigma, 1e-9 * sigma);

  const StressTensor st = stress_tensor(world, box);
  EXPECT_NEAR(st.contact.yy, sigma, 1e-9 * sigma);
  EXPECT_EQ(st.contact.xx, 0.0);
  EXPECT_EQ(st.contact.xy, 0.0);
  EXPECT_EQ(st.contact.yx, 0.0);
  EXPECT_NEAR(box_volume(world, box), lx * 2.0 * r * rows, 1e-12);
}

// Frictionless triangular stacking under a piston, rows of n disks at spacing s > 2r (row
// neighbours apart, so the structure is isostatic and its forces unique), alternate rows shifted
// by s/2. Each disk rests on two below along e = (±s/2, d)/2r, d = √(4r² − s²/4). A layer of 2n
// such contacts carries the piston force F: 2n f d/2r = F. Per layer Σ ℓ_x f_x = 2n·2r f e_x² =
// F s²/(4d) and Σ ℓ_y f_y = F d; the floor and piston contacts add 2rF to the yy sum only.
// With m rows, H = 2r + (m − 1)d and L_x = ns:
//   σ_yy = F/L_x,   σ_xx/σ_yy = (m − 1) s² / (4 d H).
TEST(Stress, TriangularStackHasAnalyticLateralToVerticalRatio) {
  const int per_row = 4, rows = 5;
  const double r = 1.0, s = 2.2 * r, lx = per_row * s, sigma = 1.5;
  const double d = std::sqrt(4.0 * r * r - 0.25 * s * s);
  WorldSettings ws = periodic_settings(lx);
  ws.solver.tolerance = 1e-10;  // 1e-12 is below the round-off floor of the residual
  ws.solver.max_sweeps = 100000;
  World world(ws);
  std::vector<Vec2> centres;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < per_row; ++i) {
      centres.push_back({s * (i + 0.25 + 0.5 * (j % 2)), r + j * d});
    }
  }
  const scenes::CompactionBox box =
      scenes::make_compaction_box(world, centres, {.radius = r, .piston_stress = sigma});
  for (int k = 0; k < 5; ++k) world.step();
  ASSERT_TRUE(world.last_step().converged);

  const double height = 2.0 * r + (rows - 1) * d;
  ASSERT_NEAR(box_height(world, box), height, 1e-12);
  const StressTensor st = stress_tensor(world, box);
  EXPECT_NEAR(st.contact.yy, sigma, 1e-9 * sigma);
  const double ratio = (rows - 1) * s * s / (4.0 * d * height);
  EXPECT_NEAR(st.contact.xx / st.contact.yy, ratio, 1e-9);
  EXPECT_NEAR(st.contact.xy, 0.0, 1e-9 * sigma);
  EXPECT_NEAR(st.contact.yx, 0.0, 1e-9 * sigma);
}

// ---- Kinetic stress, energy, momentum ----------------------------------------------------------

// A free gas (no contact carries force): the contact part vanishes and the kinetic part is
// (1/V) Σ m v_a v_b; the energy and momentum are the plain sums.
TEST(Kinetic, FreeGasStressEnergyAndMomentumAreTheSums) {
  const double lx = 40.0;
  World world(periodic_settings(lx));
  const std::vector<Vec2> centres = {{2, 1}, {10, 5}, {20, 9}, {30, 3}, {35, 13}};
  const std::vector<Vec2> v = {{1.0, -2.0}, {0.5, 0.25}, {-3.0, 1.5}, {0.0, -0.75}, {2.0, 2.0}};
  const std::vector<double> w = {0.5, -1.0, 2.0, 0.0, 3.0};
  const scenes::CompactionBox box =
      scenes::make_compaction_box(world, centres, {.density = 2.0, .piston_stress = 0.0});
  for (std::size_t k = 0; k < centres.size(); ++k) world.set_velocity(box.disks[k], v[k], w[k]);
  world.set_velocity(box.piston, {0.0, -0.5}, 0.0);

  const double volume = lx * 14.0;  // floor at 0, piston on the highest disk (y = 13 + r)
  ASSERT_NEAR(box_volume(world, box), volume, 1e-12);
  const double m = 2.0 * kPi;
  Tensor2 expected;
  double translational = 0.0, rotational = 0.0;
  Vec2 p{};
  for (std::size_t k = 0; k < v.size(); ++k) {
    expected.xx += m * v[k].x * v[k].x / volume;
    expected.xy += m * v[k].x * v[k].y / volume;
    expected.yx += m * v[k].y * v[k].x / volume;
    expected.yy += m * v[k].y * v[k].y / volume;
    translational += 0.5 * m * dot(v[k], v[k]);
    rotational += 0.25 * m * w[k] * w[k];  // I = m r²/2
    p += m * v[k];
  }
  const StressTensor st = stress_tensor(world, box);
  const double tol = 1e-14;
  EXPECT_EQ(st.contact.xx, 0.0);
  EXPECT_EQ(st.contact.yy, 0.0);
  EXPECT_NEAR(st.kinetic.xx, expected.xx, tol * std::abs(expected.xx));
  EXPECT_NEAR(st.kinetic.xy, expected.xy, tol * std::abs(expected.xy));
  EXPECT_NEAR(st.kinetic.yx, expected.yx, tol * std::abs(expected.yx));
  EXPECT_NEAR(st.kinetic.yy, expected.yy, tol * std::abs(expected.yy));
  EXPECT_EQ(st.kinetic.xy, st.kinetic.yx);
  EXPECT_DOUBLE_EQ(st.sigma_y(), st.kinetic.yy);

  const KineticEnergy e = kinetic_energy(world, box);
  EXPECT_NEAR(e.translational, translational, tol * translational);
  EXPECT_NEAR(e.rotational, rotational, tol * rotational);
  EXPECT_DOUBLE_EQ(e.piston, 0.5 * 1.0 * 0.25);  // default M_p = 1
  const Momentum mom = momentum(world, box);
  EXPECT_NEAR(mom.disks.x, p.x, tol * 10.0);
  EXPECT_NEAR(mom.disks.y, p.y, tol * 10.0);
  EXPECT_DOUBLE_EQ(mom.piston_y, -0.5);
}

TEST(Kinetic, RestEnergyLeavesOutTheSpinOfADiskThatTouchesNothing) {
  // Disk A lands on the floor (a closed contact), disk B floats free under a piston that
  // moves away. Both are then set spinning in place: A's spin counts (friction at its contact
  // can move the packing), B's does not (no torque ever reaches it).
  World world(periodic_settings(40.0));
  const scenes::CompactionBox box = scenes::make_compaction_box(
      world, std::vector<Vec2>{{5, 1}, {20, 6}}, {.density = 1.0, .piston_stress = 0.0});
  world.set_velocity(box.disks[0], {0.0, -1.0}, 0.0);
  world.set_velocity(box.piston, {0.0, 1.0}, 0.0);
  world.step();
  world.set_velocity(box.disks[0], {0.0, 0.0}, 2.0);
  world.set_velocity(box.disks[1], {0.0, 0.0}, 3.0);
  const double m = kPi;  // r = 1, ρ = 1
  EXPECT_DOUBLE_EQ(kinetic_energy(world, box).disks(), 0.25 * m * (4.0 + 9.0));
  EXPECT_DOUBLE_EQ(packing_kinetic_energy(world, box), 0.25 * m * 4.0);
  // Translation counts whether or not the disk touches anything.
  world.set_velocity(box.disks[1], {0.5, 0.0}, 3.0);
  EXPECT_DOUBLE_EQ(packing_kinetic_energy(world, box), 0.25 * m * 4.0 + 0.5 * m * 0.25);
}

TEST(Kinetic, DimensionlessStressAndVolumeExcessFollowTheirDefinitions) {
  EXPECT_DOUBLE_EQ(dimensionless_stress(3.0, 0.5, 2.0), 0.75);  // σ̃ = σ r/F_c (paper Eq. 3)
  const Tensor2 t = dimensionless_stress(Tensor2{1.0, 2.0, 3.0, 4.0}, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(t.yx, 0.75);
  EXPECT_DOUBLE_EQ(volume_excess(0.8, 0.8), 0.0);  // Ẽ = ν_max/ν − 1 (paper Eq. 2)
  EXPECT_DOUBLE_EQ(volume_excess(0.4, 0.8), 1.0);
}

// ---- Profiles ----------------------------------------------------------------------------------

// Midpoint rule for the area of a disk between heights y0 and y1 (chord length 2√(r² − (y−c)²)).
double numerical_slice(double c, double r, double y0, double y1) {
  const int n = 1'000'000;
  const double lo = std::max(y0, c - r), hi = std::min(y1, c + r);
  if (hi <= lo) return 0.0;
  const double h = (hi - lo) / n;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = lo + (k + 0.5) * h - c;
    sum += 2.0 * std::sqrt(std::max(0.0, r * r - u * u));
  }
  return sum * h;
}

TEST(Profiles, CircleSegmentAreaMatchesNumericalIntegral) {
  const double c = 0.3, r = 1.7;
  EXPECT_EQ(disk_area_below(c, r, c - r - 1.0), 0.0);
  EXPECT_DOUBLE_EQ(disk_area_below(c, r, c + r + 1.0), kPi * r * r);
  EXPECT_DOUBLE_EQ(disk_area_below(c, r, c), 0.5 * kPi * r * r);
  for (const double y : {-1.2, -0.5, 0.0, 0.9, 1.8}) {
    EXPECT_NEAR(disk_area_below(c, r, y), numerical_slice(c, r, c - r, y), 1e-8) << "y " << y;
  }
}

// A single disk straddling a bin edge splits its area by the circle-segment formula.
TEST(Profiles, DiskStraddlingTwoBinsSplitsItsAreaExactly) {
  const double lx = 10.0;
  World world(periodic_settings(lx));
  const scenes::CompactionBox box =
      scenes::make_compaction_box(world, std::vector<Vec2>{Vec2{5.0, 2.3}}, {});
  // Piston on the disk: H = 3.3, three bins of 1.1; the disk spans [1.3, 3.3] across y = 2.2.
  const Profiles p = profiles(world, box, 3);
  ASSERT_EQ(p.solid_fraction.size(), 3u);
  EXPECT_NEAR(p.bin_width, 1.1, 1e-15);
  EXPECT_NEAR(p.y[1], 1.65, 1e-15);
  const double bin_area = lx * 1.1;
  EXPECT_EQ(p.solid_fraction[0], 0.0);
  const double lower = numerical_slice(2.3, 1.0, 1.1, 2.2);
  EXPECT_NEAR(p.solid_fraction[1] * bin_area, lower, 1e-8);
  EXPECT_NEAR(p.solid_fraction[2] * bin_area, kPi - lower, 1e-8);
  // u = −0.1: A = r² (acos 0.1 − 0.1 √0.99).
  EXPECT_NEAR(p.solid_fraction[1] * bin_area, std::acos(0.1) - 0.1 * std::sqrt(0.99), 1e-14);
}

// The bins hold every disk's whole area: their mean solid fraction is ν (to rounding), their
// masses add up to the disks' mass.
TEST(Profiles, BinsAddUpToTotalSolidFraction) {
  const double lx = 12.0;
  World world(periodic_settings(lx));
  const auto centres = scenes::ballistic_deposit({.count = 60, .period_x = lx, .seed = 7});
  const scenes::CompactionBox box = scenes::make_compaction_box(world, centres, {.density = 1.5});
  const double nu = solid_fraction(world, box);
  for (const int bins : {1, 7, 40, 333}) {
    const Profiles p = profiles(world, box, bins);
    double mean = 0.0, mass = 0.0;
    for (int k = 0; k < bins; ++k) {
      mean += p.solid_fraction[static_cast<std::size_t>(k)] / bins;
      mass += p.mass[static_cast<std::size_t>(k)];
    }
    EXPECT_NEAR(mean, nu, 1e-12) << bins << " bins";
    EXPECT_NEAR(mass, 60 * 1.5 * kPi, 1e-12 * mass) << bins << " bins";
  }
}

// The velocity profile is the slice-mass-weighted mean: two disks of densities 1 and 2 at
// heights 1 and 1.5 (r = 1) in bins [0,1], [1,2], [2,3]. Disk A (centre on the edge y = 1) puts
// π/2 into bins 0 and 1; disk B puts π/3 − √3/4 into bins 0 and 2 and π/3 + √3/2 into bin 1.
TEST(Profiles, VelocityIsSliceMassWeightedMean) {
  const double lx = 10.0;
  World world(periodic_settings(lx));
  scenes::CompactionBox box;
  box.disks.push_back(world.add_disk({.position = {2.0, 1.0}, .density = 1.0, .velocity = {0, 1}}));
  box.disks.push_back(
      world.add_disk({.position = {6.0, 1.5}, .density = 2.0, .velocity = {0, -3}}));
  box.floor = world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}});
  box.piston = world.add_piston({.y = 3.0});
  const Profiles p = profiles(world, box, 3);
  const double a_half = kPi / 2.0;
  const double b_cap = kPi / 3.0 - std::sqrt(3.0) / 4.0;
  const double b_mid = kPi / 3.0 + std::sqrt(3.0) / 2.0;
  const double m0 = a_half + 2.0 * b_cap, m1 = a_half + 2.0 * b_mid, m2 = 2.0 * b_cap;
  EXPECT_NEAR(p.mass[0], m0, 1e-14);
  EXPECT_NEAR(p.mass[1], m1, 1e-14);
  EXPECT_NEAR(p.mass[2], m2, 1e-14);
  EXPECT_NEAR(p.velocity_y[0], (a_half - 6.0 * b_cap) / m0, 1e-14);
  EXPECT_NEAR(p.velocity_y[1], (a_half - 6.0 * b_mid) / m1, 1e-14);
  EXPECT_NEAR(p.velocity_y[2], -3.0, 1e-14);
  EXPECT_NEAR(p.solid_fraction[1], (a_half + b_mid) / lx, 1e-14);
}

// ---- Coordination ------------------------------------------------------------------------------

ContactView view(std::uint32_t a, std::uint32_t b, std::uint8_t state, double force_n, bool neck) {
  ContactView c;
  c.a = {a};
  c.b = {b};
  c.state = state;
  c.force_n = force_n;
  c.neck = neck;
  return c;
}

// Bodies 0 (floor) and 1 (piston) bound disks 2..9: a necked triangle 2-3-4, a chain 4-5-6
// hanging from it (4-5 closed under compression, 5-6 an open neck under tension), disk 7 on the
// floor only, disk 8 free, disk 9 squeezed between floor and piston. Contacts that join nothing:
// 3-8 open, 2-9 closed without force, 0-8 open.
// All: N = 8, N_c = 5, N_w = 3. Rattlers (fewer than 2 contacts, repeatedly): 6, 7, 8, then 5;
// left 2, 3, 4, 9 with N_c = 3 (the triangle), N_w = 2.
TEST(Coordination, HandMadeContactsGiveKnownCountsAndRattlers) {
  const double compressed = 1.0, tension = -1.0;
  const std::vector<ContactView> contacts = {
      view(2, 3, kClosed, 0.5, true),         view(3, 4, kClosed, 0.0, true),
      view(2, 4, kOpen, tension, true),       view(4, 5, kClosed, compressed, false),
      view(5, 6, kOpen, tension, true),       view(0, 7, kClosed, compressed, false),
      view(0, 9, kClosed, compressed, false), view(1, 9, kClosed | kSliding, compressed, false),
      view(3, 8, kOpen, 0.0, false),          view(2, 9, kClosed, 0.0, false),
      view(0, 8, kOpen, 0.0, false),
  };
  std::vector<BodyId> disks;
  for (std::uint32_t k = 2; k <= 9; ++k) disks.push_back({k});
  const Coordination c = coordination(contacts, disks, 10);
  EXPECT_EQ(c.all.disks, 8);
  EXPECT_EQ(c.all.pair_contacts, 5);
  EXPECT_EQ(c.all.wall_contacts, 3);
  EXPECT_DOUBLE_EQ(c.all.z(), 10.0 / 8.0);
  EXPECT_DOUBLE_EQ(c.all.z_with_walls(), 13.0 / 8.0);
  EXPECT_EQ(c.necks, 4);
  EXPECT_EQ(c.rattlers(), 4);
  EXPECT_EQ(c.non_rattler.disks, 4);
  EXPECT_EQ(c.non_rattler.pair_contacts, 3);
  EXPECT_EQ(c.non_rattler.wall_contacts, 2);
  EXPECT_DOUBLE_EQ(c.non_rattler.z(), 1.5);
  EXPECT_DOUBLE_EQ(c.non_rattler.z_with_walls(), 2.0);

  // A stricter threshold (3, the frictionless rule) removes everything: the triangle's disks
  // have two contacts each.
  const Coordination strict = coordination(contacts, disks, 10, {.min_contacts = 3});
  EXPECT_EQ(strict.non_rattler.disks, 0);
  EXPECT_EQ(strict.non_rattler.z(), 0.0);
}

// In a World: three touching cohesive disks in a row on the floor, the piston on top. The
// necks (formed by make_compaction_box) join the row before any step; the floor contacts count
// once gravity holds them closed under compression; the piston, drawn upwards, leaves.
TEST(Coordination, EngineContactsCountNecksAndLoadedWallContacts) {
  WorldSettings ws = periodic_settings(12.0);
  ws.particle_material.cohesion_force = 1.0;
  ws.gravity = {0.0, -1.0};
  World world(ws);
  const std::vector<Vec2> row = {{1.0, 1.0}, {3.0, 1.0}, {5.0, 1.0}};
  const scenes::CompactionBox box = scenes::make_compaction_box(world, row, {});
  world.set_piston_velocity(box.piston, 1.0);
  const Coordination before = coordination(world, box);
  EXPECT_EQ(before.all.pair_contacts, 2);
  EXPECT_EQ(before.necks, 2);
  EXPECT_EQ(before.all.wall_contacts, 0);
  EXPECT_EQ(before.rattlers(), 3);  // a chain: its ends have one contact, then the middle none

  world.step();
  const Coordination after = coordination(world, box);
  EXPECT_EQ(after.all.pair_contacts, 2);
  EXPECT_EQ(after.all.wall_contacts, 3);
  EXPECT_DOUBLE_EQ(after.all.z(), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(after.all.z_with_walls(), 7.0 / 3.0);
  EXPECT_EQ(after.rattlers(), 0);
}

}  // namespace
}  // namespace compacta
