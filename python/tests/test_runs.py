"""Runs through the Python API: the same code as `compacta run`, the same bits, the same errors.

COMPACTA_EXE names the command line (set by ctest, python/CMakeLists.txt).
"""

import os
import shutil
import subprocess
import tempfile
import unittest

import compacta

EXE = os.environ.get("COMPACTA_EXE", "compacta")

# A short shock run: 16 disks, at most 50 steps.
SMALL = """\
seed = 3
[packing]
count = 16
[box]
period_x = 10.0
[protocol]
max_time = 0.5
[solver]
time_step = 1e-2
[output]
png = false
series_interval = 0.05
checkpoint_steps = 20
"""


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Runs(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="compacta-py-")
        self.scenario_file = os.path.join(self.dir, "small.toml")
        with open(self.scenario_file, "w") as f:
            f.write(SMALL)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def out(self, name):
        return os.path.join(self.dir, name)

    def test_run_from_python_gives_the_bits_of_the_command_line(self):
        subprocess.run([EXE, "run", self.scenario_file, "--out", self.out("cli")], check=True,
                       stdout=subprocess.DEVNULL)
        r = compacta.run(compacta.load_scenario(self.scenario_file), self.out("py"))
        self.assertEqual(r.status, compacta.RUN_OK)
        # (checkpoint.bin holds the wall time too.)
        for name in ("series.csv", "profiles.csv", "scenario.toml", "initial_packing.csv", "final_packing.csv"):
            self.assertEqual(read(self.out("cli") + "/" + name), read(self.out("py") + "/" + name), name)
        cli = compacta.RunFolder(self.out("cli")).summary
        py = r.summary
        for s in (cli, py):
            del s["wall_time_s"]
        self.assertEqual(cli, py)
        self.assertGreater(py["steps"], 10)

    def test_a_scenario_from_a_string_runs_like_its_file(self):
        # Relative packing paths aside, where the text comes from does not matter.
        a = compacta.run(compacta.parse_scenario(SMALL), self.out("text"))
        b = compacta.run(self.scenario_file, self.out("file"))
        self.assertEqual(read(a.path("series.csv")), read(b.path("series.csv")))

    def test_callback_sees_every_step_and_stopping_then_resuming_gives_the_same_bits(self):
        steps = []
        compacta.run(self.scenario_file, self.out("whole"), on_step=lambda w, s: steps.append(s.step))
        total = compacta.RunFolder(self.out("whole")).summary["steps"]
        self.assertEqual(steps, list(range(1, total + 1)))

        def stop_at_25(world, step):
            self.assertEqual(world.time, step.time)
            self.assertEqual(world.kinds[step.piston], int(compacta.BodyKind.piston))
            return step.step < 25

        r = compacta.run(self.scenario_file, self.out("split"), on_step=stop_at_25)
        self.assertEqual(r.status, compacta.RUN_ABORTED)
        r = compacta.resume(self.out("split"))
        self.assertEqual(r.status, compacta.RUN_OK)
        self.assertEqual(read(self.out("whole") + "/series.csv"), read(self.out("split") + "/series.csv"))

    def test_iterating_over_a_run_yields_each_step_and_the_outputs(self):
        seen = 0
        it = compacta.iter_run(self.scenario_file, self.out("iter"))
        try:
            while True:
                world, step = next(it)
                seen += 1
                self.assertEqual(step.step, seen)
                self.assertEqual(len(world.disks), 16)
        except StopIteration as stop:
            folder = stop.value
        self.assertEqual(folder.summary["steps"], seen)
        self.assertEqual(len(folder.series["time"]), len(folder.series["nu"]))

    def test_leaving_the_iteration_early_stops_the_run_and_resuming_gives_the_same_bits(self):
        it = compacta.iter_run(self.scenario_file, self.out("break"))
        for world, step in it:
            if step.step == 5:
                break
        it.close()
        self.assertFalse(os.path.exists(self.out("break") + "/summary.json"))
        self.assertEqual(compacta.resume(self.out("break")).status, compacta.RUN_OK)
        compacta.run(self.scenario_file, self.out("whole"))
        self.assertEqual(read(self.out("whole") + "/series.csv"), read(self.out("break") + "/series.csv"))

    def test_an_exception_in_the_callback_reaches_the_caller(self):
        def fail(world, step):
            raise KeyError("from the callback")

        with self.assertRaises(KeyError):
            compacta.run(self.scenario_file, self.out("raise"), on_step=fail)


class Errors(unittest.TestCase):
    def test_load_scenario_raises_the_messages_of_compacta_check(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write("[packing]\ncount = -3\n[protocl]\nkind = \"shock\"\n")
            cli = subprocess.run([EXE, "check", path], capture_output=True, text=True)
            self.assertEqual(cli.returncode, 2)
            with self.assertRaises(compacta.ScenarioError) as e:
                compacta.load_scenario(path)
            self.assertEqual(str(e.exception), cli.stderr.strip())
            self.assertIn("packing.count", str(e.exception))

    def test_setting_a_key_checks_type_and_range_like_the_parser(self):
        s = compacta.Scenario()
        s["packing.count"] = 30
        self.assertEqual(s["packing.count"], 30)
        s["protocol.kind"] = "strain"
        self.assertEqual(s["protocol.kind"], "strain")
        with self.assertRaises(compacta.ScenarioError):
            s["particles.friction"] = -1.0
        with self.assertRaises(compacta.ScenarioError):
            s["packing.count"] = "many"
        with self.assertRaises(KeyError):
            s["packing.cuont"] = 3
        # Every key reads back as what the resolved scenario writes.
        for key in s.keys():
            self.assertEqual(compacta.parse_scenario(s.to_toml())[key], s[key], key)


if __name__ == "__main__":
    unittest.main()
