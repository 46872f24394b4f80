"""Piston position with and without cohesion and rolling friction (paper Sec. 2, Fig. 9).

One packing is compacted by shocks of increasing σ̃ (cohesion, Coulomb and rolling friction)
and by V_min runs (cohesion and rolling friction off, Coulomb friction kept) at several
stresses. Claims: the final piston height of the shock runs comes down towards the V_min one
as σ̃ grows (Fig. 9 caption); V_min does not depend on the stress of the V_min run (rigid
particles without cohesion have no stress scale, PHYSICS.md §6) — only the time to reach it,
which scales as 1/√σ̃.
"""

from __future__ import annotations

import math

import numpy as np

from .. import fits, plots
from .. import report as report_mod
from ..report import Claim, Report, fmt
from ..runs import RunSpec
from . import common


def settings(quick: bool) -> dict:
    return {
        "count": 60 if quick else 1000,
        "aspect_ratio": 2.0,
        "mass_ratio": 0.5,
        "seed": 1,
        "shock_stresses": [1e-3, 1e-2, 1e-1, 1.0, 10.0],
        "vmin_stresses": [1.0, 10.0, 100.0],
    }


def plan(quick: bool) -> list[RunSpec]:
    s = settings(quick)
    packing = common.ballistic(s["count"], s["aspect_ratio"], s["seed"], s["mass_ratio"])
    h = common.deposit_height(s["count"], s["aspect_ratio"])
    tmax = 1500.0 if quick else 40 * h
    specs = [
        RunSpec(f"shock_{common.sigma_id(x)}", common.shock(packing, x, tmax),
                cost=s["count"], meta={"kind": "shock", "sigma": x})
        for x in s["shock_stresses"]
    ]
    specs += [
        RunSpec(f"vmin_{common.sigma_id(x)}", common.vmin(packing, tmax, sigma=x),
                cost=3 * s["count"], meta={"kind": "vmin", "sigma": x, "dt": "fixed"})
        for x in s["vmin_stresses"]
    ]
    # The same with Δt = Δt_0/√σ̃: the rescaled problem is then the same discrete problem, so ν_max
    # must agree to rounding (amplified by the chaotic dynamics).
    specs += [
        RunSpec(f"vmin_{common.sigma_id(x)}_dtscaled",
                common.vmin(packing, tmax, sigma=x, dt0=common.SLOW_DT / x**0.5),
                cost=3 * s["count"] * x**0.5, meta={"kind": "vmin", "sigma": x, "dt": "scaled"})
        for x in s["vmin_stresses"] if x != 1.0
    ]
    return specs


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "vmin")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    s = settings(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    rep = Report("Piston position with and without cohesion (paper Fig. 9)")
    shocks = [loaded[x.id] for x in specs if x.meta["kind"] == "shock" and x.id in loaded]
    vmins = [loaded[x.id] for x in specs
             if x.meta["kind"] == "vmin" and x.meta["dt"] == "fixed" and x.id in loaded]
    scaled = [loaded[x.id] for x in specs
              if x.meta["kind"] == "vmin" and x.meta["dt"] == "scaled" and x.id in loaded]

    fig, (a1, a2) = plots.new(ncols=2)
    finals = []
    for i, r in enumerate(shocks):
        ser = r.series()
        sg = r.spec.meta["sigma"]
        a1.plot(ser["time"], ser["piston_y"], "-", color=plots.COLORS[i % 10], label=f"σ̃ = {sg:g}")
        a2.plot(ser["time"] * math.sqrt(sg), ser["piston_y"], "-", color=plots.COLORS[i % 10])
        finals.append((sg, float(ser["piston_y"][-1]), r.nu))
    vfinal = []
    for j, r in enumerate(vmins):
        ser = r.series()
        sg = r.spec.meta["sigma"]
        a1.plot(ser["time"], ser["piston_y"], "--", color="k", alpha=0.4 + 0.2 * j,
                label=f"V_min run, σ̃ = {sg:g}")
        a2.plot(ser["time"] * math.sqrt(sg), ser["piston_y"], "--", color="k", alpha=0.4 + 0.2 * j)
        vfinal.append((sg, float(ser["piston_y"][-1]), float(r.summary["final"].get("nu_max") or r.nu),
                       float(r.summary["time"]), r.status))
    a1.set_xscale("log")
    a1.set_xlabel("t")
    a1.set_ylabel("piston height")
    a1.legend(fontsize=6)
    a2.set_xscale("log")
    a2.set_xlabel("t √σ̃ (time in units of r √(ρ r/σ))")
    a2.set_ylabel("piston height")
    plots.save(fig, ctx.out, "vmin_fig9")

    for r in scaled:
        ser = r.series()
        sg = r.spec.meta["sigma"]
        a2.plot(ser["time"] * math.sqrt(sg), ser["piston_y"], ":", color="C3", linewidth=1.0)
    vscaled = [(r.spec.meta["sigma"], float(r.summary["final"].get("nu_max") or r.nu)) for r in scaled]
    nu_max_vals = [v[2] for v in vfinal]
    nm, nsd, _ = fits.mean_sd_sem(nu_max_vals)
    rel_spread = (max(nu_max_vals) - min(nu_max_vals)) / nm if len(nu_max_vals) > 1 else math.nan
    heights = [f[1] for f in sorted(finals)]
    monotone = all(b <= a + 1e-9 for a, b in zip(heights, heights[1:]))
    h_vmin = float(np.mean([v[1] for v in vfinal])) if vfinal else math.nan
    gap = [(f[0], (f[1] - h_vmin) / h_vmin) for f in sorted(finals)]

    rep.add(
        f"Packing: N = {s['count']}, L_y/L_x = {s['aspect_ratio']:g}, M_p/M = {s['mass_ratio']:g}, "
        f"seed {s['seed']}.",
        "",
    )
    rep.table(
        ["run", "σ̃", "final piston height", "final ν", "(h − h_Vmin)/h_Vmin"],
        [["shock", f"{sg:g}", f"{h:.3f}", f"{nu:.4f}", f"{(h - h_vmin) / h_vmin:.3f}"]
         for sg, h, nu in sorted(finals)]
        + [[f"V_min ({st})", f"{sg:g}", f"{h:.3f}", f"{nu:.4f}", "0 (reference)"]
           for sg, h, nu, t, st in vfinal],
    )
    rep.add(
        f"ν_max over the V_min stresses: {fmt(nm, nsd, 4)} (relative spread {rel_spread:.2g}); "
        "time to rest of the V_min runs: "
        + ", ".join(f"σ̃ = {sg:g}: t = {t:.1f} (t√σ̃ = {t * math.sqrt(sg):.1f})"
                    for sg, h, nu, t, st in vfinal)
        + ".",
        "",
    )
    if vscaled:
        ref = next((v[2] for v in vfinal if v[0] == 1.0), math.nan)
        rep.add(
            "With Δt = Δt_0/√σ̃ (the same discrete problem in rescaled time; red dotted on the "
            "right): ν_max = " + ", ".join(f"{nm_:.5f} at σ̃ = {sg:g}" for sg, nm_ in vscaled)
            + f" against {ref:.5f} at σ̃ = 1. The spread with a fixed Δt_0 above is therefore "
            "a time-step effect (σ̃ = 100 at Δt_0 is σ̃ = 1 at 10 Δt_0).",
            "",
        )
    rep.figure("vmin_fig9", "Piston height against time (left) and against t√σ̃ (right); "
               "full lines: shock runs with cohesion, Coulomb and rolling friction; dashed: "
               "cohesion and rolling friction off (paper Fig. 9).")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    rep.claim(
        Claim(
            "The final piston height comes down to the V_min one as σ̃ grows (Fig. 9)",
            "monotone approach",
            ", ".join(f"σ̃={sg:g}: {g:+.3f}" for sg, g in gap),
            "vmin_fig9",
            ("agrees" if monotone else "disagrees")
            + ("" if not gap or gap[-1][1] < 0.02 else "; a gap remains at the largest σ̃"),
        )
    )
    # The physics claim is tested with Δt ∝ σ̃^(−1/2) (the same discrete problem); with a fixed
    # Δt_0 the spread measures the time-step effect and is reported next to it.
    ref = [v[2] for v in vfinal if v[0] == 1.0]
    same = ref + [v for _, v in vscaled]
    spread_scaled = (max(same) - min(same)) / float(np.mean(same)) if len(same) > 1 else math.nan
    rep.claim(
        Claim(
            "V_min independent of the stress of the V_min run",
            "no stress scale without cohesion",
            "ν_max = " + ", ".join(f"{v:.4f}" for v in same)
            + f" at σ̃ = 1, {', '.join(f'{sg:g}' for sg, _ in vscaled)} with Δt ∝ σ̃^(−1/2) "
            f"(spread {100 * spread_scaled:.2f} %); with a fixed Δt_0: spread "
            f"{100 * rel_spread:.2f} %",
            "vmin_fig9",
            "agrees" if np.isfinite(spread_scaled) and spread_scaled < 0.01 else "disagrees",
            "relative spread < 1 %",
        )
    )
    summary = {
        "study": "vmin",
        "quick": ctx.quick,
        "nu_max": nm,
        "nu_max_sd": nsd,
        "nu_max_relative_spread": rel_spread,
        "nu_max_relative_spread_dt_scaled": spread_scaled,
        "shock_final": [{"sigma": a, "piston_y": b, "nu": c} for a, b, c in sorted(finals)],
        "vmin_final": [{"sigma": a, "piston_y": b, "nu_max": c, "time": d, "status": e}
                       for a, b, c, d, e in vfinal],
        "vmin_dt_scaled": [{"sigma": a, "nu_max": b} for a, b in vscaled],
        "monotone": monotone,
        "runs": common.wall_times(loaded),
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary
