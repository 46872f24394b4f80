"""Shock curves under the two rolling laws (issue 10; docs/physics.md M8, M8b).

For each rolling law (`load`: threshold μ_r r̄ (R_n + F_c); `neck`: μ_r r̄ min(R_n + F_c, F_c) on
necked contacts only) and μ_r log-spaced over 0.01…1, the shock curve Ẽ(σ̃) of ballistic
deposits, several seeds, with per curve the four features of the paper's Fig. 6:

- plateau: the run of lowest stresses with |Ẽ/Ẽ_0 − 1| ≤ 10 %, Ẽ_0 = ν_max/ν_0 − 1; it counts as a
  plateau when it spans at least one decade of σ̃;
- crossover σ̃_c: where the power law above it meets Ẽ_0 (fits.fit_above_crossover);
- β of Ẽ = A σ̃^(−β); it counts when the fit range spans at least two decades;
- floor Ẽ_∞: the σ̃ → ∞ run (F_c → 10⁻⁴ at σ = 1, common.infinite_stress_limit; under `neck`
  the rolling resistance goes with F_c).

Per curve every feature is the mean over seeds; its uncertainty is the seed-to-seed standard
error (⊕ the fit-range spread for β and σ̃_c). The default size is the paper's system A
(N = 242, L_y/L_x = 1, M_p = 0.1 M); --quick is N = 30 and a coarse grid, for a look in minutes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import fits, plots, scenario_toml
from .. import report as report_mod
from ..report import Report, fmt
from ..runs import RunSpec
from . import common

LAWS = ["load", "neck"]
PLATEAU_TOL = 0.1  # |Ẽ/Ẽ_0 − 1| within the plateau
PLATEAU_DECADES = 1.0  # a plateau spans at least this many decades of σ̃
BETA_DECADES = 2.0  # β is a power law over at least this many decades


@dataclass
class Plan:
    count: int
    aspect_ratio: float
    mass_ratio: float
    seeds: list[int]
    mu_r: list[float]
    stresses: list[float]
    max_time: float
    specs: list[RunSpec]


def curve_id(law: str, mu_r: float) -> str:
    return f"{law}_mur{math.log10(mu_r):+.2f}"


def plan(quick: bool) -> Plan:
    if quick:
        count, aspect, mass = 30, 1.0, 0.1
        seeds = [1, 2, 3]
        mu_r = common.log_spaced(-2, 0, 1)
        stresses = common.log_spaced(-3, 2, 1)
    else:
        count, aspect, mass = 242, 1.0, 0.1
        seeds = [1, 2, 3, 4, 5]
        mu_r = common.log_spaced(-2, 0, 2)
        stresses = common.log_spaced(-4, 3, 4)
    h = common.deposit_height(count, aspect)
    tmax = max(300.0, 15.0 * h) if quick else 40.0 * h
    specs = []
    for seed in seeds:
        packing = common.ballistic(count, aspect, seed, mass)
        # ν_max: cohesion and rolling friction off, so one V_min run per packing serves all laws.
        specs.append(RunSpec(f"s{seed}_vmin", common.vmin(packing, tmax), cost=count * 3.0,
                             meta={"seed": seed, "kind": "vmin"}))
        for law in LAWS:
            for m in mu_r:
                cid = curve_id(law, m)
                mat = {"particles": {"rolling_friction": float(m), "rolling_law": law}}
                meta = {"seed": seed, "law": law, "mu_r": m, "curve": cid}
                for s in stresses:
                    specs.append(RunSpec(
                        f"{cid}_s{seed}_{common.sigma_id(s)}",
                        common.shock(packing, s, tmax, **mat),
                        cost=count * (1 + 0.3 * abs(math.log10(s))),
                        meta={**meta, "kind": "shock", "sigma": s}))
                lim = common.infinite_stress_limit(packing, tmax)
                specs.append(RunSpec(
                    f"{cid}_s{seed}_limit",
                    scenario_toml.merge(lim, {"particles": {"rolling_friction": float(m),
                                                                   "rolling_law": law}}),
                    cost=count * 1.5, meta={**meta, "kind": "limit"}))
    return Plan(count, aspect, mass, seeds, mu_r, stresses, tmax, specs)


def features(sigma, E, E0: float, E_limit: float = math.nan) -> dict:
    """The four features of one shock curve Ẽ(σ̃) (module text). Pure: no runs needed."""
    sigma = np.asarray(sigma, float)
    E = np.asarray(E, float)
    order = np.argsort(sigma)
    s, e = sigma[order], E[order]
    # Plateau: the lowest stresses, contiguous, with Ẽ within PLATEAU_TOL of Ẽ_0.
    k = 0
    while k < s.size and E0 > 0 and abs(e[k] / E0 - 1.0) <= PLATEAU_TOL:
        k += 1
    decades = float(math.log10(s[k - 1] / s[0])) if k >= 1 else 0.0
    out = {
        "E0": float(E0),
        "plateau_points": int(k),
        "plateau_decades": decades,
        "plateau_sigma_max": float(s[k - 1]) if k >= 1 else math.nan,
        "plateau_level": float(np.mean(e[:k])) if k >= 1 else math.nan,
        "plateau": bool(decades >= PLATEAU_DECADES),
        "beta": math.nan,
        "beta_err": math.nan,
        "beta_decades": 0.0,
        "power_law": False,
        "sigma_c": math.nan,
        "sigma_c_err_range": math.nan,
        "E_inf": float(E_limit),
        "fit_error": "",
    }
    try:
        f = fits.fit_above_crossover(s, e, E0)
    except ValueError as err:
        out["fit_error"] = str(err)
        return out
    bd = float(math.log10(f.law.x_max / f.law.x_min))
    out.update(beta=f.beta, beta_err=f.beta_err, beta_decades=bd, power_law=bool(bd >= BETA_DECADES),
               sigma_c=f.sigma_c, sigma_c_err_range=f.sigma_c_err_range)
    return out


def combine(per_seed: list[dict]) -> dict:
    """Features of one curve over its seeds: mean, and the standard error over seeds (⊕ the mean
    fit-range/slope error for β; σ̃_c averaged in log10)."""
    def ms(key):
        m, sd, sem = fits.mean_sd_sem([f[key] for f in per_seed])
        return m, sd, sem

    beta, beta_sd, beta_sem = ms("beta")
    fit_err = fits.mean_sd_sem([f["beta_err"] for f in per_seed])[0]
    parts = [x for x in (beta_sem, fit_err) if np.isfinite(x)]
    lsc = fits.mean_sd_sem([math.log10(f["sigma_c"]) for f in per_seed
                            if np.isfinite(f["sigma_c"]) and f["sigma_c"] > 0])
    out = {"seeds": len(per_seed)}
    for key in ("E0", "plateau_decades", "E_inf"):
        m, sd, sem = ms(key)
        out[key] = {"mean": m, "sd": sd, "sem": sem}
    out["beta"] = {"mean": beta, "sd": beta_sd, "err": math.sqrt(sum(x * x for x in parts))
                   if parts else math.nan}
    out["beta_decades_min"] = min((f["beta_decades"] for f in per_seed), default=0.0)
    out["sigma_c"] = {"mean": 10 ** lsc[0] if np.isfinite(lsc[0]) else math.nan,
                      "log10_sd": lsc[1], "log10_sem": lsc[2]}
    out["plateau_seeds"] = sum(f["plateau"] for f in per_seed)
    out["power_law_seeds"] = sum(f["power_law"] for f in per_seed)
    return out


def run(ctx: common.Context) -> dict:
    p = plan(ctx.quick)
    ctx.execute(p.specs, "rolling")
    return analyse(ctx, p)


def analyse(ctx: common.Context, p: Plan | None = None) -> dict:
    p = p or plan(ctx.quick)
    loaded, notes = common.load(ctx, p.specs)
    curves = {}
    for law in LAWS:
        for m in p.mu_r:
            cid = curve_id(law, m)
            seeds = []
            for seed in p.seeds:
                vm = loaded.get(f"s{seed}_vmin")
                pts = [(s, loaded[i]) for s in p.stresses
                       if (i := f"{cid}_s{seed}_{common.sigma_id(s)}") in loaded]
                if vm is None or not pts:
                    continue
                nu_max = float(vm.summary["final"].get("nu_max") or vm.nu)
                sig = np.array([s for s, _ in pts])
                E = np.array([nu_max / r.nu - 1.0 for _, r in pts])
                E0 = nu_max / vm.nu0 - 1.0
                lim = loaded.get(f"{cid}_s{seed}_limit")
                E_lim = nu_max / lim.nu - 1.0 if lim is not None else math.nan
                f = features(sig, E, E0, E_lim)
                if f["fit_error"]:
                    notes.append(f"{cid} seed {seed}: {f['fit_error']}")
                seeds.append({"seed": seed, "sigma": sig, "E": E, **f})
            if seeds:
                curves[cid] = {"law": law, "mu_r": m, "per_seed": seeds, **combine(seeds)}

    rep = Report("Shock curves under the rolling laws load and neck (issue 10)")
    rep.add(
        f"Ballistic deposits of N = {p.count} disks, L_y/L_x = {p.aspect_ratio:g}, "
        f"M_p = {p.mass_ratio:g} M, seeds {p.seeds}; σ̃ = {p.stresses[0]:.3g} … "
        f"{p.stresses[-1]:.3g} ({len(p.stresses)} stresses) and the σ̃ → ∞ run; "
        f"μ_r = {', '.join(f'{m:.3g}' for m in p.mu_r)}. Rolling law `load`: μ_r r̄ (R_n + F_c) "
        "(M8); `neck`: μ_r r̄ min(R_n + F_c, F_c) on necked contacts, none on others (M8b). "
        f"Plateau: lowest stresses with |Ẽ/Ẽ_0 − 1| ≤ {PLATEAU_TOL:g}, a plateau if it spans ≥ "
        f"{PLATEAU_DECADES:g} decade; β: fit range ≥ {BETA_DECADES:g} decades to count. "
        "Means over seeds ± standard error (β: ⊕ mean fit error).",
        "",
    )
    rows = []
    for c in curves.values():
        rows.append([
            c["law"], f"{c['mu_r']:.3g}", c["seeds"],
            fmt(c["E0"]["mean"], c["E0"]["sem"]),
            f"{c['plateau_decades']['mean']:.2g} ({c['plateau_seeds']}/{c['seeds']} ≥ 1)",
            f"{c['sigma_c']['mean']:.2g} (log10 ± {c['sigma_c']['log10_sem']:.2g})",
            fmt(c["beta"]["mean"], c["beta"]["err"]),
            f"{c['beta_decades_min']:.2g} ({c['power_law_seeds']}/{c['seeds']} ≥ 2)",
            fmt(c["E_inf"]["mean"], c["E_inf"]["sem"]),
        ])
    rep.table(["law", "μ_r", "seeds", "Ẽ_0", "plateau decades", "σ̃_c", "β",
               "β fit decades (min)", "Ẽ_∞"], rows)
    if curves:
        figure(ctx, p, curves)
        rep.figure("rolling_curves", "Ẽ(σ̃), mean over seeds ± standard error, per law and μ_r; "
                   "dashed: the σ̃ → ∞ floor Ẽ_∞ of each curve.")
    short = [cid for cid, c in curves.items() if c["plateau_seeds"] < c["seeds"]]
    unfit = [cid for cid, c in curves.items() if c["power_law_seeds"] < c["seeds"]]
    if short or unfit:
        rep.add(
            f"Criteria not met by every seed: plateau ≥ {PLATEAU_DECADES:g} decade in "
            f"{len(short)} of {len(curves)} curves ({', '.join(short) or '–'}), power law over ≥ "
            f"{BETA_DECADES:g} decades in {len(unfit)} ({', '.join(unfit) or '–'}). Their plateau "
            "extent and β are quoted as measured but are not a Fig. 6 plateau or exponent"
            + (" (quick size: a small system on a coarse grid)." if ctx.quick else "."),
            "",
        )
    limited = [r.spec.id for r in loaded.values() if r.status == "time_limit"]
    if limited:
        rep.add(f"{len(limited)} runs stopped at max_time: " + ", ".join(limited[:12]), "")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    summary = {"study": "rolling", "quick": ctx.quick, "count": p.count, "seeds": p.seeds,
               "mu_r": p.mu_r, "stresses": p.stresses, "curves": curves,
               "runs": common.wall_times(loaded), "notes": notes}
    report_mod.write(ctx.out, rep, summary)
    return summary


def figure(ctx, p: Plan, curves: dict) -> None:
    fig, axes = plots.new(ncols=len(LAWS))
    for ax, law in zip(np.atleast_1d(axes), LAWS):
        ax.set_xscale("log")
        ax.set_yscale("log")
        for i, m in enumerate(p.mu_r):
            c = curves.get(curve_id(law, m))
            if c is None:
                continue
            sig = np.unique(np.concatenate([f["sigma"] for f in c["per_seed"]]))
            mean, err = [], []
            for s in sig:
                v = [f["E"][f["sigma"] == s][0] for f in c["per_seed"] if np.any(f["sigma"] == s)]
                mm, _, sem = fits.mean_sd_sem(v)
                mean.append(mm)
                err.append(sem)
            plots.errorbars(ax, sig, mean, err, i=i, label=f"μ_r = {m:.3g}")
            if np.isfinite(c["E_inf"]["mean"]) and c["E_inf"]["mean"] > 0:
                ax.axhline(c["E_inf"]["mean"], color=plots.COLORS[i % len(plots.COLORS)],
                           linestyle="--", linewidth=0.8)
        e0 = [c["E0"]["mean"] for c in curves.values() if c["law"] == law]
        if e0:
            ax.axhline(float(np.mean(e0)), color="0.3", linestyle=":", linewidth=0.8,
                       label="Ẽ_0 (mean)")
        ax.set_title(f"rolling law {law}")
        ax.set_xlabel("σ̃ = σ r / F_c")
        ax.set_ylabel("Ẽ = ν_max/ν − 1")
        ax.legend(fontsize=7)
    plots.save(fig, ctx.out, "rolling_curves")
