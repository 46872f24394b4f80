"""Fractal against ballistic packings under the same stresses (paper Sec. 9, Figs. 12-14).

A fractal packing of coordination ≈ 3-4 (square-lattice fractal, docs/packings.md; g = 5,
k = 2: N = 256, ν = 0.322, L_x = 50 r) and ballistic deposits of the same N and width (ν ≈
0.3-0.34) are shock-compacted at the same σ̃; each packing gets its own V_min run. Claims
(Fig. 13): the fractal stays stable (Ẽ ≈ Ẽ_0) to much higher stress, then collapses abruptly
(no smooth crossover), after which both follow the same law.

Measures: stability stress σ̃_s = the largest σ̃ below which every run kept Ẽ ≥ 0.9 Ẽ_0;
abruptness = the largest local slope −Δlog Ẽ/Δlog σ̃ between neighbouring stresses; the ratio
of Ẽ fractal/ballistic at the highest stresses.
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
    if quick:
        fractal = {"fractal_levels": 2, "fractal_generator": 5, "fractal_base_block": 1,
                   "fractal_tiles_x": 1, "fractal_tiles_y": 1}
        return {"fractal": fractal, "count": 256, "period_x": 50.0, "seeds": [1],
                "stresses": common.log_spaced(-3, 1, 2), "mass_ratio": 0.5}
    fractal = {"fractal_levels": 3, "fractal_generator": 4, "fractal_base_block": 1,
               "fractal_tiles_x": 1, "fractal_tiles_y": 1}  # N = 1728, ν = 0.331
    return {"fractal": fractal, "count": 1728, "period_x": 128.0, "seeds": [1, 2, 3],
            "stresses": common.log_spaced(-3, 3, 4), "mass_ratio": 0.5}


def packings(quick: bool) -> list[tuple[str, dict]]:
    s = settings(quick)
    out = [("fractal", {"seed": 1, "packing": {"kind": "fractal", **s["fractal"]},
                        "piston": {"mass_ratio": s["mass_ratio"]}})]
    for seed in s["seeds"]:
        out.append((f"ballistic_s{seed}", {
            "seed": seed,
            "packing": {"kind": "ballistic", "count": s["count"]},
            "box": {"period_x": s["period_x"], "aspect_ratio": 0.0},
            "piston": {"mass_ratio": s["mass_ratio"]},
        }))
    return out


def plan(quick: bool) -> list[RunSpec]:
    s = settings(quick)
    specs = []
    tmax = 1500.0 if quick else 6000.0
    for name, packing in packings(quick):
        extra = {"output": {"png": True}}
        for x in s["stresses"]:
            specs.append(RunSpec(f"{name}_{common.sigma_id(x)}",
                                 scenario_toml.merge(common.shock(packing, x, tmax), extra),
                                 cost=s["count"], meta={"packing": name, "sigma": x}))
        specs.append(RunSpec(f"{name}_vmin", common.vmin(packing, tmax), cost=3 * s["count"],
                             meta={"packing": name, "kind": "vmin"}))
    return specs


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "fractal")
    return analyse(ctx, specs)


def _curve(loaded, name, stresses):
    vm = loaded.get(f"{name}_vmin")
    pts = [(x, loaded[i]) for x in stresses if (i := f"{name}_{common.sigma_id(x)}") in loaded]
    if vm is None or not pts:
        return None
    nu_max = float(vm.summary["final"].get("nu_max") or vm.nu)
    sig = np.array([p for p, _ in pts])
    nu = np.array([r.nu for _, r in pts])
    nu0 = pts[0][1].nu0
    return {"name": name, "sigma": sig, "nu": nu, "E": nu_max / nu - 1, "nu0": nu0,
            "nu_max": nu_max, "E0": nu_max / nu0 - 1,
            "z0": float(pts[0][1].summary["initial"]["z"]),
            "at_rest": np.array([r.at_rest for _, r in pts])}


def stability_stress(c) -> float:
    """Largest σ̃ such that every run at or below it kept Ẽ ≥ 0.9 Ẽ_0 (NaN if none)."""
    out = math.nan
    for s, e in zip(c["sigma"], c["E"]):
        if e >= 0.9 * c["E0"]:
            out = float(s)
        else:
            break
    return out


def max_local_slope(c) -> float:
    E, s = c["E"], c["sigma"]
    sl = [-math.log10(E[k + 1] / E[k]) / math.log10(s[k + 1] / s[k])
          for k in range(len(s) - 1) if E[k] > 0 and E[k + 1] > 0]
    return max(sl) if sl else math.nan


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    s = settings(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    rep = Report("Fractal against ballistic packings (paper Figs. 12-14)")
    curves = [c for name, _ in packings(ctx.quick) if (c := _curve(loaded, name, s["stresses"]))]
    frac = next((c for c in curves if c["name"] == "fractal"), None)
    balls = [c for c in curves if c["name"] != "fractal"]

    fig, (a1, a2) = plots.new(ncols=2)
    for ax in (a1, a2):
        ax.set_xscale("log")
    a1.set_yscale("log")
    for i, c in enumerate(curves):
        lab = f"{c['name']} (ν_0 = {c['nu0']:.3f}, z_0 = {c['z0']:.2f})"
        plots.errorbars(a1, c["sigma"], c["E"], None, i=i, label=lab, linestyle="-")
        a2.plot(1 / c["sigma"], c["E"], plots.MARKERS[i % 8] + "-", color=plots.COLORS[i % 10], label=c["name"])
        a1.axhline(c["E0"], color=plots.COLORS[i % 10], linewidth=0.6, linestyle=":")
    a2.set_yscale("log")
    if balls:
        b = balls[0]
        k = len(b["sigma"]) // 2
        plots.slope_guide(a2, 1 / b["sigma"][-1], b["E"][-1], 0.75, 2, "slope 3/4")
    a1.set_xlabel("σ̃")
    a1.set_ylabel("Ẽ")
    a1.legend(fontsize=6)
    a2.set_xlabel("1/σ̃")
    a2.set_ylabel("Ẽ")
    a2.set_title("as in paper Fig. 13")
    a2.legend(fontsize=6)
    plots.save(fig, ctx.out, "fractal_fig13")

    rows = []
    for c in curves:
        rows.append([c["name"], f"{c['nu0']:.3f}", f"{c['z0']:.2f}", f"{c['nu_max']:.4f}",
                     f"{c['E0']:.3f}", f"{stability_stress(c):.3g}", f"{max_local_slope(c):.2f}",
                     f"{c['E'][-1]:.3f}"])
    rep.add(
        f"Fractal: {s['fractal']} (N = {s['count']}); ballistic deposits of the same N and "
        f"L_x = {s['period_x']:g}, seeds {s['seeds']}; M_p/M = {s['mass_ratio']:g}.",
        "",
    )
    rep.table(["packing", "ν_0", "z_0", "ν_max", "Ẽ_0", "stable up to σ̃_s", "max local slope",
               f"Ẽ at σ̃ = {s['stresses'][-1]:g}"], rows)
    rep.figure("fractal_fig13", "Volume excess against σ̃ (left) and against 1/σ̃ as in the "
               "paper's Fig. 13 (right); dotted: initial Ẽ_0 of each packing.")
    summary = {"study": "fractal", "quick": ctx.quick, "curves": curves, "notes": notes,
               "runs": common.wall_times(loaded)}
    if frac and balls:
        ss_f = stability_stress(frac)
        ss_b = float(np.nanmean([stability_stress(b) for b in balls]))
        sl_f = max_local_slope(frac)
        sl_b = float(np.nanmean([max_local_slope(b) for b in balls]))
        ratio = frac["E"][-1] / float(np.mean([b["E"][-1] for b in balls]))
        rep.claim(Claim("Fractal stable to much higher stress (Sec. 9)", "σ̃_s(fractal) ≫ σ̃_s(ballistic)",
                        f"σ̃_s = {ss_f:.3g} (fractal) vs {ss_b:.3g} (ballistic)", "fractal_fig13",
                        "agrees" if ss_f > 3 * ss_b else "disagrees", "≫ taken as > 3×"))
        rep.claim(Claim("Abrupt collapse of the fractal (Fig. 13)", "no smooth crossover",
                        f"max local slope {sl_f:.2f} (fractal) vs {sl_b:.2f} (ballistic)",
                        "fractal_fig13", "agrees" if sl_f > 2 * sl_b else "disagrees",
                        "abrupt taken as twice the ballistic's steepest local slope"))
        rep.claim(Claim("After the collapse the same law as ballistic deposits (Fig. 14)",
                        "same Ẽ(σ̃)", f"Ẽ fractal/ballistic at σ̃ = {s['stresses'][-1]:g}: {ratio:.2f}",
                        "fractal_fig13", "agrees" if 0.67 < ratio < 1.5 else "disagrees",
                        "within a factor 1.5"))
        summary.update(stability_fractal=ss_f, stability_ballistic=ss_b, slope_fractal=sl_f,
                       slope_ballistic=sl_b, high_stress_ratio=ratio)
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    report_mod.write(ctx.out, rep, summary)
    return summary
