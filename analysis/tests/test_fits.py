"""The fits recover known exponents, crossovers and floors from synthetic data with noise."""

import math
import unittest

import numpy as np

from compacta_analysis import fits


def noisy(y, rel, seed):
    rng = np.random.default_rng(seed)
    return y * np.exp(rel * rng.standard_normal(np.shape(y)))


class PowerLawFit(unittest.TestCase):
    def test_exact_power_law_is_recovered_exactly(self):
        x = np.geomspace(1e-2, 1e2, 9)
        f = fits.fit_power_law(x, 0.3 * x**-0.75)
        self.assertAlmostEqual(f.exponent, -0.75, places=12)
        self.assertAlmostEqual(f.prefactor, 0.3, places=12)
        self.assertLess(f.rms_log10, 1e-12)

    def test_noisy_exponent_within_three_standard_errors(self):
        x = np.geomspace(1e-3, 1e2, 16)
        for seed in range(5):
            f = fits.fit_power_law(x, noisy(2.0 * x**-0.5, 0.1, seed))
            self.assertLess(abs(f.exponent + 0.5), 3 * f.exponent_err + 1e-12)
            self.assertLess(f.exponent_err, 0.03)

    def test_standard_error_matches_the_scatter_over_many_samples(self):
        # The quoted slope error is the standard deviation of the slope over noise samples.
        x = np.geomspace(1e-2, 1e2, 12)
        slopes, errs = [], []
        for seed in range(300):
            f = fits.fit_power_law(x, noisy(x**-0.75, 0.2, seed))
            slopes.append(f.exponent)
            errs.append(f.exponent_err)
        self.assertAlmostEqual(np.std(slopes), np.mean(errs), delta=0.15 * np.std(slopes))

    def test_weights_follow_the_error_bars(self):
        # One wild point with a huge error bar barely moves a weighted fit.
        x = np.geomspace(1, 1e3, 7)
        y = x**-1.0
        y[5] *= 5
        e = 0.01 * y
        e[5] = 100 * y[5]
        self.assertAlmostEqual(fits.fit_power_law(x, y, e).exponent, -1.0, delta=0.01)
        self.assertGreater(abs(fits.fit_power_law(x, y).exponent + 1.0), 0.02)

    def test_nonpositive_points_are_left_out(self):
        x = np.array([1.0, 2.0, 4.0, 8.0])
        y = np.array([1.0, -1.0, 0.25, 0.125])
        f = fits.fit_power_law(x, y)
        self.assertEqual(f.n, 3)
        self.assertAlmostEqual(f.exponent, -1.0, places=10)

    def test_needs_two_points(self):
        with self.assertRaises(ValueError):
            fits.fit_power_law([1.0], [1.0])


class Crossover(unittest.TestCase):
    def test_crossover_stress_hand_value(self):
        law = fits.PowerLaw(-0.75, 0.0, 0.1, 0.0, 5, 1, 10, 0.0)
        # 0.1 σ^(−3/4) = 1  ⇒  σ = 0.1^(4/3)
        self.assertAlmostEqual(fits.crossover_stress(law, 1.0), 0.1 ** (4 / 3), places=12)
        self.assertTrue(math.isnan(fits.crossover_stress(law, 0.0)))

    def test_power_law_range_starts_where_all_higher_points_have_dropped(self):
        x = np.array([1, 2, 3, 4, 5, 6.0])
        y = np.array([1.0, 0.9, 0.4, 0.6, 0.3, 0.2])  # 0.6 at x = 4 breaks the run from x = 3
        self.assertEqual(fits.power_law_range(x, y, 1.0, 0.5), 5.0)
        self.assertEqual(fits.power_law_range(x[::-1], y[::-1], 1.0, 0.5), 5.0)  # unsorted
        self.assertTrue(math.isnan(fits.power_law_range(x, y + 1, 1.0, 0.5)))

    def test_recovers_beta_and_crossover_from_noisy_plateau_and_power_law(self):
        E0, sc, beta = 1.6, 3e-4, 0.75
        sigma = np.geomspace(1e-6, 1e2, 33)
        truth = E0 * np.minimum(1.0, (sigma / sc) ** -beta)
        for seed in range(4):
            f = fits.fit_above_crossover(sigma, noisy(truth, 0.05, seed), E0)
            self.assertAlmostEqual(f.beta, beta, delta=max(3 * f.beta_err, 0.02))
            self.assertLess(abs(math.log10(f.sigma_c / sc)), 0.15)
            self.assertGreaterEqual(len(f.variations), 4)
            self.assertTrue(np.isfinite(f.beta_err_range))

    def test_smooth_crossover_gives_the_asymptotic_exponent(self):
        # Ẽ = Ẽ0 / (1 + (σ/σc)^β): the range rule keeps the points well above the knee.
        E0, sc, beta = 1.0, 1e-3, 0.6
        sigma = np.geomspace(1e-6, 1e3, 37)
        f = fits.fit_above_crossover(sigma, E0 / (1 + (sigma / sc) ** beta), E0, drop=0.1,
                                     drops=(0.05, 0.1))
        self.assertAlmostEqual(f.beta, beta, delta=0.02)

    def test_no_range_above_the_crossover_is_an_error(self):
        with self.assertRaises(ValueError):
            fits.fit_above_crossover(np.geomspace(1, 10, 5), np.ones(5), 1.0)

    def test_broken_power_law_finds_the_knee(self):
        sigma = np.geomspace(1e-5, 1e2, 29)
        truth = 1.5 * np.minimum(1.0, (sigma / 1e-3) ** -0.7)
        f = fits.fit_broken_power_law(sigma, noisy(truth, 0.03, 7))
        self.assertAlmostEqual(f.beta, 0.7, delta=0.03)
        self.assertLess(abs(math.log10(f.x_c / 1e-3)), 0.15)
        self.assertAlmostEqual(f.plateau, 1.5, delta=0.05)


class OtherFits(unittest.TestCase):
    def test_offset_power_law_recovers_floor_and_exponent(self):
        sigma = np.geomspace(1e-3, 1e3, 25)
        y = noisy(0.07 + 0.2 * sigma**-0.6, 0.01, 3)
        f = fits.fit_offset_power_law(sigma, y)
        self.assertAlmostEqual(f.offset, 0.07, delta=0.005)
        self.assertAlmostEqual(f.beta, 0.6, delta=0.03)

    def test_proportional_fit(self):
        x = np.linspace(1, 10, 10)
        k, err = fits.fit_proportional(x, 0.6 * x)
        self.assertAlmostEqual(k, 0.6, places=12)
        self.assertAlmostEqual(err, 0.0, places=12)
        k, err = fits.fit_proportional(x, 0.6 * x + np.tile([0.1, -0.1], 5))
        self.assertAlmostEqual(k, 0.6, delta=2 * err + 1e-3)
        self.assertGreater(err, 0)

    def test_mean_sd_sem(self):
        m, sd, sem = fits.mean_sd_sem([1.0, 2.0, 3.0, float("nan")])
        self.assertEqual((m, sd), (2.0, 1.0))
        self.assertAlmostEqual(sem, 1 / math.sqrt(3))


if __name__ == "__main__":
    unittest.main()
