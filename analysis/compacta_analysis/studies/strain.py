"""Strain-controlled uniaxial compaction (paper Sec. 2, Fig. 5; PHYSICS.md §8).

The piston moves down at constant speed until the solid fraction reaches a target (or σ̃_y a
cap); series.csv records the principal stresses σ̃_x = σ_xx r/F_c and σ̃_y = σ_yy r/F_c (total:
contact and kinetic parts). The claim is σ_x ∝ σ_y. The series is averaged in blocks (window
`block` rows) to tame the rigid-particle stress noise; σ̃_x = k σ̃_y is fitted through the
origin on the blocks with σ̃_y above `stress_min` (the compaction regime, beyond the
crossover). Uncertainty of k: the fit error, the spread between seeds, and the difference
between the fits on the lower and the upper half of the σ̃_y range. A log-log slope of σ̃_x
against σ̃_y near 1 is the proportionality test independent of the prefactor.
"""

from __future__ import annotations

import math

import numpy as np

from .. import fits, plots, scenario_toml
from .. import report as report_mod
from ..report import Claim, Report, fmt, verdict
from ..runs import RunSpec
from . import common


FAST = {"time_step": common.DT0, "tolerance": common.TOLERANCE}  # the shocks' numerics
SLOW = {"time_step": common.SLOW_DT, "tolerance": common.SLOW_TOLERANCE}


def settings(quick: bool, demo: bool = False) -> dict:
    """quick: N = 60, 2 seeds; demo: the paper's system A (N = 242), 3 seeds, v = 0.1, each
    also with the shocks' faster numerics (Δt = 10⁻², ε = 10⁻³: the paired check of
    `numerics`); full: N = 1000, 2 seeds, v = 0.05, 0.1, 0.2 (the approach to the quasi-static
    limit) with the faster numerics, fitted up to σ̃_y = 3, the range in which the demo's
    paired check found them equal to the slow ones (docs/studies.md)."""
    return {
        "count": 60 if quick else (242 if demo else 1000),
        "aspect_ratio": 1.0,
        "seeds": [1, 2] if quick else ([1, 2, 3] if demo else [1, 2]),
        "velocities": [0.1] if quick or demo else [0.05, 0.1, 0.2],
        "final_solid_fraction": 0.75,
        "max_stress": 30.0,
        "block": 10,  # rows of series.csv (output.series_interval each) per average
        "stress_min": 1e-2,
        # full: the fits stop at σ̃_y = 3, the range in which the demo's paired check found
        # the fast numerics equal to the slow ones (above, near ν ≈ 0.74, they part)
        "stress_fit_max": math.inf if quick or demo else 3.0,
        "numerics": SLOW if quick or demo else FAST,
        # demo: the same runs again with FAST, paired by seed (ids strain_fast_…)
        "check_numerics": bool(demo and not quick),
    }


def _spec(s: dict, v: float, seed: int, numerics: dict, prefix: str = "strain") -> RunSpec:
    h = common.deposit_height(s["count"], s["aspect_ratio"])
    packing = common.ballistic(s["count"], s["aspect_ratio"], seed, 1.0)
    sc = scenario_toml.merge(
        common.PHYSICS,
        packing,
        {
            "protocol": {
                "kind": "strain",
                "velocity": v,
                "final_solid_fraction": s["final_solid_fraction"],
                "max_stress": s["max_stress"],
                "max_time": 2.0 * h / v,
            },
            "solver": dict(numerics),
            "output": {"series_interval": 0.1, "profile_interval": 0.0},
        },
    )
    return RunSpec(f"{prefix}_v{v:g}_s{seed}", sc, cost=s["count"] * h / v,
                   meta={"seed": seed, "velocity": v, "numerics": numerics,
                         "check": prefix != "strain"})


def plan(quick: bool, demo: bool = False) -> list[RunSpec]:
    s = settings(quick, demo)
    specs = [_spec(s, v, seed, s["numerics"]) for v in s["velocities"] for seed in s["seeds"]]
    if s["check_numerics"]:
        specs += [_spec(s, v, seed, FAST, "strain_fast") for v in s["velocities"]
                  for seed in s["seeds"]]
    return specs


def blocks(series: dict[str, np.ndarray], n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Block means of σ̃_y, σ̃_x and ν over n consecutive rows."""
    m = (series["sigma_tilde_y"].size // n) * n
    f = lambda a: a[:m].reshape(-1, n).mean(axis=1)  # noqa: E731
    return f(series["sigma_tilde_y"]), f(series["sigma_tilde_x"]), f(series["nu"])


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick, bool(ctx.options.get("demo")))
    ctx.execute(specs, "strain")
    return analyse(ctx, specs)


HIGH_STRESS = 0.3  # σ̃_y above which the demo found σ_x close to proportional to σ_y


def measure(r, spec, s) -> dict | str:
    """k, its halves and the log-log slopes (all blocks above stress_min, and above
    HIGH_STRESS) of one run; a string saying why not."""
    sy, sx, nu = blocks(r.series(), s["block"])
    sel = (sy > s["stress_min"]) & (sy <= s["stress_fit_max"])
    if np.count_nonzero(sel) < 4:
        return f"{spec.id}: fewer than 4 blocks with {s['stress_min']} < σ̃_y ≤ {s['stress_fit_max']}"
    k, kerr = fits.fit_proportional(sy[sel], sx[sel])
    # Halves of the σ̃_y range (in log) for the range uncertainty.
    mid = math.sqrt(sy[sel].min() * sy[sel].max())
    lo, hi = sel & (sy <= mid), sel & (sy > mid)
    k_lo = fits.fit_proportional(sy[lo], sx[lo])[0] if np.count_nonzero(lo) >= 2 else math.nan
    k_hi = fits.fit_proportional(sy[hi], sx[hi])[0] if np.count_nonzero(hi) >= 2 else math.nan
    pos = sel & (sx > 0)
    slope = fits.fit_power_law(sy[pos], sx[pos]) if np.count_nonzero(pos) >= 3 else None
    hpos = pos & (sy > HIGH_STRESS)
    hslope = fits.fit_power_law(sy[hpos], sx[hpos]) if np.count_nonzero(hpos) >= 3 else None
    return {
        "id": spec.id,
        "seed": spec.meta["seed"],
        "velocity": spec.meta["velocity"],
        "check": bool(spec.meta.get("check")),
        "k": k,
        "k_err": kerr,
        "k_low_half": k_lo,
        "k_high_half": k_hi,
        "loglog_slope": slope.exponent if slope else math.nan,
        "loglog_slope_err": slope.exponent_err if slope else math.nan,
        "loglog_slope_high": hslope.exponent if hslope else math.nan,
        "loglog_slope_high_err": hslope.exponent_err if hslope else math.nan,
        "final_nu": r.nu,
        "final_sigma_y": float(r.summary["final"]["sigma_tilde_y"]),
        "wall_time_s": float(r.summary.get("wall_time_s", 0.0)),
        "steps": int(r.summary.get("steps", 0)),
        "sy": sy,
        "sx": sx,
        "nu": nu,
    }


def combine(results: list[dict]) -> dict:
    """k over runs (seed error ⊕ range-halves error) and the mean log-log slopes."""
    k, sd, sem = fits.mean_sd_sem([x["k"] for x in results])
    halves = [abs(x["k_high_half"] - x["k_low_half"]) / 2 for x in results
              if np.isfinite(x["k_high_half"]) and np.isfinite(x["k_low_half"])]
    range_err = float(np.mean(halves)) if halves else math.nan
    fit_err = float(np.mean([x["k_err"] for x in results])) if results else math.nan
    seed_err = sem if np.isfinite(sem) else fit_err
    k_err = (math.sqrt(sum(e * e for e in (seed_err, range_err) if np.isfinite(e)))
             if results else math.nan)
    slope, _, slope_sem = fits.mean_sd_sem([x["loglog_slope"] for x in results])
    if not np.isfinite(slope_sem) and len(results) == 1:
        slope_sem = results[0]["loglog_slope_err"]
    hs, _, hs_sem = fits.mean_sd_sem([x["loglog_slope_high"] for x in results])
    if not np.isfinite(hs_sem) and len(results) == 1:
        hs_sem = results[0]["loglog_slope_high_err"]
    return {"k": k, "k_err": k_err, "seed_err": seed_err, "range_err": range_err,
            "slope": slope, "slope_sem": slope_sem, "slope_high": hs, "slope_high_sem": hs_sem,
            "runs": len(results)}


def _fit_range(x: dict, lo: float, hi: float) -> dict:
    """k and the log-log slopes of one run's blocks with lo < σ̃_y ≤ hi."""
    sy, sx = x["sy"], x["sx"]
    sel = (sy > lo) & (sy <= hi)
    pos = sel & (sx > 0)
    hpos = pos & (sy > HIGH_STRESS)
    out = {"k": fits.fit_proportional(sy[sel], sx[sel])[0] if np.count_nonzero(sel) >= 2
           else math.nan}
    out["loglog_slope"] = (fits.fit_power_law(sy[pos], sx[pos]).exponent
                           if np.count_nonzero(pos) >= 3 else math.nan)
    out["loglog_slope_high"] = (fits.fit_power_law(sy[hpos], sx[hpos]).exponent
                                if np.count_nonzero(hpos) >= 3 else math.nan)
    return out


def paired(main: list[dict], check: list[dict], stress_min: float) -> dict:
    """Fast − slow numerics, paired by (speed, seed): mean ± standard error of the differences
    of k and of the log-log slopes, each pair fitted on its common range of σ̃_y (up to the
    lower of the two runs' highest block), against the seed-to-seed standard deviation; the
    final ν and σ̃_y (the end of the run) as they are."""
    by = {(x["velocity"], x["seed"]): x for x in main}
    pairs = [(by[(c["velocity"], c["seed"])], c) for c in check if (c["velocity"], c["seed"]) in by]
    out = {"pairs": len(pairs)}
    tops = [min(float(m["sy"].max()), float(c["sy"].max())) for m, c in pairs]
    fm = [_fit_range(m, stress_min, t) for (m, _), t in zip(pairs, tops)]
    fc = [_fit_range(c, stress_min, t) for (_, c), t in zip(pairs, tops)]
    out["common_top_sigma_y"] = tops
    for key in ("k", "loglog_slope", "loglog_slope_high"):
        d, dsd, dsem = fits.mean_sd_sem([c[key] - m[key] for m, c in zip(fm, fc)])
        _, ssd, _ = fits.mean_sd_sem([m[key] for m in fm])
        out[key] = {"diff": d, "diff_sd": dsd, "diff_sem": dsem, "seed_sd": ssd,
                    "main": [m[key] for m in fm], "fast": [c[key] for c in fc]}
    for key in ("final_nu", "final_sigma_y"):
        d, dsd, dsem = fits.mean_sd_sem([c[key] - m[key] for m, c in pairs])
        _, ssd, _ = fits.mean_sd_sem([m[key] for m, _ in pairs])
        out[key] = {"diff": d, "diff_sd": dsd, "diff_sem": dsem, "seed_sd": ssd,
                    "main": [m[key] for m, _ in pairs], "fast": [c[key] for _, c in pairs]}
    return out


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick, bool(ctx.options.get("demo")))
    s = settings(ctx.quick, bool(ctx.options.get("demo")))
    loaded, notes = common.load(ctx, specs)
    rep = Report("Strain-controlled compaction: σ_x against σ_y (paper Fig. 5)")
    allres = []
    for spec in specs:
        r = loaded.get(spec.id)
        if r is None:
            continue
        m = measure(r, spec, s)
        if isinstance(m, str):
            notes.append(m)
        else:
            allres.append(m)
    results = [x for x in allres if not x["check"]]
    check = [x for x in allres if x["check"]]
    tot = combine(results)
    k, k_err, slope, slope_sem = tot["k"], tot["k_err"], tot["slope"], tot["slope_sem"]
    by_speed = {f"{v:g}": combine([x for x in results if x["velocity"] == v])
                for v in s["velocities"] if any(x["velocity"] == v for x in results)}

    figs = []
    fig, (a1, a2) = plots.new(ncols=2)
    for i, x in enumerate(results):
        lab = f"v = {x['velocity']:g}, seed {x['seed']}"
        a1.plot(x["sy"], x["sx"], plots.MARKERS[i % 8], markersize=3, label=lab,
                color=plots.COLORS[i % 10])
        ok = (x["sy"] > 0) & (x["sx"] > 0)
        a2.loglog(x["sy"][ok], x["sx"][ok], plots.MARKERS[i % 8], markersize=3,
                  color=plots.COLORS[i % 10])
    if results:
        top = max(float(np.max(x["sy"])) for x in results)
        a1.plot([0, top], [0, k * top], "k-", label=f"σ̃_x = k σ̃_y, k = {fmt(k, k_err)}")
        a2.loglog([s["stress_min"], top], [k * s["stress_min"], k * top], "k-",
                  label=f"slope 1; fitted log-log slope {fmt(slope, slope_sem)}")
    a1.set_xlabel("σ̃_y")
    a1.set_ylabel("σ̃_x")
    a1.legend(fontsize=6)
    a2.set_xlabel("σ̃_y")
    a2.set_ylabel("σ̃_x")
    a2.legend(fontsize=6)
    plots.save(fig, ctx.out, "strain_fig5")
    figs.append(("strain_fig5", "Principal stresses in strain-controlled compaction (block "
                 "means), linear and log-log (paper Fig. 5)."))

    num = s["numerics"]
    rep.add(
        f"N = {s['count']}, L_y/L_x = {s['aspect_ratio']:g}, piston speeds "
        f"{', '.join(f'{v:g}' for v in s['velocities'])}, seeds {s['seeds']}; until ν = "
        f"{s['final_solid_fraction']} or σ̃_y = {s['max_stress']:g}; Δt = {num['time_step']:g}, "
        f"ε = {num['tolerance']:g}. Fit on block means ({s['block']} rows) with "
        f"{s['stress_min']:g} < σ̃_y ≤ {s['stress_fit_max']:g}.",
        "",
        f"σ̃_x/σ̃_y = k = {fmt(k, k_err)} (seeds ± {tot['seed_err']:.2g}, range halves ± "
        f"{tot['range_err']:.2g}); log-log slope of σ̃_x against σ̃_y = {fmt(slope, slope_sem)}; "
        f"above σ̃_y = {HIGH_STRESS:g}: {fmt(tot['slope_high'], tot['slope_high_sem'])}.",
        "",
    )
    if len(by_speed) > 1:
        rep.add("By piston speed (seed mean ± standard error):", "")
        rep.table(["v", "runs", "k", "log-log slope", f"slope above σ̃_y = {HIGH_STRESS:g}"],
                  [[v, f"{c['runs']}", fmt(c["k"], c["k_err"]), fmt(c["slope"], c["slope_sem"]),
                    fmt(c["slope_high"], c["slope_high_sem"])] for v, c in by_speed.items()])
    rep.table(
        ["run", "k", "k (lower half)", "k (upper half)", "log-log slope",
         f"slope above σ̃_y = {HIGH_STRESS:g}", "final ν", "final σ̃_y", "wall s"],
        [
            [x["id"], fmt(x["k"], x["k_err"]), f"{x['k_low_half']:.3f}", f"{x['k_high_half']:.3f}",
             fmt(x["loglog_slope"], x["loglog_slope_err"]),
             fmt(x["loglog_slope_high"], x["loglog_slope_high_err"]), f"{x['final_nu']:.3f}",
             f"{x['final_sigma_y']:.3g}", f"{x['wall_time_s']:.0f}"]
            for x in allres
        ],
    )
    check_summary = None
    if check:
        check_summary = paired(results, check, s["stress_min"])
        rep.add(
            f"Numerics check: the runs strain_fast_* repeat the main runs with Δt = "
            f"{FAST['time_step']:g}, ε = {FAST['tolerance']:g} (main: Δt = {num['time_step']:g}, "
            f"ε = {num['tolerance']:g}); fast − main, paired by seed "
            f"({check_summary['pairs']} pairs; mean ± s.e., seed sd of the main runs); k and "
            f"the slopes on each pair's common σ̃_y range (σ̃_y ≤ "
            + ", ".join(f"{t:.2g}" for t in check_summary["common_top_sigma_y"]) + "):", "")
        rep.table(["quantity", "main", "fast", "fast − main", "seed sd"],
                  [[q, ", ".join(f"{v:.3g}" for v in c["main"]),
                    ", ".join(f"{v:.3g}" for v in c["fast"]),
                    fmt(c["diff"], c["diff_sem"]), f"{c['seed_sd']:.3g}"]
                   for q, c in check_summary.items() if isinstance(c, dict)])
    for name, cap in figs:
        rep.figure(name, cap)
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    rep.claim(
        Claim(
            "Strain control: σ_x ∝ σ_y (Fig. 5)",
            "proportional (log-log slope 1)",
            f"k = {fmt(k, k_err)}, log-log slope {fmt(slope, slope_sem)} (above σ̃_y = "
            f"{HIGH_STRESS:g}: {fmt(tot['slope_high'], tot['slope_high_sem'])})",
            "strain_fig5",
            verdict(slope, slope_sem if np.isfinite(slope_sem) else 0.0, 1.0, 0.05),
            "slope tested against 1 ± 0.05",
        )
    )
    summary = {
        "study": "strain",
        "quick": ctx.quick,
        "sigma_ratio": k,
        "sigma_ratio_err": k_err,
        "sigma_ratio_err_seeds": tot["seed_err"],
        "sigma_ratio_err_range": tot["range_err"],
        "loglog_slope": slope,
        "loglog_slope_err": slope_sem,
        "loglog_slope_high": tot["slope_high"],
        "loglog_slope_high_err": tot["slope_high_sem"],
        "by_speed": by_speed,
        "numerics_check": check_summary,
        "runs_detail": [{k2: v for k2, v in x.items() if k2 not in ("sy", "sx", "nu")} for x in allres],
        "runs": common.wall_times(loaded),
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary
