"""The analysis package takes compacta's defaults and constants from compacta's one definition:
compacta_defaults.json is `compacta settings --json` (of the built executable and of the Python
module, when they are there), and the studies' physics, numerics and deposit heights use it
instead of numbers of their own."""

import json
import os
import subprocess
import sys
import unittest
from pathlib import Path

from compacta_analysis import costs, defaults, runs
from compacta_analysis.studies import common

REPO = Path(__file__).resolve().parents[2]


class DefaultsTest(unittest.TestCase):
    def test_the_file_is_the_settings_json_of_the_built_compacta(self):
        try:
            exe = runs.find_compacta(os.environ.get("COMPACTA") or None)
        except FileNotFoundError:
            self.skipTest("no built compacta")
        out = subprocess.run([str(exe), "settings", "--json"], check=True, capture_output=True,
                             text=True).stdout
        self.assertEqual(out, defaults.PATH.read_text(),
                         "regenerate: compacta settings --json > " + str(defaults.PATH))

    def test_the_file_is_the_python_modules_settings_json(self):
        sys.path.insert(0, str(REPO / "build" / "release" / "python"))
        try:
            import compacta
        except ImportError:
            self.skipTest("the compacta module is not built")
        finally:
            sys.path.pop(0)
        if getattr(compacta, "__file__", None) is None:  # an empty folder of a build under way
            self.skipTest("the compacta module is not built")
        self.assertEqual(compacta.settings_json(), defaults.PATH.read_text())
        self.assertEqual(compacta.constants.BALLISTIC_SOLID_FRACTION,
                         defaults.BALLISTIC_SOLID_FRACTION)

    def test_the_file_holds_every_scenario_key_and_the_constants(self):
        data = json.loads(defaults.PATH.read_text())
        self.assertEqual(set(data), {"about", "constants", "scenario"})
        self.assertIn("ballistic_solid_fraction", data["constants"])
        for key in ("seed", "packing.count", "protocol.stress", "particles.friction",
                    "solver.tolerance", "solver.time_step", "output.png"):
            self.assertIn(key, data["scenario"])
        with self.assertRaises(KeyError):
            defaults.scenario("no.such_key")

    def test_studies_use_compactas_ballistic_solid_fraction(self):
        self.assertEqual(common.NU_BALLISTIC, defaults.BALLISTIC_SOLID_FRACTION)
        h = common.deposit_height(100, 1.0)
        self.assertAlmostEqual(h * h, 100 * 3.141592653589793 / defaults.BALLISTIC_SOLID_FRACTION)

    def test_studies_physics_and_numerics_are_the_scenario_defaults(self):
        for key, value in (("particles.friction", common.MU),
                           ("particles.rolling_friction", common.MU_R),
                           ("particles.cohesion_range", common.D_C),
                           ("particles.rolling_law", common.ROLLING_LAW),
                           ("solver.tolerance", common.TOLERANCE),
                           ("solver.time_step", common.DT0),
                           ("solver.max_sweeps", common.MAX_SWEEPS)):
            self.assertEqual(defaults.scenario(key), value, key)
        for table, keys in common.PHYSICS.items():
            for key, value in keys.items():
                if table == "particles":
                    self.assertEqual(value, defaults.scenario(f"{table}.{key}"), key)

    def test_the_cost_model_reads_left_out_keys_as_compactas_defaults(self):
        kind, sigma = costs.classify({})
        self.assertEqual(kind, defaults.scenario("protocol.kind"))
        self.assertEqual(sigma, defaults.scenario("protocol.stress"))
        self.assertEqual(costs.classify({"protocol": {"kind": "vmin", "stress": 10.0}}),
                         ("vmin", 10.0))
        self.assertEqual(costs.classify({"particles": {"cohesion_force": 1e-4}})[0], "limit")
        self.assertEqual(defaults.get({"protocol": {"stress": 3.0}}, "protocol.stress"), 3.0)


if __name__ == "__main__":
    unittest.main()
