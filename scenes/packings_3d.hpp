// Initial packings of spheres in 3D (issue 14; PHYSICS.md §1, §6): the ballistic deposit with a
// capture distance, and its statistics. The geometry follows PHYSICS.md: y is the vertical (the
// compression axis, as in 2D), the box is periodic in x and z with periods L_x and L_z, the
// floor is y = 0, no lid. Pairs interact through the seams with the minimum image.
#pragma once

#include <cstdint>
#include <vector>

#include "vec3.hpp"

namespace compacta {

struct Packing3 {
  std::vector<Vec3> centres;  // [length], x in [0, L_x), z in [0, L_z), y above the floor
  std::vector<double> radii;  // [length], one per centre
  double period_x = 0.0;      // L_x [length]
  double period_z = 0.0;      // L_z [length]
};

// Ballistic deposition of equal spheres: one at a time along vertical lines at seeded uniform
// random (x, z), each sticking where it is first captured on the way down: as soon as its
// surface comes within r_capt of a deposited sphere (centre distance 2r + r_capt, periodic images
// included) or of the floor (centre height r + r_capt). It is then moved by r_capt straight
// towards the capturer and sticks there, touching it (no overlap: every deposited sphere is at
// least 2r + r_capt away at the capture point). r_capt = 0 is plain ballistic deposition, whose
// bulk solid fraction is about 0.15 with a mean coordination of about 2 (Lubachevsky, Privman &
// Roy, J. Phys. A 1993, arXiv:cond-mat/9207014), against 0.33 for disks in 2D.
// Cost: a grid of columns at least 2r + r_capt wide, each sorted by height, scanned top down.
struct Ballistic3Settings {
  int count = 1000;               // N [1]
  double radius = 1.0;            // r [length]
  double period_x = 20.0;         // L_x [length]; ≥ 2 (2r + r_capt)
  double period_z = 20.0;         // L_z [length]; ≥ 2 (2r + r_capt)
  double capture_distance = 0.0;  // r_capt [length], ≥ 0
  std::uint64_t seed = 1;         // same seed → the same bits
};
Packing3 ballistic_deposit_3d(const Ballistic3Settings& s);

struct Packing3Stats {
  int count = 0;
  double top = 0.0;                  // H = max (y + r) [length]
  double solid_fraction = 0.0;       // Σ (4/3)πr³ / (L_x L_z H) [1]
  double bulk_solid_fraction = 0.0;  // sphere volume inside [margin, H − margin] / its volume;
                                     // NaN if the band is empty [1]
  int sphere_contacts = 0;           // touching sphere–sphere pairs [1]
  int floor_contacts = 0;            // spheres touching the floor [1]
  double coordination = 0.0;         // 2 N_contacts / N, sphere–sphere only [1]
  double min_gap = 0.0;              // smallest surface gap (pairs and floor) [length]
};
// touch_tolerance: a pair with surface gap below it touches [length]; bulk_margin: thickness
// left out at the bottom and at the top for the bulk solid fraction [length].
Packing3Stats packing_stats_3d(const Packing3& p, double touch_tolerance = 1e-9,
                               double bulk_margin = 10.0);

}  // namespace compacta
