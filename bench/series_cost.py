"""CPU cost of one paper-size series (issue 9): the paper's system A (N = 242, L_y/L_x = 1,
M_p = 0.1 M), one packing seed, 8 shocks σ̃ = 10^-1.5…10², its V_min run and its σ̃ → ∞ run,
with the studies' numerics now (studies/common.py) and with those before 2026-12-17
(ε = 10⁻⁴, Δt = 5·10⁻³ min(1, σ̃^(−1/2)), V_min at 5·10⁻³), side by side in one process tree.
Each run is timed with /usr/bin/time (user + system CPU seconds).

    /usr/bin/python3 bench/series_cost.py OUT [--seed 1] [--only now|before]
        [--baseline PATH]

--baseline PATH adds a third column: the "before" numerics run by another compacta executable
(an older build, e.g. of the commit an issue was filed against), into OUT/baseline; the keys an
old build does not know (particles.rolling_law, solver.acceleration) are left out there, so it
runs its only law, load: pass --rolling-law load to run the same law in all three columns.
"before" runs plain Gauss-Seidel (solver.acceleration = "none"), as the code of 2026-12-16.
"""
import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "analysis"))
from compacta_analysis import runs, scenario_toml  # noqa: E402
from compacta_analysis.studies import common  # noqa: E402

BEFORE = {"tolerance": 1e-4, "dt0": 5e-3}


def series(seed: int, before: bool, law=None):
    """(id, scenario) of the series (law: particles.rolling_law of the shocks, None: the
    studies')."""
    count, aspect, mass = 242, 1.0, 0.1
    packing = common.ballistic(count, aspect, seed, mass)
    tmax = 40.0 * common.deposit_height(count, aspect)
    out = []
    for k in range(8):
        sigma = 10 ** (-1.5 + k * 3.5 / 7)
        sc = common.shock(packing, sigma, tmax)
        if law:
            sc = scenario_toml.merge(sc, {"particles": {"rolling_law": law}})
        if before:
            sc = scenario_toml.merge(sc, {"solver": {
                "tolerance": BEFORE["tolerance"],
                "time_step": BEFORE["dt0"] * min(1.0, sigma**-0.5)}})
        out.append((f"shock_{common.sigma_id(sigma)}", sc))
    vm = common.vmin(packing, tmax)
    lim = common.infinite_stress_limit(packing, tmax)
    if before:
        vm = scenario_toml.merge(vm, {"solver": {"tolerance": BEFORE["tolerance"],
                                                 "time_step": BEFORE["dt0"]}})
        lim = scenario_toml.merge(lim, {"solver": {"tolerance": BEFORE["tolerance"],
                                                   "time_step": BEFORE["dt0"]}})
    out += [("vmin", vm), ("limit", lim)]
    if before:
        out = [(rid, scenario_toml.merge(sc, {"solver": {"acceleration": "none"}}))
               for rid, sc in out]
    return out


def for_old_build(sc):
    """The scenario without the keys an old build does not know."""
    sc = {k: dict(v) if isinstance(v, dict) else v for k, v in sc.items()}
    for section, key in (("particles", "rolling_law"), ("solver", "acceleration")):
        if isinstance(sc.get(section), dict):
            sc[section].pop(key, None)
    return sc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", choices=["now", "before"])
    ap.add_argument("--rolling-law", choices=["load", "neck"],
                    help="particles.rolling_law of the shocks (default: the studies')")
    ap.add_argument("--baseline", help="another compacta executable for the before numerics")
    a = ap.parse_args()
    out = Path(a.out)
    table = {}
    labels = [x for x in ("now", "before") if not a.only or a.only == x]
    if a.baseline:
        labels.append("baseline")
    for label in labels:
        exe = Path(a.baseline).resolve() if label == "baseline" else runs.find_compacta()
        for rid, sc in series(a.seed, label != "now", a.rolling_law):
            if label == "baseline":
                sc = for_old_build(sc)
            d = out / label / rid
            d.mkdir(parents=True, exist_ok=True)
            summary = d / "run" / "summary.json"
            if not summary.exists():
                (d / "scenario.toml").write_text(scenario_toml.to_toml(sc))
                subprocess.run(["/usr/bin/time", "-f", "%U %S", "-o", str(d / "time.txt"),
                                str(exe), "run", str(d / "scenario.toml"), "--out",
                                str(d / "run")], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, check=False)
            cpu = sum(float(x) for x in (d / "time.txt").read_text().split()[-2:])
            j = json.loads(summary.read_text()) if summary.exists() else {}
            table.setdefault(rid, {})[label] = (cpu, j.get("final", {}).get("nu", math.nan),
                                                j.get("status", "?"))
    total = dict.fromkeys(labels, 0.0)
    print("| run | " + " | ".join(f"CPU s {x} | ν {x}" for x in labels) + " |")
    print("| --- |" + " ---: | ---: |" * len(labels))
    for rid, v in table.items():
        cells = []
        for x in labels:
            cpu, nu, status = v.get(x, (math.nan, math.nan, ""))
            if not math.isnan(cpu):
                total[x] += cpu
            cells.append(f"{cpu:.1f} | {nu:.4f} {status}")
        print(f"| {rid} | " + " | ".join(cells) + " |")
    print("| total | " + " | ".join(f"{total[x]:.0f} | " for x in labels) + " |")
    for x in labels[1:]:
        if total["now"] if "now" in total else 0:
            print(f"{x} / now = {total[x] / total['now']:.1f}")


if __name__ == "__main__":
    main()
