"""The cost model of a study: CPU-seconds per run by N and σ̃, measured on finished runs, and
the wall time a study would take on P cores with the executors' most-expensive-first order.

    PYTHONPATH=analysis /usr/bin/python3 -m compacta_analysis cost DIR [DIR ...] \
        [--study shock] [--nodes 1 4 16] [--cores 64] [--exponent P]

Each finished run of the folders gives (kind, N, σ̃, CPU-seconds): kind is vmin, limit (the
σ̃ → ∞ run, cohesion < 1) or shock; CPU-seconds are user + system time of compacta, summed over its attempts (the "# cpu" lines
that the executors write into logs/<id>.log), or, for runs without them, compacta's wall time
(summary.json wall_time_s, summed over resumes), which on a loaded machine is larger. One core
per run (solver.threads = 1). The model is

    cpu(kind, N, σ̃) = c_kind(σ̃) · N^p

with c taken from the runs of the largest N measured for each kind (the closest to the paper's
sizes; for shocks the largest N with two stresses or more; geometric mean over seeds) and p fitted by least squares within
groups of equal kind and σ̃: on the runs of N ≥ 200 where their N spans 2× (small packings have
a fixed cost that flattens the law), else on all runs where N spans 4×, else p = 2 (steps ∝
height, sweeps and contacts ∝ N); or --exponent. log c_shock is interpolated linearly in log σ̃ between the measured
stresses and held constant beyond them. Small packings (N ≲ 60) are a poor guide to the
exponent: their cost depends more on the aspect ratio and on whether the jammed state keeps
the solver at its sweep cap than on N. The estimate of a study (default: the full
shock study, 620 runs) applies the model to every run of its plan; its wall time on P = nodes ×
cores ranks is the makespan of the runs handed out most expensive first to the first free rank
(the MPI executor: rank 0 runs too), which is at least the longest run.

Everything is recomputed from the folders given, so the table follows the solver as it gets
faster: run a few runs of the new build and call the command again.
"""

from __future__ import annotations

import heapq
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import defaults, runs, scenario_toml


MIN_SPAN = 4.0  # a group of runs fits the exponent if its N spans this factor
N_LARGE = 200  # runs this large fit the exponent on their own if they span 2×


@dataclass
class Sample:
    kind: str
    count: int
    sigma: float
    cpu_s: float
    status: str
    run: str
    measured: str = "cpu"  # cpu: user + system from the log; wall: compacta's wall time


def classify(scenario: dict) -> tuple[str, float]:
    """(kind, σ̃) of a scenario dictionary; keys it leaves out take compacta's defaults."""
    kind = defaults.get(scenario, "protocol.kind")
    sigma = float(defaults.get(scenario, "protocol.stress"))
    if kind == "vmin":
        return "vmin", sigma
    # The σ̃ → ∞ run: a shock with the cohesion below the force unit F_c = 1.
    if kind == "shock" and float(defaults.get(scenario, "particles.cohesion_force")) < 1.0:
        return "limit", sigma
    return kind, sigma


def samples(folders: list[Path]) -> list[Sample]:
    out = []
    for folder in folders:
        for sc in sorted((Path(folder) / "scenarios").glob("*.toml")):
            run_dir = Path(folder) / "runs" / sc.stem
            status = runs.read_status(run_dir)
            if status not in runs.DONE_STATUSES:
                continue
            summary = json.loads((run_dir / "summary.json").read_text())
            kind, sigma = classify(scenario_toml.parse(sc.read_text()))
            cpu = runs.attempts_cpu_seconds(Path(folder) / "logs" / f"{sc.stem}.log")
            measured = "cpu" if cpu is not None else "wall"
            out.append(Sample(kind, int(summary["particles"]), sigma,
                              cpu if cpu is not None else float(summary["wall_time_s"]), status,
                              f"{folder}/{sc.stem}", measured))
    return out


def _group(s: Sample) -> tuple[str, float]:
    return (s.kind, round(math.log10(s.sigma), 2) if s.kind == "shock" else 0.0)


def fit_exponent(data: list[Sample]) -> tuple[float | None, float | None, str]:
    """p, its standard error and the runs it rests on: first from the runs of N ≥ N_LARGE whose
    N spans 2× within a group (the small packings carry a fixed cost that flattens the law),
    else from all runs spanning MIN_SPAN×; (None, None, why) if neither exists."""
    large = [s for s in data if s.count >= N_LARGE]
    p, err = _fit(large, 2.0)
    if p is not None:
        return p, err, f"runs of N ≥ {N_LARGE} spanning ≥ 2× ({_sizes(large)})"
    p, err = _fit(data, MIN_SPAN)
    if p is not None:
        return p, err, f"runs spanning ≥ {MIN_SPAN:g}× ({_sizes(data)})"
    return None, None, f"no kind and σ̃ measured at N spanning {MIN_SPAN:g}× ({_sizes(data)})"


def _sizes(data: list[Sample]) -> str:
    return "N = " + ", ".join(str(n) for n in sorted({s.count for s in data}))


def _fit(data: list[Sample], span: float) -> tuple[float | None, float | None]:
    groups: dict[tuple, list[Sample]] = {}
    for s in data:
        groups.setdefault(_group(s), []).append(s)
    sxy = sxx = 0.0
    resid: list[float] = []
    used = []
    for g in groups.values():
        n = np.log([s.count for s in g])
        if len(g) < 2 or n.max() - n.min() < math.log(span) - 1e-9:
            continue
        y = np.log([max(s.cpu_s, 1e-6) for s in g])
        sxy += float(((n - n.mean()) * (y - y.mean())).sum())
        sxx += float(((n - n.mean()) ** 2).sum())
        used.append((n, y))
    if sxx <= 0:
        return None, None
    p = sxy / sxx
    dof = -len(used)
    for n, y in used:
        a = y.mean() - p * n.mean()
        resid += list(y - a - p * n)
        dof += len(n)
    dof -= 1
    err = math.sqrt(sum(r * r for r in resid) / dof / sxx) if dof > 0 else math.nan
    return p, err


class Model:
    def __init__(self, data: list[Sample], exponent: float | None = None):
        self.data = data
        fitted, self.exponent_err, self.exponent_from = fit_exponent(data)
        self.fitted = fitted
        self.p = exponent if exponent is not None else (fitted if fitted is not None else 2.0)
        groups: dict[tuple, list[Sample]] = {}
        for s in data:
            groups.setdefault(_group(s), []).append(s)
        # Calibrated on the largest N measured for each kind (the closest to the paper's sizes),
        # if that N has runs at two stresses or more (shock); else on every N.
        n_top: dict[str, int] = {}
        for kind in {s.kind for s in data}:
            counts = sorted({s.count for s in data if s.kind == kind}, reverse=True)
            for n in counts:
                stresses = {_group(s)[1] for s in data if s.kind == kind and s.count == n}
                if kind != "shock" or len(stresses) >= 2:
                    n_top[kind] = n
                    break
        self.c, self.n_used = {}, {}
        for g, runs_ in groups.items():
            if g[0] in n_top:
                runs_ = [r for r in runs_ if r.count == n_top[g[0]]]
                if not runs_:
                    continue
            n_max = max(r.count for r in runs_)
            big = [r for r in runs_ if r.count == n_max]
            self.c[g] = float(np.mean([math.log(max(r.cpu_s, 1e-6)) - self.p * math.log(n_max)
                                       for r in big]))
            self.n_used[g] = n_max
        shock = sorted((g[1], v) for g, v in self.c.items() if g[0] == "shock")
        self.shock_x = np.array([x for x, _ in shock])
        self.shock_y = np.array([y for _, y in shock])

    def seconds(self, kind: str, count: int, sigma: float) -> float:
        if kind == "shock" or (kind, 0.0) not in self.c:
            if self.shock_x.size == 0:
                raise ValueError("no finished shock runs to base the model on")
            logc = float(np.interp(math.log10(sigma), self.shock_x, self.shock_y))
        else:
            logc = self.c[(kind, 0.0)]
        return math.exp(logc + self.p * math.log(count))


def makespan(costs: list[float], slots: int) -> float:
    """Wall time of costs handed out largest first to the first free of `slots` ranks."""
    free = [0.0] * max(1, slots)
    for c in sorted(costs, reverse=True):
        t = heapq.heappop(free)
        heapq.heappush(free, t + c)
    return max(free)


def plan_costs(study: str, model: Model) -> list[tuple[str, str, int, float, float]]:
    """(id, kind, N, σ̃, estimated CPU-seconds) for every run of the study's full plan."""
    if study != "shock":
        raise ValueError("the cost command estimates the shock study (its plan has N and σ̃ per run)")
    from .studies import shock

    out = []
    sizes = {sy.name: sy.count for sy in shock.FULL_SYSTEMS}
    for spec in shock.plan(quick=False).specs:
        kind = spec.meta["kind"]
        sigma = spec.meta.get("sigma", 1.0)
        n = sizes[spec.meta["system"]]
        out.append((spec.id, kind, n, sigma, model.seconds(kind, n, sigma)))
    return out


def _h(seconds: float) -> str:
    if seconds >= 86400 * 2:
        return f"{seconds / 86400:.1f} d"
    if seconds >= 3600:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 60:.0f} min"


def main(args) -> str:
    data = samples(args.folders)
    if not data:
        raise SystemExit("no finished runs in " + ", ".join(map(str, args.folders)))
    model = Model(data, args.exponent)
    lines = [f"Cost model from {len(data)} finished runs in " + ", ".join(map(str, args.folders)),
             ""]
    ns = sorted({s.count for s in data})
    if model.fitted is not None:
        err = "" if math.isnan(model.exponent_err) else f" ± {model.exponent_err:.2f}"
        lines.append(f"exponent p (cpu ∝ N^p): fitted {model.fitted:.2f}{err} from the "
                     f"{model.exponent_from}" + ("" if args.exponent is None
                                                else f"; used {args.exponent:g} (--exponent)"))
    else:
        lines.append(f"exponent p: {model.p:g} (assumed: {model.exponent_from})")
    wall = sum(1 for x in data if x.measured == "wall")
    if wall:
        lines += ["", f"{wall} of {len(data)} runs have no CPU time in their logs: their wall "
                  "time is used (larger than the CPU time on a loaded machine)."]
    lines += ["", "Measured CPU-seconds per run (mean over seeds); the model's c = cpu / N^p is "
              "taken from the largest N of each kind (marked *):", "",
              "| kind | σ̃ | N | runs | CPU-s (mean) | c |", "| --- | --- | --- | --- | --- | --- |"]
    table: dict[tuple, list[Sample]] = {}
    for s in data:
        table.setdefault((s.kind, _group(s)[1], s.count), []).append(s)
    for (kind, lg, n), g in sorted(table.items()):
        cpu = float(np.mean([s.cpu_s for s in g]))
        sig = f"10^{lg:+.2f}" if kind == "shock" else "–"
        used = "*" if model.n_used.get(_group(g[0])) == n else ""
        lines.append(f"| {kind} | {sig} | {n} | {len(g)} | {cpu:.3g} | "
                     f"{cpu / n ** model.p:.3g}{used} |")
    plan = plan_costs(args.study, model)
    total = sum(c for *_, c in plan)
    longest = max(plan, key=lambda r: r[-1])
    lines += ["", f"Full {args.study} study: {len(plan)} runs, estimated {total:.3g} CPU-s "
              f"({total / 3600:.3g} core-h); longest run {longest[0]} (N = {longest[2]}) "
              f"{_h(longest[-1])}.", ""]
    by_system: dict[int, float] = {}
    for _, _, n, _, c in plan:
        by_system[n] = by_system.get(n, 0.0) + c
    lines.append("Per system (N): " + ", ".join(f"{n}: {c / 3600:.3g} core-h"
                                              for n, c in sorted(by_system.items())))
    lines += ["", "| nodes | cores | wall time (most expensive first) | bound: CPU / cores |",
              "| --- | --- | --- | --- |"]
    for nodes in args.nodes:
        p = nodes * args.cores
        lines.append(f"| {nodes} | {p} | {_h(makespan([c for *_, c in plan], p))} | "
                     f"{_h(total / p)} |")
    return "\n".join(lines)
