"""Crossover scaling: every ballistic shock curve on one plot Ẽ/Ẽ_0 against σ̃/σ̃_c (paper
Sec. 10, outlook: "a scaling function for the crossover"; issue 15).

Data: the shock study's packings (its systems and seeds) and the rolling study's curves (both
rolling laws, every μ_r, and its variants: a looser deposit, a larger system), read from their
summary.json (`--shock DIR`, `--rolling DIR`; without them the two studies are run into
DIR/shock and DIR/rolling: --quick, --demo = shock --demo with the rolling study at its full
size, which is the same system A, N = 242; otherwise both at full size). A curve that appears
in both (the shock demo's system A is the rolling study's neck, μ_r = 1 main grid: the same
scenarios, the same bits) is taken once.

Each packing (one seed of one curve) is rescaled either by its curve's scales (the mean Ẽ_0 of
its seeds and the log-mean of their σ̃_c: the collapse of different systems, laws and μ_r) or by
its own plateau Ẽ_0 = ν_max/ν_0 − 1 and its own crossover σ̃_c (where its fitted power law meets
Ẽ_0, fits.fit_above_crossover; packings without a fit are left out and counted): the second also
asks the seed-to-seed differences to scale, with the noise of each packing's σ̃_c estimate.
Besides the studies' σ̃_c (a property of the power-law fit: for a curve that bends onto a floor,
its shallow fit meets Ẽ_0 decades below the knee), the half-drop stress σ̃_½ (where Ẽ/Ẽ_0 = 1/2,
interpolated; half_drop_stress) is tried as the crossover scale: it needs no power law. Points
whose curve mean is consistent with Ẽ = 0 (rolling.compacted: compacted to V_min within the
seed scatter) and points with Ẽ ≤ 0 stay out (no logarithm), as in the fits.

Collapse quality, on log10 y (y = Ẽ/Ẽ_0 after scaling, Ẽ before):
- master curve f(x) = (1 + x^k)^(−β/k) (plateau 1 for x ≪ 1, x^(−β) for x ≫ 1: the two
  asymptotes that the scaling imposes), β and k fitted to the collapsed points; before scaling
  the same form with a free amplitude and crossover, A (1 + (σ̃/s)^k)^(−β/k), 4 parameters;
  R = rms residual of log10 y about the fitted curve, and the ratio R_after/R_before (< 1: the
  scaling gathers the curves);
- spread at fixed abscissa: in bins of half a decade of x (after) or at each σ̃ of the grid
  (before), the standard deviation of log10 y over the curves in it, averaged over bins with
  ≥ 2 curves; and the ratio; the same on the crossover region alone (points with
  Ẽ/Ẽ_0 ≥ NEAR = 0.2, above the floors and the compaction to V_min);
- χ²/dof: per curve and σ̃ the seed mean of the packings' residuals about the master curve
  (each at its own σ̃/σ̃_c) against its standard error over the seeds (chi2_of_means): ≈ 1 when
  the curves differ from one master curve only by their seed scatter. Curves of one seed have
  no error and stay out.
Subsets: all data, the `neck` law (every μ_r), the studies' defaults (neck, μ_r = 1: shock
study and rolling variants), the `load` law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import plots
from .. import report as report_mod
from ..report import Claim, Report, fmt
from . import common, rolling

LN10 = math.log(10.0)
CHI2_OK = 2.0  # χ²/dof at or below which the curves collapse within their seed scatter
SPREAD_OK = 0.7  # spread ratio below which the scaling gathers the curves
BIN_DECADES = 0.5  # width of the x bins of the spread measure [decades]
NEAR = 0.2  # the crossover region: points with Ẽ/Ẽ_0 ≥ NEAR (above the floors and V_min)
K_MIN, K_MAX = 0.3, 50.0  # bounds of the master curve's sharpness k: from a crossover spread over
# ~ 3 decades (below, the form degenerates into a shallow slope through everything) to a corner


@dataclass
class Packing:
    """One packing's shock curve: where it comes from, its points and its scales."""

    dataset: str  # e.g. "shock A", "rolling neck μ_r=1", "rolling N1000 neck μ_r=1"
    source: str  # shock | rolling
    law: str
    mu_r: float
    count: int
    seed: int
    sigma: np.ndarray
    E: np.ndarray
    E0: float
    sigma_c: float
    excluded: np.ndarray  # bool per point: compacted (consistent with Ẽ = 0) or Ẽ ≤ 0


def _arr(v) -> np.ndarray:
    return np.array([math.nan if a is None else a for a in (v or [])], float)


def packings_from_shock(sm: dict) -> list[Packing]:
    out = []
    systems = sm.get("systems", {}) or {}
    by_sys = {}
    for p in sm.get("packings", []) or []:
        by_sys.setdefault(p["system"], []).append(p)
    for name, ps in by_sys.items():
        zero = rolling.compacted([(_arr(p["sigma"]), _arr(p["E"])) for p in ps])
        label = (systems.get(name) or {}).get("label", name)
        count = _count_of(label)
        for p in ps:
            sig, E = _arr(p["sigma"]), _arr(p["E"])
            sc = p.get("sigma_crossover")
            out.append(Packing(
                f"shock {name}", "shock", common.ROLLING_LAW, common.MU_R, count, int(p["seed"]),
                sig, E, float(p["E0"]), math.nan if sc is None else float(sc),
                np.isin(sig, list(zero)) | ~(E > 0)))
    return out


def _count_of(label: str) -> int:
    # "A: N=242, L_y/L_x=1, M_p/M=0.1"
    for part in label.replace(":", ",").split(","):
        part = part.strip()
        if part.startswith("N="):
            try:
                return int(part[2:])
            except ValueError:
                return 0
    return 0


def packings_from_rolling(sm: dict) -> list[Packing]:
    out = []
    for cid, c in (sm.get("curves", {}) or {}).items():
        zero = set(c.get("compacted_sigma") or [])
        group = c.get("group", "main")
        tag = "" if group == "main" else f"{c.get('group_label', group)}, "
        name = f"rolling {tag}{c['law']} μ_r={c['mu_r']:g}"
        for s in c.get("per_seed", []) or []:
            sig, E = _arr(s["sigma"]), _arr(s["E"])
            sc = s.get("sigma_c")
            out.append(Packing(
                name, "rolling", c["law"], float(c["mu_r"]), int(c.get("count", 0)),
                int(s["seed"]), sig, E, float(s.get("E0_value", s.get("E0"))),
                math.nan if sc is None else float(sc),
                np.isin(sig, list(zero)) | ~(E > 0)))
    return out


def deduplicate(ps: list[Packing]) -> tuple[list[Packing], list[str]]:
    """Drops packings whose (seed, σ̃, Ẽ) equal an earlier one's (the same runs in two studies)."""
    out, notes, seen = [], [], {}
    for p in ps:
        key = (p.seed, p.sigma.tobytes(), np.round(p.E, 12).tobytes())
        if key in seen:
            notes.append(f"{p.dataset} seed {p.seed}: the same curve as {seen[key]} (taken once)")
            continue
        seen[key] = p.dataset
        out.append(p)
    return out, notes


def half_drop_stress(p: Packing) -> float:
    """σ̃_½: the lowest stress at which Ẽ/Ẽ_0 has fallen to 1/2, interpolated in log-log between
    the neighbouring points (NaN if it never does): a crossover scale that needs no power law."""
    order = np.argsort(p.sigma)
    s, y = p.sigma[order], p.E[order] / p.E0
    for j in range(1, s.size):
        if y[j] <= 0.5 and y[j - 1] > 0.5:
            if y[j] <= 0:
                return float(s[j])
            t = (math.log10(0.5) - math.log10(y[j - 1])) / (math.log10(y[j]) - math.log10(y[j - 1]))
            return float(10 ** (math.log10(s[j - 1]) + t * math.log10(s[j] / s[j - 1])))
    return math.nan


def with_half_drop(ps: list[Packing]) -> list[Packing]:
    """The packings with σ̃_½ in place of their σ̃_c."""
    from dataclasses import replace

    return [replace(p, sigma_c=half_drop_stress(p)) for p in ps]


def by_curve(ps: list[Packing]) -> list[Packing]:
    """The packings rescaled by their curve's scales instead of their own: Ẽ_0 the mean over
    the curve's packings, σ̃_c the log-mean over those with a crossover fit (NaN if none)."""
    from dataclasses import replace

    out = []
    for name in dict.fromkeys(p.dataset for p in ps):
        group = [p for p in ps if p.dataset == name]
        E0 = float(np.mean([p.E0 for p in group]))
        lsc = [math.log10(p.sigma_c) for p in group if np.isfinite(p.sigma_c) and p.sigma_c > 0]
        sc = 10 ** float(np.mean(lsc)) if lsc else math.nan
        out += [replace(p, E0=E0, sigma_c=sc) for p in group]
    return out


# ---- master curve and collapse measures ---------------------------------------------------------


def master(x, beta: float, k: float) -> np.ndarray:
    """log10 f(x), f = (1 + x^k)^(−β/k)."""
    lx = np.log10(np.asarray(x, float))
    # log10(1 + 10^(k lx)) without overflow
    return -(beta / k) * np.logaddexp(0.0, k * lx * LN10) / LN10


def fit_master(x, ly, w=None) -> tuple[float, float, float, float, np.ndarray]:
    """β, k (with their errors) of log10 y = master(x) by least squares; residuals."""
    from scipy.optimize import least_squares

    x, ly = np.asarray(x, float), np.asarray(ly, float)
    w = np.ones_like(ly) if w is None else np.asarray(w, float)

    def res(p):
        return (ly - master(x, p[0], p[1])) * w

    best = None
    for k0 in (0.5, 1.0, 2.0, 4.0):
        r = least_squares(res, (0.7, k0), bounds=([0.0, K_MIN], [5.0, K_MAX]))
        if best is None or r.cost < best.cost:
            best = r
    beta, k = best.x
    err = _param_errors(best, ly.size)
    return float(beta), float(k), err[0], err[1], ly - master(x, beta, k)


def fit_raw(sigma, lE) -> tuple[np.ndarray, np.ndarray]:
    """The master form with a free amplitude and crossover on unscaled data: log10 Ẽ =
    log10 A + master(σ̃/s); parameters (log10 A, log10 s, β, k) and residuals."""
    from scipy.optimize import least_squares

    sigma, lE = np.asarray(sigma, float), np.asarray(lE, float)

    def res(p):
        return lE - (p[0] + master(sigma / 10 ** p[1], p[2], p[3]))

    best = None
    for ls0 in (-4.0, -3.0, -2.0, -1.0, 0.0):
        for k0 in (1.0, 3.0):
            r = least_squares(res, (float(np.max(lE)), ls0, 0.7, k0),
                              bounds=([-5, -9, 0.0, K_MIN], [5, 5, 5.0, K_MAX]))
            if best is None or r.cost < best.cost:
                best = r
    return best.x, res(best.x)


def _param_errors(r, n: int) -> tuple[float, float]:
    dof = max(n - len(r.x), 1)
    try:
        cov = np.linalg.inv(r.jac.T @ r.jac) * (2 * r.cost / dof)
        e = np.sqrt(np.diag(cov))
        return float(e[0]), float(e[1])
    except np.linalg.LinAlgError:
        return math.nan, math.nan


def rms(v) -> float:
    v = np.asarray(v, float)
    return float(np.sqrt(np.mean(v * v))) if v.size else math.nan


def spread_binned(curves: list[tuple[np.ndarray, np.ndarray]],
                  width: float | None) -> tuple[float, int]:
    """Mean over abscissa bins (log10 width `width`; None: exact abscissa values) of the sd of
    log10 y over the curves with a point in the bin (each curve's points in a bin averaged
    first); bins with ≥ 2 curves. Returns (mean sd, bins used)."""
    cells: dict = {}
    for i, (lx, ly) in enumerate(curves):
        keys = np.round(lx, 9) if width is None else np.floor(lx / width)
        for key, v in zip(keys, ly):
            cells.setdefault(float(key), {}).setdefault(i, []).append(v)
    sds = []
    for per_curve in cells.values():
        if len(per_curve) >= 2:
            means = [float(np.mean(v)) for v in per_curve.values()]
            sds.append(float(np.std(means, ddof=1)))
    return (float(np.mean(sds)) if sds else math.nan), len(sds)


def collapse(ps: list[Packing]) -> dict:
    """The collapse measures (module text) of a set of packings."""
    use = [p for p in ps if np.isfinite(p.sigma_c) and p.sigma_c > 0 and p.E0 > 0]
    pts_x, pts_ly, raw_s, raw_le = [], [], [], []
    after_curves, before_curves = [], []
    near_after, near_before = [], []  # the crossover region: Ẽ/Ẽ_0 ≥ NEAR
    for p in use:
        keep = ~p.excluded & (p.E > 0)
        if not keep.any():
            continue
        x = p.sigma[keep] / p.sigma_c
        ly = np.log10(p.E[keep] / p.E0)
        pts_x.append(x)
        pts_ly.append(ly)
        raw_s.append(p.sigma[keep])
        raw_le.append(np.log10(p.E[keep]))
        after_curves.append((np.log10(x), ly))
        before_curves.append((np.log10(p.sigma[keep]), np.log10(p.E[keep])))
        near = ly >= math.log10(NEAR)
        if near.any():
            near_after.append((np.log10(x[near]), ly[near]))
            near_before.append((np.log10(p.sigma[keep][near]), np.log10(p.E[keep][near])))
    out = {"packings": len(ps), "packings_scaled": len(after_curves),
           "packings_without_crossover": len(ps) - len(use),
           "datasets": sorted({p.dataset for p in use})}
    if not pts_x or sum(a.size for a in pts_x) < 5:
        out["error"] = "fewer than 5 points"
        return out
    x, ly = np.concatenate(pts_x), np.concatenate(pts_ly)
    s, le = np.concatenate(raw_s), np.concatenate(raw_le)
    beta, k, beta_err, k_err, res_after = fit_master(x, ly)
    raw_p, res_before = fit_raw(s, le)
    r_after, r_before = rms(res_after), rms(res_before)
    sp_after, nb_after = spread_binned(after_curves, BIN_DECADES)
    sp_before, nb_before = spread_binned(before_curves, None)
    nsp_after, _ = spread_binned(near_after, BIN_DECADES)
    nsp_before, _ = spread_binned(near_before, None)
    out.update({
        "points": int(x.size),
        "master": {"beta": beta, "beta_err": beta_err, "k": k, "k_err": k_err},
        "raw_fit": {"log10_A": raw_p[0], "log10_s": raw_p[1], "beta": raw_p[2], "k": raw_p[3]},
        "rms_after": r_after, "rms_before": r_before,
        "rms_ratio": r_after / r_before if r_before > 0 else math.nan,
        "spread_after": sp_after, "spread_after_bins": nb_after,
        "spread_before": sp_before, "spread_before_bins": nb_before,
        "spread_ratio": sp_after / sp_before if sp_before > 0 else math.nan,
        "near_spread_after": nsp_after, "near_spread_before": nsp_before,
        "near_spread_ratio": nsp_after / nsp_before if nsp_before > 0 else math.nan,
    })
    out.update(chi2_of_means(use, beta, k))
    return out


def chi2_of_means(ps: list[Packing], beta: float, k: float) -> dict:
    """χ²/dof of the curves about the master curve (β, k fitted to all collapsed points): per
    curve and σ̃, the seed mean of the packings' own residuals log10 y − log10 f(x) (each seed
    at its own x = σ̃/σ̃_c) against its standard error, sd/√n with the seed sd pooled over the
    curve's stresses. χ² ≈ dof when the curves
    differ from the master curve only by what their seeds scatter; dof = cells − 2."""
    by = {}
    for p in ps:
        by.setdefault(p.dataset, []).append(p)
    cells, chi2 = 0, 0.0
    per_curve = {}
    for name, group in by.items():
        if len(group) < 2:
            continue
        sig = np.unique(np.concatenate([p.sigma for p in group]))
        cell_res = []
        for sv in sig:
            res = []
            for p in group:
                j = np.flatnonzero(p.sigma == sv)
                if j.size and not p.excluded[j[0]] and p.E[j[0]] > 0:
                    x = sv / p.sigma_c
                    res.append(math.log10(p.E[j[0]] / p.E0) - float(master(x, beta, k)))
            if len(res) >= 2:
                cell_res.append(np.array(res))
        # The seed scatter pooled over the curve's stresses (a standard error from 2-3 seeds
        # alone would make χ² heavy-tailed: Student's t with 1-2 degrees of freedom).
        ss = sum(float(np.sum((r - r.mean()) ** 2)) for r in cell_res)
        nu = sum(r.size - 1 for r in cell_res)
        sd = math.sqrt(ss / nu) if nu else math.nan
        c2, n = 0.0, 0
        if np.isfinite(sd) and sd > 0:
            for r in cell_res:
                c2 += float(r.mean()) ** 2 / (sd * sd / r.size)
                n += 1
        if n:
            per_curve[name] = {"chi2": c2, "cells": n, "seed_sd_log10": sd}
            chi2 += c2
            cells += n
    dof = cells - 2
    if dof < 1:
        return {"chi2_dof": math.nan, "chi2_cells": cells}
    return {"chi2_dof": chi2 / dof, "chi2": chi2, "chi2_cells": cells, "dof": dof,
            "chi2_per_curve": per_curve}


# ---- the study ---------------------------------------------------------------------------------


def _summary_of(ctx: common.Context, key: str, name: str) -> tuple[dict | None, Path]:
    from . import rolling as rolling_mod
    from . import shock as shock_mod

    given = ctx.options.get(key)
    d = Path(given).resolve() if given else ctx.out / name
    sm = common.read_study_summary(d)
    if (sm is None or sm.get("study") != name) and not ctx.analyse_only:
        module = shock_mod if name == "shock" else rolling_mod
        sub = common.Context(d, ctx.quick, ctx.jobs, ctx.compacta,
                             {"demo": bool(ctx.options.get("demo")) and name == "shock"},
                             ctx.log, ctx.analyse_only, ctx.mpi, ctx.heartbeat, ctx.only)
        sm = module.run(sub)
    return (sm if sm and sm.get("study") == name else None), d


def run(ctx: common.Context) -> dict:
    return analyse(ctx)


SUBSETS = [
    ("all", lambda p: True),
    ("neck (every μ_r)", lambda p: p.law == "neck"),
    ("studies' defaults (neck, μ_r = 1)", lambda p: p.law == common.ROLLING_LAW
     and math.isclose(p.mu_r, common.MU_R)),
    ("load (every μ_r)", lambda p: p.law == "load"),
]


def analyse(ctx: common.Context) -> dict:
    ctx.out.mkdir(parents=True, exist_ok=True)
    shock_sm, shock_dir = _summary_of(ctx, "shock", "shock")
    rolling_sm, rolling_dir = _summary_of(ctx, "rolling", "rolling")
    notes = []
    ps = []
    if shock_sm:
        ps += packings_from_shock(shock_sm)
    else:
        notes.append(f"no shock study summary in {shock_dir}")
    if rolling_sm:
        ps += packings_from_rolling(rolling_sm)
    else:
        notes.append(f"no rolling study summary in {rolling_dir}")
    ps, dup = deduplicate(ps)
    notes += dup
    rep = Report("Crossover scaling: Ẽ/Ẽ_0 against σ̃/σ̃_c for every ballistic shock curve")
    results = {}
    for name, sel in SUBSETS:
        chosen = [p for p in ps if sel(p)]
        if chosen:
            results[f"{name}, σ̃_c per curve"] = collapse(by_curve(chosen))
            results[f"{name}, σ̃_c per packing"] = collapse(chosen)
            results[f"{name}, σ̃_½ per curve"] = collapse(by_curve(with_half_drop(chosen)))
            results[f"{name}, σ̃_½ per packing"] = collapse(with_half_drop(chosen))
    datasets = {}
    for p in ps:
        d = datasets.setdefault(p.dataset, {"packings": 0, "with_crossover": 0, "N": p.count,
                                            "law": p.law, "mu_r": p.mu_r})
        d["packings"] += 1
        d["with_crossover"] += int(np.isfinite(p.sigma_c) and p.sigma_c > 0)

    figs = figures(ctx, by_curve(ps), results.get("all, σ̃_c per curve"), "crossover_scaling",
                   "each packing by its curve's mean Ẽ_0 and σ̃_c")
    figs += figures(ctx, ps, results.get("all, σ̃_c per packing"), "crossover_scaling_packings",
                    "each packing by its own Ẽ_0 and σ̃_c")
    figs += figures(ctx, by_curve(with_half_drop(ps)), results.get("all, σ̃_½ per curve"),
                    "crossover_scaling_half", "each packing by its curve's mean Ẽ_0 and σ̃_½")
    def size(sm):
        sm = sm or {}
        return "demo" if sm.get("demo") else ("quick" if sm.get("quick") else "full")

    rep.add(
        f"Data: shock study {shock_dir} ({size(shock_sm)} size), "
        f"rolling study {rolling_dir} ({size(rolling_sm)} size): "
        f"{len(ps)} packings in {len(datasets)} curves. Each packing is rescaled by its curve's "
        "Ẽ_0 (seed mean) and σ̃_c (log-mean over seeds) — 'per curve' — or by its own Ẽ_0 and "
        "σ̃_c — 'per packing'; as crossover scale either the studies' σ̃_c (the fitted power law "
        "meets Ẽ_0) or σ̃_½ (Ẽ = Ẽ_0/2, interpolated); compacted points (curve mean "
        "consistent with Ẽ = 0) and Ẽ ≤ 0 stay out. The claims use the per-curve scaling. With a single curve the 'before' fit "
        "already has that curve's own amplitude and crossover, so R after/before ≥ 1 there: the "
        "ratio tests a collapse only where several curves are scaled together. "
        f"The sharpness k is bounded to [{K_MIN:g}, {K_MAX:g}]. "
        "Master curve f(x) = (1 + x^k)^(−β/k) fitted to the collapsed points; before scaling "
        "the same form with free amplitude and crossover (4 parameters). R: rms residual of "
        "log10 y; spread: sd of log10 y over the curves at fixed abscissa (after: bins of "
        f"{BIN_DECADES:g} decade of σ̃/σ̃_c; before: each σ̃), mean over bins with ≥ 2 curves; "
        "χ²/dof: per curve and σ̃ the seed mean of the packings' residuals about the master "
        "curve against its standard error over the seeds (≈ 1: the curves differ from one "
        "master curve only by their seed scatter).",
        "",
    )
    rep.add("## Curves", "")
    rep.table(["curve", "N", "law", "μ_r", "packings", "with a crossover fit"],
              [[k, v["N"], v["law"], f"{v['mu_r']:g}", v["packings"], v["with_crossover"]]
               for k, v in datasets.items()])
    rep.add("## Collapse quality", "")
    rows = []
    for name, r in results.items():
        if "error" in r:
            rows.append([name, r["packings_scaled"]] + ["–"] * 9)
            continue
        m = r["master"]
        rows.append([
            name, r["packings_scaled"], r["points"], fmt(m["beta"], m["beta_err"]),
            _k_text(m["k"], m["k_err"]), f"{r['rms_before']:.3f}", f"{r['rms_after']:.3f}",
            f"{r['rms_ratio']:.2f}",
            f"{r['spread_before']:.3f} → {r['spread_after']:.3f} ({r['spread_ratio']:.2f})",
            f"{r['near_spread_before']:.3f} → {r['near_spread_after']:.3f} "
            f"({r['near_spread_ratio']:.2f})",
            (f"{r['chi2_dof']:.2f} ({r['dof']} dof)" if np.isfinite(r.get("chi2_dof", math.nan))
             else "n/a"),
        ])
    rep.table(["data", "packings", "points", "master β", "master k", "R before", "R after",
               "R after/before", "spread before → after (ratio)",
               f"spread where Ẽ/Ẽ_0 ≥ {NEAR:g}", "χ²/dof (means)"], rows)
    for name, cap in figs:
        rep.figure(name, cap)
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    for name, r in results.items():
        if "error" in r or not name.endswith("per curve") or not (
                name.startswith("all") or name.startswith("neck")):
            continue
        chi = r.get("chi2_dof", math.nan)
        sp = r["spread_ratio"]
        if np.isfinite(chi) and chi <= CHI2_OK:
            v = "collapses within the errors"
        elif np.isfinite(sp) and sp < SPREAD_OK:
            v = (f"gathers the curves (spread ×{sp:.2f}) but not within the errors"
                 + (f" (χ²/dof = {chi:.1f})" if np.isfinite(chi) else ""))
        else:
            v = "does not collapse"
        rep.claim(Claim(
            f"One scaling function Ẽ/Ẽ_0 = f(σ̃/σ̃_c) for all curves: {name}",
            "proposed (outlook)",
            f"R {r['rms_before']:.3f} → {r['rms_after']:.3f} (×{r['rms_ratio']:.2f}), spread "
            f"×{r['spread_ratio']:.2f} (×{r['near_spread_ratio']:.2f} where Ẽ/Ẽ_0 ≥ {NEAR:g}), "
            "χ²/dof = "
            + (f"{chi:.2f}" if np.isfinite(chi) else "n/a")
            + f"; master β = {fmt(r['master']['beta'], r['master']['beta_err'])}",
            "crossover_scaling",
            v,
            f"within the errors: χ²/dof ≤ {CHI2_OK:g}; gathers: spread ratio < {SPREAD_OK:g}",
        ))
    summary = {
        "study": "crossover",
        "quick": ctx.quick,
        "demo": bool(ctx.options.get("demo")),
        "shock_dir": str(shock_dir),
        "rolling_dir": str(rolling_dir),
        "curves": datasets,
        "subsets": results,
        "packings": [{"dataset": p.dataset, "seed": p.seed, "N": p.count, "law": p.law,
                      "mu_r": p.mu_r, "E0": p.E0, "sigma_c": p.sigma_c} for p in ps],
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary


def _k_text(k: float, err: float) -> str:
    """The master curve's sharpness k; a sharp knee leaves it unconstrained (error > k)."""
    if np.isfinite(err) and err < k:
        return fmt(k, err)
    return f"{k:.2g} (unconstrained)"


def figures(ctx, ps: list[Packing], allres: dict | None, name: str,
            how: str) -> list[tuple[str, str]]:
    out = []
    if not ps:
        return out
    names = list(dict.fromkeys(p.dataset for p in ps))
    fig, (a1, a2) = plots.new(ncols=2, size=(6.0, 4.8))
    for ax in (a1, a2):
        ax.set_xscale("log")
        ax.set_yscale("log")
    for p in ps:
        i = names.index(p.dataset)
        keep = ~p.excluded & (p.E > 0)
        first = p is next(q for q in ps if q.dataset == p.dataset)
        kw = dict(i=i, markersize=3, linestyle="-", linewidth=0.5, capsize=0)
        plots.errorbars(a1, p.sigma[keep], p.E[keep], None, label=p.dataset if first else None,
                        **kw)
        if np.isfinite(p.sigma_c) and p.sigma_c > 0:
            plots.errorbars(a2, p.sigma[keep] / p.sigma_c, p.E[keep] / p.E0, None, **kw)
    if allres and "master" in allres:
        m = allres["master"]
        scaled = [p.sigma / p.sigma_c for p in ps if np.isfinite(p.sigma_c) and p.sigma_c > 0]
        lo = min(float(np.min(x)) for x in scaled)
        hi = max(float(np.max(x)) for x in scaled)
        plots.line(a2, lambda x: 10 ** master(x, m["beta"], m["k"]), lo, hi,
                   label=f"(1 + x^k)^(−β/k): β = {m['beta']:.2f}, k = {m['k']:.2f}")
        a2.legend(fontsize=7)
    a1.set_xlabel("σ̃")
    a1.set_ylabel("Ẽ")
    a1.set_title("before scaling")
    a1.legend(fontsize=5, ncol=2)
    a2.set_xlabel("σ̃ / σ̃_c")
    a2.set_ylabel("Ẽ / Ẽ_0")
    a2.set_title(how, fontsize=9)
    plots.save(fig, ctx.out, name)
    out.append((name, "Every ballistic shock curve (one line per packing; colours: curves) "
                f"before and after scaling, {how}, with the master curve fitted to all "
                "collapsed points."))
    return out
