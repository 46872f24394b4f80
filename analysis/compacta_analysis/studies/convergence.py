"""Convergence in the time step and the solver tolerance (PHYSICS.md §5).

One packing size (N = 242, the paper's system A) is shock-compacted at σ̃ = 10⁻³, 10⁻², 1 and
10² (quick: 10⁻², 1, 10² at N = 60), each with the time step Δt = f · Δt(σ̃) for f = 2, 1, 1/2
(Δt(σ̃) the study rule, common.time_step) and with the tolerance ε = 10⁻³ (the default), 10⁻⁴,
10⁻⁵ at f = 1; a fixed Δt = Δt_0 at the high stress tests the rule itself. Small packings react
to any change of the numerics like to a change of seed, so every setting is run for several
seeds and the changes are paired by seed. ν_max comes from one V_min run per seed at the
default settings; the V_min run itself is repeated at Δt/2 and ε/100.
"""

from __future__ import annotations

import math

import numpy as np

from .. import fits, plots, scenario_toml
from .. import report as report_mod
from ..report import Claim, Report, fmt
from ..runs import RunSpec
from . import common


def settings(quick: bool) -> dict:
    return {
        "count": 60 if quick else 242,
        "aspect_ratio": 1.0,
        "mass_ratio": 0.5,
        "seeds": [1, 2, 3] if quick else [1, 2, 3, 4, 5],
        "stresses": [1e-2, 1.0, 100.0] if quick else [1e-3, 1e-2, 1.0, 100.0],
        "dt_factors": [2.0, 1.0, 0.5],
        "tolerances": [1e-3, 1e-4, 1e-5],
    }


def _variants(s):
    """(name, σ̃, Δt, ε) of every setting."""
    out = []
    for x in s["stresses"]:
        for f in s["dt_factors"]:
            out.append((f"{common.sigma_id(x)}_dt{f:g}", x, f * common.time_step(x), common.TOLERANCE))
        for e in s["tolerances"]:
            if e != common.TOLERANCE:
                out.append((f"{common.sigma_id(x)}_eps{e:g}", x, common.time_step(x), e))
    hi = max(s["stresses"])
    out.append((f"{common.sigma_id(hi)}_dtfixed", hi, common.DT0, common.TOLERANCE))
    return out


def plan(quick: bool) -> list[RunSpec]:
    s = settings(quick)
    specs = []
    h = common.deposit_height(s["count"], s["aspect_ratio"])
    tmax = 1500.0 if quick else 40 * h
    for seed in s["seeds"]:
        packing = common.ballistic(s["count"], s["aspect_ratio"], seed, s["mass_ratio"])
        for name, x, dt, eps in _variants(s):
            sc = scenario_toml.merge(common.shock(packing, x, tmax),
                                     {"solver": {"time_step": dt, "tolerance": eps}})
            specs.append(RunSpec(f"s{seed}_{name}", sc, cost=s["count"] * common.time_step(x) / dt,
                                 meta={"seed": seed, "sigma": x, "dt": dt, "eps": eps,
                                       "variant": name}))
        specs.append(RunSpec(f"s{seed}_vmin", common.vmin(packing, tmax), cost=3 * s["count"],
                             meta={"seed": seed, "kind": "vmin"}))
        # ν_max itself at Δt/2 and ε/100 (it enters every Ẽ).
        for name, over in (("dt0.5", {"time_step": 0.5 * common.SLOW_DT}),
                           (f"eps{min(s['tolerances']):g}", {"tolerance": min(s["tolerances"])})):
            specs.append(RunSpec(f"s{seed}_vmin_{name}",
                                 scenario_toml.merge(common.vmin(packing, tmax), {"solver": over}),
                                 cost=6 * s["count"],
                                 meta={"seed": seed, "kind": "vmin_variant", "variant": name}))
    return specs


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "convergence")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    s = settings(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    rep = Report("Convergence in Δt and ε")
    numax = {seed: float(r.summary["final"].get("nu_max") or r.nu)
             for seed in s["seeds"] if (r := loaded.get(f"s{seed}_vmin"))}
    table = {}  # variant → list of (seed, Ẽ, status, wall)
    for spec in specs:
        if spec.meta.get("kind") in ("vmin", "vmin_variant") or spec.id not in loaded:
            continue
        seed = spec.meta["seed"]
        if seed not in numax:
            continue
        r = loaded[spec.id]
        table.setdefault(spec.meta["variant"], []).append(
            (seed, numax[seed] / r.nu - 1.0, r.status, r.summary.get("wall_time_s", math.nan),
             r.summary.get("steps_at_sweep_cap", 0)))
    rows, stats = [], {}
    for name, x, dt, eps in _variants(s):
        vals = table.get(name, [])
        m, sd, sem = fits.mean_sd_sem([v[1] for v in vals])
        stats[name] = {"sigma": x, "dt": dt, "eps": eps, "E_mean": m, "E_sd": sd, "E_sem": sem,
                       "E": [v[1] for v in vals], "wall_s": float(np.sum([v[3] for v in vals])),
                       "steps_at_cap": int(np.sum([v[4] for v in vals])),
                       "time_limit": sum(v[2] == "time_limit" for v in vals)}
        rows.append([f"{x:g}", f"{dt:.3g}", f"{eps:g}", fmt(m, sem), f"{sd:.3g}",
                     " ".join(f"{v[1]:.3f}" for v in vals), stats[name]["steps_at_cap"],
                     f"{stats[name]['wall_s']:.0f}"])
    rep.add(f"N = {s['count']}, L_y/L_x = {s['aspect_ratio']:g}, M_p/M = {s['mass_ratio']:g}, "
            f"seeds {s['seeds']}.", "")
    rep.table(["σ̃", "Δt", "ε", "mean Ẽ ± sem", "seed sd", "Ẽ per seed", "steps at sweep cap",
               "CPU s"], rows)

    # Figure: mean Ẽ against Δt (left) and ε (right) per stress.
    fig, (a1, a2) = plots.new(ncols=2)
    for i, x in enumerate(s["stresses"]):
        sid = common.sigma_id(x)
        dts = [(stats[f"{sid}_dt{f:g}"]["dt"], stats[f"{sid}_dt{f:g}"]) for f in s["dt_factors"]]
        plots.errorbars(a1, [d for d, _ in dts], [v["E_mean"] for _, v in dts],
                        [v["E_sem"] for _, v in dts], i=i, label=f"σ̃ = {x:g}", linestyle="-")
        eps = [(e, stats[f"{sid}_eps{e:g}"] if e != common.TOLERANCE else stats[f"{sid}_dt1"])
               for e in s["tolerances"]]
        plots.errorbars(a2, [e for e, _ in eps], [v["E_mean"] for _, v in eps],
                        [v["E_sem"] for _, v in eps], i=i, label=f"σ̃ = {x:g}", linestyle="-")
    hi = common.sigma_id(max(s["stresses"]))
    fx = stats.get(f"{hi}_dtfixed")
    if fx:
        plots.errorbars(a1, [fx["dt"]], [fx["E_mean"]], [fx["E_sem"]], i=len(s["stresses"]) - 1,
                        markerfacecolor="white", label=f"σ̃ = {max(s['stresses']):g}, fixed Δt_0")
    for ax, lab in ((a1, "Δt"), (a2, "ε")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(lab)
        ax.set_ylabel("final Ẽ (mean over seeds)")
        ax.legend(fontsize=6)
    plots.save(fig, ctx.out, "convergence")
    rep.figure("convergence", "Final volume excess against the time step (left; Δt = f·Δt(σ̃), "
               "open marker: fixed Δt_0) and the solver tolerance (right).")

    # Verdict per stress: the change from the default to the finest Δt and ε, paired by seed
    # (same packing), against the standard error of the paired differences.
    checks = []
    for x in s["stresses"]:
        sid = common.sigma_id(x)
        ref = dict((v[0], v[1]) for v in table.get(f"{sid}_dt1", []))
        for other in (f"{sid}_dt{min(s['dt_factors']):g}", f"{sid}_eps{min(s['tolerances']):g}",
                      *( [f"{sid}_dtfixed"] if f"{sid}_dtfixed" in stats else [])):
            pairs = [(ref[v[0]], v[1]) for v in table.get(other, []) if v[0] in ref]
            d, dsd, dsem = fits.mean_sd_sem([b - a for a, b in pairs])
            m_ref = float(np.mean([a for a, _ in pairs])) if pairs else math.nan
            checks.append({"sigma": x, "variant": other, "pairs": len(pairs), "change": d,
                           "error": dsem, "relative": d / m_ref if m_ref else math.nan,
                           "sd_seeds": stats[f"{sid}_dt1"]["E_sd"]})
    rep.add("Change of Ẽ from the default settings (Δt(σ̃), ε = 10⁻³) to the finest Δt and ε "
            "and to a fixed Δt_0, paired by seed (same packing); compared with the seed-to-seed "
            "standard deviation of Ẽ at the default settings:", "")
    rep.table(["σ̃", "variant", "seeds", "mean ΔẼ ± sem", "relative", "seed sd of Ẽ"],
              [[f"{c['sigma']:g}", c["variant"], c["pairs"], fmt(c["change"], c["error"]),
                f"{100 * c['relative']:+.1f} %", f"{c['sd_seeds']:.3g}"] for c in checks])
    # ν_max (V_min) at Δt/2 and ε/100, paired by seed: it enters every Ẽ.
    numax_sd = float(np.std(list(numax.values()), ddof=1)) if len(numax) > 1 else math.nan
    vrows = []
    for spec in specs:
        if spec.meta.get("kind") != "vmin_variant" or spec.meta["seed"] != s["seeds"][0]:
            continue
        name = spec.meta["variant"]
        pairs = [(numax[sd], float(r.summary["final"].get("nu_max") or r.nu))
                 for sd in s["seeds"] if sd in numax and (r := loaded.get(f"s{sd}_vmin_{name}"))]
        d, dsd, dsem = fits.mean_sd_sem([b - a for a, b in pairs])
        checks.append({"sigma": math.nan, "variant": f"vmin_{name}", "pairs": len(pairs),
                       "change": d, "error": dsem, "relative": d / float(np.mean(
                           [a for a, _ in pairs])) if pairs else math.nan,
                       "sd_seeds": numax_sd, "observable": "nu_max"})
        vrows.append([f"V_min {name}", len(pairs), fmt(d, dsem), f"{numax_sd:.3g}"])
    if vrows:
        rep.add("Change of ν_max (V_min) from the default settings, paired by seed, against the "
                "seed-to-seed standard deviation of ν_max:", "")
        rep.table(["variant", "seeds", "mean Δν_max ± sem", "seed sd of ν_max"], vrows)
    finite = [c for c in checks if np.isfinite(c["change"])]
    ok = all(abs(c["change"]) <= 2 * (c["error"] if np.isfinite(c["error"]) else 0)
             or abs(c["change"]) <= 0.5 * c["sd_seeds"] for c in finite)
    worst = max(finite, key=lambda c: abs(c["change"]), default=None)
    rep.claim(Claim(
        "Results converged in Δt and ε (PHYSICS.md §5)", "required",
        (f"largest paired change {worst['change']:+.3f} ({worst['variant']}, σ̃ = {worst['sigma']:g})"
         f" against a seed sd of {worst['sd_seeds']:.3f}") if worst else "n/a",
        "convergence", "agrees" if ok else "disagrees",
        "converged: within 2 sem of the paired differences or below half the seed-to-seed sd"))
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    summary = {"study": "convergence", "quick": ctx.quick, "variants": stats, "checks": checks,
               "converged": ok, "runs": common.wall_times(loaded), "notes": notes}
    report_mod.write(ctx.out, rep, summary)
    return summary
