// Initial packings (PHYSICS.md §6; paper Secs. 3, 9; docs/packings.md). Ballistic deposits:
// no overlaps, every disk supported from below, exactly one new contact per deposited disk,
// the solid fraction of the LAMMPS peer's deposit, looser with a capture distance, bit-exact
// determinism. Fractal packings: the intended counts, contacts, coordination 4 inside and the
// fractal dimension. CSV files: exact round trip, bad files named with file:line.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "packing_csv.hpp"
#include "packings.hpp"
#include "rng.hpp"

namespace compacta {
namespace {

constexpr double kTouch = 1e-9;  // touch tolerance [length], r = 1

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const Packing& a, const Packing& b) {
  if (a.centres.size() != b.centres.size() || a.radii.size() != b.radii.size()) return false;
  if (!same_bits(a.period_x, b.period_x)) return false;
  for (std::size_t i = 0; i < a.centres.size(); ++i) {
    if (!same_bits(a.centres[i].x, b.centres[i].x) || !same_bits(a.centres[i].y, b.centres[i].y) ||
        !same_bits(a.radii[i], b.radii[i])) {
      return false;
    }
  }
  return true;
}

BallisticSettings peer_deposit(std::uint64_t seed, double capture = 0.0) {
  // The LAMMPS peer's deposit: N = 1000, L_x = 40 d = 80 r.
  return {
      .count = 1000, .radius = 1.0, .period_x = 80.0, .capture_distance = capture, .seed = seed};
}

struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;
};
MeanSd mean_sd(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  const double m = s / static_cast<double>(v.size());
  double q = 0.0;
  for (const double x : v) q += (x - m) * (x - m);
  return {m, std::sqrt(q / static_cast<double>(v.size() - 1))};
}

// ---------------------------------------------------------------- ballistic deposits

TEST(BallisticDeposit, HasNoOverlapsAndEveryDiskRestsOnAnEarlierDiskOrTheFloor) {
  for (const double capture : {0.0, 0.5}) {
    const Packing p = ballistic_deposit(
        {.count = 2000, .radius = 1.0, .period_x = 80.0, .capture_distance = capture, .seed = 3});
    const PackingStats st = packing_stats(p, kTouch);
    EXPECT_GE(st.min_gap, -1e-9) << "capture " << capture;
    for (const Vec2 c : p.centres) {
      EXPECT_GE(c.x, 0.0);
      EXPECT_LT(c.x, 80.0);
    }
    // Support: a touching disk strictly lower, or the floor.
    std::vector<bool> supported(p.centres.size(), false);
    for (std::size_t i = 0; i < p.centres.size(); ++i) {
      supported[i] = p.centres[i].y - 1.0 < kTouch;
    }
    for (const auto& [i, j] : touching_pairs(p, kTouch)) {
      const auto a = static_cast<std::size_t>(i);
      const auto b = static_cast<std::size_t>(j);
      if (p.centres[a].y < p.centres[b].y) supported[b] = true;
      if (p.centres[b].y < p.centres[a].y) supported[a] = true;
    }
    for (std::size_t i = 0; i < p.centres.size(); ++i) {
      EXPECT_TRUE(supported[i]) << "disk " << i << " floats, capture " << capture;
    }
  }
}

TEST(BallisticDeposit, EachDiskAddsExactlyOneContactSoZIsTwoMinusTheFloorShare) {
  // A disk sticks touching its capturer only, so N_contacts = N − N_floor and
  // z = 2 (N − N_floor)/N exactly; z → 2 as the floor's share vanishes.
  for (const double capture : {0.0, 0.3, 1.0}) {
    const Packing p = ballistic_deposit(
        {.count = 2000, .radius = 1.0, .period_x = 80.0, .capture_distance = capture, .seed = 7});
    const PackingStats st = packing_stats(p, kTouch);
    EXPECT_EQ(st.disk_contacts, st.count - st.floor_contacts) << "capture " << capture;
    EXPECT_DOUBLE_EQ(st.coordination, 2.0 * (st.count - st.floor_contacts) / st.count);
    EXPECT_GE(st.coordination, 1.9);
    EXPECT_LE(st.coordination, 2.1);
    EXPECT_DOUBLE_EQ(st.coordination_with_floor, 2.0 - st.floor_contacts / double(st.count));
    // Only disks of the first layer can reach the floor: about L_x/(2r) of them at most.
    EXPECT_GT(st.floor_contacts, 0);
    EXPECT_LE(st.floor_contacts, 40);
  }
}

// The O(N²) definition: the falling line meets the capture circle (radius 2r + r_capt) of every
// deposited disk and every periodic image; the highest meeting wins. Must match bit for bit.
Packing brute_force_deposit(const BallisticSettings& s) {
  Rng rng(s.seed);
  const double r = s.radius;
  const double L = s.period_x;
  const double reach = 2.0 * r + s.capture_distance;
  Packing p;
  p.period_x = L;
  for (int k = 0; k < s.count; ++k) {
    const double x = rng.uniform(0.0, L);
    double best = r + s.capture_distance;
    int capturer = -1;
    for (std::size_t j = 0; j < p.centres.size(); ++j) {
      const double dx = std::remainder(x - p.centres[j].x, L);
      if (std::abs(dx) >= reach) continue;
      const double y = p.centres[j].y + std::sqrt(reach * reach - dx * dx);
      if (y > best) {
        best = y;
        capturer = static_cast<int>(j);
      }
    }
    Vec2 c{x, best};
    if (capturer < 0) {
      c.y = r;
    } else if (s.capture_distance > 0.0) {
      const Vec2 q = p.centres[static_cast<std::size_t>(capturer)];
      const Vec2 d{std::remainder(x - q.x, L), best - q.y};
      c = q + (2.0 * r / length(d)) * d;
      if (c.x < 0.0) c.x += L;
      if (c.x >= L) c.x -= L;
    }
    p.centres.push_back(c);
    p.radii.push_back(r);
  }
  return p;
}

TEST(BallisticDeposit, ColumnSearchFindsTheSameCapturesAsTheAllPairsDefinition) {
  for (const double capture : {0.0, 0.4}) {
    // A narrow box (4 columns) exercises the periodic neighbour columns.
    for (const double period : {80.0, 2.0 * (2.0 + capture) + 0.5}) {
      const BallisticSettings s{.count = 1500,
                                .radius = 1.0,
                                .period_x = period,
                                .capture_distance = capture,
                                .seed = 11};
      EXPECT_TRUE(same_bits(ballistic_deposit(s), brute_force_deposit(s)))
          << "capture " << capture << " period " << period;
    }
  }
}

TEST(BallisticDeposit, BulkSolidFractionMatchesTheLammpsPeerDeposit) {
  // The LAMMPS peer (shared/peers/lammps, same algorithm, Python's RNG, seed 12345) measured
  // ν = 0.324 overall and 0.354 in the band y = 10–50 d of its 60.6 d high deposit. Its
  // generator over seeds 1–100 gives ν = 0.3395 ± 0.0178 and bulk ν = 0.3684 ± 0.0188
  // (band [10 d, H − 10 d], the default margin), so 12345 is a 0.8σ low draw. A single
  // deposit scatters by σ ≈ 0.017, measured here over 10 seeds.
  std::vector<double> nu;
  std::vector<double> bulk;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PackingStats st = packing_stats(ballistic_deposit(peer_deposit(seed)));
    nu.push_back(st.solid_fraction);
    bulk.push_back(st.bulk_solid_fraction);
    EXPECT_GT(st.bulk_solid_fraction, st.solid_fraction) << "the rough top is looser";
  }
  const MeanSd b = mean_sd(bulk);
  const MeanSd n = mean_sd(nu);
  EXPECT_GT(b.sd, 0.005);
  EXPECT_LT(b.sd, 0.03);
  // Against the peer's single deposit: both sides scatter, 3σ of the difference.
  EXPECT_NEAR(b.mean, 0.354, 3.0 * b.sd * std::sqrt(1.0 + 1.0 / 10.0));
  EXPECT_NEAR(n.mean, 0.324, 3.0 * n.sd * std::sqrt(1.0 + 1.0 / 10.0));
  // Against the peer generator's 100-seed means: 3 standard errors of the difference.
  EXPECT_NEAR(b.mean, 0.3684, 3.0 * std::sqrt(b.sd * b.sd / 10.0 + 0.0188 * 0.0188 / 100.0));
  EXPECT_NEAR(n.mean, 0.3395, 3.0 * std::sqrt(n.sd * n.sd / 10.0 + 0.0178 * 0.0178 / 100.0));
}

TEST(BallisticDeposit, CaptureDistanceMakesTheDepositLooserMonotonically) {
  // Mean over 8 seeds; neighbouring capture distances differ by ≥ 0.02 in ν (5 standard
  // errors of the mean of 8 deposits).
  double previous = 1.0;
  for (const double capture : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    double sum = 0.0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      sum += packing_stats(ballistic_deposit(peer_deposit(seed, capture))).bulk_solid_fraction;
    }
    const double nu = sum / 8.0;
    EXPECT_LT(nu, previous - 0.01) << "capture " << capture;
    previous = nu;
  }
}

TEST(BallisticDeposit, SameSeedGivesTheSameBitsAndAnotherSeedAnotherDeposit) {
  const Packing a = ballistic_deposit(peer_deposit(5, 0.3));
  const Packing b = ballistic_deposit(peer_deposit(5, 0.3));
  const Packing c = ballistic_deposit(peer_deposit(6, 0.3));
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_FALSE(same_bits(a, c));
  int same_x = 0;
  for (std::size_t i = 0; i < a.centres.size(); ++i) same_x += a.centres[i].x == c.centres[i].x;
  EXPECT_EQ(same_x, 0);
}

TEST(BallisticDeposit, HundredThousandDisksStayOverlapFree) {
  // Feasibility at N = 10⁵ (tens of milliseconds); z → 2 as the floor share 1/N_layers drops.
  const Packing p = ballistic_deposit({.count = 100000, .period_x = 200.0, .seed = 2});
  const PackingStats st = packing_stats(p, kTouch);
  EXPECT_GE(st.min_gap, -1e-9);
  EXPECT_EQ(st.disk_contacts, st.count - st.floor_contacts);
  EXPECT_NEAR(st.coordination, 2.0, 2e-3);
  EXPECT_NEAR(st.bulk_solid_fraction, 0.36, 0.03);
}

TEST(BallisticDeposit, RejectsImpossibleSettings) {
  EXPECT_THROW(ballistic_deposit({.count = -1}), std::invalid_argument);
  EXPECT_THROW(ballistic_deposit({.radius = 0.0}), std::invalid_argument);
  EXPECT_THROW(ballistic_deposit({.capture_distance = -0.1}), std::invalid_argument);
  EXPECT_THROW(ballistic_deposit({.period_x = 3.9}), std::invalid_argument);  // < 2 · 2r
  EXPECT_NO_THROW(ballistic_deposit({.count = 0}));
}

TEST(PackingStats, MeasuresAHandMadeSquareArrangement) {
  // Two rows of 4 touching disks (r = 1) in L_x = 8, periodic: 8 horizontal + 4 vertical
  // contacts, 4 on the floor; ν = 8π / (8 · 4); the band [1, 3] cuts every disk in half.
  Packing p;
  p.period_x = 8.0;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) p.centres.push_back({1.0 + 2.0 * i, 1.0 + 2.0 * j});
  }
  p.radii.assign(8, 1.0);
  const PackingStats st = packing_stats(p, {.touch_tolerance = kTouch, .bulk_margin = 1.0});
  EXPECT_EQ(st.count, 8);
  EXPECT_EQ(st.disk_contacts, 12);
  EXPECT_EQ(st.floor_contacts, 4);
  EXPECT_DOUBLE_EQ(st.coordination, 3.0);
  EXPECT_DOUBLE_EQ(st.coordination_with_floor, 3.5);
  EXPECT_DOUBLE_EQ(st.top, 4.0);
  EXPECT_DOUBLE_EQ(st.solid_fraction, std::numbers::pi / 4.0);
  EXPECT_NEAR(st.bulk_solid_fraction, 8.0 * std::numbers::pi / 2.0 / (8.0 * 2.0), 1e-14);
  EXPECT_DOUBLE_EQ(st.min_gap, 0.0);

  // Push one disk 0.1 into its right neighbour: the overlap shows as min_gap = −0.1.
  p.centres[0].x += 0.1;
  EXPECT_NEAR(packing_stats(p, kTouch).min_gap, -0.1, 1e-12);
  // A band thicker than the packing has no bulk.
  EXPECT_TRUE(std::isnan(packing_stats(p, {.bulk_margin = 2.0}).bulk_solid_fraction));
}

TEST(PackingStats, FindsContactsInAHugeSparseBox) {
  // A user file may hold far-apart disks: the cell grid must stay about N cells.
  Packing p;
  p.period_x = 1e9;
  p.centres = {{1.0, 1.0}, {3.0, 1.0}, {5e8, 1e12}, {1e9 - 1.0, 1.0}};
  p.radii.assign(4, 1.0);
  const PackingStats st = packing_stats(p, kTouch);
  EXPECT_EQ(st.disk_contacts, 2);  // (0, 1) and (0, 3) through the seam
  EXPECT_EQ(st.floor_contacts, 3);
  EXPECT_EQ(touching_pairs(p, kTouch), (std::vector<std::pair<int, int>>{{0, 1}, {0, 3}}));
  const Packing d = ballistic_deposit({.count = 50, .period_x = 1e12, .seed = 9});
  EXPECT_EQ(packing_stats(d, kTouch).floor_contacts, 50);
}

// ---------------------------------------------------------------- fractal packings

// Sites (column, row) of a packing on the square lattice of spacing 2r.
std::set<std::pair<long, long>> lattice_sites(const Packing& p, double r) {
  std::set<std::pair<long, long>> sites;
  for (const Vec2 c : p.centres) {
    const double i = c.x / (2.0 * r) - 0.5;
    const double j = c.y / (2.0 * r) - 0.5;
    EXPECT_EQ(i, std::round(i));
    EXPECT_EQ(j, std::round(j));
    sites.insert({std::lround(i), std::lround(j)});
  }
  return sites;
}

// Disk–disk contacts of the level-k block: C_k = m C_{k−1} + m b₀ g^(k−1) (the m ring blocks
// touch their two ring neighbours along full edges), C_0 = 2 b₀ (b₀ − 1).
double block_contacts(int g, int b0, int k) {
  const double m = 4.0 * (g - 1);
  double c = 2.0 * b0 * (b0 - 1);
  double side = b0;
  for (int l = 0; l < k; ++l) {
    c = m * c + m * side;
    side *= g;
  }
  return c;
}

TEST(FractalPacking, SierpinskiCarpetLeavesASiteEmptyIffSomeBaseThreeDigitPairIsOneOne) {
  const FractalSettings s{.levels = 4};
  const Packing p = fractal_packing(s);
  const auto sites = lattice_sites(p, 1.0);
  EXPECT_EQ(sites.size(), p.centres.size());
  for (long i = 0; i < 81; ++i) {
    for (long j = 0; j < 81; ++j) {
      bool hole = false;
      for (long a = i, b = j; a > 0 || b > 0; a /= 3, b /= 3)
        hole = hole || (a % 3 == 1 && b % 3 == 1);
      EXPECT_EQ(sites.count({i, j}) == 1, !hole) << i << "," << j;
    }
  }
  EXPECT_DOUBLE_EQ(p.period_x, 162.0);
}

TEST(FractalPacking, CountsContactsAndSolidFractionFollowTheRecursion) {
  for (const FractalSettings s :
       {FractalSettings{.levels = 3}, FractalSettings{.levels = 2, .generator_side = 4},
        FractalSettings{.levels = 2, .generator_side = 5, .base_block = 2},
        FractalSettings{.levels = 2, .base_block = 3, .radius = 0.5, .tiles_x = 2, .tiles_y = 3},
        FractalSettings{.levels = 0, .base_block = 4}}) {
    const Packing p = fractal_packing(s);
    const PackingStats st = packing_stats(p, kTouch * s.radius);
    const int g = s.generator_side;
    const double m = 4.0 * (g - 1);
    const double tiles = s.tiles_x * s.tiles_y;
    const double side = s.base_block * std::pow(g, s.levels);
    EXPECT_EQ(st.count, tiles * s.base_block * s.base_block * std::pow(m, s.levels));
    EXPECT_EQ(fractal_block_side(s), static_cast<long>(side));
    // Blocks touch across the periodic seams (one per tile column) and between stacked tiles.
    const double seams = s.tiles_x * s.tiles_y * side + (s.tiles_y - 1) * s.tiles_x * side;
    EXPECT_EQ(st.disk_contacts, tiles * block_contacts(g, s.base_block, s.levels) + seams);
    EXPECT_EQ(st.floor_contacts, s.tiles_x * side);
    EXPECT_DOUBLE_EQ(p.period_x, s.tiles_x * side * 2.0 * s.radius);
    EXPECT_DOUBLE_EQ(st.top, s.tiles_y * side * 2.0 * s.radius);
    // ν = (π/4) (m/g²)^k: the square-lattice packing fraction thinned by m/g² per level.
    // (The area sum rounds once per disk: 1e-12 relative.)
    EXPECT_NEAR(st.solid_fraction, std::numbers::pi / 4.0 * std::pow(m / (g * g), s.levels), 1e-12);
    EXPECT_EQ(st.min_gap, 0.0);
  }
}

TEST(FractalPacking, InteriorDisksTouchExactlyTheirFourLatticeNeighbours) {
  for (const FractalSettings s :
       {FractalSettings{.levels = 4},
        FractalSettings{.levels = 3, .generator_side = 4, .base_block = 2, .tiles_x = 2}}) {
    const Packing p = fractal_packing(s);
    const auto sites = lattice_sites(p, s.radius);
    const long columns = fractal_block_side(s) * s.tiles_x;
    std::vector<int> touching(p.centres.size(), 0);
    for (const auto& [i, j] : touching_pairs(p, kTouch)) {
      ++touching[static_cast<std::size_t>(i)];
      ++touching[static_cast<std::size_t>(j)];
    }
    int interior = 0;
    for (std::size_t k = 0; k < p.centres.size(); ++k) {
      const long i = std::lround(p.centres[k].x / 2.0 - 0.5);
      const long j = std::lround(p.centres[k].y / 2.0 - 0.5);
      int occupied = 0;
      for (const auto& [di, dj] : {std::pair{1L, 0L}, {-1L, 0L}, {0L, 1L}, {0L, -1L}}) {
        occupied += static_cast<int>(sites.count({(i + di + columns) % columns, j + dj}));
        EXPECT_EQ(sites.count({(i + di + columns) % columns, j + dj}) == 1,
                  fractal_site_occupied(s, (i + di + columns) % columns, j + dj));
      }
      EXPECT_EQ(touching[k], occupied) << "disk at site " << i << "," << j;
      if (occupied == 4) {
        ++interior;
        EXPECT_EQ(touching[k], 4);
      }
    }
    EXPECT_GT(interior, static_cast<int>(p.centres.size()) / 4);
  }
}

TEST(FractalPacking, BoxCountingGivesTheFractalDimension) {
  // Boxes of side 3^l disks aligned with the carpet: 8^(k−l) of them hold disks, so the
  // box-counting dimension is log 8 / log 3 at every scale.
  const FractalSettings s{.levels = 5};
  const Packing p = fractal_packing(s);
  const auto sites = lattice_sites(p, 1.0);
  EXPECT_NEAR(fractal_dimension(s), std::log(8.0) / std::log(3.0), 1e-15);
  std::vector<double> log_size;
  std::vector<double> log_count;
  for (int l = 0; l <= s.levels; ++l) {
    const long box = std::lround(std::pow(3.0, l));
    std::set<std::pair<long, long>> boxes;
    for (const auto& [i, j] : sites) boxes.insert({i / box, j / box});
    EXPECT_EQ(static_cast<double>(boxes.size()), std::pow(8.0, s.levels - l));
    log_size.push_back(std::log(static_cast<double>(box)));
    log_count.push_back(std::log(static_cast<double>(boxes.size())));
  }
  // Least-squares slope of log N_box against log(1/box).
  const MeanSd xs = mean_sd(log_size);
  const MeanSd ys = mean_sd(log_count);
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t k = 0; k < log_size.size(); ++k) {
    sxy += (log_size[k] - xs.mean) * (log_count[k] - ys.mean);
    sxx += (log_size[k] - xs.mean) * (log_size[k] - xs.mean);
  }
  EXPECT_NEAR(-sxy / sxx, fractal_dimension(s), 1e-12);
  // Mass–size relation N(L) ∝ L^D_f of whole carpets: log N_k / log L_k = D_f for b₀ = 1.
  for (int k = 1; k <= 5; ++k) {
    const FractalSettings sk{.levels = k};
    const double n = static_cast<double>(fractal_packing(sk).centres.size());
    EXPECT_NEAR(std::log(n) / std::log(static_cast<double>(fractal_block_side(sk))),
                fractal_dimension(sk), 1e-12);
  }
}

TEST(FractalPacking, MeanCoordinationTendsToTheInfiniteFractalsValue) {
  // z_∞ of docs/packings.md against the recursion taken to k = 40, and the finite carpet's z
  // approaching it from below.
  for (const FractalSettings s : {FractalSettings{}, FractalSettings{.generator_side = 4},
                                  FractalSettings{.generator_side = 3, .base_block = 5}}) {
    const double m = 4.0 * (s.generator_side - 1);
    const double z40 = 2.0 * block_contacts(s.generator_side, s.base_block, 40) /
                       (s.base_block * s.base_block * std::pow(m, 40));
    EXPECT_NEAR(fractal_coordination_limit(s), z40, 1e-9);
  }
  EXPECT_DOUBLE_EQ(fractal_coordination_limit({}), 3.2);
  double previous = 0.0;
  for (int k = 1; k <= 5; ++k) {
    const double z = packing_stats(fractal_packing({.levels = k}), kTouch).coordination;
    EXPECT_GT(z, previous);
    EXPECT_LT(z, 3.2 + 1e-12);
    previous = z;
  }
  EXPECT_GT(previous, 3.15);
}

TEST(FractalPacking, RejectsImpossibleSettings) {
  EXPECT_THROW(fractal_packing({.levels = -1}), std::invalid_argument);
  EXPECT_THROW(fractal_packing({.generator_side = 2}), std::invalid_argument);
  EXPECT_THROW(fractal_packing({.base_block = 0}), std::invalid_argument);
  EXPECT_THROW(fractal_packing({.radius = -1.0}), std::invalid_argument);
  EXPECT_THROW(fractal_packing({.levels = 0, .base_block = 2}), std::invalid_argument);  // 2 cols
  EXPECT_THROW(fractal_packing({.levels = 12}), std::invalid_argument);  // 8^12 disks
}

// ---------------------------------------------------------------- CSV files

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::path(testing::TempDir()) / ("compacta_packing_" + name + ".csv");
}

std::filesystem::path write_text(const std::string& name, const std::string& text) {
  const auto path = temp_file(name);
  std::ofstream(path) << text;
  return path;
}

// The message of the runtime_error that reading `text` throws ("" when none).
std::string read_error(const std::string& name, const std::string& text) {
  const auto path = write_text(name, text);
  try {
    read_packing_csv(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PackingCsv, WriteThenReadRoundTripsBitExactly) {
  // Capture moves disks off the lattice of simple decimals: every digit matters.
  const Packing p = ballistic_deposit(peer_deposit(4, 0.37));
  const auto path = temp_file("roundtrip");
  write_packing_csv(p, path);
  EXPECT_TRUE(same_bits(read_packing_csv(path), p));

  Packing odd;
  odd.period_x = 0.1 + 0.2;
  odd.centres = {{std::nextafter(1.0, 2.0), 5e-324}, {1e300, -0.0}};
  odd.radii = {std::numbers::pi, 1e-300};
  write_packing_csv(odd, path);
  EXPECT_TRUE(same_bits(read_packing_csv(path), odd));
}

TEST(PackingCsv, ReadsHandWrittenFilesWithCommentsBlanksAndSpaces) {
  const auto path = write_text("hand",
                               "# my packing\r\n\n#period_x=12\r\n x , y , radius \n"
                               "1.5, 1, 1\n# a comment between rows\n\n4,1.25e0,0.5\n");
  const Packing p = read_packing_csv(path);
  EXPECT_EQ(p.period_x, 12.0);
  ASSERT_EQ(p.centres.size(), 2u);
  EXPECT_EQ(p.centres[1], (Vec2{4.0, 1.25}));
  EXPECT_EQ(p.radii[1], 0.5);
}

TEST(PackingCsv, RejectsBadFilesNamingFileAndLine) {
  const std::string head = "# period_x = 40\nx,y,radius\n";
  const struct {
    const char* name;
    std::string text;
    int line;
    const char* says;
  } cases[] = {
      {"missing_column", head + "1,1,1\n2,1\n", 4, "expected 3 values"},
      {"extra_column", head + "1,1,1,7\n", 3, "expected 3 values"},
      {"header_column", "# period_x = 40\nx,y\n1,1\n", 2, "header row"},
      {"not_a_number", head + "1,abc,1\n", 3, "'abc' is not a number"},
      {"trailing_junk", head + "1,1x,1\n", 3, "is not a number"},
      {"empty_field", head + "1,,1\n", 3, "is not a number"},
      {"not_finite", head + "1,nan,1\n", 3, "y must be finite"},
      {"negative_radius", head + "1,1,-1\n", 3, "radius must be positive"},
      {"zero_radius", head + "1,1,0\n", 3, "radius must be positive"},
      {"missing_period", "# a packing\nx,y,radius\n1,1,1\n", 2, "period_x"},
      {"bad_period", "# period_x = forty\nx,y,radius\n", 1, "'forty' is not a number"},
      {"negative_period", "# period_x = -4\nx,y,radius\n", 1, "period_x must be positive"},
      {"twice_period", "# period_x = 4\n# period_x = 5\nx,y,radius\n", 2, "twice"},
      {"late_period", head + "1,1,1\n# period_x = 5\n", 4, "before the header"},
      {"no_header", "# period_x = 40\n\n", 2, "missing header"},
      {"empty", "", 0, "missing"},
  };
  for (const auto& c : cases) {
    const std::string where = temp_file(c.name).string() + ":" + std::to_string(c.line) + ": ";
    const std::string message = read_error(c.name, c.text);
    EXPECT_EQ(message.rfind(where, 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.name << ": " << message;
  }
  EXPECT_THROW(read_packing_csv(temp_file("does_not_exist")), std::runtime_error);
}

}  // namespace
}  // namespace compacta
