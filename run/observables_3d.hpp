// Observables of a 3D compaction state (issue 14; PHYSICS.md §7 in 3D, docs/observables.md):
// the counterparts of observables.hpp for spheres. The box: the spheres, the fixed floor plane
// (normal +ŷ) at y_floor, the piston (normal −ŷ) at y_piston, periodic in x and z with periods
// L_x and L_z; V = L_x L_z (y_piston − y_floor). Contact forces are those of the last step
// (World3::contacts()). Stresses compressive positive. Every function is O(N + contacts).
#pragma once

#include <cstdint>
#include <vector>

#include "world_3d.hpp"

namespace compacta {

struct CompactionBox3 {
  std::vector<BodyId> spheres;
  BodyId floor;
  BodyId piston;
};

// H = y_piston − y_floor [length]; V = L_x L_z H [length³].
double box_height(const World3& world, const CompactionBox3& box);
double box_volume(const World3& world, const CompactionBox3& box);
// ν = Σ (4/3) π r_i³ / V [1].
double solid_fraction(const World3& world, const CompactionBox3& box);

// A 3×3 tensor, s[a][b] with a the row (x = 0, y = 1, z = 2).
struct Tensor3 {
  double s[3][3] = {};
};

// Mean stress [force/length²], compressive positive, as in 2D (observables.hpp, stress_tensor):
//   contact part  σᶜ_ab = (1/V) Σ_contacts ℓ_a f_b,  f = R_n n + R_t the force on b,
//                 ℓ = (r_a + r_b + h) n for a sphere pair, (r_b + h) n for a plane/piston pair;
//   kinetic part  σᵏ_ab = (1/V) Σ_spheres m v_a v_b.
struct StressTensor3 {
  Tensor3 contact;
  Tensor3 kinetic;
  Tensor3 total() const;
};
StressTensor3 stress_tensor(const World3& world, const CompactionBox3& box);

// Force of the particles on the piston (−ŷ component of the contact forces on it, compressive
// positive) over L_x L_z [force/length²].
double piston_contact_stress(const World3& world, const CompactionBox3& box);

// Kinetic energy of the spheres, ½ m v² + ½ I ω², leaving out the spin of spheres without any
// closed contact (a free spin does not move the packing) [force·length].
double packing_kinetic_energy(const World3& world, const CompactionBox3& box);

// Coordination: z = 2 (closed sphere–sphere contacts) / N, and z without rattlers (spheres with
// fewer than 4 closed contacts, walls included, removed iteratively; d + 1 = 4 in 3D).
struct Coordination3 {
  double z = 0.0;
  double z_no_rattlers = 0.0;
};
Coordination3 coordination(const World3& world, const CompactionBox3& box);

// Everything the outputs of a 3D run record, in one place.
struct Measurement3 {
  double time = 0.0;
  double piston_y = 0.0, piston_vy = 0.0;
  double nu = 0.0;
  double volume_excess = -1.0;  // Ẽ = ν_max/ν − 1; −1 when ν_max is unknown
  Tensor3 sigma{};              // total stress [force/length²]
  double sigma_piston = 0.0;    // piston_contact_stress
  double z = 0.0, z_no_rattlers = 0.0;
  std::uint32_t contacts = 0, closed = 0, necks = 0;
  double kinetic_energy = 0.0;
};
Measurement3 measure(const World3& world, const CompactionBox3& box, double nu_max);

}  // namespace compacta
