// Initial packings of the compaction runs (PHYSICS.md §6; paper Secs. 3 and 9): ballistic
// deposits with an optional capture distance, hierarchical "fractal" packings of coordination
// number 4 on a square lattice, and the statistics that characterise a packing (solid fraction,
// coordination number, overlaps). docs/packings.md describes the constructions.
//
// Geometry shared by all packings: disks in a box periodic in x with period L_x, centres with
// x in [0, L_x), resting on a floor at y = 0; no lid (the piston is placed later on the highest
// disk). Pairs interact through the seam with the minimum image.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "vec2.hpp"

namespace compacta {

// Disk centres and radii, in construction order (the deposition order for ballistic deposits).
struct Packing {
  std::vector<Vec2> centres;  // [length], x in [0, period_x), y above the floor
  std::vector<double> radii;  // [length], one per centre
  double period_x = 0.0;      // L_x [length]
};

// Ballistic deposition (Vold 1959; paper Fig. 4): equal disks fall one at a time along vertical
// lines at seeded uniform random x in [0, L_x) and stick where they are first captured by a
// deposited disk (periodic images included) or by the floor.
//
// Capture distance r_capt ≥ 0: the falling disk is captured as soon as its surface comes within
// r_capt of a deposited disk's surface (centre distance 2r + r_capt) or of the floor (centre
// height r + r_capt), whichever happens first on the way down. It is then moved by r_capt
// straight towards the capturer (along the line of centres, or vertically onto the floor) and
// sticks there, touching it. At the capture point every deposited disk is at least 2r + r_capt
// away, so the move of length r_capt cannot create an overlap (triangle inequality): every
// deposited disk touches exactly one earlier disk or the floor (ties have probability zero).
// r_capt = 0 is plain ballistic deposition; a larger r_capt captures disks higher up on the
// flanks of the deposit, which makes it looser: lower ν, the density tuning of PHYSICS.md §6.
//
// Cost: column lists of width ≥ 2r + r_capt sorted by height, scanned from the top down, so a
// deposit costs O(1) in practice (10⁴ disks take ~2 ms, 10⁵ well under a second).
struct BallisticSettings {
  int count = 400;                // N [1]
  double radius = 1.0;            // r [length]
  double period_x = 40.0;         // L_x [length]; must be ≥ 2 (2r + r_capt)
  double capture_distance = 0.0;  // r_capt [length], ≥ 0
  std::uint64_t seed = 1;         // same seed → the same bits (compacta::Rng)
};
Packing ballistic_deposit(const BallisticSettings& s);

// A hierarchical packing on a square lattice of touching disks (lattice spacing 2r), with pores
// at every scale (paper Sec. 9, Figs. 12–14). Level 0 is a solid b₀ × b₀ block of disks. Level
// k is a g × g arrangement of level-(k−1) blocks whose central (g−2) × (g−2) blocks are left
// empty, so a level-k block keeps the ring of m = 4(g−1) sub-blocks. g = 3 is the Sierpinski
// carpet. The outer rows and columns of every block are full, so the blocks touch along whole
// edges; a disk has exactly 4 touching neighbours except next to a pore, at the free top and on
// the floor (3 disks + the floor). tiles_x × tiles_y level-k blocks fill the box; the columns
// wrap periodically, so L_x = tiles_x · b₀ · g^k · 2r follows from the settings.
//
// N = tiles_x · tiles_y · b₀² · m^k; fractal dimension D_f = log m / log g (1.893 for g = 3).
struct FractalSettings {
  int levels = 3;          // k, recursion depth [1], ≥ 0
  int generator_side = 3;  // g, sub-blocks per side of a level [1], ≥ 3; 3 = Sierpinski carpet
  int base_block = 1;      // b₀, side of the solid level-0 block [disks], ≥ 1
  double radius = 1.0;     // r [length]
  int tiles_x = 1;         // level-k blocks side by side [1], ≥ 1
  int tiles_y = 1;         // level-k blocks stacked [1], ≥ 1
};
Packing fractal_packing(const FractalSettings& s);

// Side of one level-k block, b₀ g^k [disks]; the packing has tiles_x times as many columns.
long fractal_block_side(const FractalSettings& s);
// Whether lattice site (column i, row j), counted from the bottom-left disk, holds a disk.
bool fractal_site_occupied(const FractalSettings& s, long i, long j);
// D_f = log(4(g − 1)) / log g.
double fractal_dimension(const FractalSettings& s);
// Mean disk–disk coordination of the infinite fractal (k → ∞, floor and top not counted):
// z_∞ = (2/b₀) [2(b₀ − 1) + m/(m − g)] with m = 4(g − 1); 3.2 for the Sierpinski carpet.
double fractal_coordination_limit(const FractalSettings& s);

struct PackingStatsSettings {
  double touch_tolerance = 1e-9;  // pairs (and floor contacts) with gap below this touch [length]
  // Thickness left out at the bottom and at the top for the bulk solid fraction [length].
  // 20 = 10 diameters for r = 1: the LAMMPS peer's band y = 10–50 d of a deposit 60.6 d high.
  double bulk_margin = 20.0;
};

struct PackingStats {
  int count = 0;                // N [1]
  double top = 0.0;             // H = max (y + r) [length]
  double solid_fraction = 0.0;  // ν = Σ πr² / (L_x H) [1]
  double bulk_lo = 0.0;         // bulk band [bulk_lo, bulk_hi] = [margin, H − margin] [length]
  double bulk_hi = 0.0;
  double bulk_solid_fraction = 0.0;      // disk area inside the band / (L_x · band height); NaN if
                                         // the band is empty [1]
  int disk_contacts = 0;                 // touching disk–disk pairs [1]
  int floor_contacts = 0;                // disks touching the floor y = 0 [1]
  double coordination = 0.0;             // z = 2 N_contacts / N, disk–disk only [1]
  double coordination_with_floor = 0.0;  // (2 N_contacts + N_floor) / N [1]
  // Smallest surface gap over the floor and all pairs within reach of each other [length];
  // negative = overlap. A valid packing has min_gap ≥ −1e-9 r.
  double min_gap = 0.0;
};
PackingStats packing_stats(const Packing& p, const PackingStatsSettings& s = {});
PackingStats packing_stats(const Packing& p, double touch_tolerance);

// Touching disk pairs (i < j, gap < touch_tolerance, minimum image in x), sorted.
std::vector<std::pair<int, int>> touching_pairs(const Packing& p, double touch_tolerance);

}  // namespace compacta
