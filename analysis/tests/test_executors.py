"""How a study's runs are executed, with the real compacta ($COMPACTA, or the repository's build)
on the `tiny` study (8 shocks of 40 disks, about a second each): the MPI executor gives the bits
of the local one; a killed worker rank costs only its run, which the next call resumes; SIGTERM
to a study (local or mpiexec) leaves no compacta running and the next call finishes the study
to the same bits; a study started on one executor is finished on the other.

The MPI tests need mpiexec (openmpi-bin) and mpi4py for /usr/bin/python3 (python3-mpi4py), both
installed by scripts/install-deps.sh; they are skipped, saying so, only where mpiexec is absent.
"""

import fcntl
import hashlib
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

from compacta_analysis import runs

PYTHON = "/usr/bin/python3"
MPIEXEC = shutil.which("mpiexec")
# OpenMPI refuses root without these (CI runs as root); --oversubscribe: more ranks than cores.
# In containers (CI) the shared-memory transport's cross-memory attach may be forbidden: copy.
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_btl_vader_single_copy_mechanism": "none"}
TIMEOUT = 300  # seconds any one study call may take here (the tiny study needs ~10 CPU-s)


def compacta() -> str:
    return str(runs.find_compacta(os.environ.get("COMPACTA") or None))


def study(out: Path, *extra: str) -> list[str]:
    # `compacta study` hands over to /usr/bin/python3 -m compacta_analysis (as users call it).
    return [compacta(), "study", "tiny", "--out", str(out), *extra]


def mpi(n: int, out: Path, *extra: str) -> list[str]:
    return [MPIEXEC, "--oversubscribe", "--enable-recovery", "-n", str(n),
            *study(out, "--executor", "mpi", *extra)]


def start(cmd: list[str], log: Path) -> subprocess.Popen:
    with open(log, "w") as out:  # the child keeps its own descriptor
        return subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env={**os.environ, **MPI_ENV})


def call(cmd: list[str], log: Path) -> int:
    p = start(cmd, log)
    try:
        return p.wait(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        raise AssertionError(f"{cmd} took over {TIMEOUT} s:\n{log.read_text()}") from None


def alive(pid: int) -> bool:
    """True while pid runs (a zombie, dead but not yet reaped, is not alive)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def leases(out: Path) -> list[dict]:
    found = []
    for p in (out / "leases").glob("*.json"):
        try:
            found.append(json.loads(p.read_text()))
        except (OSError, ValueError):
            pass  # being replaced
    return [x for x in found if x.get("compacta_pid")]


def wait_for_leases(out: Path, n: int, proc: subprocess.Popen, pick=lambda x: True,
                    seconds: float = 120) -> list[dict]:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        got = [x for x in leases(out) if pick(x)]
        if len(got) >= n:
            return got
        if proc.poll() is not None:
            break
        time.sleep(0.02)
    raise AssertionError(f"never saw {n} running runs in {out}")


def checkpointed(out: Path):
    """Leases of runs that have written their first checkpoint (resumable)."""
    return lambda x: (out / "runs" / x["run"] / "checkpoint.bin").is_file()


def digests(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())["runs"]


def status(out: Path) -> dict:
    return json.loads((out / "status.json").read_text())


def resumed(out: Path, run_id: str) -> bool:
    return "compacta run --resume" in (out / "logs" / f"{run_id}.log").read_text()


def reference_study(scratch: Path) -> Path:
    """The tiny study run locally (--jobs 2). With $COMPACTA_TEST_CACHE (the build tree, from
    ctest) it is made once per compacta binary and analysis code and shared by the tests, which
    ctest runs one process each; otherwise it is made in `scratch`."""
    cache = os.environ.get("COMPACTA_TEST_CACHE")
    if not cache:
        out = scratch / "local"
        rc = call(study(out, "--jobs", "2"), scratch / "local.log")
        assert rc == 0, (scratch / "local.log").read_text()
        return out
    exe = Path(compacta())
    key = hashlib.sha256(f"{exe} {exe.stat().st_mtime_ns} {exe.stat().st_size}".encode())
    for f in sorted((Path(runs.__file__).parent).rglob("*.py")):
        key.update(f.read_bytes())
    out = Path(cache) / f"tiny-local-{key.hexdigest()[:16]}"
    Path(cache).mkdir(parents=True, exist_ok=True)
    with open(Path(cache) / "tiny-local.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # one test makes it, the others wait
        if not (out / "summary.json").is_file():
            for old in Path(cache).glob("tiny-local-*"):  # made by an earlier build
                shutil.rmtree(old, ignore_errors=True)
            rc = call(study(out, "--jobs", "2"), scratch / "local.log")
            assert rc == 0, (scratch / "local.log").read_text()
    return out


class Executors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.root = Path(cls.tmp.name)
        cls.ref = reference_study(cls.root)
        cls.reference = digests(cls.ref)
        assert len(cls.reference) == 8 and all(
            d["status"] == "finished" for d in cls.reference.values()), cls.reference

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        if MPIEXEC is None and self._testMethodName.startswith("test_mpi"):
            self.skipTest("mpiexec not found: install openmpi-bin and python3-mpi4py "
                          "(scripts/install-deps.sh)")

    def finish(self, out: Path, cmd: list[str], name: str) -> None:
        log = self.root / f"{name}.log"
        self.assertEqual(call(cmd, log), 0, log.read_text())
        self.assertEqual(digests(out), self.reference, log.read_text())

    def test_local_study_status_file_counts_runs_and_core_time(self):
        s = status(self.ref)
        self.assertEqual((s["state"], s["runs"], s["done"], s["running"], s["left"]),
                         ("finished", 8, 8, 0, 0))
        self.assertGreater(s["cpu_hours_used"], 0)
        self.assertIn("8/8 done", (self.ref / "status.txt").read_text())

    def test_mpi_study_on_three_ranks_gives_the_bits_of_the_local_study(self):
        out = self.root / "mpi3"
        self.finish(out, mpi(3, out), "mpi3")
        logs = "".join(p.read_text() for p in (out / "logs").glob("*.log"))
        for rank in (0, 1, 2):  # every rank ran runs (rank 0 too)
            self.assertIn(f"rank {rank})", logs)
        self.assertEqual(status(out)["state"], "finished")

    def test_mpi_killed_rank_costs_only_its_run_and_the_next_call_resumes_it(self):
        out = self.root / "killed"
        log = self.root / "killed.log"
        proc = start(mpi(3, out, "--heartbeat", "0.5"), log)
        # A worker rank (not rank 0, which hands out the runs) in the middle of a run that has
        # written its first checkpoint.
        victim = wait_for_leases(
            out, 1, proc, lambda x: x.get("rank", 0) >= 1 and checkpointed(out)(x))[0]
        os.kill(victim["pid"], signal.SIGKILL)
        try:
            proc.wait(timeout=TIMEOUT)
        finally:
            if proc.poll() is None:
                proc.kill()
        text = log.read_text()
        s = status(out)
        self.assertEqual(s["lost"], [victim["run"]], text)
        self.assertIn(f"lost {victim['run']}", text)
        self.assertFalse(alive(victim["compacta_pid"]), "the dead rank's compacta survived")
        # Only that run was lost: the others finished on the surviving ranks in the same call.
        done = [i for i in self.reference if runs.run_state(out / "runs" / i) == "done"]
        self.assertEqual(sorted(done), sorted(set(self.reference) - {victim["run"]}), text)
        self.assertEqual(runs.run_state(out / "runs" / victim["run"]), "resume")
        # The next call (here: the local executor) resumes it from its checkpoint.
        self.finish(out, study(out, "--jobs", "2"), "killed-next")
        self.assertTrue(resumed(out, victim["run"]))

    def test_sigterm_to_a_local_study_stops_its_children_and_the_mpi_executor_finishes_it(self):
        out = self.root / "sigterm-local"
        log = self.root / "sigterm-local.log"
        proc = start(study(out, "--jobs", "2"), log)
        running = wait_for_leases(out, 2, proc, checkpointed(out))
        end = time.monotonic() + 30  # the status file says what runs (rewritten within 5 s)
        while status(out)["running"] != 2 and time.monotonic() < end:
            time.sleep(0.05)
        self.assertEqual(sorted(status(out)["running_runs"]), sorted(x["run"] for x in running))
        proc.send_signal(signal.SIGTERM)
        self.assertEqual(proc.wait(timeout=TIMEOUT), 128 + signal.SIGTERM, log.read_text())
        for lease in running:
            self.assertFalse(alive(lease["compacta_pid"]), f"{lease['run']} still running")
            # The thread that waited for it saw it stop (and logged its CPU time).
            self.assertIn("# stopped by signal 15", (out / "logs" / f"{lease['run']}.log")
                          .read_text())
        self.assertEqual(list((out / "leases").glob("*.json")), [])
        self.assertEqual(status(out)["state"], "interrupted")
        if MPIEXEC is None:
            self.finish(out, study(out, "--jobs", "2"), "sigterm-local-next")
        else:  # started locally, finished on MPI
            self.finish(out, mpi(2, out), "sigterm-local-next")
        self.assertTrue(all(resumed(out, lease["run"]) for lease in running))

    def test_mpi_sigterm_to_mpiexec_stops_every_rank_and_child_and_the_next_call_resumes(self):
        out = self.root / "sigterm-mpi"
        log = self.root / "sigterm-mpi.log"
        proc = start(mpi(3, out), log)
        running = wait_for_leases(out, 3, proc, checkpointed(out))
        proc.send_signal(signal.SIGTERM)  # what Slurm does at the time limit, and scancel
        proc.wait(timeout=TIMEOUT)
        end = time.monotonic() + 30
        pids = [x["compacta_pid"] for x in running] + [x["pid"] for x in running]
        while any(alive(p) for p in pids) and time.monotonic() < end:
            time.sleep(0.1)
        self.assertEqual([p for p in pids if alive(p)], [], log.read_text())
        # A run may come to rest between its lease and the signal: only the stopped ones resume.
        stopped = [x["run"] for x in running if not (out / "runs" / x["run"] / "summary.json").exists()]
        self.assertGreater(len(stopped), 0)
        self.finish(out, study(out, "--jobs", "2"), "sigterm-mpi-next")
        self.assertTrue(all(resumed(out, run) for run in stopped))

    def test_second_call_on_a_running_folder_is_refused(self):
        out = self.root / "locked"
        log = self.root / "locked.log"
        proc = start(study(out, "--jobs", "1"), log)
        try:
            wait_for_leases(out, 1, proc)
            second = self.root / "locked-second.log"
            self.assertEqual(call(study(out, "--jobs", "1"), second), 2)
            self.assertIn("is being run by another call", second.read_text())
        finally:
            proc.send_signal(signal.SIGTERM)
            proc.wait(timeout=TIMEOUT)


if __name__ == "__main__":
    unittest.main()
