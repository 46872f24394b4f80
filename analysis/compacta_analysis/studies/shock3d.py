"""Shock compaction of 3D ballistic deposits of spheres (issue 14, point 6; paper Sec. 3, Eq. 4).

The 3D counterpart of the shock study: per packing (seed) a V_min run (ν_max), shocks at σ̃ =
σ r²/F_c log-spaced across the crossover (10⁻⁴…10², 2 per decade: the loose 3D deposits, ν_0 ≈
0.11, are compacted to Ẽ < Ẽ_0/2 already at σ̃ = 10⁻², so the plateau lies below) and the σ̃ → ∞ limit; Ẽ(σ̃) =
ν_max/ν − 1 (Eq. 2), its plateau Ẽ_0 and β of Ẽ ~ σ̃^(−β) above the crossover (Eq. 4) by the
2D study's fit (fits.fit_above_crossover, shock.combined_beta: mean over seeds ± standard error
⊕ fit-range spread). The planning, the curves, the fits, the report and the figures are the
shock study's (shock.packing_specs, shock.analyse); this module adds the 3D packing and a
convergence check.

Numerics: Δt(σ̃) = common.time_step(σ̃, DT0_3D), a quarter of the 2D studies' step (the V_min run
likewise SLOW_DT/4), ε = 10⁻³ (the scenario default), rest rule and time limits as in 2D. At the
2D step the 3D shocks were not converged (Δt/4 raised ν by 0.004 at σ̃ = 0.1 and 10, while Δt/4
and Δt/8 agree within 0.001: docs/studies.md "3D time step"). Convergence is checked at σ̃ =
10⁻¹ and 10 (on both sides of the crossover) by repeating every seed's shock with Δt/2, ε/10 and
ε/100: the mean change of ν, paired by seed, must be within two standard errors or within the
seed-to-seed standard deviation of ν (convergence_checks). The same shock with another sweep
order (solver.seed) gives the scatter of the trajectory itself; as a run of the default
numerics it joins the reference (default_ensemble).

Physics: μ = 0.3, μ_r = μ_o = 1 under the neck law (common.MU_O_3D), F_c = 1, d_c = 10⁻³ r.
"""

from __future__ import annotations

import math

import numpy as np

from .. import fits, scenario_toml
from ..report import Claim, fmt
from ..runs import RunSpec
from . import common, shock

SYSTEM = shock.System("3D", 400, 1.0, 0.5)
QUICK_SYSTEM = shock.System("3D", 40, 1.0, 0.5)
CONVERGENCE_STRESSES = [0.1, 10.0]
# (variant name, factor on Δt, factor on ε, solver.seed offset): the numerics tightened, and
# ("order") the same numerics with another sweep order, the trajectory's own scatter that a
# paired change of the numerics is to be read against.
VARIANTS = [("dt0.5", 0.5, 1.0, 0), ("eps0.1", 1.0, 0.1, 0), ("eps0.01", 1.0, 0.01, 0),
            ("order", 1.0, 1.0, 1000)]
DT0 = common.DT0_3D  # shock Δt at σ̃ = 1 [time]
VMIN_DT = common.SLOW_DT * common.DT_FACTOR_3D  # Δt of the V_min runs [time]


def time_step(sigma: float) -> float:
    """The 3D shock Δt at σ̃: the 2D rule (common.time_step) with a quarter of its step."""
    return common.time_step(sigma, DT0)


PAPER_BETA = "β ≈ 3/4 (2D; Eq. 20 with the 3D experiments' α ≈ 1/2 gives 3/4 too)"


def plan(quick: bool, demo: bool = False) -> shock.Plan:  # noqa: ARG001 (no demo size)
    """Full: N = 400 spheres, L_y/L_x = L_z/L_x = 1, M_p = 0.5 M, seeds 1-5, σ̃ = 10⁻⁴…10² at 2
    per decade, with the convergence variants 115 runs (1.2 core-hours on this machine);
    quick: N = 40, 2 seeds, 10⁻²…10², 1 per decade."""
    sy = QUICK_SYSTEM if quick else SYSTEM
    seeds = [1, 2] if quick else [1, 2, 3, 4, 5]
    stresses = common.log_spaced(-2, 2, 1) if quick else common.log_spaced(-4, 2, 2)
    h = common.deposit_height(sy.count, sy.aspect_ratio, dimension=3)
    tmax = max(300.0, 15.0 * h) if quick else 40.0 * h
    specs = []
    for seed in seeds:
        packing = common.ballistic(sy.count, sy.aspect_ratio, seed, sy.mass_ratio, dimension=3)
        specs += shock.packing_specs(sy, seed, packing, stresses, tmax, DT0, VMIN_DT)
        specs += convergence_specs(sy, seed, packing, tmax)
    return shock.Plan([sy], seeds, stresses, {sy.name: tmax}, specs)


def convergence_specs(sy: shock.System, seed: int, packing: dict, tmax: float) -> list[RunSpec]:
    """The shocks at CONVERGENCE_STRESSES again with Δt/2, ε/10, ε/100 and another sweep order."""
    out = []
    for s, (name, fdt, feps, dseed) in [(s, v) for s in CONVERGENCE_STRESSES for v in VARIANTS]:
        sc = scenario_toml.merge(
            common.shock(packing, s, tmax, DT0),
            {"solver": {"time_step": fdt * time_step(s),
                        "tolerance": feps * common.TOLERANCE,
                        **({"seed": seed + dseed} if dseed else {})}})
        out.append(RunSpec(f"{sy.name}_s{seed}_{common.sigma_id(s)}_{name}", sc,
                           cost=sy.count * (1 + 0.3 * abs(math.log10(s))) / (fdt * feps**0.3),
                           meta={"system": sy.name, "seed": seed, "kind": "convergence",
                                 "sigma": s, "variant": name}))
    return out


def paired_change(base: dict[int, float], other: dict[int, float]) -> dict[str, float]:
    """Change of ν from the default numerics to a variant, paired by seed (same packing): mean ±
    standard error of the differences, their largest magnitude, and the seed-to-seed standard
    deviation of ν at the default numerics. `converged`: the ensemble mean of the change is
    within two of its standard errors or within the seed sd of ν (no change detectable, or one
    smaller than a change of packing). The largest single change is reported, not judged: one
    run of a jammed packing moves with the sweep order (at σ̃ = 10 another solver.seed alone
    moved single runs by up to 0.009 in ν, more than twice the seed sd), so only ensemble means
    are evidence (docs/studies.md "3D studies")."""
    seeds = sorted(set(base) & set(other))
    d = [other[k] - base[k] for k in seeds]
    mean, sd, sem = fits.mean_sd_sem(d)
    _, seed_sd, _ = fits.mean_sd_sem([base[k] for k in sorted(base)])
    worst = max((abs(x) for x in d), default=math.nan)
    bound = max(seed_sd, 2 * sem if np.isfinite(sem) else 0.0)
    ok = bool(d) and np.isfinite(seed_sd) and abs(mean) <= bound
    return {"pairs": len(d), "change": mean, "change_sem": sem, "change_max": worst,
            "seed_sd": seed_sd, "converged": ok}


def default_ensemble(default: dict[int, float], order: dict[int, float]) -> dict[int, float]:
    """ν at the default numerics per seed, averaged over the sweep orders run (the default
    solver.seed and, where it was run, the "order" variant's): the reference that the tightened
    numerics are compared with, as both orders are runs of the default numerics."""
    return {k: (v + order[k]) / 2 if k in order else v for k, v in default.items()}


def relative_change_E(base: dict[int, float], other: dict[int, float],
                      nu_max: dict[int, float]) -> tuple[float, float]:
    """Mean ± s.e. over seeds of Ẽ_variant/Ẽ_default − 1 (Ẽ = ν_max/ν − 1 with the seed's own
    ν_max): what a change of ν means for the quantity that β is fitted to."""
    seeds = sorted(set(base) & set(other) & set(nu_max))
    r = [(nu_max[k] / other[k] - 1) / (nu_max[k] / base[k] - 1) - 1 for k in seeds]
    m, _, sem = fits.mean_sd_sem(r)
    return m, sem


def convergence_checks(loaded: dict[str, common.Run], p: shock.Plan) -> list[dict]:
    """One paired_change per (convergence stress, variant), with the relative change of Ẽ."""
    sy = p.systems[0]
    nu_max = {k: float(r.summary["final"].get("nu_max") or r.nu) for k in p.seeds
              if (r := loaded.get(f"{sy.name}_s{k}_vmin")) is not None}
    rows = []
    for s in CONVERGENCE_STRESSES:
        sid = common.sigma_id(s)
        default = {k: loaded[i].nu for k in p.seeds
                   if (i := f"{sy.name}_s{k}_{sid}") in loaded}
        runs = {name: {k: loaded[i].nu for k in p.seeds
                       if (i := f"{sy.name}_s{k}_{sid}_{name}") in loaded}
                for name, *_ in VARIANTS}
        pooled = default_ensemble(default, runs.get("order", {}))
        for name, fdt, feps, _ in VARIANTS:
            other = runs[name]
            # The order variant against the default run: the trajectory's own scatter.
            base = default if name == "order" else pooled
            rel, rel_sem = relative_change_E(base, other, nu_max)
            rows.append({"sigma": s, "variant": name, "dt": fdt * time_step(s),
                         "eps": feps * common.TOLERANCE, **paired_change(base, other),
                         "E_relative_change": rel, "E_relative_change_sem": rel_sem})
    return rows


def add_convergence(rep, summary: dict, loaded: dict[str, common.Run], p: shock.Plan) -> None:
    """Report section and claim of the Δt/2, ε/10, ε/100 check (shock.analyse's `extra` hook);
    the sweep-order variant is reported beside them, not judged: it is the scale of a
    trajectory's scatter, not a change of the numerics."""
    rows = convergence_checks(loaded, p)
    summary["convergence"] = rows
    rep.add("## Convergence (Δt/2, ε/10, ε/100)", "",
            "Each seed's shock at the stresses below repeated with half the time step, with a "
            "tenth and a hundredth of the tolerance, and (order) with the default numerics but "
            "another sweep order (solver.seed = seed + 1000). Change of ν paired by seed (mean ± "
            "s.e., largest) from the default numerics averaged over both sweep orders (order: "
            "from the default run, the scatter of a trajectory), against the seed-to-seed "
            "standard deviation of ν at the default numerics. Converged: the mean change within "
            "2 s.e. or within the seed sd; the largest single change is not judged (one run "
            "moves with the sweep order).", "")
    rep.table(["σ̃", "variant", "Δt", "ε", "seeds", "Δν (mean ± s.e.)", "max |Δν|",
               "seed sd of ν", "converged (mean)", "Ẽ_variant/Ẽ − 1"],
              [[f"{r['sigma']:g}", r["variant"], f"{r['dt']:.3g}", f"{r['eps']:g}", r["pairs"],
                fmt(r["change"], r["change_sem"]), f"{r['change_max']:.2g}",
                f"{r['seed_sd']:.2g}", "yes" if r["converged"] else "no",
                fmt(r["E_relative_change"], r["E_relative_change_sem"])] for r in rows])
    measured = [r for r in rows if r["pairs"] and r["variant"] != "order"]
    worst = max(measured, key=lambda r: abs(r["change"]), default=None)
    rep.claim(Claim(
        "3D shocks converged in Δt and ε (PHYSICS.md §5)", "required",
        (f"largest mean Δν {fmt(worst['change'], worst['change_sem'])} ({worst['variant']}, "
         f"σ̃ = {worst['sigma']:g}) against a seed sd of {worst['seed_sd']:.2g}") if worst
        else "n/a",
        "shock3d_fig6",
        ("agrees" if all(r["converged"] for r in measured) else "disagrees") if measured
        else "not measured",
        "converged: |mean Δν| ≤ max(2 s.e., seed sd of ν), from the default numerics over two "
        "sweep orders"))


def run(ctx: common.Context) -> dict:
    p = plan(ctx.quick)
    ctx.execute(p.specs, "shock3d")
    return analyse(ctx, p)


def analyse(ctx: common.Context, p: shock.Plan | None = None) -> dict:
    p = p or plan(ctx.quick)
    return shock.analyse(
        ctx, p, study="shock3d",
        title="Shock compaction of 3D ballistic deposits of spheres (issue 14; paper Eq. 4)",
        paper_beta=PAPER_BETA, extra=add_convergence, stress="σ̃ = σ r²/F_c",
        intro=(f"Spheres, {p.systems[0].label()}, L_z = L_x, seeds {p.seeds}; σ̃ = σ r²/F_c; "
               f"μ = {common.MU:g}, μ_r = μ_o = {common.MU_O_3D:g} ({common.ROLLING_LAW} law); "
               f"max_time {p.max_time[p.systems[0].name]:.0f}."))
