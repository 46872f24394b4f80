"""The MPI executor: a study's runs on the ranks of an MPI job (mpi4py.futures, OpenMPI).

    mpiexec --enable-recovery -n N compacta study NAME --executor mpi --out DIR ...

Every rank starts the same command. Rank 0 plans the study, writes the scenarios, hands the
runs out most expensive first (runs.schedule), writes DIR/status.* and analyses the results;
ranks 1…N−1 serve an mpi4py.futures pool (MPICommExecutor) and run one `compacta run` each at a
time; rank 0 also runs one itself in a thread (its scheduling costs next to nothing), so N ranks
run N runs at a time. The study folder, on a file system all ranks share, is the only state: the
same command resumes it, on the cluster or with the local executor, and the other way round.
`python3 -m mpi4py.futures -m compacta_analysis study ... --executor mpi` works too (then the
workers are mpi4py's own servers).

A worker rank that dies (killed, its node lost) costs only its run: with --enable-recovery,
OpenMPI 4 keeps the other ranks going; rank 0 sees that run's lease (DIR/leases/<id>.json,
rewritten every heartbeat by the worker) stop changing, reports the run lost and gives up its
slot. At the end rank 0 writes the report and ends the job with MPI_Abort (an orderly shutdown
would wait for the dead rank for ever); the next call resumes the lost run from its checkpoint.
Without --enable-recovery OpenMPI ends the whole job when a rank dies: the runs in flight are
interrupted and the next call resumes all of them.

SIGTERM (Slurm's time limit, scancel, or mpiexec forwarding a Ctrl-C) reaches every rank: each
stops its compacta child, waits for it and leaves; their runs resume from their checkpoints.
"""

from __future__ import annotations

import os
import signal
import sys
from concurrent.futures import Future
from pathlib import Path

from . import runs

_worker_handlers = {"installed": False}
SHUTDOWN_TIMEOUT = 60.0  # seconds rank 0 waits for the worker ranks to leave


def _worker_signal(signum, frame):  # noqa: ARG001
    runs.request_stop(signum)  # SIGTERM to the child; the rank's _call waits for it
    raise runs.StudyInterrupted(signum)


def remote_execute(study_dir: str, spec: runs.RunSpec, compacta: str, timeout, heartbeat: float):
    """One run on a worker rank (runs.execute). A signal ends the rank once its child is gone."""
    if not _worker_handlers["installed"]:
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, _worker_signal)
        _worker_handlers["installed"] = True
    try:
        return runs.execute(Path(study_dir), spec, Path(compacta), timeout, heartbeat)
    except runs.StudyInterrupted as e:
        _leave(128 + e.signum)


def _leave(code: int) -> None:
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


class MPIBackend(runs.Backend):
    """The worker ranks of an mpi4py.futures pool; runs there can be lost."""

    name = "mpi"
    can_lose = True

    def __init__(self, pool, workers: int, study_dir: Path, compacta: Path, timeout,
                 heartbeat: float):
        self.pool = pool
        self.slots = workers
        self.args = (str(study_dir), str(compacta), timeout, heartbeat)

    def submit(self, spec: runs.RunSpec) -> Future:
        d, exe, timeout, heartbeat = self.args
        return self.pool.submit(remote_execute, d, spec, exe, timeout, heartbeat)


class Session:
    """The MPI job of one call: `with Session() as s:` returns on the worker ranks only when
    the job ends (s.is_root False), and on rank 0 gives s.run_all for the studies."""

    def __init__(self):
        try:
            from mpi4py import MPI
            from mpi4py.futures import MPICommExecutor
        except ImportError as e:  # pragma: no cover (install-deps installs python3-mpi4py)
            raise SystemExit(
                f"--executor mpi needs mpi4py for /usr/bin/python3 (Debian: python3-mpi4py "
                f"openmpi-bin, scripts/install-deps.sh): {e}"
            ) from None
        self.MPI = MPI
        self.comm = MPI.COMM_WORLD
        self._ctx = MPICommExecutor(self.comm, root=0)
        self.pool = None
        self.lost = False
        self.workers = self.comm.Get_size() - 1

    def __enter__(self) -> "Session":
        from mpi4py.futures import _lib  # noqa: PLC0415 (which pool mpi4py gives rank 0)

        shared = _lib.SharedPool is not None
        if shared:
            self.workers = self.comm.Get_size() - 1
        if self.comm.Get_size() < 2 and not shared:
            raise SystemExit(
                "--executor mpi runs under mpiexec with at least 2 ranks, e.g. "
                "mpiexec --enable-recovery -n 64 compacta study NAME --executor mpi --out DIR"
            )
        try:
            self.pool = self._ctx.__enter__()
        except runs.StudyInterrupted as e:  # a worker rank stopped while it waited for work
            _leave(128 + e.signum)
        if self.pool is None:  # a worker rank: the job has ended; exit through MPI_Finalize
            raise SystemExit(0)
        return self

    @property
    def is_root(self) -> bool:
        return self.pool is not None

    def run_all(self, study_dir: Path, specs, compacta: Path, timeout=None, log=None,
                heartbeat: float = runs.HEARTBEAT, local_slot: bool = True):
        """runs.run_all on the worker ranks (and one slot on rank 0)."""
        backends: list[runs.Backend] = [
            MPIBackend(self.pool, self.workers, study_dir, compacta, timeout, heartbeat)
        ]
        local = runs.LocalBackend(study_dir, compacta, 1, timeout, heartbeat) if local_slot else None
        if local:
            local.name = "rank0"
            backends.insert(0, local)
        with runs.StudyLock(study_dir):
            try:
                out = runs.schedule(study_dir, specs, backends, log, heartbeat)
            except BaseException as e:
                runs.request_stop(getattr(e, "signum", signal.SIGTERM))
                if local:
                    local.close()
                raise
            if local:
                local.close()
        if any(o.status == "lost" for o in out.values()):
            self.lost = True
        return out

    def __exit__(self, exc_type, exc, tb):
        if exc_type in (None, SystemExit) and not self.lost:
            # Stops the worker ranks. A rank that died while it waited for work (no run lost)
            # never answers: then the job is ended below.
            import threading

            t = threading.Thread(target=self._ctx.__exit__, args=(None, None, None), daemon=True)
            t.start()
            t.join(SHUTDOWN_TIMEOUT)
            if not t.is_alive():
                return False
            print(f"a worker rank did not answer the shutdown in {SHUTDOWN_TIMEOUT:g} s; "
                  "ending the job", file=sys.stderr)
            exc_type = None
        # A dead or stopped worker never answers the shutdown: end the job here.
        code = 3 if exc_type in (None, SystemExit) else (128 + exc.signum if isinstance(exc, runs.StudyInterrupted)
                                           else 1)
        if exc_type is not None and not isinstance(exc, (runs.StudyInterrupted, SystemExit)):
            import traceback

            traceback.print_exception(exc_type, exc, tb)
        if isinstance(exc, runs.StudyInterrupted):
            print("interrupted: run the same command again to resume", file=sys.stderr)
        sys.stdout.flush()
        sys.stderr.flush()
        self.comm.Abort(code)
        return False
