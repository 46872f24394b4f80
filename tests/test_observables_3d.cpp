// Observables of a 3D compaction state (run/observables_3d.hpp) on hand-built World3 states:
// the solid fraction of a simple cubic lattice, the Love stress of a loaded column at rest
// against its closed form, the piston's contact stress, the kinetic energies and stress of given
// velocities, and the coordination with the rattler removal (threshold 4) on an octahedron with
// a dangling chain.
#include "observables_3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "measure.hpp"

namespace compacta {
namespace {

constexpr double kPi = std::numbers::pi;

// A box periodic in x and z with periods L_x = L_z = side, floor at y = 0, piston at y_piston.
struct Box {
  World3 world;
  CompactionBox3 box;
};

WorldSettings periodic(double side) {
  WorldSettings ws;
  ws.periodic_x = true;
  ws.period_x = side;
  ws.time_step = 1e-2;
  ws.solver.tolerance = 1e-10;
  ws.solver.max_sweeps = 100000;
  ws.solver.order = SweepOrder::fixed;
  return ws;
}

void add_walls(World3& world, CompactionBox3& box, double y_piston, double piston_force) {
  box.floor = world.add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}});
  box.piston =
      world.add_piston({.y = y_piston, .mass = 1.0, .force = piston_force, .feels_gravity = false});
}

double sphere_mass(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;  // density 1
}

TEST(Observables3D, SimpleCubicLatticeOfTouchingSpheresHasSolidFractionPiOverSix) {
  // n × m × n spheres of radius r on the cubic lattice of spacing 2r, in a box of 2rn × 2rm ×
  // 2rn: every sphere fills (4/3)πr³ of its cell (2r)³, ν = π/6.
  const int n = 3, m = 4;
  const double r = 0.5;
  const double side = 2.0 * r * n;
  World3 world(periodic(side), side);
  CompactionBox3 box;
  add_walls(world, box, 2.0 * r * m, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      for (int k = 0; k < n; ++k) {
        box.spheres.push_back(world.add_sphere(
            {.position = {(2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r}, .radius = r}));
      }
    }
  }
  EXPECT_DOUBLE_EQ(box_height(world, box), 2.0 * r * m);
  EXPECT_DOUBLE_EQ(box_volume(world, box), side * side * 2.0 * r * m);
  EXPECT_NEAR(solid_fraction(world, box), kPi / 6.0, 1e-15);
  const Measurement3 me = measure(world, box, 0.64);
  EXPECT_NEAR(me.nu, kPi / 6.0, 1e-15);
  EXPECT_NEAR(me.volume_excess, 0.64 / (kPi / 6.0) - 1.0, 1e-14);
  EXPECT_EQ(measure(world, box, 0.0).volume_excess, -1.0);
}

// A column of k touching spheres (r = 1, density 1) on the floor under the piston with the
// downward force F, gravity g = 1, frictionless, no cohesion, brought to rest. Force balance:
// the contact between spheres i and i + 1 (from the bottom, i = 1..k−1) carries F + (k − i) m g,
// the piston F, the floor F + W with W = k m g. Love formula, ℓ = 2r n between spheres and r n
// at a wall, all along ŷ:
//   V σ_yy = r F + r (F + W) + Σ_{i=1}^{k−1} 2r (F + (k − i) m g) = 2rkF + r m g k²,
// and V = A · 2rk (A = L_x L_z), so σ_yy = (F + W/2)/A: the mean over the column of the load.
// Every other component is 0; σ_piston = F/A.
TEST(Observables3D, LoveStressOfAColumnAtRestIsThePistonLoadPlusHalfTheWeight) {
  const int k = 5;
  const double side = 5.0, force = 3.0, g = 1.0;
  WorldSettings ws = periodic(side);
  ws.gravity = {0.0, -g};
  World3 world(ws, side);
  CompactionBox3 box;
  add_walls(world, box, 2.0 * k, force);
  for (int i = 0; i < k; ++i) {
    box.spheres.push_back(world.add_sphere({.position = {2.5, 2.0 * i + 1.0, 2.5}}));
  }
  for (int s = 0; s < 5; ++s) {
    const StepStats st = world.step();
    ASSERT_TRUE(st.converged);
  }
  const double area = side * side;
  const double weight = k * sphere_mass(1.0) * g;
  // The solve stops at a relative change of 1e-10 per sweep: forces to ~1e-9 relative.
  const double tol_force = 1e-8 * (force + weight);
  const double tol = tol_force / area;
  // The state is at rest: the piston and the spheres have not moved.
  EXPECT_NEAR(world.position(box.piston).y, 2.0 * k, 1e-10);
  EXPECT_NEAR(world.contact_force_on(box.floor).y, -(force + weight), tol_force);

  EXPECT_NEAR(piston_contact_stress(world, box), force / area, tol);
  const StressTensor3 st = stress_tensor(world, box);
  const Tensor3 total = st.total();
  EXPECT_NEAR(st.contact.s[1][1], (force + 0.5 * weight) / area, tol);
  EXPECT_NEAR(total.s[1][1], (force + 0.5 * weight) / area, tol);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a == 1 && b == 1) continue;
      EXPECT_NEAR(total.s[a][b], 0.0, tol) << a << b;
    }
  }
  EXPECT_NEAR(total.s[0][0] + total.s[1][1] + total.s[2][2], (force + 0.5 * weight) / area, tol);
  EXPECT_LT(std::abs(st.kinetic.s[1][1]), 1e-16);

  // Coordination: k − 1 sphere pairs, every sphere with 2 contacts (< 4): all rattlers.
  const Coordination3 z = coordination(world, box);
  EXPECT_DOUBLE_EQ(z.z, 2.0 * (k - 1) / k);
  EXPECT_EQ(z.z_no_rattlers, 0.0);

  const Measurement3 me = measure(world, box, 0.0);
  EXPECT_NEAR(me.sigma.s[1][1], (force + 0.5 * weight) / area, tol);
  EXPECT_NEAR(me.sigma_piston, force / area, tol);
  EXPECT_EQ(me.contacts, static_cast<std::uint32_t>(k + 1));  // k − 1 pairs, floor, piston
  EXPECT_EQ(me.closed, static_cast<std::uint32_t>(k + 1));
  EXPECT_EQ(me.necks, 0u);
  EXPECT_DOUBLE_EQ(me.z, 2.0 * (k - 1) / k);
}

TEST(Observables3D, KineticEnergyAndKineticStressOfGivenVelocities) {
  // No gravity, no contacts: E = Σ ½ m v², the spins left out (no sphere touches anything);
  // σᵏ = Σ m v ⊗ v / V.
  const double side = 10.0;
  World3 world(periodic(side), side);
  CompactionBox3 box;
  add_walls(world, box, 10.0, 0.0);
  const Vec3 v1{0.3, -0.4, 1.2}, w1{1.0, 2.0, -3.0};
  const Vec3 v2{-2.0, 0.5, 0.0}, w2{0.0, 0.0, 4.0};
  box.spheres.push_back(world.add_sphere(
      {.position = {2.0, 5.0, 2.0}, .radius = 1.0, .velocity = v1, .angular_velocity = w1}));
  box.spheres.push_back(world.add_sphere({.position = {7.0, 5.0, 7.0},
                                          .radius = 0.5,
                                          .density = 2.0,
                                          .velocity = v2,
                                          .angular_velocity = w2}));
  const double m1 = sphere_mass(1.0), m2 = 2.0 * sphere_mass(0.5);
  const double i1 = 0.4 * m1, i2 = 0.4 * m2 * 0.25;
  const double translational = 0.5 * m1 * dot(v1, v1) + 0.5 * m2 * dot(v2, v2);
  const double rotational = 0.5 * i1 * dot(w1, w1) + 0.5 * i2 * dot(w2, w2);
  EXPECT_NEAR(packing_kinetic_energy(world, box), translational, 1e-13);
  EXPECT_NEAR(measure(world, box, 0.0).kinetic_energy, translational + rotational, 1e-13);

  const StressTensor3 st = stress_tensor(world, box);
  const double vol = side * side * 10.0;
  const double xy = (m1 * v1.x * v1.y + m2 * v2.x * v2.y) / vol;
  const double yy = (m1 * v1.y * v1.y + m2 * v2.y * v2.y) / vol;
  const double xz = (m1 * v1.x * v1.z + m2 * v2.x * v2.z) / vol;
  EXPECT_NEAR(st.kinetic.s[0][1], xy, 1e-15);
  EXPECT_NEAR(st.kinetic.s[1][0], xy, 1e-15);
  EXPECT_NEAR(st.kinetic.s[1][1], yy, 1e-15);
  EXPECT_NEAR(st.kinetic.s[0][2], xz, 1e-15);
  EXPECT_EQ(st.contact.s[1][1], 0.0);
}

TEST(Observables3D, SpinCountsOnceTheSphereTouches) {
  // Sphere 1 rests on the frictionless floor under gravity, sliding along x and spinning; after
  // a step its contact is closed under its weight and its spin counts; sphere 2 falls freely.
  WorldSettings ws = periodic(10.0);
  ws.gravity = {0.0, -1.0};
  World3 world(ws, 10.0);
  CompactionBox3 box;
  add_walls(world, box, 20.0, 0.0);
  const Vec3 v1{0.5, 0.0, 0.0}, w1{0.0, 0.0, 2.0};
  const Vec3 v2{0.0, 1.0, 0.0}, w2{3.0, 0.0, 0.0};
  box.spheres.push_back(
      world.add_sphere({.position = {2.0, 1.0, 2.0}, .velocity = v1, .angular_velocity = w1}));
  box.spheres.push_back(
      world.add_sphere({.position = {6.0, 10.0, 6.0}, .velocity = v2, .angular_velocity = w2}));
  world.step();
  const double m = sphere_mass(1.0), inertia = 0.4 * m;
  const Vec3 v2_after{0.0, 1.0 - ws.time_step, 0.0};
  const double expected =
      0.5 * m * dot(v1, v1) + 0.5 * inertia * dot(w1, w1) + 0.5 * m * dot(v2_after, v2_after);
  EXPECT_NEAR(packing_kinetic_energy(world, box), expected, 1e-9);
  EXPECT_NEAR(measure(world, box, 0.0).kinetic_energy, expected + 0.5 * inertia * dot(w2, w2),
              1e-9);
}

TEST(Observables3D, RattlerRemovalKeepsTheOctahedronAndDropsTheDanglingChain) {
  // Six spheres on the vertices of an octahedron (centres at ±d x̂, ±d ŷ, ±d ẑ from its centre,
  // d = √2 r: neighbours touch) each touch 4 others; a chain of two spheres hangs from its top
  // vertex and a ninth sphere floats alone. Every touching pair gets a neck (World3::form_necks),
  // so its contacts are active without a load. z = 2 (12 + 2)/9; the chain (1 and 2 contacts)
  // and the lone sphere are rattlers, the octahedron is not: z without rattlers = 2·12/6 = 4.
  WorldSettings ws = periodic(20.0);
  ws.particle_material.cohesion_force = 1.0;
  World3 world(ws, 20.0);
  CompactionBox3 box;
  add_walls(world, box, 30.0, 0.0);
  const double r = 1.0, d = std::sqrt(2.0) * r;
  const Vec3 c{10.0, 10.0, 10.0};
  const Vec3 offsets[] = {{d, 0, 0}, {-d, 0, 0}, {0, d, 0}, {0, -d, 0}, {0, 0, d}, {0, 0, -d}};
  for (const Vec3 o : offsets) box.spheres.push_back(world.add_sphere({.position = c + o}));
  box.spheres.push_back(world.add_sphere({.position = c + Vec3{0, d + 2 * r, 0}}));
  box.spheres.push_back(world.add_sphere({.position = c + Vec3{0, d + 4 * r, 0}}));
  box.spheres.push_back(world.add_sphere({.position = {3.0, 25.0, 3.0}}));
  EXPECT_EQ(world.form_necks(1e-9), 14u);
  const Coordination3 z = coordination(world, box);
  EXPECT_DOUBLE_EQ(z.z, 28.0 / 9.0);
  EXPECT_DOUBLE_EQ(z.z_no_rattlers, 4.0);
  EXPECT_EQ(measure(world, box, 0.0).necks, 14u);
}

}  // namespace
}  // namespace compacta
