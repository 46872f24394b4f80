"""The rolling study's feature extraction recovers the plateau, crossover, exponent and floor of
synthetic shock curves Ẽ = Ẽ_0 min(1, (σ̃/σ̃_c)^(−β)), and flags too short plateaus and fit
ranges."""

import math
import unittest

import numpy as np

from compacta_analysis.studies import rolling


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


if __name__ == "__main__":
    unittest.main()
