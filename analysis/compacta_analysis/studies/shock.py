"""Shock compaction of ballistic deposits (paper Sec. 3, Fig. 6; PHYSICS.md §8).

Four systems that differ in aspect ratio L_y/L_x (1…4), number of disks N and piston mass
M_p/M (0.1…1.7), several seeds (packings) each; every packing is compacted at σ̃ log-spaced
from far below to far above the crossover, and once with cohesion and rolling friction off
(vmin) for its ν_max. Per packing: Ẽ(σ̃) = ν_max/ν − 1 against σ̃, plateau Ẽ_0 = ν_max/ν_0 − 1,
the power law Ẽ = A σ̃^(−β) above the crossover (fits.fit_above_crossover) and the crossover
stress σ̃_c where it meets Ẽ_0.

β = the mean over packings of their β; its uncertainty combines the seed-to-seed standard error
and the fit-range spread (the largest change of that mean when the fit range is varied).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import fits, plots
from .. import report as report_mod
from ..report import Claim, Report, fmt, verdict
from ..runs import RunSpec
from . import common, rolling


@dataclass(frozen=True)
class System:
    name: str
    count: int
    aspect_ratio: float
    mass_ratio: float

    def label(self) -> str:
        return f"{self.name}: N={self.count}, L_y/L_x={self.aspect_ratio:g}, M_p/M={self.mass_ratio:g}"


# The paper's range: N 242…2746, L_y/L_x 1…4, M_p 0.1…1.7 × particle mass.
FULL_SYSTEMS = [
    System("A", 242, 1.0, 0.1),
    System("B", 642, 2.0, 0.5),
    System("C", 1442, 3.0, 1.0),
    System("D", 2746, 4.0, 1.7),
]
# The demo (make demo): the paper's smallest system, enough seeds and stresses to see the
# plateau, the crossover and the power law, within ~10 minutes on 2 cores (docs/studies.md).
DEMO_SYSTEMS = [FULL_SYSTEMS[0]]
QUICK_SYSTEMS = [
    System("A", 30, 1.0, 0.1),
    System("B", 40, 2.0, 0.5),
    System("C", 50, 3.0, 1.0),
    System("D", 60, 4.0, 1.7),
]


@dataclass
class Plan:
    systems: list[System]
    seeds: list[int]
    stresses: list[float]
    max_time: dict[str, float]  # per system
    specs: list[RunSpec]


def plan(quick: bool, demo: bool = False) -> Plan:
    """quick: N = 30…60, for a look (and the tests); demo: the paper's system A alone, 3 seeds,
    σ̃ = 10⁻⁴…10³ at 2 per decade; otherwise the paper's four systems, 5 seeds, 4 per decade."""
    if demo:
        systems, seeds, stresses = DEMO_SYSTEMS, [1, 2, 3], common.log_spaced(-4, 3, 2)
    else:
        systems = QUICK_SYSTEMS if quick else FULL_SYSTEMS
        seeds = [1, 2] if quick else [1, 2, 3, 4, 5]
        stresses = common.log_spaced(-3, 1.5, 2) if quick else common.log_spaced(-4, 3, 4)
    specs, max_time = [], {}
    for sy in systems:
        h = common.deposit_height(sy.count, sy.aspect_ratio)
        # Creeping low-stress runs stop here (time_limit); the time to rest at σ̃ = 10⁻³ is
        # about 20 H.
        tmax = max(300.0, 15.0 * h) if quick else 40.0 * h
        max_time[sy.name] = tmax
        for seed in seeds:
            packing = common.ballistic(sy.count, sy.aspect_ratio, seed, sy.mass_ratio)
            specs += packing_specs(sy, seed, packing, stresses, tmax)
    return Plan(systems, seeds, stresses, max_time, specs)


def packing_specs(sy: System, seed: int, packing: dict, stresses: list[float],
                  tmax: float, dt0: float = common.DT0,
                  vmin_dt: float = common.SLOW_DT) -> list[RunSpec]:
    """The runs of one packing: shocks at every σ̃, the σ̃ → ∞ limit and the V_min run, with the
    ids `<system>_s<seed>_<σ̃ id>`, `…_limit`, `…_vmin` that curves() reads (2D and 3D). dt0: the
    shock Δt at σ̃ = 1 (common.time_step); vmin_dt: the V_min run's Δt."""
    meta = {"system": sy.name, "seed": seed}
    specs = [
        RunSpec(
            f"{sy.name}_s{seed}_{common.sigma_id(s)}",
            common.shock(packing, s, tmax, dt0),
            cost=sy.count * (1 + 0.3 * abs(math.log10(s))),
            meta={**meta, "kind": "shock", "sigma": s},
        )
        for s in stresses
    ]
    specs.append(
        RunSpec(
            f"{sy.name}_s{seed}_limit",
            common.infinite_stress_limit(packing, tmax, dt0=dt0),
            cost=sy.count * 1.5,
            meta={**meta, "kind": "limit"},
        )
    )
    specs.append(
        RunSpec(
            f"{sy.name}_s{seed}_vmin",
            common.vmin(packing, tmax, dt0=vmin_dt),
            cost=sy.count * 3.0,
            meta={**meta, "kind": "vmin"},
        )
    )
    return specs


@dataclass
class Curve:
    """Ẽ(σ̃) of one packing (system, seed)."""

    system: str
    seed: int
    nu0: float
    nu_max: float
    sigma: np.ndarray
    nu: np.ndarray
    at_rest: np.ndarray  # bool per point
    nu_limit: float = math.nan  # the σ̃ → ∞ limit: F_c → 0 with rolling friction kept
    fit: fits.CrossoverFit | None = None
    fit_error: str = ""

    @property
    def E(self) -> np.ndarray:
        return self.nu_max / self.nu - 1.0

    @property
    def E0(self) -> float:
        return self.nu_max / self.nu0 - 1.0

    @property
    def E_limit(self) -> float:
        return self.nu_max / self.nu_limit - 1.0


def curves(loaded: dict[str, common.Run], p: Plan) -> tuple[list[Curve], list[str]]:
    out, notes = [], []
    for sy in p.systems:
        for seed in p.seeds:
            vm = loaded.get(f"{sy.name}_s{seed}_vmin")
            if vm is None:
                notes.append(f"{sy.name} seed {seed}: no vmin run, packing left out")
                continue
            pts = [
                loaded[i]
                for s in p.stresses
                if (i := f"{sy.name}_s{seed}_{common.sigma_id(s)}") in loaded
            ]
            if not pts:
                continue
            nu0s = {round(r.nu0, 12) for r in pts} | {round(vm.nu0, 12)}
            if len(nu0s) > 1:
                notes.append(f"{sy.name} seed {seed}: initial ν differs between runs: {nu0s}")
            c = Curve(
                sy.name,
                seed,
                float(vm.nu0),
                float(vm.summary["final"].get("nu_max") or vm.nu),
                np.array([r.spec.meta["sigma"] for r in pts]),
                np.array([r.nu for r in pts]),
                np.array([r.at_rest for r in pts]),
            )
            lim = loaded.get(f"{sy.name}_s{seed}_limit")
            if lim is not None:
                c.nu_limit = lim.nu
            out.append(c)
    # Fits: the stresses at which a system's seed mean is consistent with Ẽ = 0 (full
    # compaction, rolling.compacted) stay out of them.
    for sy in p.systems:
        sc = [c for c in out if c.system == sy.name]
        zero = np.asarray(sorted(rolling.compacted([(c.sigma, c.E) for c in sc])), float)
        for c in sc:
            keep = ~np.isin(c.sigma, zero)
            try:
                c.fit = fits.fit_above_crossover(c.sigma[keep], c.E[keep], c.E0)
            except ValueError as e:
                c.fit_error = str(e)
                notes.append(f"{sy.name} seed {c.seed}: {e}")
    return out, notes


def mean_curve(cs: list[Curve]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """σ̃, mean Ẽ, its standard error over the curves, and the number of curves per σ̃."""
    sig = np.unique(np.concatenate([c.sigma for c in cs]))
    m, e, n = [], [], []
    for s in sig:
        vals = [c.E[c.sigma == s][0] for c in cs if np.any(c.sigma == s)]
        mean, sd, sem = fits.mean_sd_sem(vals)
        m.append(mean)
        e.append(sem)
        n.append(len(vals))
    return sig, np.array(m), np.array(e), np.array(n)


def combined_beta(cs: list[Curve]) -> dict[str, float]:
    """β = mean of the per-packing β; seed error = their standard error; range error = the
    largest change of the mean over the fit-range variations (same variation in every
    packing)."""
    fitted = [c for c in cs if c.fit is not None]
    betas = [c.fit.beta for c in fitted]
    beta, sd, sem = fits.mean_sd_sem(betas)
    # Range error: the same variation (drop, trim) in every packing, then the mean over them.
    keys = set.intersection(*(set(c.fit.variations) for c in fitted)) if fitted else set()
    range_err = math.nan
    if keys:
        means = [np.mean([-c.fit.variations[k].exponent for c in fitted]) for k in sorted(keys)]
        range_err = float(np.max(np.abs(np.array(means) - beta)))
    stat = [c.fit.beta_err_stat for c in fitted if np.isfinite(c.fit.beta_err_stat)]
    seed_err = sem if np.isfinite(sem) else (float(np.mean(stat)) if stat else math.nan)
    total = math.sqrt(sum(x * x for x in (seed_err, range_err) if np.isfinite(x)))
    lsc = [math.log10(c.fit.sigma_c) for c in fitted if np.isfinite(c.fit.sigma_c)]
    lm, lsd, lsem = fits.mean_sd_sem(lsc)
    return {
        "beta": beta,
        "beta_err": total if (np.isfinite(seed_err) or np.isfinite(range_err)) else math.nan,
        "beta_err_seeds": seed_err,
        "beta_err_range": range_err,
        "beta_sd": sd,
        "packings": len(fitted),
        "sigma_crossover": 10**lm if np.isfinite(lm) else math.nan,
        "log10_sigma_crossover_sd": lsd,
        "log10_sigma_crossover_sem": lsem,
    }


def run(ctx: common.Context) -> dict:
    p = plan(ctx.quick, bool(ctx.options.get("demo")))
    ctx.execute(p.specs, "shock")
    return analyse(ctx, p)


def analyse(ctx: common.Context, p: Plan | None = None, *, study: str = "shock",
            title: str = "Shock compaction of ballistic deposits (paper Fig. 6)",
            paper_beta: str = "β ≈ 3/4", intro: str = "", extra=None,
            stress: str = "σ̃ = σ r/F_c") -> dict:
    """The analysis of a shock study's runs (2D, and 3D for shock3d): `study` names the summary
    and prefixes the figures; `paper_beta` is the paper's value in the β claim; `intro` a first
    paragraph; extra(report, summary, loaded, plan) adds sections and claims before writing;
    `stress` the definition of σ̃ (2D σ r/F_c, 3D σ r²/F_c) in the text and the figure."""
    p = p or plan(ctx.quick, bool(ctx.options.get("demo")))
    loaded, notes = common.load(ctx, p.specs)
    cs, more = curves(loaded, p)
    notes += more
    rep = Report(title)
    if not cs:
        rep.add("No finished runs.", "", *[f"- {n}" for n in notes])
        report_mod.write(ctx.out, rep, {"study": study, "notes": notes})
        return {"study": study, "notes": notes}

    total = combined_beta(cs)
    per_system = {}
    for sy in p.systems:
        sc = [c for c in cs if c.system == sy.name]
        if sc:
            per_system[sy.name] = {
                **combined_beta(sc),
                "label": sy.label(),
                "nu0": fits.mean_sd_sem([c.nu0 for c in sc])[:2],
                "nu_max": fits.mean_sd_sem([c.nu_max for c in sc])[:2],
                "E0": fits.mean_sd_sem([c.E0 for c in sc])[:2],
            }
    E_lim = fits.mean_sd_sem([c.E_limit for c in cs])
    nu0 = fits.mean_sd_sem([c.nu0 for c in cs])
    numax = fits.mean_sd_sem([c.nu_max for c in cs])
    E0 = fits.mean_sd_sem([c.E0 for c in cs])

    # Pooled mean curve (all packings) for the shape checks: local slopes and an offset fit.
    sig, Em, Ee, n = mean_curve(cs)
    local = []
    for k in range(sig.size - 1):
        if Em[k] > 0 and Em[k + 1] > 0:
            local.append(
                (
                    math.sqrt(sig[k] * sig[k + 1]),
                    -math.log10(Em[k + 1] / Em[k]) / math.log10(sig[k + 1] / sig[k]),
                )
            )
    offset = None
    try:
        lo = fits.power_law_range(sig, Em, E0[0], 0.5)
        sel = sig >= lo
        offset = fits.fit_offset_power_law(sig[sel], Em[sel])
    except (ValueError, RuntimeError) as e:
        notes.append(f"offset power law not fitted: {e}")

    broken = None
    try:
        broken = fits.fit_broken_power_law(sig, Em)
    except ValueError as e:
        notes.append(f"broken power law not fitted: {e}")

    figs = figures(ctx, p, cs, total, per_system, sig, Em, Ee, local, offset, study, stress)
    # The other features of Fig. 6 per packing (rolling.features): plateau extent and floor.
    feats = [rolling.features(c.sigma, c.E, c.E0, c.E_limit) for c in cs]
    plateau_dec = fits.mean_sd_sem([f["plateau_decades"] for f in feats])
    plateau_n = sum(f["plateau"] for f in feats)

    # ---- report ----------------------------------------------------------------------------
    if intro:
        rep.add(intro, "")
    rep.add(
        f"Ẽ = ν_max/ν − 1 (Eq. 2) after shock compaction at the piston stress {stress}, "
        "each packing with the ν_max of its own V_min run (cohesion and rolling friction off). "
        "Fit range: the stresses at which Ẽ ≤ Ẽ_0/2 (and all higher ones); crossover σ̃_c: "
        "where the fitted power law meets the packing's own plateau Ẽ_0 = ν_max/ν_0 − 1. "
        "Uncertainties: seed-to-seed standard error ⊕ fit-range spread (drop 0.3/0.5/0.7, "
        "highest stress left out).",
        "",
    )
    rep.add("## Systems", "")
    rows = []
    for sy in p.systems:
        ps = per_system.get(sy.name)
        if not ps:
            continue
        rows.append(
            [
                sy.label(),
                ps["packings"],
                fmt(ps["nu0"][0], ps["nu0"][1], 3),
                fmt(ps["nu_max"][0], ps["nu_max"][1], 3),
                fmt(ps["E0"][0], ps["E0"][1]),
                fmt(ps["beta"], ps["beta_err"]),
                f"{ps['sigma_crossover']:.2g}",
            ]
        )
    rep.table(["system", "packings", "ν_0 (mean ± sd)", "ν_max", "Ẽ_0", "β", "σ̃_c"], rows)
    rep.add(
        f"All packings: β = {fmt(total['beta'], total['beta_err'])} "
        f"(seeds ± {total['beta_err_seeds']:.2g}, fit range ± {total['beta_err_range']:.2g}), "
        f"σ̃_c = {total['sigma_crossover']:.2g} (log10 sd {total['log10_sigma_crossover_sd']:.2g}), "
        f"ν_0 = {fmt(nu0[0], nu0[1], 3)}, ν_max = {fmt(numax[0], numax[1], 3)}.",
        "",
    )
    for name, cap in figs:
        rep.figure(name, cap)
    if local:
        rep.add("Local slopes −dlog Ẽ/dlog σ̃ of the mean curve:", "")
        rep.table(
            ["σ̃ (midpoint)", "local β"], [[f"{s:.3g}", f"{b:.3f}"] for s, b in local]
        )
    if offset is not None:
        rep.add(
            "Offset power law Ẽ = Ẽ_∞ + A σ̃^(−β') on the mean curve above the crossover "
            f"(a floor that the compaction does not go below): Ẽ_∞ = "
            f"{fmt(offset.offset, offset.offset_err)}, β' = {fmt(offset.beta, offset.beta_err)}.",
            "",
        )
    if np.isfinite(E_lim[0]):
        rep.add(
            "σ̃ → ∞ limit of the model (F_c = 10⁻⁴ at σ = 1, i.e. σ̃ = 10⁴; Coulomb and rolling "
            f"friction kept, rolling law {common.ROLLING_LAW}, μ_r = {common.MU_R:g}): Ẽ_∞ = "
            f"{fmt(E_lim[0], E_lim[2])} "
            f"(sd {E_lim[1]:.2g} over packings). A power law Ẽ ~ σ̃^(−β) down to Ẽ → 0 needs "
            "Ẽ_∞ = 0; a positive Ẽ_∞ is a floor that bends the log-log curve at high stress.",
            "",
        )
    if broken is not None:
        rep.add(
            "Broken power law (plateau, knee, power law; all free) on the mean curve: knee at "
            f"σ̃ = {broken.x_c:.2g}, plateau {broken.plateau:.3g}, exponent "
            f"{fmt(broken.beta, broken.beta_err)}. The crossover σ̃_c above extrapolates the "
            "fitted power law up to the packing's Ẽ_0; it lies below the lowest stress run "
            "when Ẽ there is already below Ẽ_0.",
            "",
        )
    limited = [r.spec.id for r in loaded.values() if r.status == "time_limit"]
    if limited:
        rep.add(
            f"{len(limited)} runs stopped at max_time before coming to rest (creep at low "
            "stress or jitter); they are plotted with open markers: " + ", ".join(limited[:12])
            + (" …" if len(limited) > 12 else ""),
            "",
        )
    balance_text, balance = common.balance_note(loaded)
    if balance_text:
        rep.add(balance_text, "")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    # A β tests 3/4 only when it is a power law over ≥ 2 decades (in every packing) and known
    # to better than 0.1 (issue 10); otherwise the verdict says why it is inconclusive.
    fit_decades = min((math.log10(c.fit.law.x_max / c.fit.law.x_min) for c in cs if c.fit),
                      default=0.0)
    beta_verdict = verdict(total["beta"], total["beta_err"], 0.75, 0.05)
    short = []
    if fit_decades < rolling.BETA_DECADES:
        short.append(f"fit range {fit_decades:.2g} decades < {rolling.BETA_DECADES:g}")
    if not (total["beta_err"] < rolling.BETA_MAX_ERR):
        short.append(f"uncertainty ≥ {rolling.BETA_MAX_ERR:g}")
    if short and np.isfinite(total["beta"]):
        beta_verdict = f"inconclusive ({', '.join(short)}; {beta_verdict})"
    rep.claim(
        Claim(
            "Shock compaction: Ẽ ~ σ̃^(−β) above a crossover (Eq. 4)",
            paper_beta,
            f"β = {fmt(total['beta'], total['beta_err'])} over ≥ {fit_decades:.2g} decades",
            f"{study}_fig6",
            beta_verdict,
            "paper's ≈ taken as ± 0.05",
        )
    )
    lowest = min(float(c.sigma.min()) for c in cs)
    rep.claim(
        Claim(
            "A plateau Ẽ ≈ Ẽ_0 below the crossover (Fig. 6)",
            "Ẽ constant at low σ̃, then the power law",
            f"plateau over {fmt(plateau_dec[0], plateau_dec[2])} decades from σ̃ = {lowest:.2g} "
            f"(|Ẽ/Ẽ_0 − 1| ≤ {rolling.PLATEAU_TOL:g}); {plateau_n} of {len(feats)} packings ≥ "
            f"{rolling.PLATEAU_DECADES:g} decade; σ̃_c = {total['sigma_crossover']:.2g}",
            f"{study}_fig6",
            "agrees" if plateau_n == len(feats) else
            ("partly" if plateau_n else "disagrees"),
            "a plateau counts when it spans ≥ 1 decade",
        )
    )
    rep.claim(
        Claim(
            "Ẽ vanishes at high stress (Fig. 6; Fig. 9: the shock comes down to V_min)",
            "Ẽ → 0",
            f"σ̃ → ∞ run: Ẽ_∞ = {fmt(E_lim[0], E_lim[2])}",
            f"{study}_fig6",
            verdict(E_lim[0], E_lim[2], 0.0, rolling.RESOLUTION),
            f"0 within ± {rolling.RESOLUTION:g} (resolution of ν at high stress)",
        )
    )
    # Weak dependence on the system: spread of β between systems against their errors, and the
    # spread of Ẽ between systems at fixed σ̃ against the change of Ẽ over the stress range.
    bs = [(v["beta"], v["beta_err"]) for v in per_system.values() if np.isfinite(v["beta"])]
    if len(bs) >= 2:
        vals = np.array([b for b, _ in bs])
        errs = np.array([e if np.isfinite(e) else 0 for _, e in bs])
        chi2 = float(np.sum((vals - vals.mean()) ** 2 / np.maximum(errs, 1e-9) ** 2))
        between, over = system_spread(cs, p)
        weak = between < over
        rep.claim(
            Claim(
                "Dependence on L_y/L_x, N, M_p much weaker than on σ̃",
                "weak (Fig. 6)",
                f"β per system {', '.join(f'{b:.2f}' for b in vals)} (χ² = {chi2:.1f} for "
                f"{len(vals) - 1} dof); Ẽ between systems varies by ×{between:.2f} at fixed σ̃, "
                f"by ×{over:.1f} over the fit range",
                f"{study}_fig6",
                "agrees" if weak else "disagrees",
            )
        )
    summary = {
        "study": study,
        "quick": ctx.quick,
        "demo": bool(ctx.options.get("demo")),
        "beta_fit_decades_min": fit_decades,
        "plateau_decades": {"mean": plateau_dec[0], "sd": plateau_dec[1], "sem": plateau_dec[2]},
        "plateau_packings": plateau_n,
        "beta": total["beta"],
        "beta_err": total["beta_err"],
        "beta_err_seeds": total["beta_err_seeds"],
        "beta_err_range": total["beta_err_range"],
        "sigma_crossover": total["sigma_crossover"],
        "log10_sigma_crossover_sd": total["log10_sigma_crossover_sd"],
        "nu0": {"mean": nu0[0], "sd": nu0[1]},
        "E_infinite_stress": {"mean": E_lim[0], "sd": E_lim[1], "sem": E_lim[2]},
        "nu_max": {"mean": numax[0], "sd": numax[1]},
        "E0": {"mean": E0[0], "sd": E0[1]},
        "prefactor_mean": float(np.exp(np.mean([math.log(c.fit.law.prefactor) for c in cs if c.fit])))
        if any(c.fit for c in cs)
        else math.nan,
        "systems": per_system,
        "packings": [
            {
                "system": c.system,
                "seed": c.seed,
                "nu0": c.nu0,
                "nu_max": c.nu_max,
                "E0": c.E0,
                "E_infinite_stress": c.E_limit,
                "beta": c.fit.beta if c.fit else None,
                "beta_err_stat": c.fit.beta_err_stat if c.fit else None,
                "beta_err_range": c.fit.beta_err_range if c.fit else None,
                "sigma_crossover": c.fit.sigma_c if c.fit else None,
                "fit_sigma_min": c.fit.law.x_min if c.fit else None,
                "sigma": c.sigma,
                "E": c.E,
                "at_rest": c.at_rest,
            }
            for c in cs
        ],
        "mean_curve": {"sigma": sig, "E": Em, "E_sem": Ee, "n": n},
        "local_slopes": local,
        "offset_fit": offset.__dict__ if offset else None,
        "broken_fit": broken.__dict__ if broken else None,
        "runs": common.wall_times(loaded),
        "balance": balance,
        "notes": notes,
    }
    if extra is not None:
        extra(rep, summary, loaded, p)
    report_mod.write(ctx.out, rep, summary)
    return summary


def system_spread(cs: list[Curve], p: Plan) -> tuple[float, float]:
    """(median over σ̃ in the common fit range of max/min of the system-mean Ẽ, ratio of the
    pooled mean Ẽ between the lowest and highest stress of that range)."""
    by_sys = {}
    for sy in p.systems:
        sc = [c for c in cs if c.system == sy.name]
        if sc:
            by_sys[sy.name] = mean_curve(sc)
    lo = max((c.fit.law.x_min for c in cs if c.fit), default=math.nan)
    sig, Em, _, _ = mean_curve(cs)
    ratios = []
    for s in sig[sig >= lo]:
        vals = [m[np.argmin(abs(sg - s))] for sg, m, _, _ in by_sys.values() if np.any(sg == s)]
        vals = [v for v in vals if v > 0]
        if len(vals) >= 2:
            ratios.append(max(vals) / min(vals))
    in_range = (sig >= lo) & (Em > 0)
    over = float(Em[in_range][0] / Em[in_range][-1]) if np.count_nonzero(in_range) >= 2 else math.nan
    return (float(np.median(ratios)) if ratios else math.nan), over


def figures(ctx, p, cs, total, per_system, sig, Em, Ee, local, offset, study="shock",
            stress="σ̃ = σ r/F_c"):
    """The figures <study>_fig6, <study>_scaling, <study>_local_slope (study: shock, shock3d)."""
    out = []
    # Fig. 6: Ẽ vs σ̃ for the four systems, fitted lines with the exponent in the legend.
    fig, ax = plots.new()
    ax.set_xscale("log")
    ax.set_yscale("log")
    for i, sy in enumerate(p.systems):
        sc = [c for c in cs if c.system == sy.name]
        if not sc:
            continue
        s, m, e, _ = mean_curve(sc)
        plots.errorbars(ax, s, m, e, i=i, label=sy.label())
        rest = np.array([all(c.at_rest[c.sigma == x].all() for c in sc if np.any(c.sigma == x)) for x in s])
        if (~rest).any():
            plots.errorbars(ax, s[~rest], m[~rest], None, i=i, markerfacecolor="white")
        fitted = [c for c in sc if c.fit]
        if fitted:
            A = float(np.exp(np.mean([math.log(c.fit.law.prefactor) for c in fitted])))
            b = per_system[sy.name]["beta"]
            x_lo = min(c.fit.law.x_min for c in fitted)
            plots.line(
                ax,
                lambda x, A=A, b=b: A * x ** (-b),
                x_lo,
                max(s),
                label=f"fit {sy.name}: β = {fmt(b, per_system[sy.name]['beta_err'])}",
                color=plots.COLORS[i % len(plots.COLORS)],
            )
    if np.isfinite(total["sigma_crossover"]):
        ax.axvline(total["sigma_crossover"], color="0.6", linewidth=0.8, linestyle=":")
    good = Em > 0
    if good.any():
        k = int(np.argmax(sig >= total.get("sigma_crossover", sig[0]))) if np.isfinite(
            total["sigma_crossover"]
        ) else 0
        plots.slope_guide(ax, sig[good][max(k, 0)], Em[good][max(k, 0)], -0.75, 3, "slope −3/4 (paper)")
    ax.set_xlabel(stress.replace("σ r/", "σ r / ").replace("σ r²/", "σ r² / "))
    ax.set_ylabel("Ẽ = ν_max/ν − 1")
    ax.set_title(f"shock compaction, β = {fmt(total['beta'], total['beta_err'])}")
    ax.legend(fontsize=6)
    plots.save(fig, ctx.out, f"{study}_fig6")
    out.append((f"{study}_fig6", "Final volume excess against the piston stress (paper Fig. 6); "
                "open markers: runs stopped at max_time; dotted: mean crossover stress."))

    # Scaling plot: Ẽ/Ẽ_0 against σ̃/σ̃_c for every packing.
    fig, ax = plots.new()
    ax.set_xscale("log")
    ax.set_yscale("log")
    for i, sy in enumerate(p.systems):
        for j, c in enumerate([c for c in cs if c.system == sy.name and c.fit]):
            plots.errorbars(
                ax,
                c.sigma / c.fit.sigma_c,
                c.E / c.E0,
                None,
                i=i,
                label=sy.name if j == 0 else None,
                markersize=4,
            )
    if np.isfinite(total["beta"]):
        plots.line(ax, lambda x: np.minimum(1, x ** (-total["beta"])), 1e-3, 1e5,
                   label=f"min(1, x^−β), β = {total['beta']:.2f}")
    ax.set_xlabel("σ̃ / σ̃_c")
    ax.set_ylabel("Ẽ / Ẽ_0")
    ax.set_title("crossover scaling (outlook of the paper)")
    ax.legend(fontsize=7)
    plots.save(fig, ctx.out, f"{study}_scaling")
    out.append((f"{study}_scaling", "Every packing rescaled by its plateau Ẽ_0 and crossover σ̃_c."))

    # Local slope of the mean curve, with the fitted β and the paper's 3/4.
    if local:
        fig, ax = plots.new()
        ax.set_xscale("log")
        xs, bs = zip(*local)
        ax.plot(xs, bs, "o-", label="local −dlog Ẽ/dlog σ̃ (mean curve)")
        ax.axhline(0.75, color="0.4", linestyle="--", label="3/4 (paper)")
        if np.isfinite(total["beta"]):
            ax.axhspan(total["beta"] - total["beta_err"], total["beta"] + total["beta_err"],
                       color="C1", alpha=0.25, label=f"fitted β = {fmt(total['beta'], total['beta_err'])}")
        if offset is not None:
            ax.axhline(offset.beta, color="C2", linestyle=":", label=f"offset fit β' = {offset.beta:.2f}")
        ax.set_xlabel("σ̃")
        ax.set_ylabel("local exponent")
        ax.legend(fontsize=7)
        plots.save(fig, ctx.out, f"{study}_local_slope")
        out.append((f"{study}_local_slope", "Local exponent of the mean Ẽ(σ̃): a power law is a plateau."))
    return out
