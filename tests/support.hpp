// Small sums over a set of disks that several test files check against.
#pragma once

#include <vector>

#include "world.hpp"

namespace compacta::test {

// Σ m v [mass·length/time].
inline Vec2 momentum(const World& w, const std::vector<BodyId>& disks) {
  Vec2 p{};
  for (const BodyId b : disks) p += w.mass(b) * w.velocity(b);
  return p;
}

// Σ ½ m |v|² + ½ I ω² [force·length].
inline double kinetic_energy(const World& w, const std::vector<BodyId>& disks) {
  double e = 0.0;
  for (const BodyId b : disks) {
    const Vec2 v = w.velocity(b);
    const double om = w.angular_velocity(b);
    e += 0.5 * w.mass(b) * dot(v, v) + 0.5 * w.inertia(b) * om * om;
  }
  return e;
}

}  // namespace compacta::test
