"""compacta: Contact Dynamics of cohesive powder compaction, from Python.

The engine::

    import compacta
    w = compacta.World(compacta.WorldSettings(time_step=1e-3, gravity=(0.0, -1.0)))
    w.add_wall(point=(0, 0), normal=(0, 1))
    d = w.add_disk(position=(0, 1))
    w.step(100)
    w.positions[d], w.contacts().force_n

The 3D engine (y vertical, vectors as 3-tuples, orientations as quaternions (w, x, y, z))::

    w3 = compacta.World3(compacta.WorldSettings(time_step=1e-3, gravity=(0.0, -1.0)), period_z=0)
    w3.add_plane(point=(0, 0, 0), normal=(0, 1, 0))
    s = w3.add_sphere(position=(0, 1, 0))
    w3.step(100)
    w3.positions[s], [c.force_n for c in w3.contacts()]

The runs (the same code as ``compacta run``, the same bits)::

    s = compacta.load_scenario("examples/shock.toml")   # ScenarioError as `compacta check`
    s["packing.count"] = 30
    r = compacta.run(s, "out/py", on_step=lambda world, step: None)
    r.summary["final"]["nu"], r.series["nu"]

    for world, step in compacta.iter_run(s, "out/py2"):   # one item per step
        ...

Units are the user's; the default r = 1, rho = 1, F_c = 1 (docs/physics.md). docs/python.md
lists the API; every setting's unit, default and range is in its docstring
(``help(compacta.WorldSettings)``) and in ``compacta.engine_settings()`` /
``compacta.scenario_keys()``.
"""

import csv as _csv
import json as _json
import os as _os
import queue as _queue
import threading as _threading

from ._core import *  # noqa: F401,F403
from ._core import (  # noqa: F401
    __version__,
    BALLISTIC_SOLID_FRACTION,
    ContactView3,
    Scenario,
    ScenarioError,
    World3,
    _resume,
    _run,
)

# Exit statuses of `compacta run` (run/runner.hpp).
RUN_OK, RUN_FAILED, RUN_BAD_INPUT, RUN_DIVERGED, RUN_ABORTED = 0, 1, 2, 3, 4
_STATUS_NAMES = {0: "ok", 1: "failed", 2: "bad input", 3: "diverged", 4: "stopped"}


class RunError(RuntimeError):
    """A run that could not start or failed (its message went to stderr, as on the command line)."""

    def __init__(self, status, out):
        super().__init__(f"compacta run into {out}: {_STATUS_NAMES.get(status, status)}")
        self.status = status
        self.out = out


def read_csv(path):
    """A CSV file of a run as a dict of column name -> numpy array (floats)."""
    import numpy as np

    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    data = np.array(body, dtype=float).reshape(len(body), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}


class RunFolder:
    """The outputs of a run folder (docs/formats.md): summary, series, profiles, levels."""

    def __init__(self, out, status=RUN_OK):
        self.out = str(out)
        self.status = status

    def path(self, name):
        return _os.path.join(self.out, name)

    @property
    def summary(self):
        """summary.json as a dict."""
        with open(self.path("summary.json")) as f:
            return _json.load(f)

    @property
    def series(self):
        """series.csv: column -> numpy array."""
        return read_csv(self.path("series.csv"))

    @property
    def profiles(self):
        """profiles.csv: column -> numpy array."""
        return read_csv(self.path("profiles.csv"))

    @property
    def levels(self):
        """levels.csv (quasi-static runs): column -> numpy array."""
        return read_csv(self.path("levels.csv"))

    @property
    def scenario(self):
        """The resolved scenario.toml of the run, as a Scenario."""
        return load_scenario(self.path("scenario.toml"))  # noqa: F405

    def __repr__(self):
        return f"RunFolder({self.out!r}, status={_STATUS_NAMES.get(self.status, self.status)})"


def _as_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(str(scenario))  # noqa: F405


def run(scenario, out, on_step=None, quiet=True):
    """Runs a scenario (a Scenario or a path) into the folder `out`, as `compacta run` does.

    on_step(world, step) is called after every step with the World (to be read only) and a
    RunStep; returning False stops the run there (status RUN_ABORTED, resumable with resume()).
    Raises ScenarioError for a scenario `compacta check` refuses, RunError when the run fails
    to start or fails; returns a RunFolder (status RUN_OK, RUN_DIVERGED or RUN_ABORTED).
    """
    status = _run(_as_scenario(scenario), str(out), on_step, quiet)
    if status in (RUN_FAILED, RUN_BAD_INPUT):
        raise RunError(status, out)
    return RunFolder(out, status)


def resume(out, quiet=True):
    """Continues the interrupted run in folder `out` (`compacta run --resume`)."""
    status = _resume(str(out), quiet)
    if status in (RUN_FAILED, RUN_BAD_INPUT):
        raise RunError(status, out)
    return RunFolder(out, status)


def iter_run(scenario, out, quiet=True):
    """Runs a scenario into `out`, yielding (world, RunStep) after every step.

    The run waits while the loop body runs, so the world may be read there (not changed).
    Leaving the loop early stops the run (resumable). The RunFolder is the generator's return
    value (StopIteration.value) when the loop runs to the end.
    """
    scenario = _as_scenario(scenario)
    to_consumer = _queue.Queue(maxsize=1)
    to_runner = _queue.Queue(maxsize=1)
    done = object()
    outcome = {}

    def on_step(world, step):
        to_consumer.put((world, step))
        return to_runner.get()

    def runner():
        try:
            outcome["status"] = _run(scenario, str(out), on_step, quiet)
        except BaseException as e:  # handed to the consumer
            outcome["error"] = e
        to_consumer.put(done)

    scenario.check()  # refused scenarios raise here, before the thread starts
    thread = _threading.Thread(target=runner, daemon=True)
    thread.start()
    stopped = False
    try:
        while True:
            item = to_consumer.get()
            if item is done:
                break
            yield item
            to_runner.put(True)
    except GeneratorExit:
        stopped = True
        to_runner.put(False)
        to_consumer.get()  # the runner's `done`
        raise
    finally:
        if not stopped:
            thread.join()
    if "error" in outcome:
        raise outcome["error"]
    status = outcome["status"]
    if status in (RUN_FAILED, RUN_BAD_INPUT):
        raise RunError(status, out)
    return RunFolder(out, status)
