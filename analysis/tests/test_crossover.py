"""The crossover study (studies/crossover.py) on synthetic shock and rolling summaries whose
packings follow one scaling function Ẽ/Ẽ_0 = (1 + x^k)^(−β/k), x = σ̃/σ̃_c, each with its own
Ẽ_0 and σ̃_c and a little noise: the collapse measures must see the collapse (R and spread fall,
χ²/dof ≈ 1 with the true per-point errors), recover β and k, take a curve found in both studies
once, and write the report, the figure and the summary. No simulation is run."""

import json
import math
import tempfile
import unittest
from pathlib import Path

import numpy as np

from compacta_analysis.studies import common, crossover

BETA, K = 0.7, 2.0
SIGMA = [float(10 ** (e / 2)) for e in range(-8, 7)]  # 10⁻⁴ … 10³, 2 per decade
NOISE = 0.02  # relative noise of a single Ẽ


def curve(E0, sc, rng):
    x = np.array(SIGMA) / sc
    E = E0 * (1 + x**K) ** (-BETA / K) * (1 + NOISE * rng.standard_normal(x.size))
    return E


def shock_summary(rng):
    packings = []
    for seed in (1, 2, 3):
        E0, sc = 1.4 * (1 + 0.1 * seed), 8e-3 * 2 ** (seed - 2)
        packings.append({"system": "A", "seed": seed, "E0": E0, "sigma_crossover": sc,
                         "sigma": SIGMA, "E": list(curve(E0, sc, rng))})
    return {"study": "shock", "demo": True, "packings": packings,
            "systems": {"A": {"label": "A: N=242, L_y/L_x=1, M_p/M=0.1"}}}


def rolling_summary(rng, shock_sm):
    curves = {}
    for law, mu, scale in (("load", 0.1, 1e-4), ("neck", 0.1, 3e-3), ("neck", 1.0, None)):
        per_seed = []
        for seed in (1, 2, 3):
            if scale is None:  # the shock study's curve again: the same bits
                p = shock_sm["packings"][seed - 1]
                per_seed.append({"seed": seed, "sigma": p["sigma"], "E": p["E"],
                                 "E0_value": p["E0"], "sigma_c": p["sigma_crossover"]})
                continue
            E0, sc = 2.0 - 0.1 * seed, scale * 1.5 ** seed
            per_seed.append({"seed": seed, "sigma": SIGMA, "E": list(curve(E0, sc, rng)),
                             "E0_value": E0, "sigma_c": sc})
        curves[f"{law}_mur{math.log10(mu):+.2f}"] = {
            "group": "main", "group_label": "main grid", "count": 242, "law": law, "mu_r": mu,
            "compacted_sigma": [], "per_seed": per_seed}
    return {"study": "rolling", "quick": False, "curves": curves}


class CrossoverStudy(unittest.TestCase):
    def test_master_curve_recovers_its_parameters(self):
        x = np.geomspace(1e-3, 1e3, 40)
        b, k, be, ke, res = crossover.fit_master(x, crossover.master(x, 0.6, 3.0))
        self.assertAlmostEqual(b, 0.6, places=4)
        self.assertAlmostEqual(k, 3.0, places=3)
        self.assertLess(np.max(np.abs(res)), 1e-8)

    def test_collapse_of_synthetic_curves(self):
        rng = np.random.default_rng(5)
        sm = shock_summary(rng)
        rs = rolling_summary(rng, sm)
        with tempfile.TemporaryDirectory() as d:
            d = Path(d)
            for name, s in (("shock", sm), ("rolling", rs)):
                (d / name).mkdir()
                (d / name / "summary.json").write_text(json.dumps(s))
            ctx = common.Context(d / "out", analyse_only=True,
                                 options={"shock": d / "shock", "rolling": d / "rolling"})
            out = crossover.analyse(ctx)
            self.assertEqual(out["study"], "crossover")
            allr = out["subsets"]["all, σ̃_c per packing"]
            self.assertEqual(allr["packings"], 9)  # 3 shock + 6 rolling; the copy taken once
            self.assertTrue(any("taken once" in n for n in out["notes"]))
            self.assertAlmostEqual(allr["master"]["beta"], BETA, delta=0.03)
            self.assertAlmostEqual(allr["master"]["k"], K, delta=0.5)
            self.assertLess(allr["rms_ratio"], 0.3)
            self.assertLess(allr["spread_ratio"], 0.3)
            self.assertLess(allr["rms_after"], 2 * NOISE / math.log(10))
            self.assertTrue(0.3 < allr["chi2_dof"] < 3.0, allr["chi2_dof"])
            self.assertIn("load (every μ_r), σ̃_½ per curve", out["subsets"])
            self.assertLess(out["subsets"]["all, σ̃_c per curve"]["rms_ratio"], 0.5)
            report = (d / "out" / "report.md").read_text()
            self.assertIn("Collapse quality", report)
            self.assertIn("collapses within the errors", report)
            self.assertTrue((d / "out" / "crossover_scaling_packings.png").is_file())
            self.assertTrue((d / "out" / "crossover_scaling.png").is_file())
            on_disk = json.loads((d / "out" / "summary.json").read_text())
            self.assertEqual(on_disk["subsets"]["all, σ̃_c per packing"]["points"], allr["points"])

    def test_half_drop_stress_of_the_scaling_function(self):
        rng = np.random.default_rng(7)
        p = crossover.packings_from_shock(shock_summary(rng))[0]
        p.E = p.E0 * (1 + (p.sigma / p.sigma_c) ** K) ** (-BETA / K)  # exact
        # (1 + x^k)^(−β/k) = 1/2 at x = (2^(k/β) − 1)^(1/k); log-log interpolation on the grid
        x_half = (2 ** (K / BETA) - 1) ** (1 / K)
        self.assertAlmostEqual(math.log10(crossover.half_drop_stress(p) / p.sigma_c),
                               math.log10(x_half), delta=0.03)

    def test_wrong_scales_do_not_collapse(self):
        rng = np.random.default_rng(6)
        sm = shock_summary(rng)
        for p in sm["packings"]:  # crossovers two decades off in alternate directions
            p["sigma_crossover"] *= 100.0 ** (1 if p["seed"] % 2 else -1)
        ps = crossover.packings_from_shock(sm)
        r = crossover.collapse(ps)
        self.assertGreater(r["rms_ratio"], 1.0)


if __name__ == "__main__":
    unittest.main()
