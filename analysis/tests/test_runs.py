"""Skip, resume and fresh-start logic of the study runner, with a fake compacta executable."""

import json
import os
import tempfile
import unittest
from pathlib import Path

from compacta_analysis import data, runs, scenario_toml

FAKE = Path(__file__).resolve().parent / "fake_compacta.py"


def specs(n=4):
    return [
        runs.RunSpec(f"r{seed}", {"seed": seed, "protocol": {"kind": "shock", "stress": 0.1 * seed}},
                     cost=seed)
        for seed in range(1, n + 1)
    ]


class RunnerTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name) / "study"
        self.log = Path(self.tmp.name) / "calls.log"
        os.environ["FAKE_COMPACTA_LOG"] = str(self.log)
        os.environ.pop("FAKE_COMPACTA_CRASH", None)

    def tearDown(self):
        os.environ.pop("FAKE_COMPACTA_LOG", None)
        os.environ.pop("FAKE_COMPACTA_CRASH", None)
        self.tmp.cleanup()

    def calls(self):
        if not self.log.exists():
            return []
        lines = self.log.read_text().split()
        self.log.unlink()
        return sorted(zip(lines[::2], lines[1::2]))

    def run_all(self, sp):
        runs.write_scenarios(self.dir, sp)
        return runs.run_all(self.dir, sp, FAKE, jobs=2, log=lambda m: None)

    def test_fresh_then_skipped(self):
        sp = specs()
        out = self.run_all(sp)
        self.assertEqual({o.status for o in out.values()}, {"finished"})
        self.assertEqual(self.calls(), [("fresh", f"r{i}") for i in range(1, 5)])
        out = self.run_all(sp)
        self.assertEqual({o.state_before for o in out.values()}, {"done"})
        self.assertEqual(self.calls(), [])

    def test_interrupted_runs_are_resumed_and_finished_ones_skipped(self):
        sp = specs()
        os.environ["FAKE_COMPACTA_CRASH"] = "1"  # odd seeds die after their checkpoint
        out = self.run_all(sp)
        self.assertEqual(out["r1"].status, "missing")
        self.assertEqual(out["r2"].status, "finished")
        self.assertEqual(runs.run_state(self.dir / "runs" / "r1"), "resume")
        self.calls()
        os.environ["FAKE_COMPACTA_CRASH"] = "0"
        out = self.run_all(sp)
        self.assertEqual(self.calls(), [("resume", "r1"), ("resume", "r3")])
        self.assertEqual(out["r1"].state_before, "resume")
        self.assertEqual({o.status for o in out.values()}, {"finished"})

    def test_time_limit_counts_as_done_and_diverged_is_not_rerun(self):
        sp = specs(2)
        self.run_all(sp)
        self.calls()
        for rid, status in (("r1", "time_limit"), ("r2", "diverged")):
            p = self.dir / "runs" / rid / "summary.json"
            s = json.loads(p.read_text())
            s["status"] = status
            p.write_text(json.dumps(s))
        out = self.run_all(sp)
        self.assertEqual(self.calls(), [])
        self.assertEqual(out["r1"].state_before, "done")
        self.assertEqual(out["r2"].state_before, "diverged")

    def test_folder_without_checkpoint_is_moved_aside_and_rerun(self):
        sp = specs(1)
        stale = self.dir / "runs" / "r1"
        stale.mkdir(parents=True)
        (stale / "series.csv").write_text("time\n")
        out = self.run_all(sp)
        self.assertEqual(out["r1"].status, "finished")
        self.assertTrue((self.dir / "runs" / "r1.stale-1" / "series.csv").exists())
        self.assertEqual(self.calls(), [("fresh", "r1")])

    def test_changed_scenario_of_an_existing_run_is_an_error(self):
        sp = specs(2)
        self.run_all(sp)
        sp[0].scenario["protocol"]["stress"] = 5.0
        with self.assertRaises(runs.ScenarioChanged):
            runs.write_scenarios(self.dir, sp)

    def test_most_expensive_run_starts_first(self):
        sp = specs(3)
        runs.write_scenarios(self.dir, sp)
        runs.run_all(self.dir, sp, FAKE, jobs=1, log=lambda m: None)
        order = self.log.read_text().split()[1::2]
        self.assertEqual(order, ["r3", "r2", "r1"])

    def test_status_estimates_the_time_left_from_the_cost_of_the_finished_runs(self):
        sp = specs(3)  # costs 1, 2, 3
        run_dir = self.dir / "runs" / "r1"
        run_dir.mkdir(parents=True)
        (run_dir / "summary.json").write_text(json.dumps({"status": "finished",
                                                          "wall_time_s": 36.0}))
        progress = runs.Progress(self.dir, sp, slots=2, executor="local", say=lambda m: None)
        n = progress.numbers()
        self.assertEqual((n["done"], n["running"], n["left"]), (1, 0, 2))
        self.assertAlmostEqual(n["cpu_hours_used"], 36.0 / 3600)
        self.assertAlmostEqual(n["cpu_hours_left_estimate"], (2 + 3) * 36.0 / 3600)
        self.assertAlmostEqual(n["wall_hours_left_estimate"], (2 + 3) * 36.0 / 3600 / 2)
        progress.update(force=True)
        self.assertIn("1/3 done, 0 running, 2 left", (self.dir / "status.txt").read_text())
        self.assertEqual(json.loads((self.dir / "status.json").read_text())["left"], 2)

    def test_a_locked_folder_refuses_a_second_runner(self):
        self.dir.mkdir(parents=True)
        with runs.StudyLock(self.dir):
            # fcntl locks belong to the process: a second process must be refused.
            import subprocess, sys
            code = ("import sys; from pathlib import Path; from compacta_analysis import runs\n"
                    "try:\n    runs.StudyLock(Path(sys.argv[1])).__enter__()\n"
                    "except runs.StudyLocked as e:\n    print(e); sys.exit(3)\n")
            r = subprocess.run([sys.executable, "-c", code, str(self.dir)], capture_output=True,
                               text=True, env={**os.environ, "PYTHONPATH": str(
                                   Path(runs.__file__).resolve().parents[1])})
            self.assertEqual(r.returncode, 3, r.stderr)
            self.assertIn("being run by another call", r.stdout)
        with runs.StudyLock(self.dir):  # released: the next call may run it
            pass

    def test_find_compacta_prefers_the_explicit_path(self):
        self.assertEqual(runs.find_compacta(FAKE), FAKE.resolve())
        with self.assertRaises(FileNotFoundError):
            runs.find_compacta(Path(self.tmp.name) / "nothing")


class Formats(unittest.TestCase):
    def test_toml_round_trip(self):
        sc = {"seed": 3, "packing": {"kind": "ballistic", "count": 60},
              "protocol": {"stress": 1e-05, "max_time": 100.0}, "output": {"png": False}}
        back = scenario_toml.parse(scenario_toml.to_toml(sc, comment="a\nb"))
        self.assertEqual(back, sc)
        self.assertIsInstance(back["protocol"]["max_time"], float)

    def test_merge_and_get(self):
        a = {"seed": 1, "solver": {"time_step": 0.005, "tolerance": 1e-4}}
        m = scenario_toml.merge(a, {"solver": {"time_step": 0.001}})
        self.assertEqual(m["solver"], {"time_step": 0.001, "tolerance": 1e-4})
        self.assertEqual(a["solver"]["time_step"], 0.005)
        self.assertEqual(scenario_toml.get(m, "solver.tolerance"), 1e-4)
        self.assertIsNone(scenario_toml.get(m, "solver.nothing"))

    def test_profiles_keep_the_last_row_of_a_repeated_time(self):
        with tempfile.TemporaryDirectory() as d:
            (Path(d) / "profiles.csv").write_text(
                "time,bin,y,nu,vy\n0,0,0.5,0.3,0\n0,1,1.5,0.3,0\n1,0,0.5,0.4,-1\n1,1,1.5,0.5,-1\n"
                "1,0,0.5,0.45,-1\n1,1,1.5,0.55,-1\n")
            p = data.read_profiles(Path(d))
            self.assertEqual(p.times.tolist(), [0.0, 1.0])
            self.assertEqual(p.nu[1].tolist(), [0.45, 0.55])


if __name__ == "__main__":
    unittest.main()
