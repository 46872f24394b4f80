// The 3D ballistic deposit (scenes/packings_3d.hpp): rigid spheres that never overlap, each
// touching the sphere that captured it, with the bulk solid fraction of the literature
// (Lubachevsky, Privman & Roy 1993: about 0.15, mean coordination about 2) and looser with a
// capture distance.
#include <gtest/gtest.h>

#include <cmath>

#include "packings_3d.hpp"

namespace compacta {
namespace {

double surface_gap(const Packing3& p, std::size_t a, std::size_t b) {
  const Vec3 d{std::remainder(p.centres[b].x - p.centres[a].x, p.period_x),
               p.centres[b].y - p.centres[a].y,
               std::remainder(p.centres[b].z - p.centres[a].z, p.period_z)};
  return norm(d) - p.radii[a] - p.radii[b];
}

TEST(BallisticDeposit3D, SpheresNeverOverlapAndEachTouchesAnEarlierSphereOrTheFloor) {
  for (const double capture : {0.0, 0.5}) {
    SCOPED_TRACE(capture);
    const Packing3 p = ballistic_deposit_3d(
        {.count = 600, .period_x = 12.0, .period_z = 9.0, .capture_distance = capture, .seed = 5});
    ASSERT_EQ(p.centres.size(), 600u);
    for (std::size_t k = 0; k < p.centres.size(); ++k) {
      EXPECT_GE(p.centres[k].x, 0.0);
      EXPECT_LT(p.centres[k].x, p.period_x);
      EXPECT_GE(p.centres[k].z, 0.0);
      EXPECT_LT(p.centres[k].z, p.period_z);
      EXPECT_GE(p.centres[k].y - p.radii[k], -1e-12);
      double closest_earlier = p.centres[k].y - p.radii[k];  // the floor
      for (std::size_t j = 0; j < p.centres.size(); ++j) {
        if (j == k) continue;
        const double gap = surface_gap(p, j, k);
        ASSERT_GE(gap, -1e-9) << "spheres " << j << " and " << k << " overlap";
        if (j < k) closest_earlier = std::min(closest_earlier, gap);
      }
      EXPECT_LT(closest_earlier, 1e-9) << "sphere " << k << " sticks to nothing";
    }
    const Packing3Stats st = packing_stats_3d(p);
    EXPECT_GE(st.min_gap, -1e-9);
    // Every sphere off the floor touches its capturer: at least one contact per such sphere.
    EXPECT_GE(st.sphere_contacts + st.floor_contacts, st.count);
  }
}

TEST(BallisticDeposit3D, PlainDepositHasTheLiteratureBulkSolidFractionAndCoordinationTwo) {
  // 10 000 spheres in a 24 × 24 box: a deposit about 490 r high, bulk band 10 r from each end.
  // (Measured: 0.1504, 0.1526, 0.1481 for seeds 1–3 at N = 12 000; z = 1.992–1.993.)
  double nu = 0.0, z = 0.0;
  const int seeds = 2;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Packing3Stats st = packing_stats_3d(ballistic_deposit_3d(
        {.count = 10000, .period_x = 24.0, .period_z = 24.0, .seed = static_cast<unsigned>(seed)}));
    EXPECT_GT(st.top, 250.0);
    nu += st.bulk_solid_fraction / seeds;
    z += st.coordination / seeds;
  }
  EXPECT_NEAR(nu, 0.15, 0.015);  // Lubachevsky, Privman & Roy: "about 15 %"
  EXPECT_NEAR(z, 2.0, 0.05);     // one capturer per sphere; further contacts have measure zero
  // A capture distance makes it looser.
  const Packing3Stats loose = packing_stats_3d(ballistic_deposit_3d(
      {.count = 10000, .period_x = 24.0, .period_z = 24.0, .capture_distance = 1.0, .seed = 1}));
  EXPECT_LT(loose.bulk_solid_fraction, nu - 0.02);
}

TEST(BallisticDeposit3D, SameSeedGivesTheSameBitsAndAnotherSeedAnotherDeposit) {
  const Ballistic3Settings s{.count = 300, .seed = 11};
  const Packing3 a = ballistic_deposit_3d(s), b = ballistic_deposit_3d(s);
  Ballistic3Settings t = s;
  t.seed = 12;
  const Packing3 c = ballistic_deposit_3d(t);
  ASSERT_EQ(a.centres.size(), b.centres.size());
  for (std::size_t k = 0; k < a.centres.size(); ++k) EXPECT_EQ(a.centres[k], b.centres[k]);
  EXPECT_NE(a.centres.back(), c.centres.back());
}

TEST(BallisticDeposit3D, RefusesBoxesNarrowerThanTwoCaptureReaches) {
  EXPECT_THROW(ballistic_deposit_3d({.count = 10, .period_x = 3.0}), std::invalid_argument);
  EXPECT_THROW(ballistic_deposit_3d({.count = 10, .radius = -1.0}), std::invalid_argument);
  EXPECT_THROW(ballistic_deposit_3d({.count = 10, .capture_distance = -0.1}),
               std::invalid_argument);
}

}  // namespace
}  // namespace compacta
