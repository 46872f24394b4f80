"""Studies end to end on a fake compacta whose results follow known laws: plan, run, analyse,
report. Shock: Ẽ = min(Ẽ_0, 0.05 σ̃^(−3/4)) ⇒ β = 3/4, σ̃_c = (0.05/Ẽ_0)^(4/3). Quasi-static:
Ẽ = min(Ẽ_0, 0.05 σ̃^(−1/2)) ⇒ α = 1/2 and Eq. (20) β = 3/4, the shock study's value."""

import json
import tempfile
import unittest
from pathlib import Path

from compacta_analysis.studies import common, quasistatic, rolling, shock

FAKE = Path(__file__).resolve().parent / "fake_compacta.py"


class ShockPipeline(unittest.TestCase):
    def test_recovers_the_fake_law(self):
        full = shock.plan(quick=True)
        systems = full.systems[:2]
        stresses = common.log_spaced(-4, 2, 1)
        specs = [s for s in full.specs if s.meta["system"] in {x.name for x in systems}
                 and (s.meta["kind"] != "shock" or s.meta["sigma"] in stresses)]
        p = shock.Plan(systems, full.seeds, stresses, full.max_time, specs)
        with tempfile.TemporaryDirectory() as d:
            ctx = common.Context(Path(d), quick=True, jobs=2, compacta=FAKE, log=lambda m: None)
            ctx.execute(p.specs, "shock")
            summary = shock.analyse(ctx, p)
            self.assertAlmostEqual(summary["beta"], 0.75, places=6)
            E0 = 0.84 / 0.32 - 1
            self.assertAlmostEqual(summary["sigma_crossover"], (0.05 / E0) ** (4 / 3), places=8)
            self.assertAlmostEqual(summary["nu_max"]["mean"], 0.84)
            self.assertAlmostEqual(summary["nu0"]["mean"], 0.32)
            on_disk = json.loads((Path(d) / "summary.json").read_text())
            self.assertAlmostEqual(on_disk["beta"], 0.75, places=6)
            self.assertIn("agrees", on_disk["claims"][0]["verdict"])
            report = (Path(d) / "report.md").read_text()
            self.assertIn("β ≈ 3/4", report)
            for f in ("shock_fig6.png", "shock_fig6.pdf", "shock_scaling.png"):
                self.assertTrue((Path(d) / f).is_file(), f)
            # A second call finds everything done and runs nothing.
            out = ctx.execute(p.specs, "shock")
            self.assertEqual({o.state_before for o in out.values()}, {"done"})



class RollingPipeline(unittest.TestCase):
    def test_every_law_gets_the_features_of_the_fake_law(self):
        # The fake ignores the rolling law: both curves are Ẽ = min(Ẽ_0, 0.05 σ̃^(−3/4)) on
        # σ̃ = 10⁻³…10²: plateau 10⁻³…10⁻² (1 decade; Ẽ(10⁻²) = 1.58 is within 10 % of
        # Ẽ_0 = 1.625), β = 3/4 on 10⁻¹…10² (Ẽ ≤ Ẽ_0/2), floor Ẽ(10⁴) = 0.05·10⁻³.
        full = rolling.plan(quick=True)
        mu_r = full.mu_r[1]
        specs = [s for s in full.specs if s.meta["kind"] == "vmin" or s.meta["mu_r"] == mu_r]
        p = rolling.Plan(full.count, full.aspect_ratio, full.mass_ratio, full.seeds, [mu_r],
                         full.stresses, full.max_time, specs)
        with tempfile.TemporaryDirectory() as d:
            ctx = common.Context(Path(d), quick=True, jobs=2, compacta=FAKE, log=lambda m: None)
            ctx.execute(p.specs, "rolling")
            summary = rolling.analyse(ctx, p)
            self.assertEqual(len(summary["curves"]), 2)
            E0 = 0.84 / 0.32 - 1
            for law in rolling.LAWS:
                c = summary["curves"][rolling.curve_id(law, mu_r)]
                self.assertEqual(c["seeds"], 3)
                self.assertAlmostEqual(c["beta"]["mean"], 0.75, places=6)
                self.assertAlmostEqual(c["sigma_c"]["mean"], (0.05 / E0) ** (4 / 3), places=8)
                self.assertAlmostEqual(c["plateau_decades"]["mean"], 1.0, places=12)
                self.assertEqual((c["plateau_seeds"], c["power_law_seeds"]), (3, 3))
                self.assertAlmostEqual(c["E_inf"]["mean"], 0.05e-3, places=12)
            self.assertTrue((Path(d) / "rolling_curves.png").is_file())
            self.assertIn("rolling law", (Path(d) / "report.md").read_text())


class QuasistaticPipeline(unittest.TestCase):
    def test_alpha_and_the_beta_of_eq20(self):
        with tempfile.TemporaryDirectory() as d:
            shock_dir = Path(d) / "shock"
            shock_dir.mkdir()
            (shock_dir / "summary.json").write_text(
                json.dumps({"study": "shock", "beta": 0.75, "beta_err": 0.02}))
            ctx = common.Context(Path(d) / "qs", quick=True, jobs=2, compacta=FAKE,
                                 options={"shock": shock_dir}, log=lambda m: None)
            summary = quasistatic.run(ctx)
            self.assertAlmostEqual(summary["alpha"], 0.5, places=6)
            self.assertAlmostEqual(summary["beta_predicted"], 0.75, places=6)
            # σ̃_y = C Ẽ^(−1/α): from Ẽ = 0.05 σ̃^(−1/2), C = 0.05².
            self.assertAlmostEqual(summary["consolidation_C"], 0.05**2, places=8)
            verdicts = {c["claim"]: c["verdict"] for c in summary["claims"]}
            self.assertTrue(any("Eq. 20" in k and v.startswith("agrees")
                                for k, v in verdicts.items()), verdicts)
            self.assertTrue((ctx.out / "quasistatic_E_sigma.pdf").is_file())


if __name__ == "__main__":
    unittest.main()
