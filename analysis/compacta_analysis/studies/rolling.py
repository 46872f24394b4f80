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

Variants (issue 10: what else moves the features), for the studies' own law and μ_r
(common.ROLLING_LAW, common.MU_R):
- a looser deposit, capture distance r_capt = CAPTURE (ν_0 ≈ 0.25 against 0.34 for r_capt = 0 at
  N = 242);
- a larger system (N = LARGE_COUNT, the same L_y/L_x and M_p/M), fewer seeds and stresses;
- the reference packing: besides the paper's V_min (cohesion and rolling friction off, Coulomb
  kept), a V_min without Coulomb friction too (the densest reference), and the curve's own
  σ̃ → ∞ shock as reference, Ẽ_∞-ref = ν_∞/ν − 1 (no analysis-free floor by construction: it
  asks whether the approach to the shock's own jammed state is a power law). Points with
  Ẽ_∞-ref < RESOLUTION (the seed scatter of ν at high stress) are left out of that fit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import fits, plots, scenario_toml
from .. import report as report_mod
from ..report import Report, fmt, verdict
from ..runs import RunSpec
from . import common

LAWS = ["load", "neck"]
CAPTURE = 1.0  # r_capt of the looser-deposit variant [r]
LARGE_COUNT = 1000  # N of the larger-system variant
RESOLUTION = 0.01  # smallest Ẽ_∞-ref that enters a fit; the tolerance of "Ẽ_∞ = 0" (seed scatter)
PAPER_BETA, PAPER_BETA_TOL = 0.75, 0.05
BETA_MAX_ERR = 0.1  # a β with a larger uncertainty does not test 3/4 (issue 10, "Done when")
PLATEAU_TOL = 0.1  # |Ẽ/Ẽ_0 − 1| within the plateau
PLATEAU_DECADES = 1.0  # a plateau spans at least this many decades of σ̃
BETA_DECADES = 2.0  # β is a power law over at least this many decades


@dataclass(frozen=True)
class Group:
    """A family of curves that share a packing kind: the main grid or one variant."""

    name: str
    prefix: str  # of every run id of the group ("" for the main grid)
    count: int
    aspect_ratio: float
    mass_ratio: float
    capture: float
    seeds: tuple[int, ...]
    laws: tuple[str, ...]
    mu_r: tuple[float, ...]
    stresses: tuple[float, ...]
    max_time: float
    label: str = ""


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
    groups: list[Group] = field(default_factory=list)

    def all_groups(self) -> list[Group]:
        """The groups; a Plan made by hand without groups is its main grid alone."""
        if self.groups:
            return self.groups
        return [Group("main", "", self.count, self.aspect_ratio, self.mass_ratio, 0.0,
                      tuple(self.seeds), tuple(LAWS), tuple(self.mu_r), tuple(self.stresses),
                      self.max_time, "main grid")]


def curve_id(law: str, mu_r: float) -> str:
    return f"{law}_mur{math.log10(mu_r):+.2f}"


def max_time(count: int, aspect: float, quick: bool) -> float:
    h = common.deposit_height(count, aspect)
    return max(300.0, 15.0 * h) if quick else 40.0 * h


def groups(quick: bool) -> list[Group]:
    """The main grid (both laws × μ_r × seeds × σ̃) and the variants for the studies' law and
    μ_r. Sized for a 2-core machine at the paper's system A (docs/studies.md, rolling study):
    1 μ_r per decade, σ̃ 2 per decade, 3 seeds; the larger system with one seed, 1 per decade."""
    law, mu = common.ROLLING_LAW, common.MU_R
    if quick:
        n, big, seeds = 30, 60, (1, 2, 3)
        mu_r = tuple(common.log_spaced(-2, 0, 1))
        stresses = tuple(common.log_spaced(-3, 2, 1))
        big_stresses, big_seeds = stresses, (1,)
    else:
        n, big, seeds = 242, LARGE_COUNT, (1, 2, 3)
        mu_r = tuple(common.log_spaced(-2, 0, 1))
        stresses = tuple(common.log_spaced(-4, 3, 2))
        big_stresses, big_seeds = tuple(common.log_spaced(-4, 3, 1)), (1,)
    tm = max_time(n, 1.0, quick)
    return [
        Group("main", "", n, 1.0, 0.1, 0.0, seeds, tuple(LAWS), mu_r, stresses, tm,
              "main grid"),
        Group("capture", f"capt{CAPTURE:g}_", n, 1.0, 0.1, CAPTURE, seeds, (law,), (mu,),
              stresses, tm, f"r_capt = {CAPTURE:g} r"),
        Group("large", f"N{big}_", big, 1.0, 0.1, 0.0, big_seeds, (law,), (mu,), big_stresses,
              max_time(big, 1.0, quick), f"N = {big}"),
    ]


def packing(g: Group, seed: int) -> dict:
    pk = common.ballistic(g.count, g.aspect_ratio, seed, g.mass_ratio)
    if g.capture:
        pk["packing"]["capture_distance"] = float(g.capture)
    return pk


def vmin_id(g: Group, seed: int, frictionless: bool = False) -> str:
    return f"{g.prefix}s{seed}_vmin" + ("_mu0" if frictionless else "")


def group_specs(g: Group) -> list[RunSpec]:
    specs = []
    scale = g.count * (g.count / 242.0) ** 1.15  # N^2.15 relative to N (docs/cluster.md)
    for seed in g.seeds:
        pk = packing(g, seed)
        base = {"seed": seed, "group": g.name}
        # ν_max: cohesion and rolling friction off, so one V_min run per packing serves all laws.
        specs.append(RunSpec(vmin_id(g, seed), common.vmin(pk, g.max_time), cost=scale * 3.0,
                             meta={**base, "kind": "vmin"}))
        if g.name == "main":
            # The densest reference: Coulomb friction off as well.
            sc = scenario_toml.merge(common.vmin(pk, g.max_time), {"particles": {"friction": 0.0}})
            specs.append(RunSpec(vmin_id(g, seed, True), sc, cost=scale * 3.0,
                                 meta={**base, "kind": "vmin", "reference": "mu0"}))
        for law in g.laws:
            for m in g.mu_r:
                cid = g.prefix + curve_id(law, m)
                mat = {"particles": {"rolling_friction": float(m), "rolling_law": law}}
                meta = {**base, "law": law, "mu_r": m, "curve": cid}
                for s in g.stresses:
                    specs.append(RunSpec(
                        f"{cid}_s{seed}_{common.sigma_id(s)}",
                        common.shock(pk, s, g.max_time, **mat),
                        cost=scale * (1 + 0.3 * abs(math.log10(s))),
                        meta={**meta, "kind": "shock", "sigma": s}))
                lim = common.infinite_stress_limit(pk, g.max_time)
                specs.append(RunSpec(f"{cid}_s{seed}_limit", scenario_toml.merge(lim, mat),
                                     cost=scale * 1.5, meta={**meta, "kind": "limit"}))
    return specs


def plan(quick: bool) -> Plan:
    gs = groups(quick)
    main = gs[0]
    specs = [s for g in gs for s in group_specs(g)]
    return Plan(main.count, main.aspect_ratio, main.mass_ratio, list(main.seeds),
                list(main.mu_r), list(main.stresses), main.max_time, specs, gs)


def compacted(per_seed: list[tuple[np.ndarray, np.ndarray]]) -> set[float]:
    """The stresses at which the seed mean of Ẽ is consistent with full compaction, Ẽ = 0
    (mean − 2 standard errors ≤ 0; with one seed, Ẽ ≤ 0). Such points carry no exponent: on
    log axes they are noise about 0 (and Ẽ < 0 happens, the V_min packing not being the
    densest), so they stay out of the power-law fits of every seed."""
    sig = np.unique(np.concatenate([s for s, _ in per_seed])) if per_seed else []
    out = set()
    for x in sig:
        v = [e[s == x][0] for s, e in per_seed if np.any(s == x)]
        m, _, sem = fits.mean_sd_sem(v)
        if m <= 0 or (np.isfinite(sem) and m - 2.0 * sem <= 0):
            out.add(float(x))
    return out


def features(sigma, E, E0: float, E_limit: float = math.nan, exclude=()) -> dict:
    """The four features of one shock curve Ẽ(σ̃) (module text). Pure: no runs needed. The
    stresses in `exclude` (compacted(): Ẽ consistent with 0) stay out of the power-law fit."""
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
        keep = ~np.isin(s, np.asarray(list(exclude), float))
        f = fits.fit_above_crossover(s[keep], e[keep], E0)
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


def picture(c: dict) -> dict:
    """Which of the paper's Fig. 6 features one curve (seed means) shows: a plateau in every
    seed, a power law over ≥ 2 decades in every seed, β consistent with 3/4 (report.verdict with
    the paper's ≈ as ± 0.05, and an uncertainty below BETA_MAX_ERR) and a floor that vanishes (Ẽ_∞ consistent with 0 by report.verdict,
    with RESOLUTION as the tolerance)."""
    n = c["seeds"]
    beta, err = c["beta"]["mean"], c["beta"]["err"]
    e_inf, e_sem = c["E_inf"]["mean"], c["E_inf"]["sem"]
    floor_zero = verdict(e_inf, e_sem, 0.0, RESOLUTION).startswith("agrees")
    beta_ok = (verdict(beta, err, PAPER_BETA, PAPER_BETA_TOL).startswith("agrees")
               and bool(np.isfinite(err)) and err < BETA_MAX_ERR)
    out = {
        "plateau": c["plateau_seeds"] == n,
        "power_law": c["power_law_seeds"] == n,
        "beta_3_4": bool(beta_ok),
        "floor_vanishes": floor_zero,
    }
    out["all"] = all(out.values())
    return out


def run(ctx: common.Context) -> dict:
    p = plan(ctx.quick)
    ctx.execute(p.specs, "rolling")
    return analyse(ctx, p)


def seed_curve(loaded, g: Group, cid: str, seed: int, stresses) -> dict | None:
    """Ẽ(σ̃) of one curve and seed against the paper's V_min, its features, and the same
    against the curve's own σ̃ → ∞ state (the reference variant)."""
    vm = loaded.get(vmin_id(g, seed))
    pts = [(s, loaded[i]) for s in stresses
           if (i := f"{cid}_s{seed}_{common.sigma_id(s)}") in loaded]
    if vm is None or not pts:
        return None
    nu_max = float(vm.summary["final"].get("nu_max") or vm.nu)
    nu0 = float(vm.nu0)
    sig = np.array([s for s, _ in pts])
    nu = np.array([r.nu for _, r in pts])
    E = nu_max / nu - 1.0
    lim = loaded.get(f"{cid}_s{seed}_limit")
    nu_inf = float(lim.nu) if lim is not None else math.nan
    out = {"seed": seed, "sigma": sig, "E": E, "nu": nu, "nu0": nu0, "nu_max": nu_max,
           "nu_inf": nu_inf, "E0_value": nu_max / nu0 - 1.0, "E_inf_value": nu_max / nu_inf - 1.0}
    mu0 = loaded.get(vmin_id(g, seed, True))
    out["nu_max_mu0"] = float(mu0.nu) if mu0 is not None else math.nan
    if np.isfinite(nu_inf):
        E_ref = nu_inf / nu - 1.0
        keep = E_ref >= RESOLUTION
        out["ref"] = (features(sig[keep], E_ref[keep], nu_inf / nu0 - 1.0, 0.0)
                      if np.count_nonzero(keep) else None)
    else:
        out["ref"] = None
    return out


def analyse(ctx: common.Context, p: Plan | None = None) -> dict:
    p = p or plan(ctx.quick)
    loaded, notes = common.load(ctx, p.specs)
    curves = {}
    for g in p.all_groups():
        for law in g.laws:
            for m in g.mu_r:
                cid = g.prefix + curve_id(law, m)
                seeds = []
                for seed in g.seeds:
                    sc = seed_curve(loaded, g, cid, seed, g.stresses)
                    if sc is not None:
                        seeds.append(sc)
                if not seeds:
                    continue
                zero = compacted([(s["sigma"], s["E"]) for s in seeds])
                for sc in seeds:
                    sc.update(features(sc["sigma"], sc["E"], sc["E0_value"], sc["E_inf_value"],
                                       exclude=zero))
                    if sc["fit_error"]:
                        notes.append(f"{cid} seed {sc['seed']}: {sc['fit_error']}")
                c = {"group": g.name, "group_label": g.label, "count": g.count,
                     "compacted_sigma": sorted(zero),
                     "capture": g.capture, "law": law, "mu_r": m, "per_seed": seeds,
                     **combine(seeds)}
                refs = [s["ref"] for s in seeds if s["ref"] is not None]
                c["ref_inf"] = combine(refs) if refs else None
                for key in ("nu0", "nu_max", "nu_max_mu0", "nu_inf"):
                    mm, sd, sem = fits.mean_sd_sem([s[key] for s in seeds])
                    c[key] = {"mean": mm, "sd": sd, "sem": sem}
                c["picture"] = picture(c)
                c["local_slopes"] = local_slopes(seeds)
                curves[cid] = c

    rep = Report("Shock curves under the rolling laws load and neck (issue 10)")
    main = p.all_groups()[0]
    rep.add(
        f"Ballistic deposits of N = {main.count} disks, L_y/L_x = {main.aspect_ratio:g}, "
        f"M_p = {main.mass_ratio:g} M, seeds {list(main.seeds)}; σ̃ = {main.stresses[0]:.3g} … "
        f"{main.stresses[-1]:.3g} ({len(main.stresses)} stresses) and the σ̃ → ∞ run; "
        f"μ_r = {', '.join(f'{m:.3g}' for m in main.mu_r)}. Rolling law `load`: μ_r r̄ (R_n + F_c) "
        "(M8); `neck`: μ_r r̄ min(R_n + F_c, F_c) on necked contacts, none on others (M8b). "
        f"Plateau: lowest stresses with |Ẽ/Ẽ_0 − 1| ≤ {PLATEAU_TOL:g}, a plateau if it spans ≥ "
        f"{PLATEAU_DECADES:g} decade; β: fit range ≥ {BETA_DECADES:g} decades to count. "
        "Means over seeds ± standard error (β: ⊕ mean fit error). Numerics: ε = "
        f"{common.PHYSICS['solver']['tolerance']:g}, Δt(σ̃ = 1) = {common.time_step(1.0):g}, "
        f"Δt(σ̃ = 10⁻⁴) = {common.time_step(1e-4):g}.",
        "",
    )

    def feature_row(c):
        pic = c["picture"]
        return [
            c["group_label"], c["law"], f"{c['mu_r']:.3g}", c["seeds"],
            fmt(c["E0"]["mean"], c["E0"]["sem"]),
            f"{c['plateau_decades']['mean']:.2g} ({c['plateau_seeds']}/{c['seeds']} ≥ 1)",
            f"{c['sigma_c']['mean']:.2g} (log10 ± {c['sigma_c']['log10_sem']:.2g})",
            fmt(c["beta"]["mean"], c["beta"]["err"]),
            f"{c['beta_decades_min']:.2g} ({c['power_law_seeds']}/{c['seeds']} ≥ 2)",
            fmt(c["E_inf"]["mean"], c["E_inf"]["sem"]),
            " ".join(k for k in ("plateau", "power_law", "beta_3_4", "floor_vanishes")
                     if pic[k]) or "–",
        ]

    header = ["packings", "law", "μ_r", "seeds", "Ẽ_0", "plateau decades", "σ̃_c", "β",
              "β fit decades (min)", "Ẽ_∞", "Fig. 6 features met"]
    rep.add("## The four features per curve", "")
    rep.table(header, [feature_row(c) for c in curves.values()])
    full = [cid for cid, c in curves.items() if c["picture"]["all"]]
    rep.add(
        "Fig. 6 features met: `plateau` (every seed ≥ 1 decade), `power_law` (every seed ≥ 2 "
        "decades), `beta_3_4` (β agrees with 3/4 at the paper's ± 0.05, with an uncertainty below "
        f"{BETA_MAX_ERR:g}), `floor_vanishes` (Ẽ_∞ consistent with 0: within 2 √(sem² + {RESOLUTION:g}²)). Curves with all four: "
        + (", ".join(full) if full else "none") + ".",
        "",
    )
    if curves:
        figure(ctx, p, curves)
        rep.figure("rolling_curves", "Ẽ(σ̃), mean over seeds ± standard error, per law and μ_r; "
                   "dashed: the σ̃ → ∞ floor Ẽ_∞ of each curve.")
    rep.add("## The reference packing", "")
    rep.add(
        "ν_max: the paper's V_min (cohesion and rolling friction off, Coulomb friction kept); "
        "ν_max(μ = 0): V_min without Coulomb friction too (main grid only); ν_∞: the curve's "
        "σ̃ → ∞ shock (F_c = 10⁻⁴ at σ = 1, the law and μ_r kept). β with the σ̃ → ∞ reference: "
        f"the fit above the crossover of ν_∞/ν − 1 on the points where it is ≥ {RESOLUTION:g}.",
        "",
    )
    rows = []
    for cid, c in curves.items():
        r = c["ref_inf"]
        rows.append([
            c["group_label"], c["law"], f"{c['mu_r']:.3g}",
            nu_fmt(c["nu0"]), nu_fmt(c["nu_max"]), nu_fmt(c["nu_max_mu0"]), nu_fmt(c["nu_inf"]),
            fmt(r["beta"]["mean"], r["beta"]["err"]) if r else "n/a",
            f"{r['beta_decades_min']:.2g} ({r['power_law_seeds']}/{r['seeds']} ≥ 2)" if r else "n/a",
        ])
    rep.table(["packings", "law", "μ_r", "ν_0", "ν_max", "ν_max(μ = 0)", "ν_∞",
               "β (ref ν_∞)", "fit decades (min)"], rows)
    rep.add("## Local slopes −dlog Ẽ/dlog σ̃ of the mean curves", "")
    sig_all = sorted({s for c in curves.values() for s, _ in c["local_slopes"]})
    if sig_all:
        rows = []
        for cid, c in curves.items():
            d = dict(c["local_slopes"])
            rows.append([cid] + [f"{d[s]:.2f}" if s in d else "" for s in sig_all])
        rep.table(["curve"] + [f"{s:.2g}" for s in sig_all], rows)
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
        rep.add(f"{len(limited)} runs stopped at max_time: " + ", ".join(limited[:12])
                + (" …" if len(limited) > 12 else ""), "")
    balance_text, balance = common.balance_note(loaded)
    if balance_text:
        rep.add(balance_text, "")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    summary = {"study": "rolling", "quick": ctx.quick, "count": p.count, "seeds": p.seeds,
               "mu_r": p.mu_r, "stresses": p.stresses, "curves": curves,
               "groups": [g.__dict__ for g in p.all_groups()],
               "full_picture": full, "balance": balance,
               "runs": common.wall_times(loaded), "notes": notes}
    report_mod.write(ctx.out, rep, summary)
    return summary


def nu_fmt(v: dict) -> str:
    """A solid fraction to 4 decimals ± its standard error (1 digit)."""
    if not np.isfinite(v["mean"]):
        return "n/a"
    return f"{v['mean']:.4f}" + (f" ± {v['sem']:.1g}" if np.isfinite(v["sem"]) else "")


def local_slopes(per_seed: list[dict]) -> list[tuple[float, float]]:
    """(σ̃ midpoint, −dlog Ẽ/dlog σ̃) of the seed-mean curve between neighbouring stresses."""
    sig, mean = mean_curve(per_seed)[:2]
    out = []
    for k in range(sig.size - 1):
        if mean[k] > 0 and mean[k + 1] > 0:
            out.append((float(math.sqrt(sig[k] * sig[k + 1])),
                        float(-math.log10(mean[k + 1] / mean[k]) / math.log10(sig[k + 1] / sig[k]))))
    return out


def mean_curve(per_seed: list[dict]):
    sig = np.unique(np.concatenate([f["sigma"] for f in per_seed]))
    mean, err = [], []
    for s in sig:
        v = [f["E"][f["sigma"] == s][0] for f in per_seed if np.any(f["sigma"] == s)]
        mm, _, sem = fits.mean_sd_sem(v)
        mean.append(mm)
        err.append(sem)
    return sig, np.array(mean), np.array(err)


def figure(ctx, p: Plan, curves: dict) -> None:
    panels = [(law, "main") for law in LAWS] + [("variants", None)]
    fig, axes = plots.new(ncols=len(panels))
    for ax, (law, group) in zip(np.atleast_1d(axes), panels):
        ax.set_xscale("log")
        ax.set_yscale("log")
        if group == "main":
            chosen = [c for c in curves.values() if c["group"] == "main" and c["law"] == law]
            title = f"rolling law {law}"
        else:
            # The studies' law and μ_r: main grid against the variants.
            chosen = [c for c in curves.values() if c["law"] == common.ROLLING_LAW
                      and math.isclose(c["mu_r"], common.MU_R)]
            title = f"variants ({common.ROLLING_LAW}, μ_r = {common.MU_R:g})"
        for i, c in enumerate(chosen):
            sig, mean, err = mean_curve(c["per_seed"])
            label = f"μ_r = {c['mu_r']:.3g}" if group == "main" else c["group_label"]
            plots.errorbars(ax, sig, mean, err, i=i, label=label)
            if np.isfinite(c["E_inf"]["mean"]) and c["E_inf"]["mean"] > 0:
                ax.axhline(c["E_inf"]["mean"], color=plots.COLORS[i % len(plots.COLORS)],
                           linestyle="--", linewidth=0.8)
        ax.set_title(title)
        ax.set_xlabel("σ̃ = σ r / F_c")
        ax.set_ylabel("Ẽ = ν_max/ν − 1")
        if chosen:
            ax.legend(fontsize=7)
    plots.save(fig, ctx.out, "rolling_curves")
