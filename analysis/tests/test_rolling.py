"""The rolling study's feature extraction recovers the plateau, crossover, exponent and floor of
synthetic shock curves Ẽ = Ẽ_0 min(1, (σ̃/σ̃_c)^(−β)), and flags too short plateaus and fit
ranges."""

import math
import unittest

import numpy as np

from compacta_analysis.studies import common, rolling, shock


def curve(sigma, E0, sigma_c, beta):
    return E0 * np.minimum(1.0, (sigma / sigma_c) ** -beta)


class Features(unittest.TestCase):
    def test_exact_curve_gives_its_plateau_crossover_exponent_and_floor(self):
        sigma = np.geomspace(1e-4, 1e3, 29)  # 4 per decade
        E0, sc, beta = 1.6, 0.1, 0.75
        f = rolling.features(sigma, curve(sigma, E0, sc, beta), E0, 0.02)
        # Within 10 % of Ẽ_0 up to σ̃_c 0.9^(−1/β) = 1.15 σ̃_c: the last grid point is σ̃_c.
        self.assertAlmostEqual(f["plateau_decades"], 3.0, places=12)
        self.assertTrue(f["plateau"])
        self.assertAlmostEqual(f["beta"], beta, places=10)
        self.assertAlmostEqual(f["sigma_c"], sc, places=10)
        # Fit range: Ẽ ≤ Ẽ_0/2 from σ̃ = σ̃_c 2^(1/β) = 0.25 (grid: 0.316) up to 10³.
        self.assertAlmostEqual(f["beta_decades"], math.log10(1e3 / 10**-0.5), places=10)
        self.assertTrue(f["power_law"])
        self.assertEqual(f["E_inf"], 0.02)

    def test_short_plateau_and_short_power_law_are_flagged(self):
        sigma = np.geomspace(0.05, 20.0, 9)
        E0, sc, beta = 1.0, 0.2, 0.5
        f = rolling.features(sigma, curve(sigma, E0, sc, beta), E0)
        self.assertLess(f["plateau_decades"], 1.0)
        self.assertFalse(f["plateau"])
        self.assertLess(f["beta_decades"], 2.0)
        self.assertFalse(f["power_law"])
        self.assertAlmostEqual(f["beta"], beta, places=10)
        self.assertTrue(math.isnan(f["E_inf"]))

    def test_no_plateau_when_the_lowest_stress_is_already_compacted(self):
        sigma = np.geomspace(1.0, 1e3, 13)
        f = rolling.features(sigma, curve(sigma, 2.0, 0.01, 0.75), 2.0)
        self.assertEqual(f["plateau_points"], 0)
        self.assertFalse(f["plateau"])
        self.assertAlmostEqual(f["sigma_c"], 0.01, places=9)

    def test_combine_gives_seed_means_and_standard_errors(self):
        sigma = np.geomspace(1e-4, 1e3, 29)
        per_seed = [rolling.features(sigma, curve(sigma, 1.0, sc, b), 1.0, fl)
                    for sc, b, fl in ((0.1, 0.7, 0.01), (0.1, 0.8, 0.03), (0.1, 0.75, 0.02))]
        c = rolling.combine(per_seed)
        self.assertEqual(c["seeds"], 3)
        self.assertAlmostEqual(c["beta"]["mean"], 0.75, places=9)
        self.assertAlmostEqual(c["beta"]["sd"], 0.05, places=9)
        self.assertGreaterEqual(c["beta"]["err"], 0.05 / math.sqrt(3) - 1e-12)
        self.assertAlmostEqual(c["E_inf"]["mean"], 0.02, places=12)
        self.assertAlmostEqual(c["E_inf"]["sem"], 0.01 / math.sqrt(3), places=12)
        self.assertAlmostEqual(c["sigma_c"]["mean"], 0.1, places=9)
        self.assertEqual(c["plateau_seeds"], 3)

    def test_stresses_compacted_to_zero_within_the_seed_scatter_stay_out_of_the_fit(self):
        # Ẽ reaches 0 at σ̃ = 10 (noise ± 0.01 about 0 above): the exponent of the part above
        # 0 is recovered only when those stresses are left out.
        sigma = np.geomspace(1e-4, 1e3, 15)
        noise = [np.array([0.0] * 10 + [0.008, -0.006, 0.01, -0.004, 0.002]) * k
                 for k in (1.0, -1.0, 0.5)]
        E = [np.where(sigma < 10, curve(sigma, 1.5, 0.01, 0.7), 0.0) + n for n in noise]
        zero = rolling.compacted([(sigma, e) for e in E])
        self.assertEqual(zero, {float(s) for s in sigma[sigma >= 10]})
        f = rolling.features(sigma, E[0], 1.5, 0.0, exclude=zero)
        self.assertAlmostEqual(f["beta"], 0.7, places=9)
        self.assertAlmostEqual(f["beta_decades"], math.log10(sigma[9] / sigma[5]), places=9)
        polluted = rolling.features(sigma, E[0], 1.5, 0.0)
        self.assertGreater(abs(polluted["beta"] - 0.7), 0.05)


class Plan(unittest.TestCase):
    def test_every_law_and_mu_r_has_three_seeds_a_limit_and_the_paper_size_by_default(self):
        p = rolling.plan(quick=False)
        self.assertEqual((p.count, p.aspect_ratio, p.mass_ratio), (242, 1.0, 0.1))
        self.assertAlmostEqual(p.mu_r[0], 0.01)
        self.assertAlmostEqual(p.mu_r[-1], 1.0)
        for quick in (True, False):
            p = rolling.plan(quick)
            self.assertGreaterEqual(len(p.seeds), 3)
            ids = {s.id for s in p.specs}
            for law in rolling.LAWS:
                for m in p.mu_r:
                    for seed in p.seeds:
                        self.assertIn(f"{rolling.curve_id(law, m)}_s{seed}_limit", ids)
            laws = {s.scenario["particles"].get("rolling_law") for s in p.specs
                    if s.meta["kind"] != "vmin"}
            self.assertEqual(laws, set(rolling.LAWS))

    def test_variants_use_the_studies_law_and_mu_r_and_differ_only_in_what_they_vary(self):
        p = rolling.plan(quick=False)
        by_name = {g.name: g for g in p.groups}
        self.assertEqual(set(by_name), {"main", "capture", "large"})
        main, capt, large = by_name["main"], by_name["capture"], by_name["large"]
        for g in (capt, large):
            self.assertEqual((g.laws, g.mu_r), ((common.ROLLING_LAW,), (common.MU_R,)))
            self.assertEqual((g.aspect_ratio, g.mass_ratio), (main.aspect_ratio, main.mass_ratio))
        self.assertEqual((capt.count, capt.capture), (main.count, rolling.CAPTURE))
        self.assertGreater(large.count, main.count)
        self.assertEqual(large.capture, 0.0)
        specs = {s.id: s for s in p.specs}
        self.assertEqual(len(specs), len(p.specs), "run ids are unique")
        capt_shock = [s for s in p.specs if s.meta["group"] == "capture" and s.meta["kind"] == "shock"]
        self.assertTrue(capt_shock)
        for s in capt_shock:
            self.assertEqual(s.scenario["packing"]["capture_distance"], rolling.CAPTURE)
        for s in p.specs:
            if s.meta["group"] != "capture":
                self.assertNotIn("capture_distance", s.scenario["packing"])
        # The frictionless reference: a V_min run per main-grid seed with μ = 0.
        mu0 = [s for s in p.specs if s.meta.get("reference") == "mu0"]
        self.assertEqual(sorted(s.meta["seed"] for s in mu0), list(main.seeds))
        for s in mu0:
            self.assertEqual(s.scenario["particles"]["friction"], 0.0)
            self.assertEqual(s.scenario["protocol"]["kind"], "vmin")


class Picture(unittest.TestCase):
    def test_a_curve_with_plateau_power_law_3_4_and_no_floor_has_all_four_features(self):
        sigma = np.geomspace(1e-4, 1e3, 15)
        per_seed = [rolling.features(sigma, curve(sigma, 1.5, 0.01, b), 1.5, 0.0)
                    for b in (0.73, 0.75, 0.77)]
        pic = rolling.picture(rolling.combine(per_seed))
        self.assertEqual(pic, {"plateau": True, "power_law": True, "beta_3_4": True,
                               "floor_vanishes": True, "all": True})

    def test_a_floor_and_a_shallow_exponent_are_not_the_papers_picture(self):
        sigma = np.geomspace(1e-4, 1e3, 15)
        per_seed = [rolling.features(sigma, curve(sigma, 1.5, 0.01, 0.3), 1.5, fl)
                    for fl in (0.09, 0.10, 0.11)]
        pic = rolling.picture(rolling.combine(per_seed))
        self.assertFalse(pic["beta_3_4"])
        self.assertFalse(pic["floor_vanishes"])
        self.assertTrue(pic["plateau"])
        self.assertFalse(pic["all"])


class ShockDemo(unittest.TestCase):
    def test_demo_is_the_papers_smallest_system_with_three_seeds_and_seven_decades(self):
        p = shock.plan(quick=False, demo=True)
        self.assertEqual([(s.count, s.aspect_ratio, s.mass_ratio) for s in p.systems],
                         [(242, 1.0, 0.1)])
        self.assertGreaterEqual(len(p.seeds), 3)
        self.assertAlmostEqual(min(p.stresses), 1e-4)
        self.assertAlmostEqual(max(p.stresses), 1e3)
        self.assertGreaterEqual(len(p.stresses), 2 * 7 + 1)
        kinds = {(s.meta["seed"], s.meta["kind"]) for s in p.specs}
        for seed in p.seeds:
            self.assertIn((seed, "vmin"), kinds)
            self.assertIn((seed, "limit"), kinds)


if __name__ == "__main__":
    unittest.main()
