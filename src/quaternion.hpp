// Unit quaternions for the orientation of spheres (issue 14). Only integrated and reported: a
// sphere's contact law does not depend on its orientation.
#pragma once

#include <cmath>

#include "vec3.hpp"

namespace compacta {

struct Quaternion {
  double w = 1.0;  // scalar part
  Vec3 v{};        // vector part
  friend constexpr bool operator==(Quaternion, Quaternion) = default;
};

constexpr Quaternion operator*(Quaternion a, Quaternion b) {
  return {a.w * b.w - dot(a.v, b.v), a.w * b.v + b.w * a.v + cross(a.v, b.v)};
}

inline double norm(Quaternion q) {
  return std::sqrt(q.w * q.w + dot(q.v, q.v));
}

inline Quaternion normalised(Quaternion q) {
  const double s = 1.0 / norm(q);
  return {s * q.w, s * q.v};
}

// The rotation of angle |φ| about φ/|φ| (φ a rotation vector [rad]).
inline Quaternion rotation(Vec3 phi) {
  const double angle = norm(phi);
  if (angle == 0.0) return {};
  const double half = 0.5 * angle;
  return {std::cos(half), (std::sin(half) / angle) * phi};
}

// a rotated by q: q a q⁻¹ for a unit quaternion.
constexpr Vec3 rotate(Quaternion q, Vec3 a) {
  const Vec3 t = 2.0 * cross(q.v, a);
  return a + q.w * t + cross(q.v, t);
}

}  // namespace compacta
