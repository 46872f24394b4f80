"""Planning and running a study's compacta runs.

Layout of a study folder DIR:
  DIR/scenarios/<id>.toml   one scenario per run (written by the study)
  DIR/runs/<id>/            the run folder that `compacta run` fills
  DIR/logs/<id>.log         stdout and stderr of compacta for that run

A run is
  done      when runs/<id>/summary.json exists with status "finished" or "time_limit";
  diverged  when its summary says "diverged" (deterministic: running it again gives the same);
  resume    when runs/<id>/checkpoint.bin exists but no summary (an interrupted run):
            `compacta run --resume runs/<id>` continues it;
  fresh     otherwise: `compacta run scenarios/<id>.toml --out runs/<id>`. A folder left
            without a checkpoint (killed in its first moments) is moved aside, never deleted.

While a study runs, DIR/study.lock names the process that owns the folder (a second call on the
same folder is refused), DIR/leases/<id>.json says where each running run is (host, rank, pids;
rewritten every `heartbeat` seconds) and DIR/status.json / DIR/status.txt say how far it is.

The executors: run_all (here: `jobs` threads on this machine, each waiting on one compacta
process) and mpi_exec.run_all (ranks of an MPI job). Both hand the runs out most expensive
first through `schedule`, which also writes the status and declares a run lost when its lease
stops being rewritten (its worker died); a lost run is resumed by the next call.

SIGTERM and SIGINT (install_stop_handlers) stop a study: its compacta children get SIGTERM, the
study waits for them and raises StudyInterrupted; every interrupted run resumes from its
checkpoint on the next call. A child also gets SIGTERM when the process that started it dies
(Linux parent-death signal, through setpriv), so no run outlives its study.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from . import scenario_toml

DONE_STATUSES = ("finished", "time_limit")


@dataclass
class RunSpec:
    """One compacta run of a study."""

    id: str  # folder name: letters, digits, '_', '-', '.'
    scenario: dict[str, Any]
    cost: float = 1.0  # relative cost estimate; the most expensive runs start first
    meta: dict[str, Any] = field(default_factory=dict)  # what the analysis needs to group runs


@dataclass
class RunOutcome:
    id: str
    state_before: str  # done | diverged | resume | fresh
    status: str  # status of summary.json afterwards, "missing", or "lost" (its worker died)
    seconds: float  # wall time spent in this call (0 for skipped runs)
    returncode: int | None = None
    where: str = ""  # host and rank or thread that ran it


class StudyInterrupted(Exception):
    """SIGTERM or SIGINT reached the study; its runs were stopped and waited for."""

    def __init__(self, signum: int):
        super().__init__(f"stopped by {signal.Signals(signum).name}")
        self.signum = signum


class StudyLocked(RuntimeError):
    """Another process is running a study in the same folder."""


HEARTBEAT = 10.0  # seconds between rewrites of a running run's lease
LEASE_TIMEOUT_BEATS = 6  # a lease not rewritten for this many heartbeats: its worker is lost


class ScenarioChanged(RuntimeError):
    """A study folder holds runs of a different scenario under the same id."""


def find_compacta(explicit: str | os.PathLike | None = None) -> Path:
    """The compacta executable: --compacta, $COMPACTA, the repository's build/release, any other
    non-sanitizer build, or `compacta` on PATH."""
    if explicit:
        p = Path(explicit)
        if not p.is_file():
            raise FileNotFoundError(f"compacta executable not found: {p}")
        return p.resolve()
    env = os.environ.get("COMPACTA")
    if env:
        return find_compacta(env)
    repo = Path(__file__).resolve().parents[2]
    candidates = [repo / "build" / "release" / "apps" / "compacta"]
    others = [
        p for p in (repo / "build").glob("*/apps/compacta") if "asan" not in p.parent.parent.name
    ]
    candidates += sorted(others, key=lambda p: p.stat().st_mtime, reverse=True)
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    which = shutil.which("compacta")
    if which:
        return Path(which)
    raise FileNotFoundError(
        "no compacta executable: build it (cmake --build build/release --target compacta) "
        "or pass --compacta PATH"
    )


def read_status(run_dir: Path) -> str:
    """Status in run_dir/summary.json, "missing" when there is none or it cannot be read."""
    path = Path(run_dir) / "summary.json"
    try:
        return str(json.loads(path.read_text())["status"])
    except (OSError, ValueError, KeyError, TypeError):
        return "missing"


def run_state(run_dir: Path) -> str:
    run_dir = Path(run_dir)
    status = read_status(run_dir)
    if status in DONE_STATUSES:
        return "done"
    if status == "diverged":
        return "diverged"
    if (run_dir / "checkpoint.bin").is_file():
        return "resume"
    return "fresh"


def write_scenarios(study_dir: Path, specs: Iterable[RunSpec], comment: str = "") -> None:
    """Writes DIR/scenarios/<id>.toml. A scenario file that exists with other content while its
    run folder exists means the folder holds another study's run: that is an error, not a
    silent rerun."""
    sdir = Path(study_dir) / "scenarios"
    sdir.mkdir(parents=True, exist_ok=True)
    changed = []
    for spec in specs:
        text = scenario_toml.to_toml(spec.scenario, comment=comment)
        path = sdir / f"{spec.id}.toml"
        run_dir = Path(study_dir) / "runs" / spec.id
        if path.is_file() and path.read_text() != text:
            if run_dir.exists():
                changed.append(spec.id)
                continue
        path.write_text(text)
    if changed:
        raise ScenarioChanged(
            f"{study_dir}: the scenarios of {len(changed)} runs differ from the ones their run "
            f"folders were made with (e.g. {changed[0]}); use another --out (a --quick and a "
            "full study cannot share a folder) or delete those runs"
        )


def _move_aside(path: Path, why: str) -> Path:
    n = 1
    while True:
        target = path.with_name(f"{path.name}.{why}-{n}")
        if not target.exists():
            path.rename(target)
            return target
        n += 1


# --- stopping: signals, children, parent-death ---------------------------------------------

_children: set[subprocess.Popen] = set()
_children_lock = threading.RLock()  # the signal handler takes it too
_stopping = threading.Event()
_stop_signal = {"signum": 0}


def stopping() -> bool:
    return _stopping.is_set()


def _stop_children(sig: int = signal.SIGTERM) -> None:
    """Sends sig to every running compacta child of this process. A child stays in _children
    until it has exited and before it is reaped (_call), so its pid cannot have been reused;
    this never reaps (Popen.send_signal would poll, and steal the exit from the waiting
    thread)."""
    with _children_lock:
        for proc in list(_children):
            try:
                os.kill(proc.pid, sig)
            except OSError:
                pass


def request_stop(signum: int = signal.SIGTERM) -> None:
    """Stops this process's runs: no new child starts, running ones get SIGTERM."""
    _stop_signal["signum"] = _stop_signal["signum"] or signum
    _stopping.set()
    _stop_children(signal.SIGTERM)


def _on_signal(signum, frame):  # noqa: ARG001 (signal handler signature)
    first = not _stopping.is_set()
    request_stop(signum)
    if first:  # a second signal while the study waits for its children changes nothing
        raise StudyInterrupted(signum)


def install_stop_handlers() -> None:
    """SIGTERM and SIGINT stop the study (request_stop) and raise StudyInterrupted in the main
    thread; the executors wait for their children before it leaves them."""
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, _on_signal)


def reset_stop() -> None:
    """For tests that run several studies in one process."""
    _stopping.clear()
    _stop_signal["signum"] = 0


_SETPRIV = shutil.which("setpriv")


def _child_command(cmd: list[str]) -> list[str]:
    # The child gets SIGTERM when the thread that started it dies (PR_SET_PDEATHSIG), e.g. a
    # worker rank killed with SIGKILL, so that it cannot go on writing its run folder while the
    # next call resumes it.
    if _SETPRIV:
        return [_SETPRIV, "--pdeathsig", "TERM", "--", *cmd]
    return cmd


def _call(cmd: list[str], out, timeout: float | None, lease: "_Lease | None" = None) -> int:
    with _children_lock:
        if _stopping.is_set():
            return -int(signal.SIGTERM)
        proc = subprocess.Popen(
            _child_command(cmd), stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
        )
        try:
            _children.add(proc)
        except BaseException:  # the signal handler ran between Popen and add
            proc.terminate()
            _wait_hard(proc)
            raise
    if lease is not None:
        lease.child(proc.pid)
    try:
        try:
            _wait_exited(proc, timeout)
            cpu = _cpu_seconds(proc.pid)
            with _children_lock:  # exited, not yet reaped: no more signals to it, then reap
                _children.discard(proc)
            rc = proc.wait()
            if cpu is not None:
                out.write(f"\n# cpu {cpu:.3f} s (user + system of this attempt, rc {rc})\n")
            return rc
        except subprocess.TimeoutExpired:
            proc.kill()  # our own child, by its handle
            proc.wait()
            out.write(f"\n# killed after {timeout} s (it can be resumed from its checkpoint)\n")
            return -9
        except BaseException:
            # StudyInterrupted raised by the signal handler in this (main) thread, which has
            # already sent SIGTERM: wait for the child before leaving.
            proc.terminate()
            _wait_hard(proc)
            raise
    finally:
        if lease is not None:
            lease.child(None)
        with _children_lock:
            _children.discard(proc)


def _wait_exited(proc: subprocess.Popen, timeout: float | None) -> None:
    """Waits until the child has exited without reaping it (its CPU time stays readable)."""
    flags = os.WEXITED | os.WNOWAIT
    if timeout is None:
        try:
            os.waitid(os.P_PID, proc.pid, flags)
        except ChildProcessError:  # already reaped (Popen.terminate polls)
            pass
        return
    end = time.monotonic() + timeout
    while True:
        try:
            if os.waitid(os.P_PID, proc.pid, flags | os.WNOHANG) is not None:
                return
        except ChildProcessError:
            return
        if time.monotonic() > end:
            raise subprocess.TimeoutExpired(proc.args, timeout)
        time.sleep(0.05)


def _cpu_seconds(pid: int) -> float | None:
    """User + system CPU seconds of an exited, not yet reaped child (Linux /proc)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def attempts_cpu_seconds(log: Path) -> float | None:
    """CPU seconds of every attempt of a run from its log ("# cpu" lines), or None when an
    attempt has none (run by an older version, or killed)."""
    try:
        text = Path(log).read_text(errors="replace")
    except OSError:
        return None
    starts = sum(1 for line in text.splitlines() if line.startswith("# ") and ": compacta run" in line)
    cpu = [float(line.split()[2]) for line in text.splitlines() if line.startswith("# cpu ")]
    return sum(cpu) if cpu and len(cpu) == starts else None


def _wait_hard(proc: subprocess.Popen, grace: float = 30.0) -> None:
    try:
        proc.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


# --- leases: where a run is running ---------------------------------------------------------


def where_am_i() -> dict[str, Any]:
    info = {"host": socket.gethostname(), "pid": os.getpid()}
    rank = os.environ.get("OMPI_COMM_WORLD_RANK") or os.environ.get("PMI_RANK")
    if rank is not None:
        info["rank"] = int(rank)
    return info


class _Lease:
    """DIR/leases/<id>.json while a run is running, rewritten every `heartbeat` seconds by a
    thread of the process that runs it (not by compacta): the scheduler takes a lease that
    stops changing for a worker that died."""

    def __init__(self, study_dir: Path, run_id: str, heartbeat: float):
        self.path = Path(study_dir) / "leases" / f"{run_id}.json"
        self.heartbeat = heartbeat
        self.info = {**where_am_i(), "run": run_id, "start": time.time(), "beat": 0,
                     "compacta_pid": None}
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._beat, daemon=True)

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._write()
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        try:
            self.path.unlink()
        except OSError:
            pass
        return False

    def child(self, pid: int | None) -> None:
        with self._lock:
            self.info["compacta_pid"] = pid
        self._write()

    def _write(self) -> None:
        with self._lock:
            self.info["beat"] += 1
            self.info["time"] = time.time()
            text = json.dumps(self.info)
        write_atomically(self.path, text)

    def _beat(self) -> None:
        while not self._stop.wait(self.heartbeat):
            try:
                self._write()
            except OSError:
                pass


def write_atomically(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


# --- one run --------------------------------------------------------------------------------


def execute(
    study_dir: Path,
    spec: RunSpec,
    compacta: Path,
    timeout: float | None = None,
    heartbeat: float = HEARTBEAT,
) -> RunOutcome:
    """Brings one run to an end state (done or diverged): skip, resume or start it. A run whose
    compacta was stopped by a signal (the study interrupted, a timeout) is left as it is, to be
    resumed from its checkpoint."""
    study_dir = Path(study_dir)
    run_dir = study_dir / "runs" / spec.id
    scenario = study_dir / "scenarios" / f"{spec.id}.toml"
    log = study_dir / "logs" / f"{spec.id}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    (study_dir / "runs").mkdir(parents=True, exist_ok=True)
    where = where_am_i()
    where_s = f"{where['host']}" + (f" rank {where['rank']}" if "rank" in where else "")
    state = run_state(run_dir)
    if state in ("done", "diverged"):
        return RunOutcome(spec.id, state, read_status(run_dir), 0.0, where=where_s)
    start = time.monotonic()

    def outcome(rc):
        return RunOutcome(spec.id, state, read_status(run_dir), time.monotonic() - start, rc,
                          where_s)

    with open(log, "a") as out, _Lease(study_dir, spec.id, heartbeat) as lease:
        if _stopping.is_set():
            return outcome(None)
        if state == "resume":
            out.write(f"# {time.ctime()} ({where_s}): compacta run --resume {run_dir}\n")
            out.flush()
            rc = _call([str(compacta), "run", "--resume", str(run_dir)], out, timeout, lease)
            if run_state(run_dir) in ("done", "diverged"):
                return outcome(rc)
            if rc < 0 or _stopping.is_set():
                out.write(f"\n# stopped by signal {-rc}; resumable from its checkpoint\n")
                return outcome(rc)
            moved = _move_aside(run_dir, "unresumable")
            out.write(f"# resume did not finish the run (rc {rc}); moved to {moved}\n")
        elif run_dir.exists() and any(run_dir.iterdir()):
            moved = _move_aside(run_dir, "stale")
            out.write(f"# {run_dir} had no checkpoint and no summary; moved to {moved}\n")
        out.write(f"# {time.ctime()} ({where_s}): compacta run {scenario} --out {run_dir}\n")
        out.flush()
        rc = _call([str(compacta), "run", str(scenario), "--out", str(run_dir)], out, timeout,
                   lease)
        if rc < 0:
            out.write(f"\n# stopped by signal {-rc}; resumable from its checkpoint\n")
    return outcome(rc)


# --- the study folder's lock ---------------------------------------------------------------


class StudyLock:
    """DIR/study.lock, locked (fcntl) while a call runs the study's runs: a second call on the
    same folder, here or on another node of a shared file system that supports locks, is
    refused instead of resuming the same runs twice."""

    def __init__(self, study_dir: Path):
        self.path = Path(study_dir) / "study.lock"
        self.fd = None

    def __enter__(self):
        import fcntl

        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            import errno

            if e.errno in (errno.EACCES, errno.EAGAIN):
                holder = os.pread(fd, 4096, 0).decode(errors="replace").strip()
                os.close(fd)
                raise StudyLocked(
                    f"{self.path.parent} is being run by another call ({holder or 'unknown'}); "
                    "wait for it or stop it (SIGTERM) first"
                ) from None
            print(f"warning: {self.path}: file locks unsupported here ({e}); "
                  "make sure no other call runs this folder", file=sys.stderr)
        os.ftruncate(fd, 0)
        w = where_am_i()
        os.pwrite(fd, f"host {w['host']} pid {w['pid']} since {time.ctime()}\n".encode(), 0)
        self.fd = fd
        # Leases left by a call that died (SIGKILL, node lost) describe no running run.
        shutil.rmtree(self.path.parent / "leases", ignore_errors=True)
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.ftruncate(self.fd, 0)
            os.close(self.fd)  # releases the lock
            self.fd = None
        return False


# --- progress ---------------------------------------------------------------------------------


def _run_cpu_seconds(run_dir: Path) -> float:
    """CPU seconds of a finished run: from its log's "# cpu" lines when every attempt has one,
    else compacta's own wall time (summary.json, summed over resumes; one core per run, more
    than the CPU time on a loaded machine)."""
    run_dir = Path(run_dir)
    cpu = attempts_cpu_seconds(run_dir.parent.parent / "logs" / f"{run_dir.name}.log")
    if cpu is not None:
        return cpu
    try:
        return float(json.loads((Path(run_dir) / "summary.json").read_text())["wall_time_s"])
    except (OSError, ValueError, KeyError, TypeError):
        return 0.0


class Progress:
    """Runs done / running / left, core-hours used and an estimate of those left, printed and
    written to DIR/status.json and DIR/status.txt. The estimate scales the runs' relative cost
    (RunSpec.cost) by the measured seconds per unit cost of the runs finished so far."""

    def __init__(self, study_dir: Path, specs: list[RunSpec], slots: int, executor: str,
                 say: Callable[[str], None], interval: float = 60.0):
        self.dir = Path(study_dir)
        self.specs = {s.id: s for s in specs}
        self.slots = slots
        self.executor = executor
        self.say = say
        self.interval = interval
        self.t0 = time.monotonic()
        self.started_at = time.time()
        self.cpu_before = 0.0  # seconds of the runs done before this call
        self.done: dict[str, float] = {}  # id -> cpu seconds (finished or diverged)
        self.running: dict[str, tuple[float, str]] = {}  # id -> (monotonic start, where)
        self.lost: list[str] = []
        self.failed: list[str] = []
        self.interrupted: list[str] = []
        self.state = "running"
        self._last_print = 0.0
        for s in specs:
            if run_state(self.dir / "runs" / s.id) in ("done", "diverged"):
                self.done[s.id] = _run_cpu_seconds(self.dir / "runs" / s.id)

    def start(self, spec_id: str, where: str = "") -> None:
        self.running[spec_id] = (time.monotonic(), where)

    def end(self, o: RunOutcome) -> None:
        self.running.pop(o.id, None)
        if o.status in DONE_STATUSES or o.status == "diverged":
            self.done[o.id] = _run_cpu_seconds(self.dir / "runs" / o.id)
        elif o.status == "lost":
            self.lost.append(o.id)
        elif _stopping.is_set() or (o.returncode is not None and o.returncode < 0):
            self.interrupted.append(o.id)
        else:
            self.failed.append(o.id)

    def numbers(self) -> dict[str, Any]:
        now = time.monotonic()
        used = sum(self.done.values()) + sum(now - t for t, _ in self.running.values())
        done_cost = sum(self.specs[i].cost for i in self.done if i in self.specs)
        done_cpu = sum(self.done.values())
        left_ids = [i for i in self.specs if i not in self.done and i not in self.running]
        per_cost = done_cpu / done_cost if done_cost > 0 and done_cpu > 0 else None
        estimate = None
        if per_cost is not None:
            estimate = sum(self.specs[i].cost for i in left_ids) * per_cost + sum(
                max(0.0, self.specs[i].cost * per_cost - (now - t))
                for i, (t, _) in self.running.items()
            )
        return {
            "state": self.state,
            "executor": self.executor,
            "slots": self.slots,
            "runs": len(self.specs),
            "done": len(self.done),
            "running": len(self.running),
            "left": len(left_ids),
            "lost": list(self.lost),
            "failed": list(self.failed),
            "interrupted": list(self.interrupted),
            "cpu_hours_used": used / 3600.0,
            "cpu_hours_left_estimate": None if estimate is None else estimate / 3600.0,
            "wall_hours_left_estimate": None if estimate is None
            else estimate / 3600.0 / max(1, self.slots),
            "elapsed_s": now - self.t0,
            "started": time.ctime(self.started_at),
            "updated": time.ctime(),
            "running_runs": {i: {"where": _lease_where(self.dir, i).strip(" ()") or w,
                                 "seconds": now - t}
                             for i, (t, w) in sorted(self.running.items())},
        }

    def line(self, n: dict[str, Any]) -> str:
        est = ("estimate after the first finished run" if n["cpu_hours_left_estimate"] is None
               else f"~{_hours(n['cpu_hours_left_estimate'], 'core-')} left "
                    f"(~{_hours(n['wall_hours_left_estimate'])} on {n['slots']} slots)")
        extra = "".join(f", {len(n[k])} {k}" for k in ("lost", "failed", "interrupted") if n[k])
        return (f"progress: {n['done']}/{n['runs']} done, {n['running']} running, {n['left']} "
                f"left{extra}; {_hours(n['cpu_hours_used'], 'core-')} used, {est}")

    def update(self, force: bool = False) -> None:
        n = self.numbers()
        line = self.line(n)
        try:
            write_atomically(self.dir / "status.json", json.dumps(n, indent=1) + "\n")
            running = "".join(f"  {i}: {r['where']}, {r['seconds']:.0f} s\n"
                              for i, r in n["running_runs"].items())
            lost = "".join(f"  lost: {i} (its worker died; resumed by the next call)\n"
                           for i in n["lost"])
            write_atomically(self.dir / "status.txt",
                             f"{n['updated']} ({n['state']}, {n['executor']}, started "
                             f"{n['started']})\n{line}\n{running}{lost}")
        except OSError:
            pass
        now = time.monotonic()
        if force or now - self._last_print >= self.interval:
            self._last_print = now
            self.say("  " + line)


def _hours(h: float, unit: str = "") -> str:
    if h >= 1.0:
        return f"{h:.1f} {unit}h"
    if h * 60 >= 1.0:
        return f"{h * 60:.1f} {unit}min"
    return f"{h * 3600:.0f} {unit}s"


# --- the scheduler both executors use ---------------------------------------------------------


class Backend:
    """Where runs go: `slots` runs at a time through submit(spec) -> Future[RunOutcome]."""

    name = "local"
    slots = 1

    def submit(self, spec: RunSpec) -> Future:
        raise NotImplementedError

    def where(self, future: Future) -> str:
        return ""


def schedule(
    study_dir: Path,
    specs: list[RunSpec],
    backends: list[Backend],
    log: Callable[[str], None] | None = None,
    heartbeat: float = HEARTBEAT,
    lease_timeout: float | None = None,
    status_interval: float = 60.0,
) -> dict[str, RunOutcome]:
    """Hands the runs that are not done to the backends' free slots, most expensive first, and
    waits for them; returns the outcomes by id. A run whose lease (DIR/leases/<id>.json) has not
    been rewritten for lease_timeout seconds is declared lost (status "lost"), and its slot with
    it: its worker died; the run stays resumable from its checkpoint. StudyInterrupted (a
    signal) is raised after every local child has been waited for."""
    study_dir = Path(study_dir)
    say = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    lease_timeout = lease_timeout or LEASE_TIMEOUT_BEATS * heartbeat
    order = sorted(specs, key=lambda s: -s.cost)
    todo = [s for s in order if run_state(study_dir / "runs" / s.id) not in ("done", "diverged")]
    slots = sum(b.slots for b in backends)
    names = "+".join(f"{b.name}×{b.slots}" for b in backends)
    progress = Progress(study_dir, specs, slots, names, say, status_interval)
    say(f"{study_dir}: {len(specs)} runs, {len(specs) - len(todo)} already done, "
        f"{len(todo)} to run on {slots} slots ({names})")
    todo_ids = {s.id for s in todo}
    outcomes = {}
    for s in order:
        if s.id not in todo_ids:
            run_dir = study_dir / "runs" / s.id
            outcomes[s.id] = RunOutcome(s.id, run_state(run_dir), read_status(run_dir), 0.0)
    pending = deque(todo)
    free = {id(b): b.slots for b in backends}
    running: dict[Future, tuple[RunSpec, Backend, float]] = {}
    beats: dict[str, tuple[int | None, float]] = {}  # id -> (lease mtime_ns, when it changed)
    count = {"n": len(outcomes)}

    def finished(o: RunOutcome) -> None:
        outcomes[o.id] = o
        count["n"] += 1
        progress.end(o)
        verb = {"resume": "resumed", "fresh": "ran"}.get(o.state_before, o.state_before)
        if o.status == "lost":
            verb = "lost"
        where = f" on {o.where}" if o.where else ""
        say(f"  [{count['n']}/{len(specs)}] {verb} {o.id}{where}: {o.status} ({o.seconds:.1f} s)")
        progress.update()

    def last_beat(spec: RunSpec, submitted: float) -> float:
        """When (this process's clock) the run's lease last changed: no clock is compared
        across nodes."""
        try:
            key = (study_dir / "leases" / f"{spec.id}.json").stat().st_mtime_ns
        except OSError:
            key = None
        old = beats.get(spec.id)
        if old is None:
            beats[spec.id] = (key, submitted if key is None else time.monotonic())
        elif key is not None and key != old[0]:
            beats[spec.id] = (key, time.monotonic())
        return beats[spec.id][1]

    try:
        progress.update(force=True)
        while pending or running:
            for b in backends:
                while pending and free[id(b)] > 0:
                    spec = pending.popleft()
                    f = b.submit(spec)
                    free[id(b)] -= 1
                    running[f] = (spec, b, time.monotonic())
                    progress.start(spec.id, b.name)
                    progress.update()
            if not running:
                break  # every slot lost
            done, _ = wait(list(running), timeout=min(heartbeat, 5.0), return_when=FIRST_COMPLETED)
            for f in done:
                spec, b, t = running.pop(f)
                free[id(b)] += 1
                beats.pop(spec.id, None)
                try:
                    o = f.result()
                except StudyInterrupted:
                    raise
                except Exception as e:  # noqa: BLE001 (a worker's error ends only its run)
                    say(f"  {spec.id}: the executor failed: {type(e).__name__}: {e}")
                    o = RunOutcome(spec.id, "fresh", "missing", time.monotonic() - t)
                finished(o)
            now = time.monotonic()
            for f, (spec, b, t) in list(running.items()):
                if not getattr(b, "can_lose", False):
                    continue
                last = last_beat(spec, t)
                if now - last > lease_timeout:
                    running.pop(f)  # its slot goes with its worker
                    beats.pop(spec.id, None)
                    where = _lease_where(study_dir, spec.id)
                    say(f"  lost {spec.id}{where}: no heartbeat for {now - last:.0f} s, its "
                        "worker died; the next call resumes it from its checkpoint")
                    finished(RunOutcome(spec.id, "resume", "lost", now - t,
                                        where=where.strip(" ()")))
            progress.update()
    except StudyInterrupted:
        progress.state = "interrupted"
        for f, (spec, _, _) in running.items():
            f.cancel()
            progress.running.pop(spec.id, None)
            progress.interrupted.append(spec.id)
        progress.update(force=True)
        raise
    progress.state = "stopped (lost workers)" if progress.lost else "finished"
    if pending:
        say(f"  {len(pending)} runs not started: no worker left")
    progress.update(force=True)
    return outcomes


def _lease_where(study_dir: Path, run_id: str) -> str:
    try:
        info = json.loads((Path(study_dir) / "leases" / f"{run_id}.json").read_text())
    except (OSError, ValueError):
        return ""
    rank = f" rank {info['rank']}" if "rank" in info else ""
    return f" ({info.get('host', '?')}{rank}, pid {info.get('pid', '?')})"


class LocalBackend(Backend):
    """`jobs` threads of this process, each waiting on one compacta child."""

    name = "local"

    def __init__(self, study_dir: Path, compacta: Path, jobs: int, timeout: float | None,
                 heartbeat: float):
        self.slots = jobs
        self.args = (Path(study_dir), compacta, timeout, heartbeat)
        self.pool = ThreadPoolExecutor(max_workers=jobs)

    def submit(self, spec: RunSpec) -> Future:
        d, exe, timeout, heartbeat = self.args
        return self.pool.submit(execute, d, spec, exe, timeout, heartbeat)

    def close(self) -> None:
        """Waits for the threads; after request_stop they end with their children."""
        self.pool.shutdown(wait=True, cancel_futures=True)


def run_all(
    study_dir: Path,
    specs: list[RunSpec],
    compacta: Path,
    jobs: int | None = None,
    timeout: float | None = None,
    log: Callable[[str], None] | None = None,
    heartbeat: float = HEARTBEAT,
) -> dict[str, RunOutcome]:
    """Runs every spec on this machine (most expensive first) with `jobs` runs at a time;
    returns the outcomes by id. A signal (install_stop_handlers) or Ctrl-C stops the running
    children and waits for them; their checkpoints let the next call resume them."""
    jobs = max(1, jobs or os.cpu_count() or 1)
    local = LocalBackend(study_dir, compacta, jobs, timeout, heartbeat)
    with StudyLock(study_dir):
        try:
            return schedule(study_dir, specs, [local], log, heartbeat)
        except BaseException as e:
            request_stop(getattr(e, "signum", signal.SIGINT))
            raise
        finally:
            local.close()
