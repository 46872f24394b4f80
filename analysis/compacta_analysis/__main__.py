"""Command line: python3 -m compacta_analysis study NAME --out DIR [options]."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .runs import ScenarioChanged, find_compacta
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
        "--jobs", type=int, default=None, help="runs at a time (default: os.cpu_count())"
    )
    st.add_argument("--compacta", type=Path, default=None, help="compacta executable")
    st.add_argument(
        "--shock", type=Path, default=None, help="folder of a shock study to compare with"
    )
    st.add_argument(
        "--quasistatic", type=Path, default=None, help="folder of a quasistatic study to use"
    )
    st.add_argument(
        "--analyse-only",
        action="store_true",
        help="do not run anything: analyse the runs that are there",
    )
    sub.add_parser("list", help="list the studies")
    args = ap.parse_args(argv)

    if args.command == "list":
        for name in sorted(NAMES):
            doc = (STUDIES[name].__doc__ or "").strip().splitlines()
            print(f"{name:12s} {doc[0] if doc else ''}")
        return 0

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
        options={"shock": args.shock, "quasistatic": args.quasistatic},
        analyse_only=args.analyse_only,
    )
    start = time.monotonic()
    try:
        summary = STUDIES[args.name].run(ctx)
    except ScenarioChanged as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: run the same command again to resume", file=sys.stderr)
        return 130
    elapsed = time.monotonic() - start
    print(f"{args.name}: {ctx.out / 'report.md'} ({elapsed:.0f} s)")
    for key in ("beta", "beta_err", "sigma_crossover", "alpha", "alpha_err", "beta_predicted",
                "sigma_ratio", "sigma_ratio_err"):
        if isinstance(summary, dict) and summary.get(key) is not None:
            print(f"  {key} = {summary[key]:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
