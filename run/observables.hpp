// Observables of a compaction state (PHYSICS.md §7; docs/observables.md has every formula).
//
// Pure functions of a World's current state and the ids of its compaction box: the disks, the
// fixed floor (normal +ŷ) at y_floor and the piston (normal −ŷ) at y_piston, periodic in x with
// period L_x. The box volume (2D: an area) is V = L_x (y_piston − y_floor). Contact forces are
// those of the last step (World::contacts()). Every function is O(N + contacts).
//
// Sign convention: stresses are compressive positive (the paper counts tension negative).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// ---- Volume and density ------------------------------------------------------------------------

// Solid fraction ν = Σ π r_i² / V [1] (P§7), computed in scenes.cpp; the using-declaration makes
// compacta::solid_fraction and scenes::solid_fraction the same function (no ambiguity via ADL).
using scenes::solid_fraction;

// H = y_piston − y_floor [length].
double box_height(const World& world, const scenes::CompactionBox& box);
// V = L_x H [length²]. Throws std::invalid_argument unless the World is periodic in x.
double box_volume(const World& world, const scenes::CompactionBox& box);
// Volume excess Ẽ = (V − V_min)/V_min = ν_max/ν − 1 [1] (paper Eq. 2).
double volume_excess(double solid_fraction, double solid_fraction_max);

// ---- Stress ------------------------------------------------------------------------------------

// A 2×2 tensor, components by name (a row index first: xy = σ_xy).
struct Tensor2 {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
};
Tensor2 operator+(const Tensor2& a, const Tensor2& b);
Tensor2 operator*(double s, const Tensor2& a);

// Mean stress in the box [force/length] (P§7), compressive positive:
//   contact part  σᶜ_ab = −(1/V) Σ_i Σ_{c∈i} (r_ic)_a (f_ic)_b
//   kinetic part  σᵏ_ab = +(1/V) Σ_i m_i (v_i)_a (v_i)_b
// r_ic runs from the centre of disk i to contact c, f_ic is the force on i at c. Per contact of
// the list (a, b, n, h, R_n, R_t) this is  ℓ_a f_b / V  with f = R_n n + R_t t the force on b and
//   ℓ = (r_a + r_b + h) n,
// the branch vector of a disk pair (a's centre to b's periodic image) or, for a wall or piston
// contact (a = wall, r_a = 0), the vector from the foot of b's centre on the wall line to the
// centre: only the disk's side of a wall contact counts. n and h are the frame the forces were
// solved in (the start of the last step). Only R_t makes the contact part asymmetric:
// σᶜ_xy − σᶜ_yx = Σ ℓ·n R_t / V; at rest (torque balance on every disk) this equals the sum of
// the rolling torques on the disks at wall contacts over V (disk–disk rolling torques cancel in
// pairs), so xy and yx are reported separately.
struct StressTensor {
  Tensor2 contact;  // σᶜ [force/length]
  Tensor2 kinetic;  // σᵏ [force/length], disks only (not the piston)

  Tensor2 total() const { return contact + kinetic; }
  double sigma_x() const { return contact.xx + kinetic.xx; }  // σ_x = σ_xx (total)
  double sigma_y() const { return contact.yy + kinetic.yy; }  // σ_y = σ_yy (total)
};
StressTensor stress_tensor(const World& world, const scenes::CompactionBox& box);

// σ̃ = σ r^(d−1)/F_c = σ r/F_c in 2D [1] (paper Eq. 3).
double dimensionless_stress(double sigma, double radius, double cohesion_force);
Tensor2 dimensionless_stress(const Tensor2& sigma, double radius, double cohesion_force);

// Stress the drive applies to the piston, F/L_x [force/length]; 0 for a velocity-driven piston.
double piston_stress(const World& world, const scenes::CompactionBox& box);
// Stress the disks exert on the piston in the last step, (Σ contact forces on it)·ŷ / L_x
// [force/length]. Equals piston_stress at rest.
double piston_contact_stress(const World& world, const scenes::CompactionBox& box);

// ---- Coordination ------------------------------------------------------------------------------

// A contact of the list is an active contact when it joins its bodies: it carries a neck, or it
// is held closed (kClosed) under compression R̂_n = R_n (no neck) > 0. A closed pair without a
// neck and R_n = 0, or an open pair, does not count.
bool is_active_contact(const ContactView& c);

struct CoordinationSettings {
  // A disk with fewer active contacts than this (wall contacts included) is a rattler [1]. The
  // removal is repeated until no disk left falls below it (dangling chains go entirely).
  int min_contacts = 2;
};

// Counts over a set of disks: N, disk–disk contacts N_c and disk–wall contacts N_w (a floor or
// piston contact counts once, for its disk).
struct ContactCount {
  int disks = 0;
  int pair_contacts = 0;
  int wall_contacts = 0;
  double z() const;             // 2 N_c / N [1]; 0 if N = 0
  double z_with_walls() const;  // (2 N_c + N_w) / N [1]; 0 if N = 0
};

struct Coordination {
  ContactCount all;          // every disk of the box
  ContactCount non_rattler;  // the disks left after the rattler removal, and their contacts
  int necks = 0;             // disk–disk pairs carrying a neck (each one is an active contact)
  int rattlers() const { return all.disks - non_rattler.disks; }
};

// From an explicit contact list: the disks are those listed; any other body is a boundary
// (wall or piston). body_count bounds the body indices of the list.
Coordination coordination(std::span<const ContactView> contacts, std::span<const BodyId> disks,
                          std::uint32_t body_count, const CoordinationSettings& settings = {});
Coordination coordination(const World& world, const scenes::CompactionBox& box,
                          const CoordinationSettings& settings = {});

// ---- Energy and momentum -----------------------------------------------------------------------

struct KineticEnergy {
  double translational = 0.0;  // Σ ½ m_i |v_i|² over the disks [force·length]
  double rotational = 0.0;     // Σ ½ I_i ω_i² over the disks [force·length]
  double piston = 0.0;         // ½ M_p v_p² [force·length]
  double disks() const { return translational + rotational; }
  double total() const { return translational + rotational + piston; }
};
KineticEnergy kinetic_energy(const World& world, const scenes::CompactionBox& box);

// The kinetic energy that can still change the packing [force·length]: the translational
// energy of every disk plus the rotational energy of the disks that touch a body (a closed
// contact or a neck). A disk spinning alone in a pore keeps its spin for ever (no torque
// reaches it) and moves nothing; the rest criterion of the runner must not wait for it.
double packing_kinetic_energy(const World& world, const scenes::CompactionBox& box);

struct Momentum {
  Vec2 disks{};           // Σ m_i v_i [mass·length/time]
  double piston_y = 0.0;  // M_p v_p [mass·length/time]
};
Momentum momentum(const World& world, const scenes::CompactionBox& box);

// ---- Profiles along y --------------------------------------------------------------------------

// Area of the part of a disk (centre height c, radius r) below the height y [length²]:
//   A(y) = r² (acos(−u) + u √(1 − u²)),  u = clamp((y − c)/r, −1, 1)
// (circle-segment formula), A = 0 below the disk and πr² above it.
double disk_area_below(double centre_y, double radius, double y);

// Equal-width bins k = 0..B−1 on [y_floor, y_piston], Δy = H/B. The slice of disk i in bin k
// has the exact area a_ik = A_i(y_{k+1}) − A_i(y_k); area below the floor goes to bin 0 and area
// above the piston to bin B−1, so that the bins hold every disk's whole area and
// (1/B) Σ_k ν_k = ν exactly up to rounding.
struct Profiles {
  double y_floor = 0.0;                // lower edge of bin 0 [length]
  double bin_width = 0.0;              // Δy [length]
  std::vector<double> y;               // bin centres y_floor + (k + ½) Δy [length]
  std::vector<double> solid_fraction;  // ν_k = Σ_i a_ik / (L_x Δy) [1]
  std::vector<double> mass;            // M_k = Σ_i ρ_i a_ik [mass]
  std::vector<double> velocity_y;      // Σ_i ρ_i a_ik v_y,i / M_k [length/time]; 0 if M_k = 0
};
// Throws std::invalid_argument unless bins ≥ 1 and the box has a positive height.
Profiles profiles(const World& world, const scenes::CompactionBox& box, int bins);

}  // namespace compacta
