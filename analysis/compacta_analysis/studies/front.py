"""Acceleration and deceleration fronts of shock compaction (paper Secs. 5-7, Figs. 8, 10, 11).

A tall ballistic deposit (L_y/L_x = 4, light piston M_p = 0.1 M so that the piston reaches its
plateau speed early) is shock-compacted at a few σ̃ far above the crossover, with dense
profiles of ν and v_y; a V_min run of the same packing gives ν_max. Measured against the
theory (module fronts for the definitions):
- Eq. (8): front speed u = v/(1 − ν_0/ν_1) from the measured v, ν_0 (initial bulk) and ν_1
  (behind the front);
- Eq. (11): v = √((Ẽ_0 − Ẽ_1)(σ_1 − σ_0)/(ρ ν_max)), σ_0 = the consolidation stress of the
  initial packing (the shock study's crossover stress when --shock DIR is given, else 0:
  σ_0 ≪ σ_1 here);
- Eq. (13): the energy dissipated per swept mass in the acceleration phase,
  dE_diss/dM = v²/2 + σ_0(Ẽ_0 − Ẽ_1)/(ρ ν_max), against the slope of the measured dissipated
  energy over the swept mass M(t) = ρ ν_0 L_x (H_0 − y_f(t));
- Eq. (16): total dissipated energy at rest = σ_1 V_min (Ẽ_0 − Ẽ_2);
- deceleration front (Eq. 14): ν_2 (final, lower half) > ν_1, and Ẽ_2 from Eq. (14) with the
  quasi-static law σ̃_y = C Ẽ^(−1/α) when --quasistatic DIR is given.
Agreement: within 10 % (the theory idealises the front as sharp).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import fits, fronts, plots, theory
from .. import report as report_mod
from ..report import Claim, Report, fmt
from ..runs import RunSpec
from . import common

TOL = 0.10  # relative agreement asked of the idealised theory


def settings(quick: bool) -> dict:
    """quick: N = 160, one seed; full: tall packings (L_y/L_x = 4) of N = 400 and 1000, two
    seeds each (the deviations from the theory with their seed errors at two sizes; N = 2000
    costs ~4× N = 1000, docs/studies.md)."""
    return {
        "counts": [160] if quick else [400, 1000],
        "aspect_ratio": 4.0,
        "mass_ratio": 0.1,
        "seeds": [1] if quick else [1, 2],
        "stresses": [0.1, 1.0, 10.0],
        "bin_width": 2.6,  # [r] profile bins (30 bins for N = 160, ~74 for N = 1000)
    }


def group_id(count: int, seed: int) -> str:
    return f"N{count}_s{seed}"


def bins(count: int, s: dict) -> int:
    return max(30, int(round(common.deposit_height(count, s["aspect_ratio"]) / s["bin_width"])))


def plan(quick: bool) -> list[RunSpec]:
    s = settings(quick)
    specs = []
    for count in s["counts"]:
        h = common.deposit_height(count, s["aspect_ratio"])
        for seed in s["seeds"]:
            g = group_id(count, seed)
            packing = common.ballistic(count, s["aspect_ratio"], seed, s["mass_ratio"])
            for x in s["stresses"]:
                sc = common.shock(
                    packing,
                    x,
                    40 * h,
                    output={
                        "profile_interval": 0.5 / math.sqrt(x),
                        "profile_bins": bins(count, s),
                        "series_interval": 0.05 / math.sqrt(x),
                        "png": True,
                    },
                )
                specs.append(RunSpec(f"front_{g}_{common.sigma_id(x)}", sc, cost=count * 2,
                                     meta={"kind": "shock", "sigma": x, "count": count,
                                           "seed": seed, "group": g}))
            specs.append(RunSpec(f"front_{g}_vmin", common.vmin(packing, 40 * h), cost=count * 3,
                                 meta={"kind": "vmin", "count": count, "seed": seed, "group": g}))
    return specs


def _study_value(path, key):
    if not path:
        return None
    sm = common.read_study_summary(Path(path))
    return None if sm is None else sm.get(key)


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "front")
    return analyse(ctx, specs)


def measure(r, spec, nu_max, sigma0, sigma_y) -> dict:
    """The front measurements of one shock run against Eqs. 8, 11, 13, 14, 16 (module text).
    Without an acceleration phase the dict has no 'phase' and says why under 'error'."""
    sigma1 = spec.meta["sigma"]
    ser, prof = r.series(), r.profiles()
    track = fronts.track_front(prof, ser)
    res = {"id": spec.id, "sigma1": sigma1, "count": spec.meta.get("count"),
           "seed": spec.meta.get("seed"), "track": track, "profiles": prof, "series": ser}
    nu0 = fronts.bulk_solid_fraction(prof, 0)
    E0 = nu_max / nu0 - 1.0
    res.update(nu0=nu0, E0=E0, nu_max=nu_max)
    try:
        ph = fronts.acceleration_phase(track, prof)
    except ValueError as e:
        res["error"] = str(e)
        return res
    E1 = nu_max / ph.nu1 - 1.0
    u_pred = theory.front_speed(ph.v_plateau, nu0, ph.nu1)
    v_pred = theory.piston_velocity(E0, E1, sigma1, sigma0, nu_max)
    # Eq. (13): slope of E_diss over the swept mass in the window.
    lx = float(r.summary["period_x"])
    h0 = float(track.piston_y[0])
    win = (ser["time"] >= ph.t_start) & (ser["time"] <= ph.t_end)
    yf = np.interp(ser["time"][win], track.times, track.height)
    swept = theory.slab_mass(nu0, lx, h0 - yf)
    diss = ser["dissipated_energy"][win]
    kin = ser["kinetic_energy"][win]
    slope_diss = float(np.polyfit(swept, diss, 1)[0]) if swept.size > 2 else math.nan
    slope_kin = float(np.polyfit(swept, kin, 1)[0]) if swept.size > 2 else math.nan
    eq13 = theory.dissipation_acceleration_front(1.0, ph.v_plateau, sigma0, E0, E1, nu_max)
    # Eq. (16) at rest.
    V_min = r.summary["particles"] * math.pi / nu_max
    E2 = nu_max / r.nu - 1.0
    eq16 = theory.shock_dissipation(sigma1, V_min, nu_max / r.nu0 - 1.0, E2)
    diss_final = float(r.summary["final"]["dissipated_energy"])
    # Deceleration: final ν in the lower half of the column against ν_1.
    last = prof.nu.shape[0] - 1
    nu2_lower = fronts.bulk_solid_fraction(prof, last, 0.05, 0.5)
    E2_lower = nu_max / nu2_lower - 1.0
    E2_pred = math.nan
    if sigma_y is not None:
        E2_pred, _ = theory.deceleration_front(E1, sigma1, ph.v_plateau, nu_max, sigma_y)
    res.update(
        lx=lx, h0=h0, phase=ph, E1=E1, u_pred=u_pred, v_pred=v_pred, slope_diss=slope_diss,
        slope_kin=slope_kin, eq13=eq13, eq16=eq16, diss_final=diss_final, nu_final=r.nu, E2=E2,
        nu2_lower=nu2_lower, E2_lower=E2_lower, E2_pred=E2_pred,
        at_rest=r.at_rest, status=r.status,
    )
    # Relative deviations measured/predicted − 1 (the quantities the claims test).
    res["dev"] = {
        "eq8": ph.front_speed / u_pred - 1.0,
        "eq11": ph.v_plateau / v_pred - 1.0,
        "eq13": slope_diss / eq13 - 1.0,
        "eq16": diss_final / eq16 - 1.0,
        "eq14": (E2_lower / E2_pred - 1.0) if np.isfinite(E2_pred) and E2_pred > 0 else math.nan,
        "nu2_minus_nu1": nu2_lower - ph.nu1,
    }
    return res


EQUATIONS = [
    ("eq8", "Front speed from mass conservation (Eq. 8)", "u = v/(1 − ν_0/ν_1)"),
    ("eq11", "Piston velocity (Eq. 11)", "ρv² = (Ẽ_0 − Ẽ_1)(σ_1 − σ_0)/ν_max"),
    ("eq13", "Dissipation per swept mass (Eq. 13)", "v²/2 + σ_0(Ẽ_0 − Ẽ_1)/(ρν_max)"),
    ("eq16", "Dissipated energy of shock compaction (Eq. 16)", "σ_1 V_min (Ẽ_0 − Ẽ_2)"),
    ("eq14", "Volume excess behind the deceleration front (Eq. 14)",
     "Ẽ_2 from the jump condition with σ_y(Ẽ) of the quasi-static law"),
]


def aggregate(done: list[dict], s: dict) -> dict:
    """Seed mean, standard deviation and standard error of each deviation, by N and σ̃."""
    out = {}
    for count in s["counts"]:
        for x in s["stresses"]:
            grp = [d for d in done if d["count"] == count and d["sigma1"] == x]
            if not grp:
                continue
            cell = {"seeds": len(grp)}
            for key in [e[0] for e in EQUATIONS] + ["nu2_minus_nu1"]:
                m, sd, sem = fits.mean_sd_sem([d["dev"][key] for d in grp])
                cell[key] = {"mean": m, "sd": sd, "sem": sem}
            for key in ("nu0", "E0", "E1", "E2", "nu_final", "nu2_lower"):
                m, sd, sem = fits.mean_sd_sem([d[key] for d in grp])
                cell[key] = {"mean": m, "sd": sd, "sem": sem}
            for key, attr in (("nu1", "nu1"), ("v", "v_plateau"), ("u", "front_speed")):
                m, sd, sem = fits.mean_sd_sem([getattr(d["phase"], attr) for d in grp])
                cell[key] = {"mean": m, "sd": sd, "sem": sem}
            out[f"N{count}_{common.sigma_id(x)}"] = {"count": count, "sigma": x, **cell}
    return out


def _pct(c: dict) -> str:
    m, e = c["mean"], c["sem"]
    if not np.isfinite(m):
        return "n/a"
    if not np.isfinite(e):
        return f"{100 * m:+.1f} %"
    return f"{100 * m:+.1f} ± {100 * e:.1f} %"


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    s = settings(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    rep = Report("Compaction fronts in shock compaction (paper Figs. 8, 10, 11)")
    # σ_0, the consolidation stress of the initial packing (paper Sec. 6): the shock study's
    # crossover, else the quasi-static study's (where Ẽ leaves its plateau), else 0.
    sigma0 = _study_value(ctx.options.get("shock"), "sigma_crossover")
    sigma0_from = "shock study crossover"
    if not sigma0:
        sigma0 = _study_value(ctx.options.get("quasistatic"), "sigma_crossover")
        sigma0_from = "quasi-static study crossover"
    if not sigma0:
        sigma0, sigma0_from = 0.0, "taken as 0"
    C = _study_value(ctx.options.get("quasistatic"), "consolidation_C")
    alpha = _study_value(ctx.options.get("quasistatic"), "alpha")
    sigma_y = theory.power_law_consolidation_stress(C, alpha) if C and alpha else None

    results, nu_maxes = [], {}
    for spec in specs:
        if spec.meta["kind"] != "shock" or spec.id not in loaded:
            continue
        vm = loaded.get(f"front_{spec.meta['group']}_vmin")
        if vm is None:
            notes.append(f"{spec.id}: the V_min run of its packing is missing (left out)")
            continue
        nu_max = float(vm.summary["final"].get("nu_max") or vm.nu)
        nu_maxes[spec.meta["group"]] = nu_max
        res = measure(loaded[spec.id], spec, nu_max, sigma0, sigma_y)
        if "error" in res:
            notes.append(f"{spec.id}: {res['error']}")
        results.append(res)
    if not results:
        rep.add("No shock run with its V_min run: nothing to analyse.")
        report_mod.write(ctx.out, rep, {"study": "front", "notes": notes})
        return {"study": "front", "notes": notes}

    done = [x for x in results if "phase" in x]
    cells = aggregate(done, s)
    # Figures: the first seed of the largest size that has results.
    top = max(x["count"] for x in results)
    first = min(x["seed"] for x in results if x["count"] == top)
    figs = figures(ctx, [x for x in results if x["count"] == top and x["seed"] == first],
                   nu_maxes[group_id(top, first)])
    rep.add(
        f"Packings: N = {', '.join(str(c) for c in s['counts'])}, seeds {s['seeds']} each, "
        f"L_y/L_x = {s['aspect_ratio']:g}, M_p/M = {s['mass_ratio']:g}; ν_max of each packing "
        f"from its V_min run ({', '.join(f'{g}: {v:.4f}' for g, v in sorted(nu_maxes.items()))}); "
        f"σ_0 = {sigma0:.3g} ({sigma0_from}); ρ = 1. "
        + (f"Eq. 14 with the quasi-static law σ̃_y = C Ẽ^(−1/α), C = {C:.3g}, α = {alpha:.3f}. "
           if sigma_y is not None else "") +
        f"Profiles in bins of ≈ {s['bin_width']:g} r.",
        "",
    )
    rows = []
    for x in done:
        ph = x["phase"]
        rows.append([
            f"{x['count']}", f"{x['seed']}", f"{x['sigma1']:g}", f"{x['nu0']:.3f}",
            fmt(ph.nu1, ph.nu1_sd, 3), fmt(ph.v_plateau, ph.v_plateau_sd), f"{x['v_pred']:.3f}",
            fmt(ph.front_speed, ph.front_speed_err), f"{x['u_pred']:.3f}",
            f"{x['slope_diss']:.3f}", f"{x['slope_kin']:.3f}", f"{x['eq13']:.3f}",
            f"{x['diss_final']:.4g}", f"{x['eq16']:.4g}", f"{x['nu2_lower']:.3f}",
            f"{x['E2_lower']:.3f}", f"{x['E2_pred']:.3f}" if np.isfinite(x["E2_pred"]) else "n/a",
        ])
    rep.table(
        ["N", "seed", "σ̃_1", "ν_0", "ν_1", "v (meas.)", "v Eq. 11", "u (meas.)", "u Eq. 8",
         "dE_diss/dM", "dE_kin/dM", "Eq. 13", "E_diss final", "Eq. 16", "ν_2 (lower half)",
         "Ẽ_2 (lower half)", "Ẽ_2 Eq. 14"],
        rows,
    )
    rep.add(
        "v: median piston speed while the front crosses 20-80 % of the column; u: −dy_f/dt "
        "there; dE/dM: slopes over the swept mass ρν_0 L_x (H_0 − y_f); ν_2: final ν of the "
        "lower half of the column (5-50 % of its height).",
        "",
        "Deviations measured/predicted − 1, seed mean ± standard error, by size:",
        "",
    )
    rep.table(
        ["N", "σ̃_1", "seeds", "Eq. 8 (u)", "Eq. 11 (v)", "Eq. 13", "Eq. 16", "Eq. 14 (Ẽ_2)",
         "ν_2 − ν_1"],
        [[f"{c['count']}", f"{c['sigma']:g}", f"{c['seeds']}", _pct(c["eq8"]), _pct(c["eq11"]),
          _pct(c["eq13"]), _pct(c["eq16"]), _pct(c["eq14"]),
          fmt(c["nu2_minus_nu1"]["mean"], c["nu2_minus_nu1"]["sem"], 3)]
         for c in cells.values()],
    )
    for name, cap in figs:
        rep.figure(name, cap)
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    # Claims at the largest size measured: the worst |deviation| over σ̃ against the tolerance.
    big = [c for c in cells.values() if c["count"] == top]
    for key, name, law in EQUATIONS:
        vals = [(c["sigma"], c[key]["mean"], c[key]["sem"]) for c in big
                if np.isfinite(c[key]["mean"])]
        if not vals:
            continue
        worst = max(abs(m) for _, m, _ in vals)
        rep.claim(Claim(
            name, law,
            "; ".join(f"σ̃ = {x:g}: {100 * m:+.1f}"
                      + (f" ± {100 * e:.1f}" if np.isfinite(e) else "") + " %"
                      for x, m, e in vals) + f" (N = {top}, worst {100 * worst:.0f} %)",
            "front_profiles",
            "agrees" if worst <= TOL else "disagrees",
            f"tolerance {100 * TOL:.0f} % (the theory idealises the front as sharp)",
        ))
    if big:
        dec = all(c["nu2_minus_nu1"]["mean"] > 0 for c in big)
        rep.claim(Claim(
            "Deceleration front compacts further: ν_2 > ν_1 (Sec. 7, Eq. 14)", "ν_2 > ν_1",
            "; ".join(f"σ̃ = {c['sigma']:g}: ν_1 = {c['nu1']['mean']:.3f}, ν_2 = "
                      f"{c['nu2_lower']['mean']:.3f}" for c in big) + f" (N = {top})",
            "front_spacetime",
            "agrees" if dec else "disagrees",
            "" if sigma_y is not None else "Eq. 14 needs --quasistatic DIR (the law σ_y(Ẽ))",
        ))
    summary = {
        "study": "front",
        "quick": ctx.quick,
        "nu_max": nu_maxes,
        "sigma0": sigma0,
        "quasistatic_law": {"C": C, "alpha": alpha} if sigma_y is not None else None,
        "deviations": cells,
        "results": [
            {k: v for k, v in x.items() if k not in ("track", "profiles", "series", "phase")}
            | ({"phase": x["phase"].__dict__} if "phase" in x else {})
            for x in results
        ],
        "runs": common.wall_times(loaded),
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary


def figures(ctx, results, nu_max):
    out = []
    if not results:
        return out
    # Fig. 8/10/11: ν and v_y profiles at several times for the middle stress.
    x = results[len(results) // 2]
    prof, track = x["profiles"], x["track"]
    fig, (a1, a2) = plots.new(ncols=2)
    n = prof.times.size
    picks = np.unique(np.linspace(0, n - 1, min(n, 8)).astype(int))
    cmap = plots.plt.get_cmap("viridis")
    for j, k in enumerate(picks):
        c = cmap(j / max(1, len(picks) - 1))
        y = fronts.heights_above_floor(prof, k)
        a1.plot(y, prof.nu[k], color=c, label=f"t = {prof.times[k]:.1f}")
        a2.plot(y, prof.vy[k], color=c)
        if np.isfinite(track.height[k]):
            a1.axvline(track.height[k], color=c, linewidth=0.6, linestyle=":")
    a1.axhline(nu_max, color="k", linestyle="--", linewidth=0.8, label="ν_max")
    a1.set_xlabel("height above the floor")
    a1.set_ylabel("ν")
    a1.set_title(f"σ̃_1 = {x['sigma1']:g}: solid fraction")
    a1.legend(fontsize=6)
    a2.set_xlabel("height above the floor")
    a2.set_ylabel("v_y")
    a2.set_title("velocity (dotted: front)")
    plots.save(fig, ctx.out, "front_profiles")
    out.append(("front_profiles", "Profiles of solid fraction and velocity at several times: the "
                "acceleration front runs down, the deceleration front back up (Figs. 8, 10, 11)."))

    # Space-time diagram of ν with the front height and the piston.
    fig, axes = plots.new(ncols=len(results), size=(4.2, 4.0), constrained_layout=True)
    axes = np.atleast_1d(axes)
    for ax, x in zip(axes, results):
        prof, track = x["profiles"], x["track"]
        if prof.times.size < 2:
            continue
        T = np.repeat(prof.times[:, None], prof.nu.shape[1], axis=1)
        Y = np.array([fronts.heights_above_floor(prof, k) for k in range(prof.times.size)])
        m = ax.scatter(T.ravel(), Y.ravel(), c=prof.nu.ravel(), s=4, marker="s", cmap="magma",
                       vmin=0.2, vmax=nu_max)
        ax.plot(track.times, track.height, "c-", linewidth=1.2, label="front y_f")
        ax.plot(track.times, track.piston_y, "-", color="lime", linewidth=1.0, label="piston")
        ax.set_xlabel("t")
        ax.set_ylabel("height")
        ax.set_title(f"σ̃_1 = {x['sigma1']:g}")
        ax.legend(fontsize=6)
    fig.colorbar(m, ax=axes.tolist(), label="ν")
    plots.save(fig, ctx.out, "front_spacetime")
    out.append(("front_spacetime", "Solid fraction against time and height, front and piston."))

    # Energies against swept mass, with the slope of Eq. (13).
    fig, ax = plots.new()
    for i, x in enumerate([x for x in results if "phase" in x]):
        ser, track, ph = x["series"], x["track"], x["phase"]
        win = (ser["time"] >= ph.t_start) & (ser["time"] <= ph.t_end)
        yf = np.interp(ser["time"][win], track.times, track.height)
        swept = theory.slab_mass(x["nu0"], x["lx"], x["h0"] - yf)
        diss = ser["dissipated_energy"][win]
        c = plots.COLORS[i % 10]
        ax.plot(swept, diss, "-", color=c, label=f"σ̃_1 = {x['sigma1']:g}: dissipated")
        ax.plot(swept, ser["kinetic_energy"][win], ":", color=c, label="kinetic (disks)")
        if swept.size:
            ax.plot(swept, diss[0] + x["eq13"] * (swept - swept[0]), "--", color="k",
                    linewidth=0.8, label="Eq. 13 slope" if i == 0 else None)
    ax.set_xlabel("swept mass ρ ν_0 L_x (H_0 − y_f)")
    ax.set_ylabel("energy")
    ax.legend(fontsize=6)
    plots.save(fig, ctx.out, "front_energy")
    out.append(("front_energy", "Dissipated and kinetic energy while the acceleration front "
                "runs, against the swept mass; dashed: the slope of Eq. (13)."))
    return out
