"""Fractal against ballistic packings under the same stresses (paper Sec. 9, Figs. 12-14).

Packings (all N = 256 for --quick; docs/packings.md):
- fractal: compacta's square-lattice fractal (g = 5, k = 2: ν = 0.322, L_x = 50 r), axis
  aligned. Its outer block columns are continuous vertical columns of touching disks from the
  floor to the top, which hold a flat rigid piston at any stress with purely normal forces.
- rotated: the same fractal turned by 45° (packings.rotated_fractal, written as a CSV packing;
  ν = 0.317, L_x = 70.7 r), so that every load path runs at ±45° and has to get round the
  pores - closer to the paper's fractal (coordination 4, pores of all sizes).
- ballistic deposits of the same N and L_x = 50 r (ν ≈ 0.3-0.36), one V_min run each.
ν_max of the fractals: the mean of the ballistic V_min runs (paper Sec. 2: V_min varies little
between random dense packings; a lattice fractal without cohesion need not reach it).

Claims (Fig. 13): the fractal stays stable (Ẽ ≈ Ẽ_0) to much higher stress, then collapses
abruptly, after which it follows the same law as the ballistic deposits. Measures: stability
stress σ̃_s = the largest σ̃ up to which every run kept Ẽ ≥ 0.9 Ẽ_0 (a lower bound when the
packing never compacted); abruptness = the largest local slope −Δlog Ẽ/Δlog σ̃ between
neighbouring stresses; the ratio of Ẽ fractal/ballistic at the highest stress.
"""

from __future__ import annotations

import math

import numpy as np

from .. import packings as packing_files, plots, scenario_toml
from .. import report as report_mod
from ..report import Claim, Report
from ..runs import RunSpec
from . import common


def settings(quick: bool) -> dict:
    if quick:
        fractal = {"fractal_levels": 2, "fractal_generator": 5, "fractal_base_block": 1,
                   "fractal_tiles_x": 1, "fractal_tiles_y": 1}
        return {"fractal": fractal, "count": 256, "period_x": 50.0, "seeds": [1],
                "stresses": common.log_spaced(-3, 1, 2),
                "fractal_stresses": common.log_spaced(-3, 1, 1), "mass_ratio": 0.5}
    fractal = {"fractal_levels": 3, "fractal_generator": 4, "fractal_base_block": 1,
               "fractal_tiles_x": 1, "fractal_tiles_y": 1}  # N = 1728, ν = 0.331
    return {"fractal": fractal, "count": 1728, "period_x": 128.0, "seeds": [1, 2, 3],
            "stresses": common.log_spaced(-3, 3, 4),
            "fractal_stresses": common.log_spaced(-3, 3, 4), "mass_ratio": 0.5}


ROTATED_CSV = "packings/rotated_fractal.csv"  # in the study folder


def write_rotated(ctx_out, quick: bool) -> None:
    f = settings(quick)["fractal"]
    c, r, lx = packing_files.rotated_fractal(f["fractal_levels"], f["fractal_generator"],
                                             f["fractal_base_block"])
    path = ctx_out / ROTATED_CSV
    path.parent.mkdir(parents=True, exist_ok=True)
    text_comment = f"45-degree rotated fractal {f} (compacta_analysis.packings.rotated_fractal)"
    packing_files.write_csv(path, c, r, lx, text_comment)


def packings(quick: bool) -> list[tuple[str, dict]]:
    s = settings(quick)
    out = [
        ("fractal", {"seed": 1, "packing": {"kind": "fractal", **s["fractal"]},
                     "piston": {"mass_ratio": s["mass_ratio"]}}),
        # Relative to DIR/scenarios/, where compacta reads the scenario.
        ("rotated", {"seed": 1, "packing": {"kind": "file", "file": f"../{ROTATED_CSV}"},
                     "piston": {"mass_ratio": s["mass_ratio"]}}),
    ]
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
        lattice = not name.startswith("ballistic")
        extra = {"output": {"png": True}}
        if lattice:
            # The intact lattice (coordination 4, statically indeterminate) keeps the solver at
            # its 1000-sweep cap with the piston stress jittering by ±25 % (measured: 256
            # disks, σ̃ = 1, residual 3–5·10⁻⁴) while ν stays put to 10⁻⁸: the lattice runs
            # stop on the piston speed alone; the report gives their balance.
            extra["protocol"] = {"rest_stress_tolerance": 1e9}
        for x in s["fractal_stresses"] if lattice else s["stresses"]:
            specs.append(RunSpec(f"{name}_{common.sigma_id(x)}",
                                 scenario_toml.merge(common.shock(packing, x, tmax), extra),
                                 cost=s["count"] * (3 if lattice else 1),
                                 meta={"packing": name, "sigma": x}))
        if not lattice:
            specs.append(RunSpec(f"{name}_vmin", common.vmin(packing, tmax),
                                 cost=3 * s["count"], meta={"packing": name, "kind": "vmin"}))
    return specs


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    write_rotated(ctx.out, ctx.quick)
    ctx.execute(specs, "fractal")
    return analyse(ctx, specs)


def _curve(loaded, name, stresses, nu_max):
    pts = [(x, loaded[i]) for x in stresses if (i := f"{name}_{common.sigma_id(x)}") in loaded]
    if not pts or not np.isfinite(nu_max):
        return None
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
    vmins = {name: float(r.summary["final"].get("nu_max") or r.nu)
             for name, _ in packings(ctx.quick) if (r := loaded.get(f"{name}_vmin"))}
    nu_max_ball = float(np.mean(list(vmins.values()))) if vmins else math.nan
    curves = []
    for name, _ in packings(ctx.quick):
        lattice = not name.startswith("ballistic")
        c = _curve(loaded, name, s["fractal_stresses"] if lattice else s["stresses"],
                   nu_max_ball if lattice else vmins.get(name, math.nan))
        if c:
            curves.append(c)
    frac = next((c for c in curves if c["name"] == "rotated"), None)
    aligned = next((c for c in curves if c["name"] == "fractal"), None)
    balls = [c for c in curves if c["name"].startswith("ballistic")]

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
        f"Fractal: {s['fractal']} (N = {s['count']}), axis aligned (compacta's) and turned by "
        f"45° (CSV); ballistic deposits of the same N and L_x = {s['period_x']:g}, seeds "
        f"{s['seeds']}; M_p/M = {s['mass_ratio']:g}. ν_max of the fractals = mean of the "
        f"ballistic V_min runs = {nu_max_ball:.4f}.",
        "",
    )
    rep.table(["packing", "ν_0", "z_0", "ν_max", "Ẽ_0", "stable up to σ̃_s", "max local slope",
               f"Ẽ at σ̃ = {s['stresses'][-1]:g}"], rows)
    rep.figure("fractal_fig13", "Volume excess against σ̃ (left) and against 1/σ̃ as in the "
               "paper's Fig. 13 (right); dotted: initial Ẽ_0 of each packing.")
    summary = {"study": "fractal", "quick": ctx.quick, "curves": curves, "notes": notes,
               "runs": common.wall_times(loaded)}
    if frac and balls:
        top = float(frac["sigma"].max())
        ss_f = stability_stress(frac)
        ss_b = float(np.nanmean([stability_stress(b) for b in balls]))
        sl_f = max_local_slope(frac)
        sl_b = float(np.nanmean([max_local_slope(b) for b in balls]))
        collapsed = bool(np.any(frac["E"] < 0.9 * frac["E0"]))
        b_top = [b["E"][np.argmin(abs(b["sigma"] - top))] for b in balls]
        ratio = float(frac["E"][-1] / np.mean(b_top))
        bound = "" if collapsed else " (never compacted: a lower bound)"
        rep.claim(Claim("Fractal stable to much higher stress (Sec. 9)",
                        "σ̃_s(fractal) ≫ σ̃_s(ballistic)",
                        f"σ̃_s = {ss_f:.3g}{bound} (45° fractal) vs {ss_b:.3g} (ballistic)",
                        "fractal_fig13", "agrees" if ss_f > 3 * ss_b else "disagrees",
                        "≫ taken as > 3×"))
        rep.claim(Claim("Abrupt collapse of the fractal (Fig. 13)", "no smooth crossover",
                        (f"max local slope {sl_f:.2f} (45° fractal) vs {sl_b:.2f} (ballistic)"
                         if collapsed else f"no collapse up to σ̃ = {top:g}"),
                        "fractal_fig13",
                        ("agrees" if sl_f > 2 * sl_b else "disagrees") if collapsed
                        else "not tested (no collapse in the stress range)",
                        "abrupt taken as twice the ballistic's steepest local slope"))
        rep.claim(Claim("After the collapse the same law as ballistic deposits (Fig. 14)",
                        "same Ẽ(σ̃)",
                        f"Ẽ 45° fractal/ballistic at σ̃ = {top:g}: {ratio:.2f}",
                        "fractal_fig13",
                        ("agrees" if 0.67 < ratio < 1.5 else "disagrees") if collapsed
                        else "not tested (no collapse in the stress range)",
                        "within a factor 1.5"))
        summary.update(stability_fractal=ss_f, stability_ballistic=ss_b, slope_fractal=sl_f,
                       slope_ballistic=sl_b, high_stress_ratio=ratio, fractal_collapsed=collapsed)
    if frac is not None and not np.any(frac["E"] < 0.9 * frac["E0"]):
        rep.add("A packing that holds the piston ends its run after the rest time "
                "5 σ̃^(−1/2) with the piston still (compacta's shock protocol stops at rest); "
                "the paper's fractal \"remains nearly unchanged for some time, before it starts "
                "to collapse\", so a collapse delayed beyond that time is not excluded. With "
                "friction and rolling thresholds growing with the normal force "
                "(μ(R_n + F_c), μ_r r̄ (R_n + F_c)), a lattice whose load paths need no tension "
                "is stable at any stress: cohesion only matters where a structure needs tension "
                "(F_c) to stand.", "")
    if aligned is not None:
        moved = bool(np.any(aligned["E"] < 0.9 * aligned["E0"]))
        rep.add(f"Axis-aligned fractal (compacta's): {'compacted' if moved else 'never compacted'}"
                f" up to σ̃ = {aligned['sigma'].max():g} (its continuous vertical columns carry "
                "the piston with normal forces only).", "")
        summary["aligned_fractal_compacted"] = moved
    lattice_runs = {k: r for k, r in loaded.items() if not r.spec.meta.get("packing", "").startswith("ballistic")}
    b = [r.summary.get("final", {}).get("piston_balance") for r in lattice_runs.values()]
    b = [float(x) for x in b if x is not None]
    if b:
        rep.add(f"Final piston stress over applied stress of the fractal runs (no balance criterion, "
                f"the solver at its cap in the intact lattice): {min(b):.2f} … {max(b):.2f}.", "")
        summary["fractal_piston_balance"] = [min(b), max(b)]
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    report_mod.write(ctx.out, rep, summary)
    return summary
