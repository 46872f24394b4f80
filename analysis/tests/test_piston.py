"""The finite-piston-mass study (studies/piston.py): the exact profile of a packing at rest on
hand-made packings (no simulation), and the quick size end to end with the real compacta
($COMPACTA, or the repository's build): 12 shocks of N = 40 and 2 V_min runs; the report, the
figures and the summary must be there and sane."""

import json
import math
import os
import tempfile
import unittest
from pathlib import Path

import numpy as np

from compacta_analysis import runs
from compacta_analysis.studies import common, piston


def write_packing(path: Path, period: float, xy) -> None:
    rows = "\n".join(f"{x!r},{y!r},1" for x, y in xy)
    path.write_text(f"# compacta packing, {len(xy)} disks\n# period_x = {period!r}\nx,y,radius\n{rows}\n")


class RestProfile(unittest.TestCase):
    def test_square_lattice_has_the_solid_fraction_pi_over_4_in_every_bin(self):
        with tempfile.TemporaryDirectory() as d:
            n, layers = 6, 3  # touching unit disks on a square lattice, walls at y = 0 and 6
            xy = [(1.0 + 2 * i, 1.0 + 2 * j) for i in range(n) for j in range(layers)]
            write_packing(Path(d) / "final_packing.csv", 2.0 * n, xy)
            p = piston.rest_profile(Path(d), math.pi / 4, bin_width=2.0)
            self.assertAlmostEqual(p["height"], 2.0 * layers)
            np.testing.assert_allclose(p["nu"], math.pi / 4, atol=1e-12)
            self.assertAlmostEqual(p["nu_whole"], math.pi / 4, places=12)
            self.assertAlmostEqual(p["A_top"], 0.0, places=12)
            self.assertAlmostEqual(p["A_floor"], 0.0, places=12)

    def test_a_denser_layer_under_the_piston_is_an_excess_there(self):
        with tempfile.TemporaryDirectory() as d:
            # Square lattice, but the top layer hexagonally nested into the one below it:
            # the piston face sits lower, the layer next to it is denser.
            n, layers = 6, 6
            xy = [(1.0 + 2 * i, 1.0 + 2 * j) for i in range(n) for j in range(layers - 1)]
            y_top = 1.0 + 2 * (layers - 2) + math.sqrt(3.0)
            xy += [(2.0 + 2 * i, y_top) for i in range(n)]
            write_packing(Path(d) / "final_packing.csv", 2.0 * n, xy)
            height = y_top + 1.0
            nu = len(xy) * math.pi / (2.0 * n * height)
            p = piston.rest_profile(Path(d), nu)
            self.assertAlmostEqual(p["height"], height, places=12)
            self.assertGreater(p["A_top"], p["A_floor"] + 0.05)
            self.assertAlmostEqual(p["nu_whole"], nu, places=12)


class QuickStudy(unittest.TestCase):
    def test_quick_study_writes_a_sane_report(self):
        exe = runs.find_compacta(os.environ.get("COMPACTA") or None)
        with tempfile.TemporaryDirectory() as d:
            out = Path(d) / "piston"
            ctx = common.Context(out, quick=True, jobs=2, compacta=exe, log=lambda m: None)
            summary = piston.run(ctx)
            s = piston.settings(True)
            for f in ("report.md", "summary.json", "piston_profiles.png", "piston_profiles.pdf",
                      "piston_amplitude.png", "piston_trajectories.png"):
                self.assertTrue((out / f).is_file(), f)
            on_disk = json.loads((out / "summary.json").read_text())
            self.assertEqual(on_disk["study"], "piston")
            self.assertEqual(len(on_disk["runs_detail"]), len(s["masses"]) * len(s["stresses"])
                             * len(s["seeds"]))
            for r in on_disk["runs_detail"]:
                # The exact profile averages to the run's own ν; the layers are solid fractions.
                self.assertAlmostEqual(r["nu_whole"], r["nu_final"], places=9)
                for key in ("nu_top", "nu_floor", "nu_bulk"):
                    self.assertTrue(0.0 < r[key] < 0.91, (r["id"], key, r[key]))
                self.assertGreater(r["E"], -0.1)
                self.assertGreater(r["height"], 0.0)
            for x in s["stresses"]:
                res = on_disk["results"][f"{x:g}"]
                self.assertEqual(sorted(res, key=float), [f"{m:g}" for m in s["masses"]])
                light = res[f"{s['masses'][0]:g}"]
                self.assertEqual(light["dA_top"]["mean"], 0.0)  # paired with itself
                self.assertIn(f"{x:g}", on_disk["verdicts"])
            # Higher stress compacts more (the two stresses straddle the crossover).
            lo, hi = (on_disk["results"][f"{x:g}"][f"{s['masses'][0]:g}"]["E"]["mean"]
                      for x in s["stresses"])
            self.assertGreater(lo, hi)
            report = (out / "report.md").read_text()
            self.assertIn("localized density excess near the piston", report)
            self.assertIn("piston_profiles.png", report)
            self.assertEqual(len(summary["claims"]), 2 * len(s["stresses"]))


if __name__ == "__main__":
    unittest.main()
