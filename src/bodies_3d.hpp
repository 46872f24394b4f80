// Body storage in 3D (issue 14; PHYSICS.md §1 with spheres). The 3D counterpart of bodies.hpp,
// split the same way by who touches what: the solver sweep reads BodyMass3 and writes
// BodyVelocity3 only. y is vertical as in 2D: gravity along −y, the piston a horizontal plane
// moving along y, periodic boundaries in x and z.
#pragma once

#include <cstdint>
#include <vector>

#include "bodies.hpp"
#include "quaternion.hpp"
#include "settings.hpp"
#include "vec3.hpp"

namespace compacta {

struct SphereDef {
  Vec3 position{};          // centre [length]
  double radius = 1.0;      // r [length]
  double density = 1.0;     // ρ [mass/length³]; m = 4/3 π ρ r³, I = 2/5 m r²
  Vec3 velocity{};          // [length/time]
  Vec3 angular_velocity{};  // ω [1/time]
  Quaternion orientation{};
};

// An infinite fixed plane {x : (x − point)·normal = 0}; particles live on the side the unit
// normal points to. With periodic x or z boundaries only horizontal planes are allowed.
struct PlaneDef {
  Vec3 point{};
  Vec3 normal{0.0, 1.0, 0.0};
  Material material{};  // plane–particle contact law
};

// The piston of PistonDef (bodies.hpp): a horizontal plane at height y, normal −ŷ, that only
// translates along y; its force drive is F = σ A with A = L_x L_z.

// Hot state: written by every impulse of the sweep (48 bytes).
struct BodyVelocity3 {
  Vec3 v{};
  Vec3 w{};  // angular velocity in the world frame
};

// Read by the sweep: inverse mass per axis (0 along a fixed axis), inverse inertia (isotropic:
// spheres), and the radius that turns tangential impulses into torques (0 for planes).
struct BodyMass3 {
  Vec3 inv_mass{};
  double inv_inertia = 0.0;
  double radius = 0.0;
};

struct BodyPose3 {
  Vec3 x{};  // sphere centre; for a plane a point on it; for the piston (0, y, 0)
  Quaternion q{};
};

// Cold bookkeeping: what the sweep never reads.
struct BodyInfo3 {
  BodyKind kind = BodyKind::disk;  // disk: the round particle, here a sphere
  bool feels_gravity = true;
  PistonDrive drive = PistonDrive::force;
  double mass = 0.0;     // [mass]; 0 for planes
  double inertia = 0.0;  // [mass·length²]; 0 for planes
  Vec3 normal{};         // planes and piston: unit normal into the domain
  Material material{};   // planes and piston: plane–particle law
  Vec3 force{};          // constant external force besides gravity [force]
  Vec3 torque{};         // constant external torque [force·length]
};

struct Bodies3 {
  std::vector<BodyVelocity3> velocity;
  std::vector<BodyMass3> mass;
  std::vector<BodyPose3> pose;
  std::vector<BodyInfo3> info;
  std::vector<std::uint32_t> spheres;  // indices of the spheres, ascending

  std::uint32_t size() const { return static_cast<std::uint32_t>(info.size()); }
  bool is_sphere(std::uint32_t b) const { return info[b].kind == BodyKind::disk; }
  std::uint32_t add(const BodyVelocity3& v, const BodyMass3& m, const BodyPose3& p,
                    const BodyInfo3& i) {
    const auto index = size();
    velocity.push_back(v);
    mass.push_back(m);
    pose.push_back(p);
    info.push_back(i);
    if (i.kind == BodyKind::disk) spheres.push_back(index);
    return index;
  }
};

// The periodic box of a 3D world: L_x from WorldSettings (periodic_x, period_x), L_z here.
struct Periodicity3 {
  bool x = false, z = false;
  double period_x = 0.0, period_z = 0.0;  // [length]
};

}  // namespace compacta
