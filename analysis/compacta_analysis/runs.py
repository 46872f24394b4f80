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
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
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
    status: str  # status of summary.json afterwards, or "missing"
    seconds: float  # wall time spent in this call (0 for skipped runs)
    returncode: int | None = None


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


def execute(
    study_dir: Path, spec: RunSpec, compacta: Path, timeout: float | None = None
) -> RunOutcome:
    """Brings one run to an end state (done or diverged): skip, resume or start it."""
    study_dir = Path(study_dir)
    run_dir = study_dir / "runs" / spec.id
    scenario = study_dir / "scenarios" / f"{spec.id}.toml"
    log = study_dir / "logs" / f"{spec.id}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    (study_dir / "runs").mkdir(parents=True, exist_ok=True)
    state = run_state(run_dir)
    if state in ("done", "diverged"):
        return RunOutcome(spec.id, state, read_status(run_dir), 0.0)
    start = time.monotonic()
    rc = None
    with open(log, "a") as out:
        if state == "resume":
            out.write(f"# {time.ctime()}: compacta run --resume {run_dir}\n")
            out.flush()
            rc = _call([str(compacta), "run", "--resume", str(run_dir)], out, timeout)
            if run_state(run_dir) in ("done", "diverged"):
                return RunOutcome(spec.id, state, read_status(run_dir), time.monotonic() - start, rc)
            moved = _move_aside(run_dir, "unresumable")
            out.write(f"# resume did not finish the run (rc {rc}); moved to {moved}\n")
        elif run_dir.exists() and any(run_dir.iterdir()):
            moved = _move_aside(run_dir, "stale")
            out.write(f"# {run_dir} had no checkpoint and no summary; moved to {moved}\n")
        out.write(f"# {time.ctime()}: compacta run {scenario} --out {run_dir}\n")
        out.flush()
        rc = _call([str(compacta), "run", str(scenario), "--out", str(run_dir)], out, timeout)
    return RunOutcome(spec.id, state, read_status(run_dir), time.monotonic() - start, rc)


_children: set[subprocess.Popen] = set()
_children_lock = threading.Lock()


def _call(cmd: list[str], out, timeout: float | None) -> int:
    proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    with _children_lock:
        _children.add(proc)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()  # our own child, by its handle
        proc.wait()
        out.write(f"\n# killed after {timeout} s (it can be resumed from its checkpoint)\n")
        return -9
    finally:
        with _children_lock:
            _children.discard(proc)


def _stop_children() -> None:
    with _children_lock:
        for proc in list(_children):
            if proc.poll() is None:
                proc.terminate()


def run_all(
    study_dir: Path,
    specs: list[RunSpec],
    compacta: Path,
    jobs: int | None = None,
    timeout: float | None = None,
    log: Callable[[str], None] | None = None,
) -> dict[str, RunOutcome]:
    """Runs every spec (most expensive first) with `jobs` runs at a time; returns the outcomes
    by id. Interrupting (Ctrl-C) stops the running children; their checkpoints let the next
    call resume them."""
    study_dir = Path(study_dir)
    jobs = max(1, jobs or os.cpu_count() or 1)
    say = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    order = sorted(specs, key=lambda s: -s.cost)
    todo = [s for s in order if run_state(study_dir / "runs" / s.id) not in ("done", "diverged")]
    say(
        f"{study_dir}: {len(specs)} runs, {len(specs) - len(todo)} already done, "
        f"{len(todo)} to run with {jobs} jobs"
    )
    outcomes: dict[str, RunOutcome] = {}
    counter = {"n": 0}
    lock = threading.Lock()

    def one(spec: RunSpec) -> RunOutcome:
        o = execute(study_dir, spec, compacta, timeout)
        with lock:
            counter["n"] += 1
            if o.state_before not in ("done", "diverged"):
                verb = "resumed" if o.state_before == "resume" else "ran"
                say(f"  [{counter['n']}/{len(specs)}] {verb} {o.id}: {o.status} ({o.seconds:.1f} s)")
        return o

    pool = ThreadPoolExecutor(max_workers=jobs)
    try:
        for o in pool.map(one, order):
            outcomes[o.id] = o
    except KeyboardInterrupt:
        _stop_children()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
    return outcomes
