"""Command line: python3 -m compacta_analysis study NAME --out DIR [options]."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import runs
from .runs import ScenarioChanged, StudyInterrupted, StudyLocked, find_compacta
from .studies import NAMES, STUDIES, common


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python3 -m compacta_analysis",
        description="Reproduce the results of 'Compaction of cohesive powders' with compacta.",
    )
    sub = ap.add_subparsers(dest="command", required=True)
    st = sub.add_parser("study", help="plan, run and analyse one study")
    st.add_argument("name", choices=sorted(NAMES), help="which study (see docs/studies.md)")
    st.add_argument("--out", required=True, type=Path, help="study folder")
    st.add_argument("--quick", action="store_true", help="laptop size instead of the paper's")
    st.add_argument(
        "--demo",
        action="store_true",
        help="shock: the paper's smallest system (N = 242), 3 seeds, σ̃ = 10⁻⁴…10³ at 2 per "
        "decade (make demo; ~10 minutes on 2 cores); quasistatic: N = 242, 2 seeds, 17 levels "
        "10⁻⁴…10^1.5 (~3 CPU-minutes); strain: N = 242, 3 seeds, v = 0.1, each also with the "
        "shocks' numerics (Δt = 10⁻², ε = 10⁻³: the paired check); piston: N = 242, 3 seeds, "
        "7 piston masses; crossover: on the shock study's --demo data",
    )
    st.add_argument(
        "--jobs", type=int, default=None, help="runs at a time (default: os.cpu_count())"
    )
    st.add_argument(
        "--executor",
        choices=("local", "mpi"),
        default="local",
        help="local: --jobs runs at a time on this machine; mpi: the ranks of the MPI job "
        "this command was started in (mpiexec --enable-recovery -n N ...; docs/cluster.md)",
    )
    st.add_argument(
        "--heartbeat",
        type=float,
        default=runs.HEARTBEAT,
        help=f"seconds between a running run's lease rewrites (default {runs.HEARTBEAT:g}); "
        f"a run whose lease is {runs.LEASE_TIMEOUT_BEATS} heartbeats old is taken as lost",
    )
    st.add_argument("--compacta", type=Path, default=None, help="compacta executable")
    st.add_argument(
        "--only",
        action="append",
        default=None,
        metavar="GLOB",
        help="run only the runs whose id matches GLOB (repeatable), e.g. 'A_s1_*'; the "
        "analysis uses whatever is in the folder (to split a study or to measure costs)",
    )
    st.add_argument(
        "--shock", type=Path, default=None, help="folder of a shock study to compare with"
    )
    st.add_argument(
        "--quasistatic", type=Path, default=None, help="folder of a quasistatic study to use"
    )
    st.add_argument(
        "--rolling", type=Path, default=None, help="folder of a rolling study to use (crossover)"
    )
    st.add_argument(
        "--analyse-only",
        action="store_true",
        help="do not run anything: analyse the runs that are there",
    )
    sub.add_parser("list", help="list the studies")
    co = sub.add_parser(
        "cost",
        help="the cost model: CPU-seconds per run by N and σ̃ from finished study folders, and "
        "the expected wall time of a study on 1, 4, 16 nodes (docs/cluster.md)",
    )
    co.add_argument("folders", nargs="+", type=Path, help="study folders with finished runs")
    co.add_argument("--study", default="shock", help="the study to estimate (full size)")
    co.add_argument("--nodes", type=int, nargs="+", default=[1, 4, 16])
    co.add_argument("--cores", type=int, default=64, help="cores (ranks) per node")
    co.add_argument("--exponent", type=float, default=None,
                    help="cost ∝ N^exponent (default: fitted, or 2 if N does not vary enough)")
    args = ap.parse_args(argv)

    if args.command == "cost":
        from . import costs

        print(costs.main(args))
        return 0

    if args.command == "list":
        for name in sorted(NAMES):
            doc = (STUDIES[name].__doc__ or "").strip().splitlines()
            print(f"{name:12s} {doc[0] if doc else ''}")
        return 0

    demo_studies = ("shock", "quasistatic", "strain", "piston", "crossover")
    if args.demo and (args.name not in demo_studies or args.quick):
        print("error: --demo is a size of the " + ", ".join(demo_studies)
              + " studies (without --quick)", file=sys.stderr)
        return 2
    try:
        exe = None if args.analyse_only else find_compacta(args.compacta)
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    ctx = common.Context(
        out=args.out.resolve(),
        quick=args.quick,
        jobs=args.jobs,
        compacta=exe,
        options={"shock": args.shock, "quasistatic": args.quasistatic, "rolling": args.rolling,
                 "demo": args.demo},
        analyse_only=args.analyse_only,
        heartbeat=args.heartbeat,
        only=args.only,
    )
    # SIGTERM and SIGINT stop the runs, wait for them and leave (exit 128 + signal).
    runs.install_stop_handlers()
    if args.executor == "mpi" and not args.analyse_only:
        from . import mpi_exec

        with mpi_exec.Session() as session:  # worker ranks serve runs in here and leave
            ctx.mpi = session
            return _study(args, ctx)
    return _study(args, ctx)


def _study(args, ctx) -> int:
    start = time.monotonic()
    try:
        summary = STUDIES[args.name].run(ctx)
    except (ScenarioChanged, StudyLocked) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, StudyInterrupted) as e:
        if ctx.mpi is not None:
            raise  # the MPI session ends the job
        print("interrupted: run the same command again to resume", file=sys.stderr)
        return 128 + getattr(e, "signum", 2)
    elapsed = time.monotonic() - start
    print(f"{args.name}: {ctx.out / 'report.md'} ({elapsed:.0f} s)")
    for key in ("beta", "beta_err", "sigma_crossover", "alpha", "alpha_err", "beta_predicted",
                "sigma_ratio", "sigma_ratio_err"):
        if isinstance(summary, dict) and summary.get(key) is not None:
            print(f"  {key} = {summary[key]:.4g}")
    if ctx.mpi is not None and ctx.mpi.lost:
        print("runs were lost with their workers (DIR/status.txt); the same command resumes "
              "them", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
