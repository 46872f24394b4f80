// Helpers of the World3 physics tests (test_world_3d.cpp, test_world_3d_cohesion.cpp): spheres,
// contact look-up with a chosen orientation, and the books (momentum, energy) over a set of
// spheres.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "world_3d.hpp"

namespace compacta::test3 {

constexpr double kG = 9.81;
// r ≠ 1 and m ≠ 1, so that a missing factor r or m shows: m = 4/3 π ρ r³ = π/3, I = 2/5 m r².
constexpr double kRadius = 0.5;
constexpr double kDensity = 2.0;
constexpr double kMass = 4.0 / 3.0 * std::numbers::pi * kDensity * kRadius * kRadius * kRadius;
constexpr double kInertia = 0.4 * kMass * kRadius * kRadius;
constexpr double kWeight = kMass * kG;

inline Vec3 unit(Vec3 a) {
  return (1.0 / norm(a)) * a;
}

inline SphereDef sphere_at(Vec3 x, Vec3 v = {}, Vec3 w = {}) {
  return {
      .position = x, .radius = kRadius, .density = kDensity, .velocity = v, .angular_velocity = w};
}

// A settings block for analytic checks: a small solver tolerance and a large sweep cap.
inline WorldSettings settings_3d(double dt, double gravity_y, const Material& particles = {}) {
  WorldSettings ws;
  ws.time_step = dt;
  ws.gravity = {0.0, gravity_y};
  ws.particle_material = particles;
  ws.solver.tolerance = 1e-10;
  ws.solver.max_sweeps = 20000;
  return ws;
}

// The contact of the last step between a and b, as seen from the pair (a, b): normal from a to
// b, forces and torques on b. A view stored the other way round is turned: the impulses act on
// its b and their opposite on its a (contact_law_3d.hpp), so R_t and T_r change sign; R_n is a
// scalar, and T_o n keeps its value with n reversed (T_o (−n) = −T_o n), so T_o does too.
inline std::optional<ContactView3> contact_between(const World3& w, BodyId a, BodyId b) {
  for (const ContactView3& c : w.contacts()) {
    if (c.a == a && c.b == b) return c;
    if (c.a == b && c.b == a) {
      ContactView3 t = c;
      t.a = a;
      t.b = b;
      t.normal = -c.normal;
      t.force_t = -c.force_t;
      t.torque_r = -c.torque_r;
      return t;
    }
  }
  return std::nullopt;
}

// Largest component difference.
inline double distance_inf(Vec3 a, Vec3 b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

inline void expect_near(Vec3 got, Vec3 expected, double tol, const char* what = "") {
  EXPECT_NEAR(got.x, expected.x, tol) << what << " x";
  EXPECT_NEAR(got.y, expected.y, tol) << what << " y";
  EXPECT_NEAR(got.z, expected.z, tol) << what << " z";
}

// Σ m v [mass·length/time].
inline Vec3 momentum(const World3& w, const std::vector<BodyId>& spheres) {
  Vec3 p{};
  for (const BodyId b : spheres) p += w.mass(b) * w.velocity(b);
  return p;
}

// Σ ½ m |v|² + ½ I |ω|² [force·length].
inline double kinetic_energy(const World3& w, const std::vector<BodyId>& spheres) {
  double e = 0.0;
  for (const BodyId b : spheres) {
    const Vec3 v = w.velocity(b);
    const Vec3 om = w.angular_velocity(b);
    e += 0.5 * w.mass(b) * dot(v, v) + 0.5 * w.inertia(b) * dot(om, om);
  }
  return e;
}

// "(x, y, z)" for failure messages.
inline std::string str(Vec3 a) {
  std::ostringstream os;
  os.precision(12);
  os << "(" << a.x << ", " << a.y << ", " << a.z << ")";
  return os.str();
}

}  // namespace compacta::test3
