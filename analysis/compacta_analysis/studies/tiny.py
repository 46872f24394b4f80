"""Eight short shock compactions, for checking how studies are executed (not a claim of the
paper): the MPI executor must give the bits of the local one, and an interrupted or killed
study must resume to the same bits.

Ballistic deposits of N = 40 disks (L_y/L_x = 2, M_p = 0.5 M), seeds 1 and 2, shocked at
σ̃ = 10⁻², 1, 10², plus a V_min run per seed; about a second each on one core. --quick changes
nothing. summary.json lists, per run, its status, steps, final ν and the SHA-256 of its
series.csv and of its summary.json without the wall time: two study folders hold the same
results exactly when their summary.json files are equal.
"""

from __future__ import annotations

import hashlib
import json

from .. import report as report_mod
from .. import scenario_toml
from ..report import Report
from ..runs import RunSpec
from . import common

COUNT, ASPECT, MASS = 40, 2.0, 0.5
SEEDS = [1, 2]
STRESSES = [1e-2, 1.0, 1e2]
MAX_TIME = 300.0
# The tiny study's own numerics, fixed here so that its runs keep lasting about a second when
# the studies' numerics get faster (the executor tests signal runs while they are going).
TOLERANCE = 1e-4


def time_step(sigma: float) -> float:
    return 5e-3 * min(1.0, sigma**-0.5)


def plan(quick: bool = True) -> list[RunSpec]:  # noqa: ARG001 (one size)
    specs = []
    for seed in SEEDS:
        packing = common.ballistic(COUNT, ASPECT, seed, MASS)
        for s in STRESSES:
            # Low stress creeps longest: the cost is the measured one (≈ steps).
            sc = common.shock(packing, s, MAX_TIME,
                              solver={"tolerance": TOLERANCE, "time_step": time_step(s)})
            specs.append(RunSpec(f"s{seed}_{common.sigma_id(s)}", sc,
                                 cost=COUNT * (1 + 0.3 * abs(s)**-0.1),
                                 meta={"seed": seed, "kind": "shock", "sigma": s}))
        vm = scenario_toml.merge(common.vmin(packing, MAX_TIME),
                                 {"solver": {"tolerance": TOLERANCE, "time_step": 5e-3}})
        specs.append(RunSpec(f"s{seed}_vmin", vm, cost=COUNT * 0.9,
                             meta={"seed": seed, "kind": "vmin"}))
    return specs


def run_digest(run_dir) -> dict:
    """What a run computed, without how long it took."""
    summary = json.loads((run_dir / "summary.json").read_text())
    summary.pop("wall_time_s", None)
    series = (run_dir / "series.csv").read_bytes()
    return {
        "status": summary.get("status"),
        "steps": summary.get("steps"),
        "nu": summary.get("final", {}).get("nu"),
        "series_sha256": hashlib.sha256(series).hexdigest(),
        "summary_sha256": hashlib.sha256(
            json.dumps(summary, sort_keys=True).encode()).hexdigest(),
    }


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "tiny")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    digests = {i: run_digest(r.dir) for i, r in sorted(loaded.items())}
    rep = Report("tiny: eight short shocks (executor check)")
    rep.add("| run | status | steps | ν | series.csv SHA-256 |", "| --- | --- | --- | --- | --- |")
    rep.add(*[f"| {i} | {d['status']} | {d['steps']} | {d['nu']:.6f} | {d['series_sha256'][:16]} |"
              for i, d in digests.items()])
    rep.add("", *[f"- {n}" for n in notes])
    summary = {"study": "tiny", "runs": digests, "missing": sorted(set(s.id for s in specs)
                                                                   - set(digests))}
    report_mod.write(ctx.out, rep, summary)
    return summary
