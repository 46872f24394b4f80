"""The front theory helpers (paper Eqs. 8, 11, 13-17, 20, 24) against hand values."""

import math
import unittest

from compacta_analysis import laws, theory


class AccelerationFront(unittest.TestCase):
    def test_eq8_front_speed_from_mass_conservation(self):
        # v = 1, ν0 = 0.3, ν1 = 0.6: half of the swept layer is closed up, u = v/(1 − 1/2) = 2.
        self.assertAlmostEqual(theory.front_speed(1.0, 0.3, 0.6), 2.0, places=14)

    def test_eq11_piston_velocity(self):
        # ρv² = (1.5 − 0.5)(1 − 0)/0.84
        self.assertAlmostEqual(theory.piston_velocity(1.5, 0.5, 1.0, 0.0, 0.84),
                               math.sqrt(1 / 0.84), places=14)
        # Linear in σ1 − σ0 for v²; density divides.
        v1 = theory.piston_velocity(1.5, 0.5, 3.0, 1.0, 0.8, rho=2.0)
        self.assertAlmostEqual(v1 * v1, 1.0 * 2.0 / 0.8 / 2.0, places=14)
        self.assertEqual(theory.piston_velocity(0.5, 1.0, 1.0, 0.0, 0.8), 0.0)

    def test_eq11_inverted_gives_back_the_volume_excess(self):
        v = theory.piston_velocity(1.6, 0.3, 2.0, 0.01, 0.84)
        self.assertAlmostEqual(theory.volume_excess_behind_front(v, 1.6, 2.0, 0.01, 0.84), 0.3,
                               places=12)

    def test_eq8_to_11_momentum_balance(self):
        # Eqs. (8)-(10): (σ1 − σ0) δt = ρ ν0 δy v with δy = u δt — the same as Eq. (11).
        nu_max, nu0, nu1, s1, s0 = 0.84, 0.32, 0.7, 1.0, 0.001
        E0, E1 = nu_max / nu0 - 1, nu_max / nu1 - 1
        v = theory.piston_velocity(E0, E1, s1, s0, nu_max)
        u = theory.front_speed(v, nu0, nu1)
        self.assertAlmostEqual(s1 - s0, theory.slab_mass(nu0, 1.0, u) * v, places=12)

    def test_eq13_dissipation_per_slab(self):
        # 2 (1/2 + 0.01 · 1/0.8) = 1.025
        self.assertAlmostEqual(
            theory.dissipation_acceleration_front(2.0, 1.0, 0.01, 1.5, 0.5, 0.8), 1.025, places=14)

    def test_eq12_energy_balance_of_the_slab(self):
        # Work of the piston = kinetic energy of the slab + Eq. (13).
        nu_max, nu0, nu1, s1, s0 = 0.84, 0.32, 0.7, 1.0, 0.01
        E0, E1 = nu_max / nu0 - 1, nu_max / nu1 - 1
        v = theory.piston_velocity(E0, E1, s1, s0, nu_max)
        dt = 1e-3
        dy = theory.front_speed(v, nu0, nu1) * dt
        dM = theory.slab_mass(nu0, 1.0, dy)
        work = s1 * v * dt
        diss = theory.dissipation_acceleration_front(dM, v, s0, E0, E1, nu_max)
        self.assertAlmostEqual(work, 0.5 * dM * v * v + diss, places=14)


class DecelerationFront(unittest.TestCase):
    def test_eq14_hand_solution(self):
        # α = 1: σ_y = 1/Ẽ. Ẽ1 = 1, σ1 = 0.5, ν_max = 1: Ẽ2 = 0.5 gives (0.5)(2 − 0.5) = 0.75.
        E2, s2 = theory.deceleration_front(1.0, 0.5, math.sqrt(0.75), 1.0, lambda E: 1.0 / E)
        self.assertAlmostEqual(E2, 0.5, places=10)
        self.assertAlmostEqual(s2, 2.0, places=9)

    def test_eq14_with_a_power_law_satisfies_the_equation(self):
        sy = theory.power_law_consolidation_stress(0.02, 0.5)
        E1, s1, v, nm = 0.4, 1.0, 1.2, 0.84
        E2, s2 = theory.deceleration_front(E1, s1, v, nm, sy)
        self.assertLess(E2, E1)
        self.assertAlmostEqual(v * v, (E1 - E2) * (s2 - s1) / nm, places=10)

    def test_eq15(self):
        self.assertAlmostEqual(theory.dissipation_deceleration_front(2.0, 1.0, 1.0, 0.5, 0.1, 0.8),
                               2.0 * (0.5 + 0.4 / 0.8), places=14)


class Energies(unittest.TestCase):
    def test_eq16_shock_dissipation(self):
        self.assertAlmostEqual(theory.shock_dissipation(2.0, 100.0, 1.5, 0.1), 280.0, places=12)

    def test_eq17_closed_form_and_quadrature(self):
        # α = 1/2, C = 1: ∫_{1/2}^{1} Ẽ^−2 dẼ = 1.
        sy = theory.power_law_consolidation_stress(1.0, 0.5)
        self.assertAlmostEqual(theory.quasistatic_dissipation(3.0, 0.5, 1.0, sy), 3.0, places=9)
        self.assertAlmostEqual(theory.quasistatic_dissipation_power_law(3.0, 0.5, 1.0, 1.0, 0.5),
                               3.0, places=12)

    def test_shock_costs_more_than_quasistatic(self):
        # Eq. (21) with σ1 < σ2 = σ_y(Ẽ2): shock from Ẽ0 to Ẽ2 at σ1 = σ_y(Ẽ2) is an upper
        # bound; even at the smaller stress of Eq. (21) it exceeds Eq. (17) for a convex law.
        C, alpha, E0, E2 = 0.01, 0.5, 1.5, 0.2
        sy = theory.power_law_consolidation_stress(C, alpha)
        qs = theory.quasistatic_dissipation_power_law(1.0, E2, E0, C, alpha)
        E1 = theory.volume_excess_after_acceleration(E0, E2, alpha)
        s1 = (sy(E0) * (E0 - E1) + sy(E2) * (E1 - E2)) / (E0 - E2)  # Eq. (21)
        self.assertGreater(theory.shock_dissipation(s1, 1.0, E0, E2), qs)


class Exponents(unittest.TestCase):
    def test_eq20(self):
        b, e = theory.beta_from_alpha(0.5, 0.1)
        self.assertAlmostEqual(b, 0.75, places=14)
        self.assertAlmostEqual(e, 0.2, places=14)
        a, ea = theory.alpha_from_beta(0.75, 0.2)
        self.assertAlmostEqual(a, 0.5, places=14)
        self.assertAlmostEqual(ea, 0.1, places=14)

    def test_eq24_leading_order_of_eq23(self):
        # For Ẽ2 → 0 the exact root of Eq. (23) approaches Eq. (24).
        alpha, E0 = 0.5, 1.5
        for E2 in (1e-3, 1e-5):
            E1 = theory.volume_excess_after_acceleration(E0, E2, alpha)
            lhs = E1 ** (1 / alpha) * (E1 - E2)
            rhs = E2 ** (1 / alpha) * (E0 - E2)
            self.assertAlmostEqual(lhs / rhs, 1.0, delta=10 * E2 / E1)

    def test_eq25_exponent(self):
        # 1/σ_piston ~ Ẽ2^(1/α − 1/(1+α)) Ẽ0^(1/(1+α)): exponent 1/β with β = α(1+α).
        alpha = 0.5
        self.assertAlmostEqual(1 / alpha - 1 / (1 + alpha), 1 / theory.beta_from_alpha(alpha)[0],
                               places=14)


class Laws(unittest.TestCase):
    def test_kawakita_limits(self):
        self.assertAlmostEqual(float(laws.kawakita(0.0, 0.6, 1.0)), 0.6)
        self.assertAlmostEqual(float(laws.kawakita(1.0, 0.6, 1.0)), 0.6 / 1.4)
        # Exponent −1 at large stress.
        r = laws.kawakita(1e6, 0.6, 1.0) / laws.kawakita(1e7, 0.6, 1.0)
        self.assertAlmostEqual(float(r), 10.0, delta=1e-4)

    def test_masteau_hand_value(self):
        # a = 2: (E/(1−E))^−1 − (E0/(1−E0))^−1 = σ/σ*; E0 = 0.5, σ = σ* ⇒ 1/q = 2, E = 1/3.
        self.assertAlmostEqual(float(laws.masteau(1.0, 0.5, 1.0)), 1 / 3, places=14)
        self.assertAlmostEqual(float(laws.masteau(0.0, 0.7, 1.0)), 0.7, places=14)

    def test_masteau_with_a_2_is_kawakita_with_another_stress_scale(self):
        import numpy as np

        E0, s_star = 0.65, 0.3
        sigma = np.geomspace(1e-3, 1e3, 13)
        np.testing.assert_allclose(laws.masteau(sigma, E0, s_star, 2.0),
                                   laws.kawakita(sigma, E0, s_star * (1 - E0) / E0), rtol=1e-12)

    def test_porosity_and_volume_excess_are_inverse(self):
        E = laws.porosity_from_volume_excess(0.25, 0.16)
        self.assertAlmostEqual(float(laws.volume_excess_from_porosity(E, 0.16)), 0.25, places=14)

    def test_fit_laws_prefers_the_paper_law_on_its_own_data(self):
        import numpy as np

        sigma = np.geomspace(1e-4, 1e2, 20)
        E = laws.paper_law(sigma, 0.68, 0.16, 1e-3, 0.75)
        f = laws.fit_laws(sigma, E, 0.68)
        self.assertAlmostEqual(f["paper"].params["beta"], 0.75, delta=0.01)
        self.assertAlmostEqual(f["paper"].params["E_min"], 0.16, delta=0.005)
        for other in ("kawakita", "masteau", "masteau_a"):
            self.assertGreater(f[other].rms_log10, 10 * f["paper"].rms_log10 + 1e-6)


if __name__ == "__main__":
    unittest.main()
