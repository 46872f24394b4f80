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

from .. import fits, packings as packing_files, plots, scenario_toml
from .. import report as report_mod
from ..report import Claim, Report, fmt
from ..runs import RunSpec
from . import common


def settings(quick: bool) -> dict:
    """quick: the g = 5, k = 2 fractal (N = 256), one ballistic seed, σ̃ ≤ 10. Full (the paper's
    sizes): the g = 4, k = 3 fractal (N = 1728, ν = 0.331, L_x = 128 r; turned by 45°:
    L_x = 181 r) in two cuts of the 45° pattern (floor rows n₀ = 0 and 32: the seed spread of a
    deterministic packing) and axis aligned, against two ballistic deposits of N = 1728 and
    L_x = 128 r, up to σ̃ = 10³; the rotated fractals at 2 stresses per decade from 10⁻², the
    ballistic deposits at 1 per decade from 10⁻³ (their plateau and crossover), the aligned
    fractal at 1 per decade (it never compacts: its columns)."""
    if quick:
        fractal = {"fractal_levels": 2, "fractal_generator": 5, "fractal_base_block": 1,
                   "fractal_tiles_x": 1, "fractal_tiles_y": 1}
        stresses = common.log_spaced(-3, 1, 1)
        return {"fractal": fractal, "count": 256, "period_x": 50.0, "seeds": [1],
                "stresses": common.log_spaced(-3, 1, 2),
                "fractal_stresses": stresses, "aligned_stresses": stresses,
                "rotated_rows": [0], "mass_ratio": 0.5, "max_time": 1500.0,
                "lattice_rest_factor": 1.0}
    fractal = {"fractal_levels": 3, "fractal_generator": 4, "fractal_base_block": 1,
               "fractal_tiles_x": 1, "fractal_tiles_y": 1}  # N = 1728, ν = 0.331
    return {"fractal": fractal, "count": 1728, "period_x": 128.0, "seeds": [1, 2],
            "stresses": common.log_spaced(-3, 3, 1),
            "fractal_stresses": common.log_spaced(-2, 3, 2),
            "aligned_stresses": common.log_spaced(-2, 3, 1),
            "rotated_rows": [0, 32], "mass_ratio": 0.5, "max_time": 3000.0,
            # The paper's fractal "remains nearly unchanged for some time, before it starts
            # to collapse": the lattice runs wait twice the shocks' rest window.
            "lattice_rest_factor": 2.0}


def rotated_name(first_row: int) -> str:
    return "rotated" if first_row == 0 else f"rotated_n{first_row}"


def rotated_csv(first_row: int) -> str:
    """The CSV packing of a rotated cut, in the study folder."""
    return ("packings/rotated_fractal.csv" if first_row == 0
            else f"packings/rotated_fractal_n{first_row}.csv")


ROTATED_CSV = rotated_csv(0)


def write_rotated(ctx_out, quick: bool) -> None:
    s = settings(quick)
    f = s["fractal"]
    for n0 in s["rotated_rows"]:
        c, r, lx = packing_files.rotated_fractal(f["fractal_levels"], f["fractal_generator"],
                                                 f["fractal_base_block"], first_row=n0)
        path = ctx_out / rotated_csv(n0)
        path.parent.mkdir(parents=True, exist_ok=True)
        text_comment = (f"45-degree rotated fractal {f}, first row {n0} "
                        "(compacta_analysis.packings.rotated_fractal)")
        packing_files.write_csv(path, c, r, lx, text_comment)


def packings(quick: bool) -> list[tuple[str, dict]]:
    s = settings(quick)
    out = [
        ("fractal", {"seed": 1, "packing": {"kind": "fractal", **s["fractal"]},
                     "piston": {"mass_ratio": s["mass_ratio"]}}),
    ]
    for n0 in s["rotated_rows"]:
        # Relative to DIR/scenarios/, where compacta reads the scenario.
        out.append((rotated_name(n0), {"seed": 1,
                                       "packing": {"kind": "file", "file": f"../{rotated_csv(n0)}"},
                                       "piston": {"mass_ratio": s["mass_ratio"]}}))
    for seed in s["seeds"]:
        out.append((f"ballistic_s{seed}", {
            "seed": seed,
            "packing": {"kind": "ballistic", "count": s["count"]},
            "box": {"period_x": s["period_x"], "aspect_ratio": 0.0},
            "piston": {"mass_ratio": s["mass_ratio"]},
        }))
    return out


def stresses_of(name: str, s: dict) -> list[float]:
    if name == "fractal":
        return s["aligned_stresses"]
    if name.startswith("rotated"):
        return s["fractal_stresses"]
    return s["stresses"]


def plan(quick: bool) -> list[RunSpec]:
    s = settings(quick)
    specs = []
    tmax = s["max_time"]
    for name, packing in packings(quick):
        lattice = not name.startswith("ballistic")
        extra = {"output": {"png": True}}
        for x in stresses_of(name, s):
            sc = common.shock(packing, x, tmax)
            if lattice:
                # The intact lattice (coordination 4, statically indeterminate) keeps the solver
                # at its 1000-sweep cap with the piston stress jittering by ±25 % (measured: 256
                # disks, σ̃ = 1, residual 3–5·10⁻⁴) while ν stays put to 10⁻⁸: the lattice runs
                # stop on the piston speed alone; the report gives their balance.
                lat = {"protocol": {"rest_stress_tolerance": 1e9}}
                if s["lattice_rest_factor"] != 1.0:
                    lat["protocol"]["rest_time"] = (
                        s["lattice_rest_factor"] * common.rest_settings(x)["rest_time"])
                sc = scenario_toml.merge(sc, lat)
            specs.append(RunSpec(f"{name}_{common.sigma_id(x)}", scenario_toml.merge(sc, extra),
                                 cost=s["count"] * (3 if lattice else 1) * max(1.0, x) ** 0.25,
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
            "at_rest": np.array([r.at_rest for _, r in pts]),
            "time": np.array([float(r.summary.get("time", math.nan)) for _, r in pts]),
            "cpu_s": np.array([float(r.summary.get("wall_time_s", 0.0)) for _, r in pts])}


def stability_stress(c) -> float:
    """Largest σ̃ such that every run at or below it kept Ẽ ≥ 0.9 Ẽ_0 (NaN if none)."""
    out = math.nan
    for s, e in zip(c["sigma"], c["E"]):
        if e >= 0.9 * c["E0"]:
            out = float(s)
        else:
            break
    return out


def collapse(c) -> dict:
    """The collapse of a lattice curve: the bracket [last stress with Ẽ ≥ 0.9 Ẽ_0, first one
    below], its geometric mean σ̃_coll, and the jump of Ẽ/Ẽ_0 across it. σ̃_coll is NaN when
    the packing never compacted (then `lower_bound` is the highest stress tried)."""
    below = np.nonzero(c["E"] < 0.9 * c["E0"])[0]
    if below.size == 0:
        return {"collapsed": False, "lower_bound": float(c["sigma"].max()), "sigma": math.nan}
    k = int(below[0])
    if k == 0:
        return {"collapsed": True, "sigma": math.nan, "upper_bound": float(c["sigma"][0]),
                "lower_bound": math.nan, "jump": math.nan}
    lo, hi = float(c["sigma"][k - 1]), float(c["sigma"][k])
    return {"collapsed": True, "lower_bound": lo, "upper_bound": hi,
            "sigma": math.sqrt(lo * hi), "log10_halfwidth": 0.5 * math.log10(hi / lo),
            "jump": float((c["E"][k - 1] - c["E"][k]) / c["E0"]), "index": k}


def crossover_width(c, hi: float = 0.9, lo: float = 0.5) -> float:
    """Decades of σ̃ over which Ẽ/Ẽ_0 falls from `hi` to `lo` (linear interpolation of Ẽ/Ẽ_0 in
    log σ̃ between the measured stresses); NaN if the curve does not cross both."""
    ls, f = np.log10(c["sigma"]), c["E"] / c["E0"]

    def cross(level):
        for k in range(len(f) - 1):
            if f[k] >= level > f[k + 1]:
                return ls[k] + (f[k] - level) / (f[k] - f[k + 1]) * (ls[k + 1] - ls[k])
        return math.nan

    return float(cross(lo) - cross(hi))


def max_local_slope(c) -> float:
    E, s = c["E"], c["sigma"]
    sl = [-math.log10(E[k + 1] / E[k]) / math.log10(s[k + 1] / s[k])
          for k in range(len(s) - 1) if E[k] > 0 and E[k + 1] > 0]
    return max(sl) if sl else math.nan


def compare_after_collapse(fracs, balls) -> list[dict]:
    """Ẽ of the collapsed fractals against the ballistic curve at the fractals' stresses above
    their collapse: means over packings, the ballistic mean interpolated linearly in log σ̃;
    the error of the difference from the pooled single-packing scatter (ballistic seeds and
    fractal cuts) sd √(1/n_b + 1/n_f), only with at least two ballistic seeds."""
    out = []
    bs = [b for b in balls]
    if not bs or not fracs:
        return out
    stresses = sorted({float(x) for f in fracs for x, e in zip(f["sigma"], f["E"])
                       if e < 0.9 * f["E0"]})
    for x in stresses:
        fe = [float(f["E"][np.argmin(abs(f["sigma"] - x))]) for f in fracs
              if np.any(np.isclose(f["sigma"], x)) and f["E"][np.argmin(abs(f["sigma"] - x))] < 0.9 * f["E0"]]
        be = [float(np.interp(math.log10(x), np.log10(b["sigma"]), b["E"])) for b in bs
              if b["sigma"].min() <= x <= b["sigma"].max()]
        if not fe or not be:
            continue
        dev = [v - np.mean(fe) for v in fe] + [v - np.mean(be) for v in be]
        dof = len(fe) + len(be) - 2
        # The scatter must include the deposits' own: with one deposit only the fractal cuts
        # would set it (seen: two collapsed cuts end within 6·10⁻⁵ of each other), so no error.
        sd = (math.sqrt(sum(d * d for d in dev) / dof) if dof > 0 and len(be) >= 2
              else math.nan)
        err = sd * math.sqrt(1 / len(fe) + 1 / len(be)) if np.isfinite(sd) else math.nan
        diff = float(np.mean(fe) - np.mean(be))
        out.append({"sigma": x, "E_fractal": float(np.mean(fe)), "n_fractal": len(fe),
                    "E_ballistic": float(np.mean(be)), "n_ballistic": len(be), "diff": diff,
                    "err": err, "z": diff / err if err and np.isfinite(err) and err > 0 else math.nan,
                    "pooled_sd": sd})
    return out


def coordination_limit(f: dict) -> dict:
    """z of the lattice fractal (docs/packings.md §2): the contact recursion C_k = m C_{k−1} +
    m b₀ g^(k−1), C_0 = 2b₀(b₀ − 1) for one block (no seam), and its k → ∞ limit
    z_∞ = (2/b₀)[2(b₀ − 1) + m/(m − g)], m = g² − (g − 2)²."""
    g, k, b = f["fractal_generator"], f["fractal_levels"], f["fractal_base_block"]
    m = g * g - (g - 2) ** 2
    C = 2 * b * (b - 1)
    for lev in range(1, k + 1):
        C = m * C + m * b * g ** (lev - 1)
    N = b * b * m**k
    return {"z_block": 2.0 * C / N, "z_infinite": (2.0 / b) * (2 * (b - 1) + m / (m - g)),
            "lattice_z": 4.0, "N_block": N}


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
        c = _curve(loaded, name, stresses_of(name, s),
                   nu_max_ball if lattice else vmins.get(name, math.nan))
        if c:
            curves.append(c)
    fracs = [c for c in curves if c["name"].startswith("rotated")]
    frac = next((c for c in fracs if c["name"] == "rotated"), fracs[0] if fracs else None)
    aligned = next((c for c in curves if c["name"] == "fractal"), None)
    balls = [c for c in curves if c["name"].startswith("ballistic")]

    fig, (a1, a2) = plots.new(ncols=2)
    for ax in (a1, a2):
        ax.set_xscale("log")
    a1.set_yscale("log")
    for i, c in enumerate(curves):
        lab = f"{c['name']} (ν_0 = {c['nu0']:.3f}, z_0 = {c['z0']:.2f})"
        ok = c["E"] > 0
        plots.errorbars(a1, c["sigma"][ok], c["E"][ok], None, i=i, label=lab, linestyle="-")
        a2.plot(1 / c["sigma"][ok], c["E"][ok], plots.MARKERS[i % 8] + "-",
                color=plots.COLORS[i % 10], label=c["name"])
        a1.axhline(c["E0"], color=plots.COLORS[i % 10], linewidth=0.6, linestyle=":")
    a2.set_yscale("log")
    if balls:
        b = balls[0]
        k = int(np.argmin(abs(b["sigma"] - 1.0)))
        if b["E"][k] > 0:
            plots.slope_guide(a2, 1 / b["sigma"][k], b["E"][k], 0.75, 2, "slope 3/4")
    a1.set_xlabel("σ̃")
    a1.set_ylabel("Ẽ")
    a1.legend(fontsize=6)
    a2.set_xlabel("1/σ̃")
    a2.set_ylabel("Ẽ")
    a2.set_title("as in paper Fig. 13")
    a2.legend(fontsize=6)
    plots.save(fig, ctx.out, "fractal_fig13")

    coll = {c["name"]: collapse(c) for c in curves if not c["name"].startswith("ballistic")}
    widths = [crossover_width(b) for b in balls]
    w_mean, w_sd, _ = fits.mean_sd_sem(widths)
    rows = []
    for c in curves:
        cl = coll.get(c["name"])
        cs = ("–" if cl is None else
              (f"{cl['sigma']:.3g} ({cl['lower_bound']:.3g}…{cl['upper_bound']:.3g})"
               if cl["collapsed"] and np.isfinite(cl["sigma"]) else
               (f"> {cl['lower_bound']:.3g}" if not cl["collapsed"] else
                f"< {cl['upper_bound']:.3g}")))
        rows.append([c["name"], f"{c['nu0']:.3f}", f"{c['z0']:.2f}", f"{c['nu_max']:.4f}",
                     f"{c['E0']:.3f}", f"{stability_stress(c):.3g}", cs,
                     f"{max_local_slope(c):.2f}", f"{c['E'][-1]:.3f}",
                     f"{np.sum(c['cpu_s']):.0f}"])
    zl = coordination_limit(s["fractal"])
    rep.add(
        f"Fractal: {s['fractal']} (N = {s['count']}), axis aligned (compacta's) and turned by "
        f"45° (CSV; cuts with floor rows n₀ = {s['rotated_rows']}); ballistic deposits of the "
        f"same N and L_x = {s['period_x']:g}, seeds {s['seeds']}; M_p/M = {s['mass_ratio']:g}. "
        f"ν_max of the fractals = mean of the ballistic V_min runs = {nu_max_ball:.4f}. Lattice "
        f"runs wait {s['lattice_rest_factor']:g}× the shocks' rest window.",
        "",
        f"Coordination (the paper: \"4 for the (infinite) fractal\"): every disk of the "
        f"lattice the fractal is cut from has z = 4; one block of this fractal has "
        f"z = {zl['z_block']:.3f} by the contact recursion, the infinite fractal "
        f"z_∞ = {zl['z_infinite']:.3f} (docs/packings.md §2: pore walls keep a finite share of "
        f"disks); measured z_0 (compacta's initial contacts, floor excluded) in the table.",
        "",
    )
    rep.table(["packing", "ν_0", "z_0", "ν_max", "Ẽ_0", "stable up to σ̃_s",
               "collapse σ̃_coll (bracket)", "max local slope",
               f"Ẽ at the top σ̃", "wall s"], rows)
    rep.figure("fractal_fig13", "Volume excess against σ̃ (left) and against 1/σ̃ as in the "
               "paper's Fig. 13 (right); dotted: initial Ẽ_0 of each packing.")
    summary = {"study": "fractal", "quick": ctx.quick, "curves": curves, "notes": notes,
               "runs": common.wall_times(loaded), "coordination": zl, "collapse": coll,
               "ballistic_crossover_width_decades": widths}
    if frac and balls:
        top = float(frac["sigma"].max())
        # A deposit already below 0.9 Ẽ_0 at its lowest stress: that stress bounds σ̃_s from above.
        ss_bs = [stability_stress(b) for b in balls]
        b_bound = any(not np.isfinite(x) for x in ss_bs)
        ss_b = float(np.mean([x if np.isfinite(x) else float(b["sigma"].min())
                              for x, b in zip(ss_bs, balls)]))
        ss_f = [stability_stress(f) for f in fracs]
        sl_f = max_local_slope(frac)
        sl_b = float(np.nanmean([max_local_slope(b) for b in balls]))
        done = [coll[f["name"]] for f in fracs if coll[f["name"]]["collapsed"]
                and np.isfinite(coll[f["name"]]["sigma"])]
        collapsed = bool(done)
        bound = "" if all(coll[f["name"]]["collapsed"] for f in fracs) else " (some never compacted: lower bounds)"
        rep.claim(Claim("Fractal stable to much higher stress (Sec. 9)",
                        "σ̃_s(fractal) ≫ σ̃_s(ballistic)",
                        f"σ̃_s = {', '.join(f'{x:.3g}' for x in ss_f)}{bound} (45° fractal cuts) "
                        f"vs {'< ' if b_bound else ''}{ss_b:.3g} (ballistic, mean of {len(balls)})",
                        "fractal_fig13",
                        "agrees" if min(ss_f) > 3 * ss_b else "disagrees",
                        "≫ taken as > 3×"))
        if collapsed:
            lg = [math.log10(d["sigma"]) for d in done]
            lm, lsd, _ = fits.mean_sd_sem(lg)
            half = max(d["log10_halfwidth"] for d in done)
            jumps = [d["jump"] for d in done]
            summary.update(collapse_sigma=10**lm, collapse_log10_sd=lsd,
                           collapse_log10_bracket_halfwidth=half, collapse_jumps=jumps)
            rep.add(f"Collapse stress of the 45° fractal cuts: σ̃_coll = "
                    + ", ".join(f"{d['sigma']:.3g}" for d in done) + f" (each ±{half:.2f} decades, "
                    f"the stress grid); log10 mean {lm:.2f}"
                    + (f", sd between cuts {lsd:.2f} decades" if np.isfinite(lsd) else "")
                    + ". Jump of Ẽ/Ẽ_0 across the bracket: "
                    + ", ".join(f"{j:.2f}" for j in jumps)
                    + f"; ballistic crossover width (Ẽ/Ẽ_0 from 0.9 to 0.5): "
                    + (f"{w_mean:.2f}" + (f" ± {w_sd:.2f}" if np.isfinite(w_sd) else "")
                       if np.isfinite(w_mean) else "n/a") + " decades.", "")
            # Abrupt: the fractal loses more of Ẽ_0 within its bracket (2 × half-width decades)
            # than the ballistic deposit loses from 0.9 to 0.5 Ẽ_0 (0.4 of Ẽ_0) over W decades.
            fr_rate = min(j / (2 * d["log10_halfwidth"]) for j, d in zip(jumps, done))
            b_rate = 0.4 / w_mean if np.isfinite(w_mean) and w_mean > 0 else math.nan
            summary.update(collapse_rate_per_decade=fr_rate, ballistic_rate_per_decade=b_rate)
            rep.claim(Claim("Abrupt collapse of the fractal (Fig. 13)", "no smooth crossover",
                            f"Ẽ/Ẽ_0 falls by {', '.join(f'{j:.2f}' for j in jumps)} within "
                            f"{2 * half:.2f} decades ({fr_rate:.2f} per decade, slowest cut) vs "
                            f"the ballistic crossover 0.9 → 0.5 over {w_mean:.2f} decades "
                            f"({b_rate:.2f} per decade); max local slope {sl_f:.2f} vs {sl_b:.2f}",
                            "fractal_fig13",
                            "agrees" if np.isfinite(b_rate) and fr_rate > 2 * b_rate else
                            ("disagrees" if np.isfinite(b_rate) else "not measured"),
                            "abrupt taken as a fall of Ẽ/Ẽ_0 per decade at least twice the "
                            "ballistic crossover's; the stress grid bounds the fractal's rate "
                            "from below"))
            after = compare_after_collapse([f for f in fracs if coll[f["name"]]["collapsed"]], balls)
            summary["after_collapse"] = after
            if after:
                rep.add("After the collapse, Ẽ of the 45° fractal cuts against the ballistic "
                        "mean (interpolated in log σ̃); error of the difference from the pooled "
                        "single-packing scatter:", "")
                rep.table(["σ̃", "Ẽ fractal (n)", "Ẽ ballistic (n)", "difference", "z"],
                          [[f"{a['sigma']:.3g}", f"{a['E_fractal']:.4f} ({a['n_fractal']})",
                            f"{a['E_ballistic']:.4f} ({a['n_ballistic']})",
                            fmt(a["diff"], a["err"]), f"{a['z']:.1f}" if np.isfinite(a["z"]) else "n/a"]
                           for a in after])
                zs = [abs(a["z"]) for a in after if np.isfinite(a["z"])]
                worst = max(zs) if zs else math.nan
                rep.claim(Claim("After the collapse the same law as ballistic deposits (Fig. 14)",
                                "same Ẽ(σ̃)",
                                "; ".join(f"σ̃ = {a['sigma']:.3g}: {fmt(a['diff'], a['err'])}"
                                          for a in after) + f" (worst |z| = {worst:.1f})",
                                "fractal_fig13",
                                ("agrees" if worst <= 2 else "disagrees") if np.isfinite(worst)
                                else "not measured (no scatter estimate)",
                                "difference of Ẽ within 2 of its errors at every stress"))
        else:
            rep.claim(Claim("Abrupt collapse of the fractal (Fig. 13)", "no smooth crossover",
                            f"no collapse up to σ̃ = {top:g}", "fractal_fig13",
                            "not tested (no collapse in the stress range)", ""))
            rep.claim(Claim("After the collapse the same law as ballistic deposits (Fig. 14)",
                            "same Ẽ(σ̃)", f"no collapse up to σ̃ = {top:g}", "fractal_fig13",
                            "not tested (no collapse in the stress range)", ""))
        b_top = [b["E"][np.argmin(abs(b["sigma"] - top))] for b in balls]
        ratio = float(frac["E"][-1] / np.mean(b_top)) if np.mean(b_top) else math.nan
        summary.update(stability_fractal=min(ss_f), stability_ballistic=ss_b,
                       slope_fractal=sl_f, slope_ballistic=sl_b, high_stress_ratio=ratio,
                       fractal_collapsed=collapsed)
    if fracs and not any(coll[f["name"]]["collapsed"] for f in fracs):
        rep.add("A packing that holds the piston ends its run after the rest window with the "
                "piston still (compacta's shock protocol stops at rest); the paper's fractal "
                "\"remains nearly unchanged for some time, before it starts to collapse\", so a "
                "collapse delayed beyond that time is not excluded.", "")
    if aligned is not None:
        moved = bool(np.any(aligned["E"] < 0.9 * aligned["E0"]))
        rep.add(f"Axis-aligned fractal (compacta's): {'compacted' if moved else 'never compacted'}"
                f" up to σ̃ = {aligned['sigma'].max():g} (its continuous vertical columns carry "
                "the piston with normal forces only).", "")
        summary["aligned_fractal_compacted"] = moved
    lattice_runs = {k: r for k, r in loaded.items() if not r.spec.meta.get("packing", "").startswith("ballistic")}
    # The mean over the last rest window (the instantaneous value jitters with ε in the
    # statically indeterminate lattice: 0.07 at the last step against 1.00 on the window seen).
    b = [(r.summary.get("final", {}).get("rest_window") or {}).get("piston_balance",
         r.summary.get("final", {}).get("piston_balance")) for r in lattice_runs.values()]
    b = [float(x) for x in b if x is not None]
    if b:
        rep.add(f"Piston stress over applied stress of the fractal runs, mean over the last rest "
                f"window (no balance criterion, the solver at its cap in the intact lattice): "
                f"{min(b):.2f} … {max(b):.2f}.", "")
        summary["fractal_piston_balance"] = [min(b), max(b)]
    if notes:
        rep.add("Notes:", "", *[f"- {n}" for n in notes], "")
    report_mod.write(ctx.out, rep, summary)
    return summary
