"""Finite piston mass: a density excess near the piston? (paper Sec. 10, outlook; issue 15).

The paper's outlook: with a finite piston mass, when the deceleration front reaches the piston
the powder is at rest but the piston still moves; stopping it would need an infinite force, so
a further compaction front runs into the powder until the piston's momentum is used up, more
and more slowly, "so that we expect a localized density inhomogeneity near the piston. In our
simulations this effect was too weak to be seen right away, so that a more careful study is
called for to check this prediction."

The study: ballistic deposits (L_y/L_x = 2 so that the compacted column is ~15 diameters high
at N = 242), shocked at one stress below and one above the crossover (σ̃_c ≈ 8·10⁻³ for the
paper's system A with the studies' defaults: docs/studies.md) with the piston mass M_p/M from
0.01 to 10 (M: the mass of all disks), the same packings (seeds) for every M_p, and a V_min run
per packing for ν_max (Ẽ = ν_max/ν − 1). Numerics of common.py (ε = 10⁻³,
Δt = 10⁻² min(2, σ̃^(−1/2)), neck rolling law, μ_r = 1).

At rest, the solid-fraction profile ν(d) against the distance d from the piston face is computed
exactly (circle-segment areas) from final_packing.csv, between the floor (y = 0) and the piston
face at H = N π r²/(ν L_x) (the run's final ν): bins of BIN r from the piston down. Measured:
- amplitude A = ν(0 < d < LAYER) − ν_bulk (LAYER = one diameter: the disks that touch the
  piston; also over two diameters, A_wide), ν_bulk the mean over the middle third of the
  column [H/3, 2H/3]; the same next to the floor (A_floor, the control: a flat wall orders the
  disks next to it whatever the piston does);
- the change with M_p, paired by seed against the lightest piston: δA(M_p) = A(M_p) − A(M_min)
  (the same packing, so the wall layering and most of the packing's own noise cancel);
- width: an exponential δν(d) = a exp(−d/λ) fitted to the seed-mean paired excess profile
  ν(d; M_p) − ν(d; M_min) with its standard errors; quoted only where the amplitude is
  significant;
- G = ν(upper half) − ν(lower half) of the column (each half without its wall layer), paired
  δG: a broad inhomogeneity, should the excess spread over more than a few diameters;
- Ẽ against M_p, and its paired change.
Every uncertainty is the standard error over seeds (n = 3 at the demo and full sizes). The
verdict calls an inhomogeneity "seen" at a stress when δA at the heaviest piston exceeds 2
standard errors (and A_floor does not move with it), otherwise "not seen" with the numbers.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import fits, plots
from .. import report as report_mod
from ..report import Claim, Report, fmt
from ..runs import RunSpec
from . import common

LAYER = 2.0  # thickness of the layer next to the piston (and the floor) [r]: one diameter,
# the disks that touch the wall
LAYER_WIDE = 4.0  # a second, wider layer (two diameters), reported beside it
BIN = 1.0  # bin width of the profiles against the distance from the piston [r]
VMIN_MASS = 0.1  # M_p/M of the V_min runs (ν_max is geometric)


def settings(quick: bool, demo: bool = False) -> dict:
    """quick: N = 40, 2 seeds, 3 masses (a smoke test, seconds); demo: N = 242 (the paper's
    smallest system), 3 seeds, 7 masses; full: N = 1000, the same grid."""
    masses = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]
    if quick:
        return {"count": 40, "aspect_ratio": 2.0, "seeds": [1, 2],
                "masses": [0.01, 1.0, 10.0], "stresses": [1e-3, 1.0]}
    return {"count": 242 if demo else 1000, "aspect_ratio": 2.0, "seeds": [1, 2, 3],
            "masses": masses, "stresses": [1e-3, 1.0]}


def rest_time(sigma: float, mass: float) -> float:
    """The studies' rest window 5 σ̃^(−1/2) (common.rest_settings), times √(M_p/M) for pistons
    heavier than the disks: a heavy piston starting from rest accelerates as σ L_x/M_p, and
    within the studies' window its mean speed can stay below the rest threshold 10⁻² √σ̃
    before it has moved at all (seen: M_p = 10 M at σ̃ = 10⁻³, N = 242, 'at rest' at
    t = 5 σ̃^(−1/2) after 0.05 r). The piston's own time scale grows as √M_p."""
    return common.rest_settings(sigma)["rest_time"] * max(1.0, math.sqrt(mass))


def max_time(count: int, aspect: float, quick: bool, mass: float) -> float:
    """The shock study's max_time, times √(M_p/M) for pistons heavier than the disks (their
    oscillation period and stopping time grow as √M_p)."""
    h = common.deposit_height(count, aspect)
    base = max(300.0, 15.0 * h) if quick else 40.0 * h
    return base * max(1.0, math.sqrt(mass))


def mass_id(mass: float) -> str:
    return f"m{math.log10(mass):+.2f}"


def run_id(mass: float, sigma: float, seed: int) -> str:
    return f"{mass_id(mass)}_{common.sigma_id(sigma)}_s{seed}"


def plan(quick: bool, demo: bool = False) -> list[RunSpec]:
    s = settings(quick, demo)
    n, a = s["count"], s["aspect_ratio"]
    specs = []
    for seed in s["seeds"]:
        vm = common.ballistic(n, a, seed, VMIN_MASS)
        specs.append(RunSpec(f"s{seed}_vmin", common.vmin(vm, max_time(n, a, quick, 1.0)),
                             cost=n * 3.0, meta={"kind": "vmin", "seed": seed}))
        for m in s["masses"]:
            packing = common.ballistic(n, a, seed, m)
            for x in s["stresses"]:
                rt = rest_time(x, m)
                sc = common.shock(
                    packing, x, max_time(n, a, quick, m),
                    output={"profile_interval": 0.5 * rt, "profile_bins": 20,
                            "series_interval": 0.05 / math.sqrt(x)},
                    protocol={"rest_time": rt},
                )
                specs.append(RunSpec(run_id(m, x, seed), sc,
                                     cost=n * (1 + 0.3 * abs(math.log10(x)))
                                     * max(1.0, math.sqrt(m)),
                                     meta={"kind": "shock", "seed": seed, "mass": m, "sigma": x}))
    return specs


# ---- profiles at rest ----------------------------------------------------------------------


def read_packing(path: Path) -> tuple[float, np.ndarray, np.ndarray]:
    """(L_x, y of the centres, radii) of a packing CSV file (docs/packings.md)."""
    period = math.nan
    rows = []
    for line in Path(path).read_text().splitlines():
        t = line.strip()
        if not t:
            continue
        if t.startswith("#"):
            body = t[1:].strip()
            if body.replace(" ", "").startswith("period_x="):
                period = float(body.split("=", 1)[1])
            continue
        if t.replace(" ", "") == "x,y,radius":
            continue
        rows.append([float(v) for v in t.split(",")])
    arr = np.array(rows, float).reshape(-1, 3)
    return period, arr[:, 1], arr[:, 2]


def area_below(y: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Total disk area below each height y (exact circle segments)."""
    y = np.asarray(y, float)[:, None]
    t = np.clip((y - centres[None, :]) / radii[None, :], -1.0, 1.0)
    seg = radii[None, :] ** 2 * (np.arcsin(t) + t * np.sqrt(1.0 - t * t) + math.pi / 2)
    return seg.sum(axis=1)


def rest_profile(run_dir: Path, nu_final: float, bin_width: float = BIN) -> dict:
    """The profile at rest from final_packing.csv: ν in bins of bin_width from the piston face
    down (d = distance from the piston), and the layer and bulk means (module text)."""
    lx, yc, rad = read_packing(Path(run_dir) / "final_packing.csv")
    height = float(np.sum(math.pi * rad**2) / (nu_final * lx))
    nb = int(height // bin_width)
    d_edges = np.arange(nb + 1) * bin_width
    a = area_below(height - d_edges, yc, rad)  # area below each edge, edges from the top down
    nu_d = (a[:-1] - a[1:]) / (lx * bin_width)

    def mean_between(lo: float, hi: float) -> float:
        lo, hi = max(lo, 0.0), min(hi, height)
        if hi <= lo:
            return math.nan
        al, ah = area_below(np.array([lo, hi]), yc, rad)
        return float((ah - al) / (lx * (hi - lo)))

    layer = min(LAYER, height / 3.0)
    wide = min(LAYER_WIDE, height / 3.0)
    top = mean_between(height - layer, height)
    top_wide = mean_between(height - wide, height)
    floor = mean_between(0.0, layer)
    bulk = mean_between(height / 3.0, 2.0 * height / 3.0)
    whole = mean_between(0.0, height)
    # A broad inhomogeneity: the upper half of the column against the lower half, each
    # without its wall layer.
    upper = mean_between(height / 2.0, height - layer)
    lower = mean_between(layer, height / 2.0)
    return {"height": height, "period_x": lx, "d": d_edges[:-1] + 0.5 * bin_width, "nu": nu_d,
            "nu_top": top, "nu_floor": floor, "nu_bulk": bulk, "nu_whole": whole,
            "A_top": top - bulk, "A_wide": top_wide - bulk, "A_floor": floor - bulk,
            "G": upper - lower, "layer": layer}


def fit_width(d: np.ndarray, excess: np.ndarray,
              err: np.ndarray) -> tuple[float, float, float, float]:
    """a, a_err, λ, λ_err of excess(d) = a exp(−d/λ) (weighted by err); NaNs where it fails."""
    from scipy.optimize import curve_fit

    ok = np.isfinite(excess) & np.isfinite(err)
    if np.count_nonzero(ok) < 4:
        return (math.nan,) * 4
    e = np.where(err[ok] > 0, err[ok], np.nanmax(err[ok]) if np.nanmax(err[ok]) > 0 else 1.0)
    try:
        p, cov = curve_fit(lambda x, a, lam: a * np.exp(-x / lam), d[ok], excess[ok],
                           p0=(excess[ok][0] if excess[ok][0] != 0 else 1e-3, 3.0), sigma=e,
                           absolute_sigma=True, bounds=([-1.0, 0.2], [1.0, 1e3]), maxfev=5000)
    except (RuntimeError, ValueError):
        return (math.nan,) * 4
    pe = np.sqrt(np.diag(cov))
    return float(p[0]), float(pe[0]), float(p[1]), float(pe[1])


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick, bool(ctx.options.get("demo")))
    ctx.execute(specs, "piston")
    return analyse(ctx, specs)


def _msem(values) -> dict:
    m, sd, sem = fits.mean_sd_sem(values)
    return {"mean": m, "sd": sd, "sem": sem, "n": int(sum(1 for v in values if np.isfinite(v)))}


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    demo = bool(ctx.options.get("demo"))
    specs = specs or plan(ctx.quick, demo)
    s = settings(ctx.quick, demo)
    loaded, notes = common.load(ctx, specs)
    rep = Report("Finite piston mass: density near the piston (paper Sec. 10, outlook)")
    nu_max = {}
    for seed in s["seeds"]:
        vm = loaded.get(f"s{seed}_vmin")
        if vm is not None:
            nu_max[seed] = float(vm.summary["final"].get("nu_max") or vm.nu)
    per_run = {}
    for spec in specs:
        if spec.meta["kind"] != "shock" or spec.id not in loaded:
            continue
        r = loaded[spec.id]
        try:
            prof = rest_profile(r.dir, r.nu)
        except (OSError, ValueError) as e:
            notes.append(f"{spec.id}: no profile at rest ({e})")
            continue
        seed = spec.meta["seed"]
        prof.update(seed=seed, mass=spec.meta["mass"], sigma=spec.meta["sigma"], nu_final=r.nu,
                    at_rest=r.at_rest, status=r.status,
                    E=nu_max[seed] / r.nu - 1.0 if seed in nu_max else math.nan,
                    time=float(r.summary.get("time", math.nan)))
        per_run[spec.id] = prof

    m_ref = s["masses"][0]
    results = {}  # sigma -> mass -> numbers
    for x in s["stresses"]:
        rx = {}
        for m in s["masses"]:
            runs_m = [per_run[i] for seed in s["seeds"] if (i := run_id(m, x, seed)) in per_run]
            if not runs_m:
                continue
            paired = [(p, per_run[run_id(m_ref, x, p["seed"])]) for p in runs_m
                      if run_id(m_ref, x, p["seed"]) in per_run]
            # Paired excess profile against the lightest piston, on the common bins.
            nb = min((min(p["nu"].size, q["nu"].size) for p, q in paired), default=0)
            if nb and paired:
                ex = np.array([p["nu"][:nb] - q["nu"][:nb] for p, q in paired])
                ex_mean = ex.mean(axis=0)
                ex_sem = (ex.std(axis=0, ddof=1) / math.sqrt(len(paired)) if len(paired) > 1
                          else np.full(nb, np.nan))
                d = runs_m[0]["d"][:nb]
            else:
                ex_mean = ex_sem = d = np.zeros(0)
            dA = _msem([p["A_top"] - q["A_top"] for p, q in paired])
            dAw = _msem([p["A_wide"] - q["A_wide"] for p, q in paired])
            dG = _msem([p["G"] - q["G"] for p, q in paired])
            dAf = _msem([p["A_floor"] - q["A_floor"] for p, q in paired])
            dE = _msem([p["E"] - q["E"] for p, q in paired])
            half = d <= 0.5 * min(p["height"] for p in runs_m) if d.size else d
            a, a_err, lam, lam_err = (fit_width(d[half], ex_mean[half], ex_sem[half])
                                      if m != m_ref and d.size else (math.nan,) * 4)
            rx[m] = {
                "runs": len(runs_m),
                "at_rest": sum(p["at_rest"] for p in runs_m),
                "nu": _msem([p["nu_final"] for p in runs_m]),
                "E": _msem([p["E"] for p in runs_m]),
                "height": _msem([p["height"] for p in runs_m]),
                "nu_top": _msem([p["nu_top"] for p in runs_m]),
                "nu_bulk": _msem([p["nu_bulk"] for p in runs_m]),
                "nu_floor": _msem([p["nu_floor"] for p in runs_m]),
                "A_top": _msem([p["A_top"] for p in runs_m]),
                "A_wide": _msem([p["A_wide"] for p in runs_m]),
                "A_floor": _msem([p["A_floor"] for p in runs_m]),
                "G": _msem([p["G"] for p in runs_m]),
                "dA_top": dA, "dA_wide": dAw, "dA_floor": dAf, "dG": dG, "dE": dE,
                "width_fit": {"a": a, "a_err": a_err, "lambda": lam, "lambda_err": lam_err},
                "excess_profile": {"d": d, "mean": ex_mean, "sem": ex_sem},
                "profile": _mean_profile(runs_m),
                "time": _msem([p["time"] for p in runs_m]),
            }
        results[x] = rx

    verdicts = {}
    for x, rx in results.items():
        masses = sorted(rx)
        if len(masses) < 2:
            continue
        heavy = rx[masses[-1]]
        dA, dAf = heavy["dA_top"], heavy["dA_floor"]
        sig = (np.isfinite(dA["sem"]) and abs(dA["mean"]) > 2 * dA["sem"])
        floor_moves = np.isfinite(dAf["sem"]) and abs(dAf["mean"]) > 2 * dAf["sem"]
        slope = _trend(rx, masses, s["seeds"], per_run, x)
        if sig and dA["mean"] > 0 and not floor_moves:
            v = "seen: a density excess near the piston"
        elif sig and dA["mean"] < 0:
            v = "not as predicted: a density deficit near the piston"
        elif sig:
            v = "inconclusive: the floor layer moves too"
        else:
            v = "not seen beyond the seed spread"
        wf = heavy["width_fit"]
        verdicts[x] = {"verdict": v, "significant": bool(sig), "heaviest": masses[-1],
                       "dA_top": dA, "dA_wide": heavy["dA_wide"], "dA_floor": dAf,
                       "dG": heavy["dG"],
                       "trend_per_decade": slope,
                       "width": wf if sig else None}

    figs = figures(ctx, s, results, per_run, loaded, specs)
    # ---- report ----------------------------------------------------------------------------
    rep.add(
        f"Ballistic deposits of N = {s['count']} disks, L_y/L_x = {s['aspect_ratio']:g}, seeds "
        f"{s['seeds']} (the same packings for every piston mass), shocked at σ̃ = "
        f"{', '.join(f'{x:g}' for x in s['stresses'])} with M_p/M = "
        f"{', '.join(f'{m:g}' for m in s['masses'])} (M = N π ρ r²); a V_min run per packing "
        f"(M_p/M = {VMIN_MASS:g}) for ν_max. Numerics: ε = {common.TOLERANCE:g}, Δt = "
        f"{common.time_step(s['stresses'][0]):g} and {common.time_step(s['stresses'][-1]):g}, "
        f"rolling law {common.ROLLING_LAW}, μ_r = {common.MU_R:g}; rest window 5 σ̃^(−1/2) "
        "√max(1, M_p/M); max_time 40 H_0 √max(1, M_p/M)"
        + (" (quick: max(300, 15 H_0) √max(1, M_p/M))" if ctx.quick else "") + ".",
        "",
        f"Profiles at rest from final_packing.csv (exact segment areas), against the distance d "
        f"from the piston face in bins of {BIN:g} r. A = ν(0 < d < {LAYER:g} r) − ν_bulk "
        f"(the layer of disks touching the piston; also over {LAYER_WIDE:g} r; ν_bulk: middle "
        "third of the column), A_floor the same next to the floor; G = ν(upper half) − "
        "ν(lower half), each without its wall layer (a broad inhomogeneity); δ: paired by "
        f"seed against M_p/M = {m_ref:g}. Means ± standard errors over seeds. Width: "
        "a exp(−d/λ) fitted to the seed-mean paired excess profile (upper half of the column), "
        "shown only where its amplitude a exceeds 2 fit errors. t_end: when the runs stopped "
        "(at rest, or max_time); below the crossover a run whose piston creeps on stops at "
        "max_time, so runs of different M_p can be compared at different times.",
        "",
    )
    for x, rx in results.items():
        rep.add(f"## σ̃ = {x:g}", "")
        rows = []
        for m, v in rx.items():
            wf = v["width_fit"]
            rows.append([
                f"{m:g}", f"{v['at_rest']}/{v['runs']}", f"{v['time']['mean']:.4g}",
                fmt(v["nu"]["mean"], v["nu"]["sem"], 3),
                fmt(v["E"]["mean"], v["E"]["sem"]), fmt(v["dE"]["mean"], v["dE"]["sem"]),
                fmt(v["nu_bulk"]["mean"], v["nu_bulk"]["sem"], 3),
                fmt(v["A_top"]["mean"], v["A_top"]["sem"]),
                fmt(v["dA_top"]["mean"], v["dA_top"]["sem"]),
                fmt(v["dA_wide"]["mean"], v["dA_wide"]["sem"]),
                fmt(v["A_floor"]["mean"], v["A_floor"]["sem"]),
                fmt(v["dA_floor"]["mean"], v["dA_floor"]["sem"]),
                fmt(v["G"]["mean"], v["G"]["sem"]), fmt(v["dG"]["mean"], v["dG"]["sem"]),
                _width_text(wf),
            ])
        rep.table(["M_p/M", "at rest", "t_end (mean)", "ν", "Ẽ", "δẼ", "ν_bulk", "A (piston)",
                   "δA (piston)",
                   f"δA ({LAYER_WIDE:g} r)", "A (floor)", "δA (floor)", "G (upper − lower)",
                   "δG",
                   "exp. fit of the excess: a, λ [r]"], rows)
        if x in verdicts:
            vd = verdicts[x]
            tr = vd["trend_per_decade"]
            rep.add(
                f"Heaviest piston (M_p/M = {vd['heaviest']:g}): δA = "
                f"{fmt(vd['dA_top']['mean'], vd['dA_top']['sem'])} at the piston, "
                f"{fmt(vd['dA_floor']['mean'], vd['dA_floor']['sem'])} at the floor, δG = "
                f"{fmt(vd['dG']['mean'], vd['dG']['sem'])} (upper − lower half); trend of A "
                f"with log10 M_p: {fmt(tr['mean'], tr['sem'])} per decade (mean of the per-seed "
                f"slopes). Verdict: **{vd['verdict']}**.",
                "",
            )
    for name, cap in figs:
        rep.figure(name, cap)
    limited = [r.spec.id for r in loaded.values() if r.status == "time_limit"]
    if limited:
        rep.add(f"{len(limited)} runs stopped at max_time (kept; their profile is the state "
                "then): " + ", ".join(limited[:12]) + (" …" if len(limited) > 12 else ""), "")
    balance_text, balance = common.balance_note(loaded)
    if balance_text:
        rep.add(balance_text, "")
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")

    for x, vd in verdicts.items():
        wtxt = ""
        if vd["width"] is not None and _width_text(vd["width"]) != "–":
            wtxt = f", width λ = {fmt(vd['width']['lambda'], vd['width']['lambda_err'])} r"
        rep.claim(Claim(
            f"Finite piston mass: localized density excess near the piston (σ̃ = {x:g})",
            "expected, too weak to be seen in the paper's runs",
            f"δA(M_p/M = {vd['heaviest']:g}) = {fmt(vd['dA_top']['mean'], vd['dA_top']['sem'])}"
            f" ({LAYER_WIDE:g} r: {fmt(vd['dA_wide']['mean'], vd['dA_wide']['sem'])}; floor "
            f"{fmt(vd['dA_floor']['mean'], vd['dA_floor']['sem'])}){wtxt}; trend "
            f"{fmt(vd['trend_per_decade']['mean'], vd['trend_per_decade']['sem'])} per decade",
            "piston_profiles",
            vd["verdict"],
            f"N = {s['count']}, {len(s['seeds'])} seeds, paired by seed",
        ))
    for x, rx in results.items():
        ms = sorted(rx)
        if len(ms) < 2:
            continue
        dE = rx[ms[-1]]["dE"]
        spread = max(rx[m]["E"]["mean"] for m in ms) - min(rx[m]["E"]["mean"] for m in ms)
        sig_E = np.isfinite(dE["sem"]) and abs(dE["mean"]) > 2 * dE["sem"]
        rel = dE["mean"] / rx[ms[0]]["E"]["mean"] if rx[ms[0]]["E"]["mean"] else math.nan
        n_se = abs(dE["mean"]) / dE["sem"] if np.isfinite(dE["sem"]) and dE["sem"] > 0 else math.nan
        verdict_E = (f"{'a significant' if sig_E else 'no significant'} change over three "
                     f"decades of M_p: δẼ/Ẽ = {100 * rel:+.2g} % ({n_se:.1f} s.e.)")
        rep.claim(Claim(
            f"Ẽ depends weakly on M_p (Fig. 6: M_p = 0.1…1.7 M), σ̃ = {x:g}",
            "weak",
            f"Ẽ = {fmt(rx[ms[0]]['E']['mean'], rx[ms[0]]['E']['sem'])} at M_p/M = {ms[0]:g}, "
            f"{fmt(rx[ms[-1]]['E']['mean'], rx[ms[-1]]['E']['sem'])} at {ms[-1]:g} (paired "
            f"δẼ = {fmt(dE['mean'], dE['sem'])}; range of the means {spread:.3g})",
            "piston_amplitude",
            verdict_E,
            "",
        ))

    summary = {
        "study": "piston",
        "quick": ctx.quick,
        "demo": demo,
        "settings": s,
        "layer": LAYER,
        "bin": BIN,
        "nu_max": nu_max,
        "results": {f"{x:g}": {f"{m:g}": {k: v for k, v in val.items()} for m, val in rx.items()}
                    for x, rx in results.items()},
        "verdicts": {f"{x:g}": v for x, v in verdicts.items()},
        "runs_detail": [
            {k: v for k, v in p.items() if k not in ("d", "nu")} | {"id": i}
            for i, p in per_run.items()
        ],
        "runs": common.wall_times(loaded),
        "balance": balance,
        "notes": notes,
    }
    report_mod.write(ctx.out, rep, summary)
    return summary


def _width_text(wf: dict) -> str:
    a, ae, lam, le = wf["a"], wf["a_err"], wf["lambda"], wf["lambda_err"]
    if not (np.isfinite(a) and np.isfinite(ae) and abs(a) > 2 * ae and np.isfinite(lam)
            and np.isfinite(le) and le < lam and lam < 100.0):
        return "–"
    return f"{fmt(a, ae)}, {fmt(lam, le)}"


def _mean_profile(runs_m: list[dict]) -> dict:
    nb = min(p["nu"].size for p in runs_m)
    arr = np.array([p["nu"][:nb] for p in runs_m])
    sem = (arr.std(axis=0, ddof=1) / math.sqrt(len(runs_m)) if len(runs_m) > 1
           else np.full(nb, np.nan))
    return {"d": runs_m[0]["d"][:nb], "mean": arr.mean(axis=0), "sem": sem}


def _trend(rx, masses, seeds, per_run, x) -> dict:
    """Per seed the slope of A (piston) against log10 M_p, then mean ± s.e. over seeds."""
    slopes = []
    for seed in seeds:
        pts = [(math.log10(m), per_run[i]["A_top"]) for m in masses
               if (i := run_id(m, x, seed)) in per_run]
        if len(pts) >= 2:
            lx, a = np.array(pts).T
            slopes.append(float(np.polyfit(lx, a, 1)[0]))
    return _msem(slopes)


def figures(ctx, s, results, per_run, loaded, specs) -> list[tuple[str, str]]:
    out = []
    results = {x: rx for x, rx in results.items() if rx}  # stresses not run (--only) drawn not
    if not results:
        return out
    cmap = plots.plt.get_cmap("viridis")
    masses = s["masses"]

    def color(m):
        k = masses.index(m) if m in masses else 0
        return cmap(k / max(1, len(masses) - 1))

    # Profiles at rest against the distance from the piston, per stress.
    fig, axes = plots.new(ncols=len(results), nrows=2, size=(5.2, 3.6))
    axes = np.array(axes).reshape(2, -1)
    for j, (x, rx) in enumerate(results.items()):
        a1, a2 = axes[0, j], axes[1, j]
        for m, v in rx.items():
            p = v["profile"]
            c = color(m)
            a1.plot(p["d"], p["mean"], "-", color=c, label=f"M_p/M = {m:g}")
            if np.isfinite(p["sem"]).any():
                a1.fill_between(p["d"], p["mean"] - p["sem"], p["mean"] + p["sem"], color=c,
                                alpha=0.2, linewidth=0)
            e = v["excess_profile"]
            if m != masses[0] and e["d"].size:
                a2.plot(e["d"], e["mean"], "-", color=c, label=f"{m:g}")
                if np.isfinite(e["sem"]).any():
                    a2.fill_between(e["d"], e["mean"] - e["sem"], e["mean"] + e["sem"], color=c,
                                    alpha=0.2, linewidth=0)
        a1.axvspan(0, LAYER, color="0.85", zorder=0)
        a1.set_xlabel("distance from the piston d [r]")
        a1.set_ylabel("ν at rest")
        a1.set_title(f"σ̃ = {x:g}: mean ± s.e. over seeds")
        a1.legend(fontsize=6)
        a2.axhline(0, color="k", linewidth=0.6)
        a2.axvspan(0, LAYER, color="0.85", zorder=0)
        a2.set_xlabel("distance from the piston d [r]")
        a2.set_ylabel(f"ν(d) − ν(d; M_p/M = {masses[0]:g})")
        a2.set_title("paired by seed")
        a2.legend(fontsize=6, title="M_p/M", title_fontsize=6)
    plots.save(fig, ctx.out, "piston_profiles")
    out.append(("piston_profiles", "Top: solid fraction at rest against the distance from the "
                f"piston face (bins of {BIN:g} r), mean ± standard error over seeds, per piston "
                f"mass; grey: the layer of {LAYER:g} r of the amplitude A. Bottom: the change "
                "against the lightest piston, paired by seed."))

    # Amplitude, paired change, floor control and Ẽ against M_p.
    fig, (a1, a2, a3) = plots.new(ncols=3, size=(4.6, 3.8))
    for i, (x, rx) in enumerate(results.items()):
        ms = np.array(sorted(rx))
        g = lambda key, sub="mean": np.array([rx[m][key][sub] for m in ms])  # noqa: E731
        plots.errorbars(a1, ms, g("A_top"), g("A_top", "sem"), i=i, label=f"piston, σ̃ = {x:g}")
        plots.errorbars(a1, ms, g("A_floor"), g("A_floor", "sem"), i=i, markerfacecolor="white",
                        label=f"floor, σ̃ = {x:g}")
        plots.errorbars(a2, ms, g("dA_top"), g("dA_top", "sem"), i=i, label=f"piston, σ̃ = {x:g}")
        plots.errorbars(a2, ms, g("dA_floor"), g("dA_floor", "sem"), i=i,
                        markerfacecolor="white", label=f"floor, σ̃ = {x:g}")
        plots.errorbars(a3, ms, g("E"), g("E", "sem"), i=i, label=f"σ̃ = {x:g}")
    for ax in (a1, a2, a3):
        ax.set_xscale("log")
        ax.set_xlabel("M_p / M")
        ax.legend(fontsize=6)
    a1.axhline(0, color="k", linewidth=0.6)
    a2.axhline(0, color="k", linewidth=0.6)
    a1.set_ylabel(f"A = ν(d < {LAYER:g} r) − ν_bulk")
    a2.set_ylabel(f"δA (paired, against M_p/M = {masses[0]:g})")
    a3.set_ylabel("Ẽ = ν_max/ν − 1")
    a3.set_yscale("log")
    plots.save(fig, ctx.out, "piston_amplitude")
    out.append(("piston_amplitude", "Density excess next to the piston (filled) and next to the "
                "floor (open, the control) against the piston mass; its change paired by seed; "
                "and Ẽ. Means ± standard errors over seeds."))

    # Piston trajectories of the first seed.
    seed = s["seeds"][0]
    fig, axes = plots.new(ncols=len(results), size=(5.2, 3.8))
    axes = np.atleast_1d(axes)
    drawn = False
    for ax, x in zip(axes, results):
        for m in masses:
            r = loaded.get(run_id(m, x, seed))
            if r is None:
                continue
            try:
                ser = r.series()
            except (OSError, ValueError, StopIteration):
                continue
            if ser["time"].size == 0:
                continue
            drawn = True
            ax.plot(ser["time"] * math.sqrt(x), ser["piston_y"], "-", color=color(m),
                    label=f"M_p/M = {m:g}", linewidth=1.0)
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_xlabel("t √σ̃")
        ax.set_ylabel("piston height")
        ax.set_title(f"σ̃ = {x:g}, seed {seed}")
        ax.legend(fontsize=6)
    if drawn:
        plots.save(fig, ctx.out, "piston_trajectories")
        out.append(("piston_trajectories", "Piston height against time (in units of σ̃^(−1/2)) "
                    "for the first packing and every piston mass."))
    else:
        plots.plt.close(fig)
    return out
