"""Quasi-static compaction (paper Secs. 7-8, the test proposed there; PHYSICS.md §6).

One packing (per seed) is compacted by successive stress increments, log-spaced from far
below to far above the crossover, and relaxed to rest at every level (protocol quasistatic,
levels.csv). Ẽ = ν_max/ν − 1 with the ν_max of a V_min run of the same packing; the power law
Ẽ = A σ̃^(−α) above the crossover (same fit rules as the shock study) gives α, and Eq. (20)
predicts β = α(1 + α) for shock compaction, compared with the shock study's β when one is
given (--shock DIR; a folder without a summary gets the shock study run into it).

Rest criteria of a level: the levels share one set, so they cannot scale with the stress as in
the shock runs: piston speed < 5·10⁻⁴ and kinetic energy < 10⁻⁵ per disk for 10 time units.
The light piston (M_p = 0.1 M) accelerates to 5·10⁻⁴ within ~6 time units even at σ̃ = 10⁻⁴
when the packing yields, so a yielding level is not mistaken for rest; levels whose solver
jitter exceeds the thresholds end at `level_time`, which is recorded (at_rest = 0 in
levels.csv) and counted in the report. Δt = Δt_0: the piston moves slowly at every level.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import fits, plots, scenario_toml, theory
from .. import report as report_mod
from ..report import Claim, Report, fmt, verdict
from ..runs import RunSpec
from . import common


def settings(quick: bool, demo: bool = False) -> dict:
    """quick: N = 60, one seed; demo: the paper's system A (N = 242), two seeds, the quick
    levels (about 3 CPU-minutes); full: N = 1000, three seeds, 43 levels up to σ̃ = 10³."""
    small = quick or demo
    return {
        "count": 60 if quick else (242 if demo else 1000),
        "aspect_ratio": 1.0,
        "mass_ratio": 0.1,
        "seeds": [1] if quick else ([1, 2] if demo else [1, 2, 3]),
        "stress_start": 1e-4,
        "stress_end": 10**1.5 if small else 1e3,
        "levels": 17 if small else 43,  # 3 (6) levels per decade
        "level_time": 100.0 if small else 600.0,
    }


def plan(quick: bool, demo: bool = False) -> list[RunSpec]:
    return specs_for(settings(quick, demo))


def specs_for(s: dict, dimension: int = 2, solver: dict | None = None,
              vmin_dt: float = common.SLOW_DT) -> list[RunSpec]:
    """Per seed the quasi-static run `qs_s<seed>` with the levels of `s` (settings()) and the
    V_min run `vmin_s<seed>` of the same packing, of disks (2D) or spheres (3D); `solver`
    overrides the quasi-static run's Δt, ε (default SLOW_DT, SLOW_TOLERANCE), vmin_dt the V_min
    run's Δt."""
    specs = []
    solver = solver or {"time_step": common.SLOW_DT, "tolerance": common.SLOW_TOLERANCE}
    for seed in s["seeds"]:
        packing = common.ballistic(s["count"], s["aspect_ratio"], seed, s["mass_ratio"],
                                   dimension=dimension)
        qs = scenario_toml.merge(
            common.PHYSICS,
            packing,
            {
                "protocol": {
                    "kind": "quasistatic",
                    "stress_start": s["stress_start"],
                    "stress_end": s["stress_end"],
                    "levels": s["levels"],
                    "max_time": s["level_time"],
                    "rest_velocity": 5e-4,
                    "rest_energy": 1e-5,
                    "rest_time": 10.0,
                    **common.STUDY_BALANCE,
                },
                "solver": dict(solver),
                "output": {"series_interval": 1.0, "profile_interval": 0.0},
            },
        )
        specs.append(
            RunSpec(f"qs_s{seed}", qs, cost=s["count"] * s["levels"], meta={"seed": seed})
        )
        specs.append(
            RunSpec(
                f"vmin_s{seed}",
                common.vmin(packing, 2000.0, dt0=vmin_dt),
                cost=s["count"] * 3,
                meta={"seed": seed, "kind": "vmin"},
            )
        )
    return specs


def shock_reference(ctx: common.Context, study: str = "shock") -> dict | None:
    """The summary of the shock study `study` (shock, shock3d) in --shock DIR (that study is
    run there first when the folder has none)."""
    d = ctx.options.get("shock")
    if not d:
        return None
    d = Path(d)
    summary = common.read_study_summary(d)
    if summary is None or summary.get("study") != study:
        from . import STUDIES

        sub = common.Context(d.resolve(), ctx.quick, ctx.jobs, ctx.compacta, {}, ctx.log,
                             ctx.analyse_only)
        summary = STUDIES[study].run(sub)
    return summary


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick, bool(ctx.options.get("demo")))
    ctx.execute(specs, "quasistatic")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None, *, s: dict | None = None,
            dimension: int = 2, study: str = "quasistatic", shock_study: str = "shock",
            title: str = "Quasi-static compaction (paper Secs. 7-8)", intro: str = "") -> dict:
    """The analysis of a quasi-static study's runs (2D; 3D for quasistatic3d, whose runs have no
    energy books: the energy comparison is left out there). `s`: the settings the specs were
    made with; `shock_study`: the study that --shock DIR holds."""
    specs = specs or plan(ctx.quick, bool(ctx.options.get("demo")))
    s = s or settings(ctx.quick, bool(ctx.options.get("demo")))
    loaded, notes = common.load(ctx, specs)
    rep = Report(title)
    if intro:
        rep.add(intro, "")
    samples = []
    for seed in s["seeds"]:
        qs, vm = loaded.get(f"qs_s{seed}"), loaded.get(f"vmin_s{seed}")
        if qs is None or vm is None:
            notes.append(f"seed {seed}: quasi-static or vmin run missing")
            continue
        lv = qs.levels()
        nu_max = float(vm.summary["final"].get("nu_max") or vm.nu)
        E = nu_max / lv["nu"] - 1.0
        E0 = nu_max / qs.nu0 - 1.0
        sample = {
            "seed": seed,
            "nu0": qs.nu0,
            "nu_max": nu_max,
            "E0": E0,
            "sigma": lv["sigma_tilde"],
            "E": E,
            "nu": lv["nu"],
            "at_rest": lv["at_rest"],
            "sigma_x": lv["sigma_tilde_x"],
            "sigma_y": lv["sigma_tilde_y"],
            "time": lv["time"],
            "fit": None,
        }
        try:
            sample["fit"] = fits.fit_above_crossover(lv["sigma_tilde"], E, E0)
        except ValueError as e:
            notes.append(f"seed {seed}: {e}")
        # Dissipated energy at each level from the series (piston work − kinetic energy); 3D
        # runs have no energy books (docs/formats.md, "3D runs").
        ser = qs.series()
        if "dissipated_energy" in ser:
            sample["dissipated"] = np.interp(lv["time"], ser["time"], ser["dissipated_energy"])
        sample["V_min"] = common.particle_volume(qs.summary["particles"], dimension) / nu_max
        samples.append(sample)

    fitted = [x for x in samples if x["fit"] is not None]
    alphas = [x["fit"].beta for x in fitted]  # CrossoverFit.beta: the fitted exponent, here α
    alpha, sd, sem = fits.mean_sd_sem(alphas)
    if len(fitted) == 1:
        f = fitted[0]["fit"]
        alpha_err = f.beta_err
        err_parts = {"stat": f.beta_err_stat, "range": f.beta_err_range}
    elif fitted:
        rng = float(np.mean([x["fit"].beta_err_range for x in fitted]))
        alpha_err = math.hypot(sem, rng if np.isfinite(rng) else 0)
        err_parts = {"seeds": sem, "range": rng}
    else:
        alpha_err, err_parts = math.nan, {}
    beta_pred, beta_pred_err = theory.beta_from_alpha(alpha, alpha_err)
    # σ_y(Ẽ) = C Ẽ^(−1/α) (Eq. 19): from Ẽ = A σ̃^(−α), C = A^(1/α).
    C = (
        float(np.exp(np.mean([math.log(x["fit"].law.prefactor) for x in fitted]))) ** (1 / alpha)
        if fitted
        else math.nan
    )
    sigma_c = (
        float(10 ** np.mean([math.log10(x["fit"].sigma_c) for x in fitted])) if fitted else math.nan
    )
    levels_total = sum(len(x["sigma"]) for x in samples)
    levels_rest = int(sum(np.sum(x["at_rest"] > 0) for x in samples))

    shock_summary = shock_reference(ctx, shock_study)
    figs = figures(ctx, samples, alpha, alpha_err, shock_summary, study)

    rep.add(
        f"{len(samples)} sample(s), N = {s['count']}, L_y/L_x = {s['aspect_ratio']:g}, "
        f"M_p/M = {s['mass_ratio']:g}; {s['levels']} levels from σ̃ = {s['stress_start']:g} to "
        f"{s['stress_end']:g}, each relaxed until at rest or {s['level_time']:g} time units "
        f"({levels_rest} of {levels_total} levels came to rest).",
        "",
        f"α = {fmt(alpha, alpha_err)} ({', '.join(f'{k} ± {v:.2g}' for k, v in err_parts.items())}), "
        f"crossover σ̃_c = {sigma_c:.2g}; consolidation law σ̃_y = C Ẽ^(−1/α) with C = {C:.3g}.",
        "",
        f"Eq. (20): β = α(1 + α) = {fmt(beta_pred, beta_pred_err)}.",
        "",
    )
    for name, cap in figs:
        rep.figure(name, cap)
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    rep.claim(
        Claim(
            "Quasi-static: Ẽ ~ σ̃^(−α) (Eq. 5)",
            "α ≈ 1/2 (implied by β ≈ 3/4; experiments)",
            f"α = {fmt(alpha, alpha_err)}",
            f"{study}_E_sigma",
            verdict(alpha, alpha_err, 0.5, 0.05),
        )
    )
    comparison = {}
    if shock_summary and shock_summary.get("beta") is not None:
        b, be = shock_summary["beta"], shock_summary.get("beta_err") or math.nan
        comparison = {"beta_shock": b, "beta_shock_err": be}
        rep.claim(
            Claim(
                "Front theory: β = α(1 + α) (Eq. 20)",
                "β = α(1+α)",
                f"α(1+α) = {fmt(beta_pred, beta_pred_err)} vs shock β = {fmt(b, be)}",
                f"{study}_E_sigma",
                verdict(beta_pred, math.hypot(beta_pred_err, be), b),
            )
        )
    # Energy: quasi-static dissipation (measured, Eq. 17) against shock dissipation to the same
    # Ẽ_2 (Eq. 16, with the shock law σ̃_1(Ẽ_2) when a shock study is given).
    energy = energy_comparison(samples, shock_summary) if all(
        "dissipated" in x for x in samples) else []
    if energy:
        rep.add(
            "Dissipated energy per V_min to reach Ẽ_2: the shock study's mean curve (Eq. 16, "
            "σ̃_1 (Ẽ_0 − Ẽ_2)) against the work measured on the quasi-static levels, and Eq. (17) "
            "with the fitted quasi-static law:",
            "",
        )
        rep.table(
            ["shock σ̃_1", "Ẽ_2", "quasi-static (measured)", "Eq. 17 with the fitted law",
             "shock (Eq. 16)", "ratio shock/qs"],
            [[f"{r[4]:.3g}", f"{r[0]:.3g}", f"{r[1]:.3g}", f"{r[2]:.3g}", f"{r[3]:.3g}",
              f"{r[3] / r[1]:.2g}"] for r in energy],
        )
        more = all(r[3] > r[1] for r in energy if np.isfinite(r[3]))
        rep.claim(
            Claim(
                "Shock compaction costs more energy than quasi-static (Eqs. 16-17)",
                "E_shock > E_qs",
                f"E_shock/E_qs = {', '.join(f'{r[3] / r[1]:.2g}' for r in energy if r[1] > 0)}",
                f"{study}_E_sigma",
                "agrees" if more else "disagrees",
                "shock and quasi-static packings differ (same preparation)",
            )
        )
    summary = {
        "study": study,
        "quick": ctx.quick,
        "alpha": alpha,
        "alpha_err": alpha_err,
        "alpha_err_parts": err_parts,
        "beta_predicted": beta_pred,
        "beta_predicted_err": beta_pred_err,
        "consolidation_C": C,
        "sigma_crossover": sigma_c,
        "levels_at_rest": levels_rest,
        "levels_total": levels_total,
        **comparison,
        "samples": [
            {k: v for k, v in x.items() if k != "fit"}
            | {"alpha": x["fit"].beta if x["fit"] else None}
            for x in samples
        ],
        "energy": energy,
        "runs": common.wall_times(loaded),
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary


def energy_comparison(samples, shock_summary):
    """Energy per V_min to compact to Ẽ_2: shock (Eq. 16, σ̃_1 (Ẽ_0 − Ẽ_2) with the shock study's
    mean Ẽ_2 at σ̃_1 and mean Ẽ_0; equal to its measured dissipation at rest) against the
    quasi-static work measured on the levels (interpolated at the same Ẽ_2) and Eq. (17) with
    the fitted law. Rows: the shock stresses in its power-law range (Ẽ_2 ≤ Ẽ_0/2) whose Ẽ_2
    the quasi-static run also reached."""
    rows = []
    if not samples or not shock_summary or not shock_summary.get("mean_curve"):
        return rows
    x = samples[0]
    mc = shock_summary["mean_curve"]
    E0s = (shock_summary.get("E0") or {}).get("mean")
    if E0s is None:
        return rows
    # Quasi-static cumulative work per V_min as a function of Ẽ (Ẽ decreases level by level).
    E_qs = np.asarray(x["E"], float)
    W_qs = np.asarray(x["dissipated"], float) / x["V_min"]
    order = np.argsort(E_qs)
    fit = x["fit"]
    for s1, E2 in zip(mc["sigma"], mc["E"]):
        if E2 is None or not (0 < E2 <= 0.5 * E0s) or not (E_qs.min() <= E2 <= E_qs.max()):
            continue
        qs = float(np.interp(E2, E_qs[order], W_qs[order]))
        eq17 = math.nan
        if fit is not None:
            C = fit.law.prefactor ** (1 / fit.beta)
            eq17 = theory.quasistatic_dissipation_power_law(1.0, E2, x["E0"], C, fit.beta)
        sh = theory.shock_dissipation(float(s1), 1.0, E0s, float(E2))
        rows.append((float(E2), qs, eq17, sh, float(s1)))
    return rows


def figures(ctx, samples, alpha, alpha_err, shock_summary, study="quasistatic"):
    """<study>_E_sigma (Ẽ of the levels with the fits and the shock curve) and <study>_stresses."""
    out = []
    fig, ax = plots.new()
    ax.set_xscale("log")
    ax.set_yscale("log")
    for i, x in enumerate(samples):
        rest = x["at_rest"] > 0
        plots.errorbars(ax, x["sigma"][rest], x["E"][rest], None, i=i,
                        label=f"quasi-static, seed {x['seed']}")
        if (~rest).any():
            plots.errorbars(ax, x["sigma"][~rest], x["E"][~rest], None, i=i,
                            markerfacecolor="white", label="level ended at max_time")
        if x["fit"] is not None:
            f = x["fit"]
            plots.line(ax, f.law, f.law.x_min, f.law.x_max, color=plots.COLORS[i % 10],
                       label=f"fit: α = {fmt(f.beta, f.beta_err)}")
    if shock_summary and shock_summary.get("mean_curve"):
        mc = shock_summary["mean_curve"]
        sg = np.array(mc["sigma"], float)
        Em = np.array([np.nan if v is None else v for v in mc["E"]], float)
        ax.plot(sg, Em, "k.--", linewidth=0.8, label=f"shock (β = {shock_summary['beta']:.2f})")
    if samples and samples[0]["fit"] is not None:
        f = samples[0]["fit"]
        plots.slope_guide(ax, f.law.x_min, f.law(f.law.x_min), -0.5, 2, "slope −1/2")
    ax.set_xlabel("σ̃")
    ax.set_ylabel("Ẽ")
    ax.set_title(f"quasi-static compaction, α = {fmt(alpha, alpha_err)}")
    ax.legend(fontsize=7)
    plots.save(fig, ctx.out, f"{study}_E_sigma")
    out.append((f"{study}_E_sigma", "Volume excess of the relaxed levels against the level stress."))

    fig, ax = plots.new()
    ax.set_xscale("log")
    ax.set_yscale("log")
    for i, x in enumerate(samples):
        ok = (x["sigma_y"] > 0) & (x["sigma_x"] > 0)
        ax.plot(x["sigma_y"][ok], x["sigma_x"][ok], plots.MARKERS[i] + "-", label=f"seed {x['seed']}")
    ax.set_xlabel("σ̃_y (relaxed level)")
    ax.set_ylabel("σ̃_x")
    ax.legend(fontsize=7)
    plots.save(fig, ctx.out, f"{study}_stresses")
    out.append((f"{study}_stresses", "Principal stresses of the relaxed levels."))
    return out
