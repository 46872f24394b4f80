// The 3D neighbour search (src/neighbour_search_3d.hpp) against its contract: exactly the pairs
// of an O(N²) search over every periodic image, in (i, j) order, with the image through each
// seam; plane and piston pairs with their gap and the piston's velocity in the widening; the
// period check; for_each_near covering every sphere within the radius, each once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "neighbour_search_3d.hpp"

namespace compacta {
namespace {

std::uint32_t add_sphere(Bodies3& b, Vec3 x, double r, Vec3 v = {}) {
  const double m = 4.0 / 3.0 * M_PI * r * r * r;
  BodyInfo3 info;
  info.mass = m;
  info.inertia = 0.4 * m * r * r;
  return b.add({v, {}}, {{1 / m, 1 / m, 1 / m}, 1 / info.inertia, r}, {x, {}}, info);
}

// A fixed plane through `point` with unit normal n.
std::uint32_t add_plane(Bodies3& b, Vec3 point, Vec3 n) {
  BodyInfo3 info;
  info.kind = BodyKind::wall;
  info.feels_gravity = false;
  info.normal = (1.0 / norm(n)) * n;
  return b.add({}, {}, {point, {}}, info);
}

// The piston: a horizontal plane at height y, normal −ŷ, moving at vy along y.
std::uint32_t add_piston(Bodies3& b, double y, double vy) {
  BodyInfo3 info;
  info.kind = BodyKind::piston;
  info.drive = PistonDrive::velocity;
  info.normal = {0.0, -1.0, 0.0};
  return b.add({{0.0, vy, 0.0}, {}}, {}, {{0.0, y, 0.0}, {}}, info);
}

using Pair = std::tuple<std::uint32_t, std::uint32_t, int, int>;

std::vector<Pair> as_tuples(const std::vector<CandidatePair3>& pairs) {
  std::vector<Pair> t;
  for (const auto& p : pairs) t.emplace_back(p.i, p.j, p.image_x, p.image_z);
  return t;
}

double ext(const NeighbourSearch3Settings& s, std::uint32_t b) {
  return s.extension.empty() ? 0.0 : s.extension[b];
}

// Every candidate by brute force: all sphere pairs over all 9 images (x_j + image shift), all
// plane–sphere pairs, with the criterion of the contract written out as a gap, sorted by (i, j).
std::vector<Pair> brute_force(const Bodies3& b, const NeighbourSearch3Settings& s) {
  std::vector<Pair> out;
  const double dt = s.time_step;
  for (const auto i : b.spheres) {
    for (const auto j : b.spheres) {
      if (j <= i) continue;
      for (int ix = -1; ix <= 1; ++ix) {
        for (int iz = -1; iz <= 1; ++iz) {
          if ((ix != 0 && !s.box.x) || (iz != 0 && !s.box.z)) continue;
          const Vec3 d =
              b.pose[j].x + Vec3{ix * s.box.period_x, 0.0, iz * s.box.period_z} - b.pose[i].x;
          const double dist = norm(d);
          const double h = dist - b.mass[i].radius - b.mass[j].radius;
          double limit = s.alert;
          if (dt > 0.0) {
            const double un = dot(b.velocity[j].v - b.velocity[i].v, (1.0 / dist) * d);
            limit += dt * std::max(0.0, -un) + ext(s, i) + ext(s, j);
          }
          if (h < limit) out.emplace_back(i, j, ix, iz);
        }
      }
    }
  }
  for (std::uint32_t p = 0; p < b.size(); ++p) {
    if (b.is_sphere(p)) continue;
    const Vec3 n = b.info[p].normal;
    for (const auto j : b.spheres) {
      const double h = dot(b.pose[j].x - b.pose[p].x, n) - b.mass[j].radius;
      double limit = s.alert;
      if (dt > 0.0) {
        const double un = dot(b.velocity[j].v - b.velocity[p].v, n);
        limit += dt * std::max(0.0, -un) + ext(s, p) + ext(s, j);
      }
      if (h < limit) out.emplace_back(p, j, 0, 0);
    }
  }
  std::sort(out.begin(), out.end(), [](const Pair& a, const Pair& c) {
    return std::tie(std::get<0>(a), std::get<1>(a)) < std::tie(std::get<0>(c), std::get<1>(c));
  });
  return out;
}

// A random gas of spheres of three radii with a floor, a plane between the sphere indices and
// the piston last: centres in [0, L) on the periodic axes, in [−2, L + 2) on the others.
Bodies3 random_scene(std::mt19937& rng, const Periodicity3& box, double lx, double lz, int n,
                     double speed) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double radii[] = {0.2, 0.35, 0.5};
  Bodies3 b;
  add_plane(b, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0});
  for (int k = 0; k < n; ++k) {
    if (k == n / 2) {
      // A tilted plane only without periodic boundaries (the contract allows it there).
      if (!box.x && !box.z) {
        add_plane(b, {0.0, 0.5, 0.0}, {0.3, 1.0, -0.2});
      } else {
        add_plane(b, {0.0, 0.8, 0.0}, {0.0, 1.0, 0.0});
      }
    }
    const Vec3 x{box.x ? lx * u(rng) : -2.0 + (lx + 4.0) * u(rng), 6.0 * u(rng),
                 box.z ? lz * u(rng) : -2.0 + (lz + 4.0) * u(rng)};
    const Vec3 v{speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1)};
    add_sphere(b, x, radii[k % 3], v);
  }
  add_piston(b, 5.5, -speed);
  return b;
}

TEST(NeighbourSearch3D, FindsExactlyTheBruteForcePairsOverAllImagesInSortedOrder) {
  const double lx = 10.0, lz = 8.0;
  int checked_seam_pairs = 0, checked_plane_pairs = 0;
  for (const bool px : {false, true}) {
    for (const bool pz : {false, true}) {
      for (const bool widening : {false, true}) {
        for (unsigned seed = 1; seed <= 3; ++seed) {
          SCOPED_TRACE(testing::Message() << "periodic x " << px << " z " << pz << " widening "
                                          << widening << " seed " << seed);
          std::mt19937 rng(seed);
          const Periodicity3 box{px, pz, lx, lz};
          Bodies3 b = random_scene(rng, box, lx, lz, 400, widening ? 2.0 : 0.0);
          std::vector<double> extension(b.size());
          std::uniform_real_distribution<double> u(0.0, 0.05);
          for (auto& e : extension) e = u(rng);
          NeighbourSearch3Settings s{.alert = 0.1, .box = box};
          if (widening) {
            s.time_step = 0.05;
            s.extension = extension;
          }
          NeighbourSearch3 search;
          std::vector<CandidatePair3> out;
          search.find(b, s, out);
          const auto expected = brute_force(b, s);
          ASSERT_EQ(as_tuples(out), expected);
          for (const auto& [i, j, ix, iz] : expected) {
            checked_seam_pairs += (ix != 0 || iz != 0);
            checked_plane_pairs += !b.is_sphere(i);
          }
        }
      }
    }
  }
  // The comparison must have exercised the seams and the planes, not only interior pairs.
  EXPECT_GT(checked_seam_pairs, 50);
  EXPECT_GT(checked_plane_pairs, 50);
}

TEST(NeighbourSearch3D, SparseGasOverAHugeBoxStillMatchesBruteForce) {
  // Centres spread over 10⁶ r with a few close pairs: the cell count is capped, pairs kept.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1e6);
  Bodies3 b;
  for (int k = 0; k < 200; ++k) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    add_sphere(b, x, 0.5);
    if (k % 10 == 0) add_sphere(b, x + Vec3{0.6, 0.5, -0.4}, 0.5);
  }
  NeighbourSearch3 search;
  std::vector<CandidatePair3> out;
  const NeighbourSearch3Settings s{};
  search.find(b, s, out);
  EXPECT_EQ(out.size(), 20u);
  EXPECT_EQ(as_tuples(out), brute_force(b, s));
}

TEST(NeighbourSearch3D, PairsThroughTheXSeamTheZSeamAndTheCornerHaveTheirImages) {
  const Periodicity3 box{true, true, 10.0, 8.0};
  const NeighbourSearch3Settings s{.alert = 0.1, .box = box};
  const double r = 0.05;
  struct Case {
    Vec3 first, second;
    int image_x, image_z;  // of the second (the higher index) seen from the first
  };
  const Case cases[] = {
      {{0.05, 1.0, 4.0}, {9.9, 1.0, 4.0}, -1, 0},      // x seam, j beyond L_x
      {{9.9, 1.0, 4.0}, {0.05, 1.0, 4.0}, +1, 0},      // x seam, j at the start
      {{5.0, 1.0, 0.05}, {5.0, 1.0, 7.9}, 0, -1},      // z seam
      {{5.0, 1.0, 7.9}, {5.0, 1.0, 0.05}, 0, +1},      // z seam, other order
      {{0.05, 1.0, 0.05}, {9.95, 1.0, 7.95}, -1, -1},  // corner
      {{9.95, 1.0, 0.05}, {0.05, 1.0, 7.95}, +1, -1},  // the other diagonal
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(testing::Message() << c.first.x << " " << c.first.z);
    Bodies3 b;
    add_sphere(b, c.first, r);
    add_sphere(b, c.second, r);
    NeighbourSearch3 search;
    std::vector<CandidatePair3> out;
    search.find(b, s, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].i, 0u);
    EXPECT_EQ(out[0].j, 1u);
    EXPECT_EQ(out[0].image_x, c.image_x);
    EXPECT_EQ(out[0].image_z, c.image_z);
    // The image gives the short distance through the seam: the gap is below the alert.
    const Vec3 image =
        c.second + Vec3{out[0].image_x * box.period_x, 0.0, out[0].image_z * box.period_z};
    const double gap = norm(image - c.first) - 2 * r;
    EXPECT_LT(gap, s.alert);
    EXPECT_GE(gap, 0.0);
    // Without the periodic boundaries the same spheres are far apart.
    search.find(b, NeighbourSearch3Settings{}, out);
    EXPECT_TRUE(out.empty());
  }
}

TEST(NeighbourSearch3D, PlanesAndThePistonGivePairsBelowTheAlertWithThePlaneFirst) {
  Bodies3 b;
  const double r = 0.5;
  const auto touching = add_sphere(b, {1.0, r + 0.05, 1.0}, r);  // gap 0.05 to the floor
  const auto floor = add_plane(b, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0});
  add_sphere(b, {3.0, r + 0.15, 1.0}, r);  // gap 0.15: beyond the alert
  // A plane tilted at 45°: the sphere at distance r + 0.08 along its normal.
  const Vec3 n = (1.0 / std::sqrt(2.0)) * Vec3{1.0, 1.0, 0.0};
  const auto tilted = add_plane(b, {-10.0, 10.0, 0.0}, n);
  const auto near_tilted = add_sphere(b, Vec3{-10.0, 10.0, 0.0} + (r + 0.08) * n, r);
  // The piston at y = 50, approaching a sphere whose gap is 0.2.
  const auto below_piston = add_sphere(b, {20.0, 50.0 - r - 0.2, 0.0}, r);
  const auto piston = add_piston(b, 50.0, -3.0);
  NeighbourSearch3 search;
  std::vector<CandidatePair3> out;
  search.find(b, {.alert = 0.1}, out);
  const std::vector<Pair> expected{{floor, touching, 0, 0}, {tilted, near_tilted, 0, 0}};
  EXPECT_EQ(as_tuples(out), expected);
  // Widened by the approach Δt·3 = 0.15 of the piston alone (the sphere is at rest): gap 0.2 <
  // 0.25. The floor's pair with the sphere at gap 0.15 stays out (nothing approaches).
  search.find(b, {.alert = 0.1, .time_step = 0.05}, out);
  const std::vector<Pair> widened{
      {floor, touching, 0, 0}, {tilted, near_tilted, 0, 0}, {piston, below_piston, 0, 0}};
  EXPECT_EQ(as_tuples(out), widened);
  // A receding piston does not widen.
  b.velocity[piston].v = {0.0, 3.0, 0.0};
  search.find(b, {.alert = 0.1, .time_step = 0.05}, out);
  EXPECT_EQ(as_tuples(out), expected);
}

TEST(NeighbourSearch3D, SpherePairsAndPlanePairsInterleaveByBodyIndex) {
  // Bodies 0 (sphere), 1 (floor), 2, 3 (spheres), all within the alert of one another.
  Bodies3 b;
  add_sphere(b, {0.0, 0.5, 0.0}, 0.5);
  add_plane(b, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0});
  add_sphere(b, {1.0, 0.5, 0.0}, 0.5);
  add_sphere(b, {0.5, 0.5, 0.9}, 0.5);
  NeighbourSearch3 search;
  std::vector<CandidatePair3> out;
  search.find(b, {.alert = 0.1}, out);
  const std::vector<Pair> expected{{0, 2, 0, 0}, {0, 3, 0, 0}, {1, 0, 0, 0},
                                   {1, 2, 0, 0}, {1, 3, 0, 0}, {2, 3, 0, 0}};
  EXPECT_EQ(as_tuples(out), expected);
}

TEST(NeighbourSearch3D, PeriodBelowTwiceTheReachThrowsOnEitherAxis) {
  // reach = 2 r_max + alert = 1.1 without widening.
  Bodies3 b;
  add_sphere(b, {0.5, 1.0, 0.5}, 0.5);
  add_sphere(b, {1.5, 1.0, 1.5}, 0.3);
  NeighbourSearch3 search;
  std::vector<CandidatePair3> out;
  const auto find = [&](Periodicity3 box, double dt = 0.0) {
    search.find(b, {.alert = 0.1, .box = box, .time_step = dt}, out);
  };
  EXPECT_THROW(find({true, false, 2.1, 0.0}), std::runtime_error);
  EXPECT_THROW(find({false, true, 0.0, 2.1}), std::runtime_error);
  EXPECT_THROW(find({true, true, 10.0, 2.1}), std::runtime_error);
  EXPECT_NO_THROW(find({true, true, 2.25, 2.25}));
  EXPECT_NO_THROW(find({true, false, 3.0, 0.5}));  // L_z unused when z is not periodic
  // The widening enters the reach: a speed of 10 over Δt = 0.1 adds 2 to it.
  b.velocity[0].v = {10.0, 0.0, 0.0};
  EXPECT_NO_THROW(find({true, true, 3.0, 3.0}));
  EXPECT_THROW(find({true, true, 3.0, 3.0}, 0.1), std::runtime_error);
}

TEST(NeighbourSearch3D, ForEachNearVisitsEverySphereWithinTheRadiusExactlyOnce) {
  const double lx = 10.0, lz = 8.0;
  for (const bool periodic : {false, true}) {
    SCOPED_TRACE(periodic);
    std::mt19937 rng(3);
    const Periodicity3 box{periodic, periodic, lx, lz};
    const Bodies3 b = random_scene(rng, box, lx, lz, 300, 0.0);
    NeighbourSearch3 search;
    std::vector<CandidatePair3> out;
    search.find(b, {.alert = 0.1, .box = box}, out);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int covered = 0;
    for (int q = 0; q < 200; ++q) {
      // Query points also outside the spheres' box, radii up to beyond a period.
      const Vec3 x{-3.0 + (lx + 6.0) * u(rng), -3.0 + 12.0 * u(rng), -3.0 + (lz + 6.0) * u(rng)};
      const double radius = q % 20 == 0 ? 12.0 : 3.0 * u(rng);
      std::vector<int> visits(b.size(), 0);
      search.for_each_near(x, radius, [&](std::uint32_t s) { ++visits[s]; });
      for (std::uint32_t s = 0; s < b.size(); ++s) {
        ASSERT_LE(visits[s], 1) << "sphere " << s << " visited twice";
        if (!b.is_sphere(s)) {
          ASSERT_EQ(visits[s], 0) << "plane " << s << " visited";
          continue;
        }
        Vec3 d = b.pose[s].x - x;
        if (periodic) {
          d.x = std::remainder(d.x, lx);
          d.z = std::remainder(d.z, lz);
        }
        if (norm(d) <= radius) {
          ASSERT_EQ(visits[s], 1) << "sphere " << s << " within " << radius << " missed";
          ++covered;
        }
      }
    }
    EXPECT_GT(covered, 1000);
  }
}

TEST(NeighbourSearch3D, OutputDependsOnTheStateOnlyNotOnTheSearchObjectsHistory) {
  const Periodicity3 box{true, true, 10.0, 8.0};
  std::mt19937 rng(11);
  const Bodies3 first = random_scene(rng, box, 10.0, 8.0, 500, 1.0);
  const Bodies3 second = random_scene(rng, box, 10.0, 8.0, 200, 1.0);
  const NeighbourSearch3Settings s{.alert = 0.1, .box = box, .time_step = 0.02};
  NeighbourSearch3 reused, fresh;
  std::vector<CandidatePair3> a, c;
  reused.find(first, s, a);
  reused.find(second, s, a);
  fresh.find(second, s, c);
  EXPECT_EQ(as_tuples(a), as_tuples(c));
  EXPECT_FALSE(a.empty());
}

TEST(NeighbourSearch3D, NonFiniteCentresAreNeverPairedAndLeaveTheOtherPairsIntact) {
  for (const bool periodic : {false, true}) {
    SCOPED_TRACE(periodic);
    std::mt19937 rng(5);
    const Periodicity3 box{periodic, periodic, 10.0, 8.0};
    Bodies3 b = random_scene(rng, box, 10.0, 8.0, 200, 0.0);
    const double inf = std::numeric_limits<double>::infinity();
    b.pose[b.spheres[0]].x = {std::nan(""), 1.0, 1.0};
    b.pose[b.spheres[1]].x = {inf, 1.0, -inf};
    b.pose[b.spheres[2]].x = {inf, 1.0, -inf};
    const NeighbourSearch3Settings s{.alert = 0.1, .box = box};
    NeighbourSearch3 search;
    std::vector<CandidatePair3> out;
    search.find(b, s, out);
    const auto expected = brute_force(b, s);
    EXPECT_EQ(as_tuples(out), expected);
    EXPECT_GT(expected.size(), 20u);
    for (const auto& p : out) {
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NE(p.i, b.spheres[k]);
        EXPECT_NE(p.j, b.spheres[k]);
      }
    }
    int visited = 0;
    search.for_each_near({std::nan(""), inf, -inf}, std::nan(""),
                         [&](std::uint32_t) { ++visited; });
    EXPECT_EQ(visited, 200);  // a NaN radius reaches every cell
  }
}

}  // namespace
}  // namespace compacta
