// The 3D integration stages (src/integrate_3d.hpp) against implicit Euler (θ = 1) written out:
// free fall, constant force and torque, the quaternion of a steady spin in the world frame, the
// periodic wrap on both axes, the piston moved and fixed planes not, the alert extensions and
// the largest speed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "integrate_3d.hpp"

namespace compacta {
namespace {

std::uint32_t add_sphere(Bodies3& b, Vec3 x, double r, Vec3 v = {}, Vec3 w = {},
                         Quaternion q = {}) {
  const double m = 4.0 / 3.0 * M_PI * r * r * r;
  BodyInfo3 info;
  info.mass = m;
  info.inertia = 0.4 * m * r * r;
  return b.add({v, w}, {{1 / m, 1 / m, 1 / m}, 1 / info.inertia, r}, {x, q}, info);
}

// One step without contacts: stage 1 then stage 6.
void step(Bodies3& b, const WorldSettings& ws, const Periodicity3& box = {}) {
  integrate_external_forces(b, ws);
  integrate_positions(b, ws, box);
}

void expect_near(Vec3 a, Vec3 e, double tol) {
  EXPECT_NEAR(a.x, e.x, tol);
  EXPECT_NEAR(a.y, e.y, tol);
  EXPECT_NEAR(a.z, e.z, tol);
}

TEST(Integrate3D, FreeFallIsImplicitEulerWithGravityAsTheVectorGxGy0) {
  // v_n = v0 + n Δt g, x_n = x0 + Σ_k Δt v_k = x0 + n Δt v0 + Δt² g n(n+1)/2.
  WorldSettings ws;
  ws.time_step = 1e-3;
  ws.gravity = {0.5, -9.81};
  Bodies3 b;
  const Vec3 x0{1.0, 20.0, 2.0}, v0{0.3, 1.0, -0.4};
  const auto s = add_sphere(b, x0, 0.5, v0);
  const int n = 1000;
  for (int k = 0; k < n; ++k) step(b, ws);
  const Vec3 g{0.5, -9.81, 0.0};
  const double dt = ws.time_step;
  expect_near(b.velocity[s].v, v0 + (n * dt) * g, 1e-12);
  expect_near(b.pose[s].x, x0 + (n * dt) * v0 + (dt * dt * n * (n + 1) / 2.0) * g, 1e-11);
  EXPECT_EQ(b.velocity[s].w, Vec3{});
}

TEST(Integrate3D, GravityAndForcesActPerAxisThroughTheInverseMass) {
  // A body that feels no gravity takes only its force; a zero inverse mass along y holds it
  // there.
  WorldSettings ws;
  ws.time_step = 0.01;
  ws.gravity = {0.0, -9.81};
  Bodies3 b;
  const auto s = add_sphere(b, {}, 0.5);
  b.info[s].feels_gravity = false;
  b.info[s].force = {1.0, 2.0, 3.0};
  b.mass[s].inv_mass = {0.5, 0.0, 0.25};
  for (int k = 0; k < 10; ++k) integrate_external_forces(b, ws);
  expect_near(b.velocity[s].v, {0.1 * 0.5 * 1.0, 0.0, 0.1 * 0.25 * 3.0}, 1e-15);
}

TEST(Integrate3D, ConstantTorqueGivesOmegaEqualTauTimesTOverI) {
  WorldSettings ws;
  ws.time_step = 2e-3;
  ws.gravity = {0.0, -9.81};
  Bodies3 b;
  const auto s = add_sphere(b, {}, 0.7);
  const Vec3 tau{0.3, -0.2, 0.5};
  b.info[s].torque = tau;
  const int n = 500;
  for (int k = 0; k < n; ++k) step(b, ws);
  expect_near(b.velocity[s].w, (n * ws.time_step / b.info[s].inertia) * tau, 1e-12);
}

TEST(Integrate3D, SteadySpinTurnsTheOrientationByNDtOmegaInTheWorldFrameWithUnitNorm) {
  // Starting from a tilted orientation q0, a spin ω about a fixed world axis gives
  // rotation(n Δt ω)·q0 (not q0·rotation: ω is in the world frame).
  WorldSettings ws;
  ws.time_step = 1e-3;
  const Vec3 omega{1.5, -4.0, 2.5};  // |ω| ≈ 4.95: about 5 rad in 1000 steps
  const Quaternion q0 = rotation({0.0, 0.0, 1.2});
  Bodies3 b;
  const auto s = add_sphere(b, {}, 0.5, {}, omega, q0);
  const int n = 1000;
  for (int k = 0; k < n; ++k) step(b, ws);
  const Quaternion expected = rotation((n * ws.time_step) * omega) * q0;
  const Quaternion q = b.pose[s].q;
  EXPECT_NEAR(q.w, expected.w, 1e-12);
  expect_near(q.v, expected.v, 1e-12);
  EXPECT_NEAR(norm(q), 1.0, 1e-14);
  // The body axis that q0 maps to the world x axis ends rotated by the spin.
  const Vec3 axis = rotate(q, rotate({q0.w, -q0.v}, {1.0, 0.0, 0.0}));
  expect_near(axis, rotate(rotation((n * ws.time_step) * omega), {1.0, 0.0, 0.0}), 1e-12);
  EXPECT_EQ(b.velocity[s].w, omega);
}

TEST(Integrate3D, SphereCentresWrapIntoTheBoxOnEachPeriodicAxisOnly) {
  WorldSettings ws;
  ws.time_step = 0.02;
  const Periodicity3 both{true, true, 10.0, 8.0};
  Bodies3 b;
  const auto out = add_sphere(b, {9.99, 1.0, 7.99}, 0.5, {1.0, 0.0, 1.0});
  const auto back = add_sphere(b, {0.01, 1.0, 0.01}, 0.5, {-1.0, 0.0, -1.0});
  // Just below zero: floor gives L − 1e−18, which rounds to L; it must end inside [0, L).
  const auto seam = add_sphere(b, {-1e-18, 1.0, -1e-18}, 0.5);
  step(b, ws, both);
  expect_near(b.pose[out].x, {0.01, 1.0, 0.01}, 1e-12);
  expect_near(b.pose[back].x, {9.99, 1.0, 7.99}, 1e-12);
  for (const auto s : {out, back, seam}) {
    EXPECT_GE(b.pose[s].x.x, 0.0);
    EXPECT_LT(b.pose[s].x.x, 10.0);
    EXPECT_GE(b.pose[s].x.z, 0.0);
    EXPECT_LT(b.pose[s].x.z, 8.0);
  }
  // Periodic in x only: z is left as it is.
  Bodies3 c;
  const auto only_x = add_sphere(c, {9.99, 1.0, 7.99}, 0.5, {1.0, 0.0, 1.0});
  step(c, ws, {true, false, 10.0, 8.0});
  expect_near(c.pose[only_x].x, {0.01, 1.0, 8.01}, 1e-12);
}

TEST(Integrate3D, VelocityDrivenPistonMovesAndFixedPlanesDoNot) {
  WorldSettings ws;
  ws.time_step = 0.01;
  ws.gravity = {0.0, -9.81};
  Bodies3 b;
  BodyInfo3 piston;
  piston.kind = BodyKind::piston;
  piston.drive = PistonDrive::velocity;
  piston.mass = 2.0;  // a mass, but a zero inverse mass: the drive holds the velocity
  piston.normal = {0.0, -1.0, 0.0};
  const auto p = b.add({{0.0, -0.5, 0.0}, {}}, {}, {{0.0, 5.0, 0.0}, {}}, piston);
  BodyInfo3 wall;
  wall.kind = BodyKind::wall;
  wall.feels_gravity = false;
  wall.normal = {0.0, 1.0, 0.0};
  // A fixed plane stays put even with a velocity written into it (and off the periodic box).
  const auto w = b.add({{1.0, 1.0, 1.0}, {0.0, 3.0, 0.0}}, {}, {{-1.0, 0.0, 12.0}, {}}, wall);
  const int n = 100;
  for (int k = 0; k < n; ++k) step(b, ws, {true, true, 10.0, 8.0});
  EXPECT_EQ(b.velocity[p].v, (Vec3{0.0, -0.5, 0.0}));
  expect_near(b.pose[p].x, {0.0, 5.0 - 0.5 * n * ws.time_step, 0.0}, 1e-12);
  EXPECT_EQ(b.pose[w].x, (Vec3{-1.0, 0.0, 12.0}));
  EXPECT_EQ(b.pose[w].q, Quaternion{});
}

TEST(Integrate3D, AlertExtensionIsTheLargestOfFloorTwiceTheKickAndTheFreeDisplacement) {
  WorldSettings ws;
  ws.time_step = 0.01;
  ws.gravity = {0.0, -10.0};
  Bodies3 b;
  const auto resting = add_sphere(b, {}, 0.5);                     // kick: 2 Δt·Δt g = 2e−3
  const auto fast = add_sphere(b, {}, 0.5, {3.0, 0.0, 4.0});       // Δt |v| = 0.05
  const auto floating = add_sphere(b, {}, 0.5, {1e-3, 0.0, 0.0});  // floor 1e−2
  b.info[floating].feels_gravity = false;
  BodyInfo3 piston;
  piston.kind = BodyKind::piston;
  piston.mass = 1.0;
  const auto p = b.add({}, {}, {}, piston);  // zero inverse mass: no kick
  std::vector<Vec3> free;
  std::vector<double> ext;
  alert_extensions(b, ws, 1e-3, free, ext);
  ASSERT_EQ(ext.size(), b.size());
  EXPECT_NEAR(ext[resting], 2.0 * 0.01 * 0.01 * 10.0, 1e-15);
  EXPECT_NEAR(ext[fast], 0.05, 1e-15);
  EXPECT_EQ(ext[p], 1e-3);
  alert_extensions(b, ws, 1e-2, free, ext);
  EXPECT_EQ(ext[floating], 1e-2);
  EXPECT_EQ(free[fast], (Vec3{3.0, 0.0, 4.0}));
}

TEST(Integrate3D, MaxSpeedIsTheNormOfVPlusRadiusTimesTheNormOfOmega) {
  Bodies3 b;
  add_sphere(b, {}, 0.5, {3.0, 4.0, 0.0}, {0.0, 1.2, 1.6});  // 5 + 0.5·2 = 6
  add_sphere(b, {}, 1.0, {0.0, 0.0, 5.5});                   // 5.5
  EXPECT_NEAR(max_speed(b), 6.0, 1e-14);
}

}  // namespace
}  // namespace compacta
