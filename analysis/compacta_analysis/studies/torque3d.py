"""Rolling and torsion friction and the porosity of a weakly loaded 3D packing (issue 14, point 6;
Bartels et al. 2005, cited by the paper for the torsion friction of its 3D simulations).

Cohesive ballistic deposits of spheres are shock-compacted at the small stress σ̃ = σ r²/F_c =
10⁻¹ (below the crossover: the weakly loaded packing keeps most of its porosity) with rolling
friction μ_r ∈ {0, 0.1, 1} × torsion friction μ_o ∈ {0, 0.1, 1}, each on the same seeds
(packings). The porosity 1 − ν of the final state is compared between the combinations, paired
by seed:

    Δν(μ_r, μ_o) = ν(μ_r, μ_o) − ν(0, 0),
    interaction I(μ_r, μ_o) = Δν(μ_r, μ_o) − Δν(μ_r, 0) − Δν(0, μ_o),

the effects are additive where I = 0 within its standard error over seeds.

Rolling law "load" (docs/physics.md M8, M13): |T_r| ≤ μ_r r̄ R̂_n and |T_o| ≤ μ_o r̄ R̂_n with the
shifted load R̂_n = R_n + F_c, torques that scale with the contact's load as Coulomb friction
does (Bartels et al.'s resistances are proportional to the normal force). Under the studies'
default "neck" law a contact without a neck has no rolling or torsion resistance at all and a
necked one saturates at F_c, so μ_r and μ_o would act only on part of the contacts.
Everything else is the shock3d study's: μ = 0.3, F_c = 1, d_c = 10⁻³ r, N = 400, L_y/L_x = 1,
M_p = 0.5 M, Δt(σ̃) = common.time_step(σ̃, DT0_3D) (a quarter of the 2D step), ε = 10⁻³, the
shock rest rule.
"""

from __future__ import annotations

import itertools

import numpy as np

from .. import fits, plots
from .. import report as report_mod
from ..report import Claim, Report, fmt, verdict
from ..runs import RunSpec
from . import common

MU_R = [0.0, 0.1, 1.0]
MU_O = [0.0, 0.1, 1.0]
LAW = "load"
SIGMA = 0.1
# ν differences below this are taken as none in the additivity verdict (it is added in
# quadrature to the standard error; the seed s.e. of Δν at N = 400 is larger).
NU_RESOLUTION = 1e-3


def settings(quick: bool) -> dict:
    """Full: N = 400 spheres, 8 seeds (72 shocks, ~1 CPU-hour on this machine); quick:
    N = 40, 2 seeds."""
    return {"count": 40 if quick else 400, "aspect_ratio": 1.0, "mass_ratio": 0.5,
            "seeds": [1, 2] if quick else list(range(1, 9)), "sigma": SIGMA}


def run_id(seed: int, mu_r: float, mu_o: float) -> str:
    return f"s{seed}_r{mu_r:g}_o{mu_o:g}"


def plan(quick: bool, demo: bool = False) -> list[RunSpec]:  # noqa: ARG001 (no demo size)
    s = settings(quick)
    h = common.deposit_height(s["count"], s["aspect_ratio"], dimension=3)
    tmax = max(300.0, 15.0 * h) if quick else 40.0 * h
    specs = []
    for seed in s["seeds"]:
        for mu_r, mu_o in itertools.product(MU_R, MU_O):
            packing = common.ballistic(s["count"], s["aspect_ratio"], seed, s["mass_ratio"],
                                       dimension=3, torsion_friction=mu_o)
            sc = common.shock(packing, s["sigma"], tmax, common.DT0_3D,
                              particles={"rolling_friction": mu_r, "rolling_law": LAW})
            specs.append(RunSpec(run_id(seed, mu_r, mu_o), sc, cost=s["count"] * (1 + mu_r),
                                 meta={"seed": seed, "mu_r": mu_r, "mu_o": mu_o}))
    return specs


def table(nu: dict[tuple[float, float, int], float], seeds: list[int]) -> dict:
    """From ν by (μ_r, μ_o, seed): per combination the porosity 1 − ν, Δν and the interaction I
    (module text), each as mean, sd, s.e. over the seeds that have all the runs it needs."""
    out = {}
    for mu_r, mu_o in itertools.product(MU_R, MU_O):
        need = {(mu_r, mu_o), (0.0, 0.0), (mu_r, 0.0), (0.0, mu_o)}
        ok = [k for k in seeds if all((a, b, k) in nu for a, b in need)]
        have = [k for k in seeds if (mu_r, mu_o, k) in nu]
        por = fits.mean_sd_sem([1.0 - nu[(mu_r, mu_o, k)] for k in have])
        d = fits.mean_sd_sem([nu[(mu_r, mu_o, k)] - nu[(0.0, 0.0, k)] for k in ok])
        inter = fits.mean_sd_sem([nu[(mu_r, mu_o, k)] - nu[(mu_r, 0.0, k)] - nu[(0.0, mu_o, k)]
                                  + nu[(0.0, 0.0, k)] for k in ok])
        add = fits.mean_sd_sem([nu[(mu_r, 0.0, k)] + nu[(0.0, mu_o, k)] - 2 * nu[(0.0, 0.0, k)]
                                for k in ok])
        out[(mu_r, mu_o)] = {
            "mu_r": mu_r, "mu_o": mu_o, "seeds": len(have), "paired_seeds": len(ok),
            "porosity": dict(zip(("mean", "sd", "sem"), por)),
            "delta_nu": dict(zip(("mean", "sd", "sem"), d)),
            "additive_prediction": dict(zip(("mean", "sd", "sem"), add)),
            "interaction": dict(zip(("mean", "sd", "sem"), inter)),
        }
    return out


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "torque3d")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    specs = specs or plan(ctx.quick)
    s = settings(ctx.quick)
    loaded, notes = common.load(ctx, specs)
    nu = {(r.spec.meta["mu_r"], r.spec.meta["mu_o"], r.spec.meta["seed"]): r.nu
          for r in loaded.values()}
    nu0 = fits.mean_sd_sem(sorted({round(r.nu0, 12) for r in loaded.values()}))
    tab = table(nu, s["seeds"])
    limited = sorted(r.spec.id for r in loaded.values() if r.status == "time_limit")
    rep = Report("Rolling and torsion friction and the porosity of a weakly loaded 3D packing "
                 "(Bartels et al. 2005)")
    rep.add(
        f"Spheres, N = {s['count']}, L_y/L_x = L_z/L_x = {s['aspect_ratio']:g}, M_p/M = "
        f"{s['mass_ratio']:g}, seeds {s['seeds']}; shock at σ̃ = σ r²/F_c = {s['sigma']:g}; "
        f"μ = {common.MU:g}, F_c = 1, rolling law \"{LAW}\" (|T_r| ≤ μ_r r̄ R̂_n, |T_o| ≤ μ_o r̄ "
        "R̂_n: torques in proportion to the shifted load, as Coulomb friction; module text). "
        f"Initial ν_0 = {fmt(nu0[0], nu0[1], 3)} (mean ± sd over the deposits).", "",
        "Δν = ν(μ_r, μ_o) − ν(0, 0) and the interaction I = Δν(μ_r, μ_o) − Δν(μ_r, 0) − "
        "Δν(0, μ_o), paired by seed; mean ± standard error over seeds.", "")

    def cell(st, key, d=4):
        v = st[key]
        return fmt(v["mean"], v["sem"], d) if st["seeds"] else "n/a"

    rows = []
    for (mu_r, mu_o), st in tab.items():
        rows.append([f"{mu_r:g}", f"{mu_o:g}", st["seeds"], cell(st, "porosity"),
                     cell(st, "delta_nu"), cell(st, "additive_prediction"),
                     cell(st, "interaction")])
    rep.table(["μ_r", "μ_o", "seeds", "porosity 1 − ν", "Δν", "Δν(μ_r,0) + Δν(0,μ_o)",
               "interaction I"], rows)
    figs = figures(ctx, tab)
    for name, cap in figs:
        rep.figure(name, cap)
    if limited:
        rep.add(f"{len(limited)} runs stopped at max_time: " + ", ".join(limited), "")
    balance_text, balance = common.balance_note(loaded, kinds=("shock",))
    if balance_text:
        rep.add(balance_text, "")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    for key, label in (((1.0, 0.0), "rolling"), ((0.0, 1.0), "torsion")):
        d = tab[key]["delta_nu"]
        rep.claim(Claim(
            f"{label.capitalize()} friction raises the porosity of the weakly loaded packing",
            "studied by Bartels et al. 2005 (its numbers are not in the repository)",
            f"Δν({key[0]:g}, {key[1]:g}) = {fmt(d['mean'], d['sem'], 3)}",
            "torque3d_porosity",
            ("agrees" if d["mean"] + 2 * d["sem"] < 0 else
             ("inconclusive (0 within 2 s.e.)" if abs(d["mean"]) <= 2 * d["sem"]
              else "disagrees")) if np.isfinite(d["mean"]) else "not measured",
            "agrees: Δν < 0 by more than 2 s.e."))
    both = [st for (a, b), st in tab.items() if a > 0 and b > 0]
    verdicts = [verdict(st["interaction"]["mean"], st["interaction"]["sem"], 0.0, NU_RESOLUTION)
                for st in both]
    measured = [v for v in verdicts if v != "not measured"]
    worst = max(both, key=lambda st: abs(st["interaction"]["mean"])
                if np.isfinite(st["interaction"]["mean"]) else -1.0)
    rep.claim(Claim(
        "The effects of rolling and torsion friction on ν are additive",
        "no value in the paper (tested here)",
        f"largest |I| at μ_r = {worst['mu_r']:g}, μ_o = {worst['mu_o']:g}: I = "
        f"{fmt(worst['interaction']['mean'], worst['interaction']['sem'], 3)}; "
        + "; ".join(f"({st['mu_r']:g}, {st['mu_o']:g}): {v}" for st, v in zip(both, verdicts)),
        "torque3d_additivity",
        ("agrees" if all(v.startswith("agrees") for v in measured) else "disagrees")
        if measured else "not measured",
        f"I = 0 within 2 (s.e. ⊕ {NU_RESOLUTION:g}) at every μ_r, μ_o > 0"))
    summary = {
        "study": "torque3d", "quick": ctx.quick, "rolling_law": LAW, "sigma": s["sigma"],
        "count": s["count"], "seeds": s["seeds"], "nu0": {"mean": nu0[0], "sd": nu0[1]},
        "table": list(tab.values()),
        "nu": [{"mu_r": a, "mu_o": b, "seed": k, "nu": v} for (a, b, k), v in sorted(nu.items())],
        "time_limit_runs": limited, "balance": balance, "runs": common.wall_times(loaded),
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary


def figures(ctx, tab: dict) -> list[tuple[str, str]]:
    out = []
    fig, ax = plots.new()
    pos = {m: i for i, m in enumerate(MU_R)}
    for i, mu_o in enumerate(MU_O):
        pts = [tab[(mu_r, mu_o)] for mu_r in MU_R if tab[(mu_r, mu_o)]["seeds"]]
        plots.errorbars(ax, [pos[p["mu_r"]] for p in pts], [p["porosity"]["mean"] for p in pts],
                        [p["porosity"]["sem"] for p in pts], i=i, label=f"μ_o = {mu_o:g}",
                        linestyle="-")
    ax.set_xticks(list(pos.values()), [f"{m:g}" for m in MU_R])
    ax.set_xlabel("rolling friction μ_r")
    ax.set_ylabel("porosity 1 − ν (mean ± s.e.)")
    ax.set_title(f"weakly loaded 3D packing, σ̃ = {SIGMA:g}, law {LAW}")
    ax.legend(fontsize=7)
    plots.save(fig, ctx.out, "torque3d_porosity")
    out.append(("torque3d_porosity", "Porosity after the shock at σ̃ = 0.1 against μ_r, one line "
                "per torsion friction μ_o."))

    fig, ax = plots.new()
    pts = [st for (a, b), st in tab.items() if a > 0 and b > 0 and st["paired_seeds"]]
    for i, st in enumerate(pts):
        ax.errorbar(st["additive_prediction"]["mean"], st["delta_nu"]["mean"],
                    xerr=st["additive_prediction"]["sem"], yerr=st["delta_nu"]["sem"],
                    fmt=plots.MARKERS[i % len(plots.MARKERS)], capsize=2,
                    label=f"μ_r = {st['mu_r']:g}, μ_o = {st['mu_o']:g}")
    vals = [v for st in pts for v in (st["additive_prediction"]["mean"], st["delta_nu"]["mean"])
            if np.isfinite(v)]
    if vals:
        lo, hi = min(vals + [0.0]), max(vals + [0.0])
        pad = 0.1 * (hi - lo or 1e-3)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", linewidth=0.8,
                label="additive")
    ax.set_xlabel("Δν(μ_r, 0) + Δν(0, μ_o)")
    ax.set_ylabel("Δν(μ_r, μ_o)")
    ax.legend(fontsize=7)
    plots.save(fig, ctx.out, "torque3d_additivity")
    out.append(("torque3d_additivity", "Combined effect against the sum of the single effects "
                "(paired by seed, ± s.e.); on the dashed line the effects are additive."))
    return out

