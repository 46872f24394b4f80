// Plain 2D vector algebra. The engine's math is written against this small set of operations
// (dot, cross, perp) so that the 3D engine can follow with a Vec3 of the same shape.
#pragma once

#include <cmath>

namespace compacta {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  friend constexpr bool operator==(Vec2, Vec2) = default;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
constexpr Vec2 operator-(Vec2 a) {
  return {-a.x, -a.y};
}
constexpr Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
constexpr Vec2 operator*(Vec2 a, double s) {
  return {s * a.x, s * a.y};
}
constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z component of the 3D cross product a × b.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
// ẑ × a: the tangent t = ẑ × n of PHYSICS.md §3.
constexpr Vec2 perp(Vec2 a) {
  return {-a.y, a.x};
}
// Component-wise product, used for the diagonal inverse mass of axis-constrained bodies.
constexpr Vec2 hadamard(Vec2 a, Vec2 b) {
  return {a.x * b.x, a.y * b.y};
}
inline double length(Vec2 a) {
  return std::sqrt(dot(a, a));
}

}  // namespace compacta
