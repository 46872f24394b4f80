"""The compaction laws of Sec. 4 fitted to the same data (PHYSICS.md §8).

The paper's law (power law above a crossover, with a minimal porosity E_min), Kawakita-Lüdde
(Eq. 6) and Masteau et al. (Eq. 7, a = 2 and a free) are fitted to the porosity E = 1 − ν
against σ̃ of the shock study (the mean over the seeds of each system) and of the quasi-static
study (each sample), with the residuals log10(E_data/E_law). The shock and quasi-static data
come from --shock DIR and --quasistatic DIR, or those studies are run into DIR/shock and
DIR/quasistatic.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import laws, plots
from .. import report as report_mod
from ..report import Claim, Report, fmt
from . import common, quasistatic, shock

LAW_ORDER = ["paper", "kawakita", "masteau", "masteau_a"]


def _data(ctx: common.Context, name: str, module):
    given = ctx.options.get(name)
    sub = common.Context(Path(given).resolve(), ctx.quick, ctx.jobs, ctx.compacta, ctx.options,
                         ctx.log, ctx.analyse_only) if given else ctx.sub(name)
    summary = common.read_study_summary(sub.out)
    if summary is None or summary.get("study") != name:
        summary = module.run(sub)
    return summary


def _arr(values) -> np.ndarray:
    """A float array from a list that may hold None (NaN in summary.json)."""
    return np.array([np.nan if v is None else v for v in values], float)


def datasets(shock_s: dict, qs_s: dict) -> list[dict]:
    """(label, σ̃, E, E_0, E_min from V_min) per shock system and quasi-static sample."""
    out = []
    for sys_name in sorted(shock_s.get("systems", {})):
        pk = [p for p in shock_s["packings"] if p["system"] == sys_name]
        if not pk:
            continue
        sig = _arr(pk[0]["sigma"])
        nus = []
        for p in pk:
            if len(p["sigma"]) == sig.size and np.allclose(_arr(p["sigma"]), sig):
                nus.append(p["nu_max"] / (1.0 + _arr(p["E"])))
        nu = np.mean(nus, axis=0)
        nu0 = float(np.mean([p["nu0"] for p in pk]))
        numax = float(np.mean([p["nu_max"] for p in pk]))
        out.append({"label": f"shock {shock_s['systems'][sys_name]['label']}", "kind": "shock",
                    "sigma": sig, "E": 1 - nu, "E0": 1 - nu0, "E_min_vmin": 1 - numax})
    for x in qs_s.get("samples", []):
        sig = _arr(x["sigma"])
        nu = _arr(x["nu"])
        out.append({"label": f"quasi-static seed {x['seed']}", "kind": "quasistatic",
                    "sigma": sig, "E": 1 - nu, "E0": 1 - x["nu0"], "E_min_vmin": 1 - x["nu_max"]})
    return out


def run(ctx: common.Context) -> dict:
    shock_s = _data(ctx, "shock", shock)
    qs_s = _data(ctx, "quasistatic", quasistatic)
    return analyse(ctx, shock_s, qs_s)


def analyse(ctx: common.Context, shock_s: dict, qs_s: dict) -> dict:
    ctx.out.mkdir(parents=True, exist_ok=True)
    rep = Report("Compaction laws compared (paper Sec. 4)")
    sets = datasets(shock_s, qs_s)
    results = []
    for d in sets:
        try:
            f = laws.fit_laws(d["sigma"], d["E"], d["E0"], E_min_guess=d["E_min_vmin"])
        except (ValueError, RuntimeError) as e:
            rep.add(f"- {d['label']}: fit failed ({e})")
            continue
        results.append((d, f))

    n = len(results)
    figs = []
    if n:
        fig, axes = plots.new(ncols=min(n, 3), nrows=2 * math.ceil(n / 3), size=(4.6, 3.2),
                              squeeze=False)
        for j, (d, f) in enumerate(results):
            ax = axes[2 * (j // 3), j % 3]
            ar = axes[2 * (j // 3) + 1, j % 3]
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.plot(d["sigma"], d["E"], "ko", markersize=4, label="data")
            xs = np.geomspace(d["sigma"].min(), d["sigma"].max(), 200)
            for i, key in enumerate(LAW_ORDER):
                lf = f[key]
                ax.plot(xs, lf.model(xs), "--" if key == "masteau" else "-", color=plots.COLORS[i],
                        label=f"{lf.name} (rms {lf.rms_log10:.3f})")
                ar.plot(d["sigma"], lf.residuals, plots.MARKERS[i] + "-", color=plots.COLORS[i],
                        markersize=3)
            ax.axhline(d["E_min_vmin"], color="0.5", linestyle=":", linewidth=0.8,
                       label="E_min of V_min")
            ax.set_title(d["label"], fontsize=7)
            ax.set_ylabel("porosity E")
            ax.legend(fontsize=5)
            ar.set_xscale("log")
            ar.axhline(0, color="k", linewidth=0.6)
            ar.set_xlabel("σ̃")
            ar.set_ylabel("log10(E/E_law)")
        for j in range(n, axes.shape[1] * (axes.shape[0] // 2)):
            axes[2 * (j // 3), j % 3].axis("off")
            axes[2 * (j // 3) + 1, j % 3].axis("off")
        plots.save(fig, ctx.out, "laws_fits")
        figs.append(("laws_fits", "Porosity against σ̃ with the four laws (top) and their "
                     "residuals (bottom)."))

    rows = []
    for d, f in results:
        for key in LAW_ORDER:
            lf = f[key]
            par = ", ".join(f"{k} = {fmt(v, lf.errors.get(k))}" for k, v in lf.params.items())
            rows.append([d["label"], lf.name, par, f"{lf.rms_log10:.4f}"])
    rep.add("Fits minimise the squared residuals of log10 E over all stresses; E_0 is the "
            "measured initial porosity. Masteau's law with a = 2 is Kawakita's with another "
            "stress scale: both read E = E_0/(1 + c σ̃) (σ̃*_Kawakita = σ̃*_Masteau (1 − E_0)/E_0), "
            "so their fits coincide (dashed over full line).", "")
    rep.table(["data", "law", "parameters", "rms log10 residual"], rows)
    for name, cap in figs:
        rep.figure(name, cap)

    best = {key: [f[key].rms_log10 for _, f in results] for key in LAW_ORDER}
    wins = sum(1 for _, f in results
               if f["paper"].rms_log10 <= min(f[k].rms_log10 for k in ("kawakita", "masteau")))
    if results:
        rep.claim(Claim(
            "Kawakita (Eq. 6) and Masteau (Eq. 7, a = 2) do not describe rigid cohesive disks",
            "wrong exponent, E_min = 0",
            f"paper's law fits best in {wins} of {len(results)} data sets; median rms: "
            + ", ".join(f"{k} {np.median(v):.3f}" for k, v in best.items()),
            "laws_fits",
            "agrees" if wins == len(results) else "partly" if wins else "disagrees",
        ))
        e_min = [f["paper"].params["E_min"] for _, f in results]
        vmins = ", ".join(f"{d['E_min_vmin']:.3f}" for d, _ in results)
        rep.add(f"Fitted E_min of the paper's law: {', '.join(f'{e:.3f}' for e in e_min)} "
                f"(V_min runs: {vmins}).", "")
    summary = {
        "study": "laws",
        "quick": ctx.quick,
        "fits": [{"data": d["label"], **{k: {"params": f[k].params, "errors": f[k].errors,
                                             "rms_log10": f[k].rms_log10} for k in LAW_ORDER}}
                 for d, f in results],
    }
    report_mod.write(ctx.out, rep, summary)
    return summary
