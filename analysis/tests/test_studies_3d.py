"""The 3D studies (issue 14, point 6): their plans (3D scenarios with the 2D studies' numerics,
the convergence variants, the μ_r × μ_o grid under the load law), their analyses on the fake
compacta's known laws (shock3d: β = 3/4; quasistatic3d: α = 1/2, Eq. 20 β = 3/4; torque3d:
additive and non-additive torque effects), and that the 2D scenarios did not change."""

import math
import os
import tempfile
import unittest
from pathlib import Path
from unittest import mock

from compacta_analysis import scenario_toml
from compacta_analysis.studies import (NAMES, STUDIES, common, quasistatic, quasistatic3d,
                                       shock, shock3d, torque3d)

FAKE = Path(__file__).resolve().parent / "fake_compacta.py"


def get(spec, key, default=None):
    return scenario_toml.get(spec.scenario, key, default)


def context(d, **options):
    return common.Context(Path(d), quick=True, jobs=2, compacta=FAKE, options=options,
                          log=lambda m: None)


class Plans(unittest.TestCase):
    def test_registered(self):
        for name in ("shock3d", "quasistatic3d", "torque3d"):
            self.assertIn(name, NAMES)
            self.assertTrue(hasattr(STUDIES[name], "run"))

    def test_2d_scenarios_carry_no_3d_keys(self):
        for spec in shock.plan(quick=True).specs + quasistatic.plan(quick=True):
            self.assertNotIn("dimension", spec.scenario)
            self.assertNotIn("torsion_friction", spec.scenario["particles"])

    def test_shock3d_plan(self):
        p = shock3d.plan(quick=False)
        self.assertEqual((p.systems[0].count, p.seeds), (400, [1, 2, 3, 4, 5]))
        self.assertEqual([round(math.log10(s), 6) for s in p.stresses],
                         [-4, -3.5, -3, -2.5, -2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2])
        ids = [s.id for s in p.specs]
        self.assertEqual(len(ids), len(set(ids)))
        # per seed: 13 shocks, the σ̃ → ∞ limit, V_min, 2 stresses × (Δt/2, ε/10, ε/100, order)
        self.assertEqual(len(ids), 5 * (13 + 2 + 8))
        for spec in p.specs:
            self.assertEqual(get(spec, "dimension"), 3)
            self.assertEqual(get(spec, "particles.torsion_friction"), common.MU_O_3D)
            kind = spec.meta["kind"]
            if kind == "shock":
                # a quarter of the 2D studies' step (the 3D convergence measurement)
                s = spec.meta["sigma"]
                self.assertAlmostEqual(get(spec, "solver.time_step"), common.time_step(s) / 4)
                self.assertEqual(get(spec, "solver.tolerance"), common.TOLERANCE)
            if kind == "limit":
                self.assertAlmostEqual(get(spec, "solver.time_step"), common.DT0 / 4)
            if kind == "vmin":
                self.assertAlmostEqual(get(spec, "solver.time_step"), common.SLOW_DT / 4)
            if kind == "convergence":
                s, v = spec.meta["sigma"], spec.meta["variant"]
                dt, eps = get(spec, "solver.time_step"), get(spec, "solver.tolerance")
                want = {"dt0.5": (0.5 * shock3d.time_step(s), common.TOLERANCE),
                        "eps0.1": (shock3d.time_step(s), 0.1 * common.TOLERANCE),
                        "eps0.01": (shock3d.time_step(s), 0.01 * common.TOLERANCE),
                        "order": (shock3d.time_step(s), common.TOLERANCE)}[v]
                # only the order variant draws another sweep order
                self.assertEqual(get(spec, "solver.seed") if v == "order" else None,
                                 spec.meta["seed"] + 1000 if v == "order" else None)
                self.assertAlmostEqual(dt, want[0])
                self.assertAlmostEqual(eps, want[1])
        conv = {(s.meta["seed"], s.meta["sigma"], s.meta["variant"]) for s in p.specs
                if s.meta["kind"] == "convergence"}
        self.assertEqual(len(conv), 5 * len(shock3d.CONVERGENCE_STRESSES) * 4)

    def test_3d_deposit_height(self):
        # L_x = L_z = H for L_y/L_x = 1: H³ = 4/3 π N / ν_b.
        h = common.deposit_height(400, 1.0, dimension=3)
        self.assertAlmostEqual(h**3, 400 * 4 / 3 * math.pi / common.NU_BALLISTIC_3D)
        self.assertAlmostEqual(common.deposit_height(400, 2.0, dimension=3),
                               2 * (400 * 4 / 3 * math.pi / common.NU_BALLISTIC_3D / 2) ** (1 / 3))

    def test_quasistatic3d_plan_has_the_2d_protocol_and_numerics(self):
        specs = quasistatic3d.plan(quick=False)
        qs = [s for s in specs if s.id.startswith("qs_")]
        self.assertEqual(len(qs), 3)
        for spec in specs:
            if spec.id.startswith("vmin_"):
                self.assertEqual(get(spec, "solver.time_step"), common.SLOW_DT / 4)
        for spec in qs:
            self.assertEqual(get(spec, "dimension"), 3)
            self.assertEqual(get(spec, "protocol.kind"), "quasistatic")
            self.assertEqual(get(spec, "solver.time_step"), common.SLOW_DT / 4)
            self.assertEqual(get(spec, "solver.tolerance"), common.SLOW_TOLERANCE)
            self.assertAlmostEqual(get(spec, "protocol.stress_start"), 1e-2)
            self.assertAlmostEqual(get(spec, "protocol.stress_end"), 10**1.5)

    def test_torque3d_plan_is_the_grid_under_the_load_law(self):
        specs = torque3d.plan(quick=False)
        grid = {(get(s, "particles.rolling_friction"), get(s, "particles.torsion_friction"),
                 s.meta["seed"]) for s in specs}
        self.assertEqual(len(grid), len(specs))
        self.assertEqual(len(specs), 9 * 8)
        for s in specs:
            self.assertEqual(get(s, "particles.rolling_law"), "load")
            self.assertEqual(get(s, "dimension"), 3)
            self.assertEqual(get(s, "protocol.stress"), torque3d.SIGMA)
            self.assertAlmostEqual(get(s, "solver.time_step"),
                                   common.time_step(torque3d.SIGMA) / 4)


class Convergence(unittest.TestCase):
    def test_a_change_within_the_seed_spread_is_converged(self):
        base = {1: 0.50, 2: 0.52, 3: 0.48}
        c = shock3d.paired_change(base, {k: v + 0.002 for k, v in base.items()})
        self.assertEqual(c["pairs"], 3)
        self.assertAlmostEqual(c["change"], 0.002)
        self.assertAlmostEqual(c["seed_sd"], 0.02)
        self.assertTrue(c["converged"])

    def test_a_change_beyond_the_seed_spread_is_not(self):
        base = {1: 0.50, 2: 0.52, 3: 0.48}
        c = shock3d.paired_change(base, {k: v + 0.05 for k, v in base.items()})
        self.assertFalse(c["converged"])
        self.assertFalse(shock3d.paired_change(base, {})["converged"])

    def test_single_runs_beyond_the_seed_spread_are_not_judged_only_the_mean(self):
        # Seed sd 0.001, but the trajectories scatter by ±0.004 around no change: the mean
        # (0 ± 0.0018) is within 2 s.e., so converged although one run moved by 4 seed sd.
        base = {1: 0.530, 2: 0.531, 3: 0.532, 4: 0.531, 5: 0.531}
        d = {1: 0.004, 2: -0.004, 3: 0.004, 4: -0.004, 5: 0.0}
        c = shock3d.paired_change(base, {k: v + d[k] for k, v in base.items()})
        self.assertAlmostEqual(c["change_max"], 0.004)
        self.assertTrue(c["converged"])
        # A shift of every run by 3 seed sd with the same scatter is detected.
        c = shock3d.paired_change(base, {k: v + d[k] + 0.006 for k, v in base.items()})
        self.assertFalse(c["converged"])

    def test_the_reference_is_the_default_numerics_over_both_sweep_orders(self):
        pooled = shock3d.default_ensemble({1: 0.50, 2: 0.52, 3: 0.48}, {1: 0.51, 3: 0.47})
        self.assertEqual(pooled, {1: 0.505, 2: 0.52, 3: 0.475})


class Torque(unittest.TestCase):
    def test_table_pairs_by_seed(self):
        # ν = ν_seed − 0.02 μ_r − 0.01 μ_o − 0.005 μ_r μ_o: I(1, 1) = −0.005 on every seed.
        nu = {(a, b, k): 0.3 + 0.01 * k - 0.02 * a - 0.01 * b - 0.005 * a * b
              for a in torque3d.MU_R for b in torque3d.MU_O for k in (1, 2, 3)}
        t = torque3d.table(nu, [1, 2, 3])
        self.assertAlmostEqual(t[(1.0, 1.0)]["delta_nu"]["mean"], -0.035)
        self.assertAlmostEqual(t[(1.0, 1.0)]["additive_prediction"]["mean"], -0.03)
        self.assertAlmostEqual(t[(1.0, 1.0)]["interaction"]["mean"], -0.005)
        self.assertAlmostEqual(t[(1.0, 1.0)]["interaction"]["sem"], 0.0, places=12)
        self.assertAlmostEqual(t[(0.0, 0.0)]["porosity"]["mean"], 1 - 0.32)
        self.assertAlmostEqual(t[(0.0, 0.0)]["porosity"]["sem"], 0.01 / math.sqrt(3))

    def _pipeline(self, torque):
        with tempfile.TemporaryDirectory() as d, \
                mock.patch.dict(os.environ, {"FAKE_COMPACTA_TORQUE": torque}):
            summary = torque3d.run(context(d))
            self.assertTrue((Path(d) / "torque3d_porosity.png").is_file())
            self.assertTrue((Path(d) / "torque3d_additivity.png").is_file())
            return summary

    def test_additive_effects_agree(self):
        summary = self._pipeline("0.02,0.01,0")
        rows = {(r["mu_r"], r["mu_o"]): r for r in summary["table"]}
        self.assertAlmostEqual(rows[(1.0, 0.0)]["delta_nu"]["mean"], -0.02)
        self.assertAlmostEqual(rows[(0.0, 1.0)]["delta_nu"]["mean"], -0.01)
        self.assertAlmostEqual(rows[(1.0, 1.0)]["interaction"]["mean"], 0.0, places=12)
        verdicts = [c["verdict"] for c in summary["claims"]]
        self.assertTrue(verdicts[0].startswith("agrees"), verdicts)  # rolling raises porosity
        self.assertTrue(verdicts[1].startswith("agrees"), verdicts)  # torsion raises porosity
        self.assertTrue(verdicts[2].startswith("agrees"), verdicts)  # additive

    def test_an_interaction_is_found(self):
        summary = self._pipeline("0.02,0.01,0.01")
        rows = {(r["mu_r"], r["mu_o"]): r for r in summary["table"]}
        self.assertAlmostEqual(rows[(1.0, 1.0)]["interaction"]["mean"], -0.01)
        self.assertTrue(summary["claims"][2]["verdict"].startswith("disagrees"))


class Pipelines(unittest.TestCase):
    def test_shock3d_recovers_the_fake_law_and_is_converged(self):
        with tempfile.TemporaryDirectory() as d:
            summary = shock3d.run(context(d))
            self.assertEqual(summary["study"], "shock3d")
            self.assertAlmostEqual(summary["beta"], 0.75, places=6)
            self.assertEqual(len(summary["packings"]), 2)
            self.assertEqual(len(summary["convergence"]), 8)
            self.assertTrue(all(r["converged"] for r in summary["convergence"]))
            claims = {c["claim"]: c["verdict"] for c in summary["claims"]}
            self.assertTrue(any("converged" in k and v == "agrees" for k, v in claims.items()))
            for f in ("shock3d_fig6.png", "shock3d_scaling.png", "report.md"):
                self.assertTrue((Path(d) / f).is_file(), f)
            self.assertIn("Convergence", (Path(d) / "report.md").read_text())

    def test_quasistatic3d_alpha_and_eq20_against_shock3d(self):
        with tempfile.TemporaryDirectory() as d:
            shock_dir = Path(d) / "shock3d"
            shock_dir.mkdir()
            (shock_dir / "summary.json").write_text(
                '{"study": "shock3d", "beta": 0.75, "beta_err": 0.02}')
            ctx = common.Context(Path(d) / "qs", quick=True, jobs=2, compacta=FAKE,
                                 options={"shock": shock_dir}, log=lambda m: None)
            summary = quasistatic3d.run(ctx)
            self.assertEqual(summary["study"], "quasistatic3d")
            self.assertAlmostEqual(summary["alpha"], 0.5, places=6)
            self.assertAlmostEqual(summary["beta_predicted"], 0.75, places=6)
            self.assertAlmostEqual(summary["beta_shock"], 0.75)
            self.assertEqual(summary["energy"], [])  # no energy books in 3D
            self.assertAlmostEqual(summary["samples"][0]["V_min"], 40 * 4 / 3 * math.pi / 0.84)
            verdicts = {c["claim"]: c["verdict"] for c in summary["claims"]}
            self.assertTrue(any("Eq. 20" in k and v.startswith("agrees")
                                for k, v in verdicts.items()), verdicts)
            self.assertTrue((ctx.out / "quasistatic3d_E_sigma.png").is_file())


if __name__ == "__main__":
    unittest.main()
