// Body storage (PHYSICS.md §1). Disks, fixed walls and the piston share one index space so that
// a contact refers to its two bodies by index whatever they are. The arrays are split by who
// touches them: the solver sweep reads BodyMass and writes BodyVelocity only.
#pragma once

#include <cstdint>
#include <vector>

#include "settings.hpp"
#include "vec2.hpp"

namespace compacta {

// Handle of a body: its index in the World's arrays. Bodies are never removed, so an index stays
// valid for the World's lifetime (no generation counter needed yet).
struct BodyId {
  std::uint32_t index = 0;
  friend constexpr bool operator==(BodyId, BodyId) = default;
};

enum class BodyKind : std::uint8_t { disk, wall, piston };

struct DiskDef {
  Vec2 position{};              // centre [length]
  double radius = 1.0;          // r [length]
  double density = 1.0;         // ρ [mass/length²]; m = ρπr², I = mr²/2
  Vec2 velocity{};              // [length/time]
  double angular_velocity = 0;  // ω, counter-clockwise positive [1/time]
  double angle = 0;             // orientation, only integrated and reported [rad]
};

// An infinite fixed line {x : (x − point)·normal = 0}; particles live on the side the unit
// normal points to. With a periodic x boundary only horizontal walls are allowed.
struct WallDef {
  Vec2 point{};
  Vec2 normal{0.0, 1.0};
  Material material{};  // wall–particle contact law; frictionless and non-cohesive by default
};

enum class PistonDrive : std::uint8_t {
  force,     // stress control: a constant downward force F = σ·L_x pushes the piston
  velocity,  // strain control: the piston moves at a prescribed velocity
};

// The piston: a horizontal wall of finite mass at height y that only translates along y and
// presses down on the particles below it (normal −ŷ). PHYSICS.md §1.
struct PistonDef {
  double y = 0.0;     // height of the piston face [length]
  double mass = 1.0;  // M_p [mass] (used by the force drive)
  PistonDrive drive = PistonDrive::force;
  double force = 0.0;   // downward force F (compressive when positive) [force], force drive
  double velocity = 0;  // prescribed vertical velocity v_y (negative = compressing) [length/time]
  bool feels_gravity = true;  // gravity acts on M_p as on the particles
  Material material{};
};

// Hot state: written by every impulse of the sweep (24 bytes).
struct BodyVelocity {
  Vec2 v{};
  double w = 0.0;
};

// Read by the sweep: inverse mass per axis (0 along a fixed axis), inverse inertia, and the
// radius that turns tangential impulses into torques (0 for walls).
struct BodyMass {
  Vec2 inv_mass{};
  double inv_inertia = 0.0;
  double radius = 0.0;
};

struct BodyPose {
  Vec2 x{};  // disk centre; for a wall a point on its line
  double angle = 0.0;
};

// Cold bookkeeping: what the sweep never reads (112 bytes, the small fields together).
struct BodyInfo {
  BodyKind kind = BodyKind::disk;
  bool feels_gravity = true;
  PistonDrive drive = PistonDrive::force;
  double mass = 0.0;     // [mass]; 0 for walls
  double inertia = 0.0;  // [mass·length²]; 0 for walls
  Vec2 normal{};         // walls and piston: unit normal into the domain
  Material material{};   // walls and piston: wall–particle law
  Vec2 force{};          // constant external force besides gravity [force]
  double torque = 0.0;   // constant external torque [force·length]
};
static_assert(sizeof(BodyInfo) == 112);

struct Bodies {
  std::vector<BodyVelocity> velocity;
  std::vector<BodyMass> mass;
  std::vector<BodyPose> pose;
  std::vector<BodyInfo> info;
  std::vector<std::uint32_t> disks;  // indices of the disks, ascending

  std::uint32_t size() const { return static_cast<std::uint32_t>(info.size()); }
  bool is_disk(std::uint32_t b) const { return info[b].kind == BodyKind::disk; }
  std::uint32_t add(const BodyVelocity& v, const BodyMass& m, const BodyPose& p, const BodyInfo& i);
};

}  // namespace compacta
