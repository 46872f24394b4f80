"""Every study in DIR/<name>/ and one report of all the paper's claims (PHYSICS.md §8).

Order: shock, quasistatic (compared with the shock β), strain, vmin, front (σ_0 from the shock
study, the quasi-static law for Eq. 14), fractal, laws (on the shock and quasi-static data),
convergence. DIR/report.md collects the claim tables; DIR/summary.json the headline numbers.
"""

from __future__ import annotations

import time

from .. import report as report_mod
from ..report import Report
from . import common, convergence, fractal, front, laws, quasistatic, shock, strain, vmin


def run(ctx: common.Context) -> dict:
    results, times = {}, {}
    previous = common.read_study_summary(ctx.out) or {}

    def step(name, module, **options):
        t = time.monotonic()
        sub = ctx.sub(name, **options)
        if name == "laws":
            results[name] = module.analyse(sub, results["shock"], results["quasistatic"])
        else:
            results[name] = module.run(sub)
        times[name] = time.monotonic() - t

    step("shock", shock)
    step("quasistatic", quasistatic, shock=ctx.out / "shock")
    step("strain", strain)
    step("vmin", vmin)
    step("front", front, shock=ctx.out / "shock", quasistatic=ctx.out / "quasistatic")
    step("fractal", fractal)
    step("laws", laws)
    step("convergence", convergence)

    rep = Report("compacta against 'Compaction of cohesive powders': all studies")
    for name, r in results.items():
        for c in r.get("claims", []) if isinstance(r, dict) else []:
            rep.claim(report_mod.Claim(**{**c, "figure": f"{name}/{c['figure']}"}))
    rep.add("Each study's own report: " + ", ".join(f"[{n}]({n}/report.md)" for n in results), "")
    if ctx.analyse_only and previous.get("wall_time_s"):
        times = previous["wall_time_s"]  # keep the times of the call that ran the studies
    rep.add("Wall time per study (runs and analysis): "
            + ", ".join(f"{n} {t:.0f} s" for n, t in times.items()), "")
    headline = {
        "beta": results["shock"].get("beta"),
        "beta_err": results["shock"].get("beta_err"),
        "sigma_crossover": results["shock"].get("sigma_crossover"),
        "nu0": results["shock"].get("nu0"),
        "nu_max": results["shock"].get("nu_max"),
        "alpha": results["quasistatic"].get("alpha"),
        "alpha_err": results["quasistatic"].get("alpha_err"),
        "beta_predicted": results["quasistatic"].get("beta_predicted"),
        "sigma_ratio": results["strain"].get("sigma_ratio"),
        "sigma_ratio_err": results["strain"].get("sigma_ratio_err"),
    }
    summary = {"study": "all", "quick": ctx.quick, **headline, "wall_time_s": times}
    report_mod.write(ctx.out, rep, summary)
    return summary
