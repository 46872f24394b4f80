#!/usr/bin/env python3
"""Medians and ratios of a side-by-side run (scripts/bench-side-by-side.sh).

usage: summarise.py RUNS.csv TABLE.csv

RUNS.csv has one row per measured key: machine,case,code,rep,key,value. TABLE.csv gets one row
per target of docs/performance.md: the medians over the repetitions of both codes, their ratio
(oriented so that larger is better for compacta), the goal and whether it is met. The table is
also printed. Standard library only.
"""
import csv
import statistics
import sys
from collections import defaultdict


def load(path):
    values = defaultdict(list)  # (case, code, key) -> [floats over repetitions]
    machine = ""
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            machine = row["machine"]
            try:
                values[(row["case"], row["code"], row["key"])].append(float(row["value"]))
            except ValueError:
                pass
    return machine, values


def main():
    machine, v = load(sys.argv[1])

    def med(case, code, key):
        xs = v.get((case, code, key))
        return statistics.median(xs) if xs else None

    def reps(case, code, key):
        return len(v.get((case, code, key), []))

    rows = []

    def target(name, case, quantity, mine, peer, theirs, ratio, goal, note=""):
        met = "" if ratio is None else ("yes" if ratio >= goal else "no")
        rows.append({
            "target": name, "case": case, "quantity": quantity,
            "compacta": "" if mine is None else f"{mine:.4g}",
            "peer": peer, "peer_value": "" if theirs is None else f"{theirs:.4g}",
            "ratio": "" if ratio is None else f"{ratio:.3g}", "goal": f">= {goal:g}",
            "met": met, "note": note,
        })

    def ratio(a, b):
        return None if a is None or b is None or b == 0 else a / b

    # Solver throughput: touching contacts x sweeps / solver time (Box2D: its velocity solver).
    for case, n in (("pile_settled_1000", "1e3"), ("pile_collapse_10000", "1e4"),
                    ("pile_collapse_40000", "4e4")):
        c = med(case, "compacta", "contact_updates_per_s_solver")
        b = med(case, "box2d", "contact_point_updates_per_s_velsolve")
        target("solver contact updates/s >= 2x Box2D", f"{case} (N={n})",
               "touching contacts x sweeps / solver s", c, "box2d", b, ratio(c, b), 2.0,
               f"{reps(case, 'compacta', 'ms_per_step')} reps")
        r = med(case, "compacta", "row_updates_per_s_solver")
        target("(same, every row the sweep visits)", f"{case} (N={n})",
               "contact rows x sweeps / solver s", r, "box2d", b, ratio(r, b), 2.0,
               "rows include pairs within the alert distance")
    # Whole step.
    for case, n in (("pile_settled_1000", "1e3"), ("pile_collapse_10000", "1e4"),
                    ("pile_collapse_40000", "4e4")):
        c = med(case, "compacta", "ms_per_step")
        b = med(case, "box2d", "ms_per_step")
        target("step time <= 1/2 Box2D", f"{case} (N={n})", "ms per step (Box2D / compacta)",
               c, "box2d", b, ratio(b, c), 2.0)
    # Scaling of the cost per contact.
    a = med("pile_collapse_10000", "compacta", "us_per_step_per_contact")
    z = med("pile_collapse_wide_1000000", "compacta", "us_per_step_per_contact")
    target("step time per contact at 1e6 within 1.5x of 1e4", "pile_collapse 1e4 vs 1e6 (wide)",
           "us per step per touching contact (1e6 / 1e4, inverted)", z, "compacta 1e4", a,
           ratio(1.5 * a, z) if a and z else None, 1.0, "ratio = 1.5 x cost(1e4) / cost(1e6)")
    # Memory per particle.
    for case, n in (("pile_collapse_wide_1000000", 1e6), ("pile_collapse_40000", 4e4)):
        kib = med(case, "compacta", "peak_rss_kib")
        per = None if kib is None else kib * 1024.0 / n
        b = med(case, "box2d", "peak_rss_kib")
        target("memory per particle <= 1 KiB", case, "peak RSS bytes / particle", per,
               "box2d" if b else "", None if b is None else b * 1024.0 / n,
               ratio(1024.0, per), 1.0, "whole process, contacts included")
    # Siconos.
    c = med("pile_siconos_500", "compacta", "ms_per_step")
    s = med("pile_siconos_500", "siconos", "ms_per_step")
    target(">= 100x faster per step than Siconos", "pile N=500 (settled window)",
           "ms per step (Siconos / compacta)", c, "siconos", s, ratio(s, c), 100.0)
    # LAMMPS, shock compaction to rest.
    for sig in ("1", "10"):
        case = f"shock_{sig}"
        c = med(case, "compacta", "wall_s")
        l = med(case, "lammps", "wall_s")
        cap = med(case, "compacta", "steps_at_cap")
        sw = med(case, "compacta", "mean_sweeps")
        target("shock compaction to rest faster than LAMMPS (soft)", f"N=1000, sigma~={sig}",
               "process wall s (LAMMPS / compacta)", c, "lammps", l, ratio(l, c), 1.0,
               f"mean sweeps/step {sw}, steps at cap {cap}, nu {med(case, 'compacta', 'nu_final')}"
               f" vs LAMMPS phi {med(case, 'lammps', 'phi')}")
    # Threads.
    one = med("pile_collapse_10000", "compacta", "solver_ms_per_step")
    many = med("pile_collapse_10000_threads", "compacta", "solver_ms_per_step")
    target("parallel sweep >= 1.7x on 2 cores", "pile_collapse_10000",
           "solver ms per step (1 thread / 2 threads)", many, "compacta 1 thread", one,
           ratio(one, many), 1.7)

    fields = ["target", "case", "quantity", "compacta", "peer", "peer_value", "ratio", "goal",
              "met", "note"]
    with open(sys.argv[2], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["machine"] + fields)
        w.writeheader()
        for r in rows:
            w.writerow({"machine": machine, **r})
    widths = {k: max(len(k), *(len(r[k]) for r in rows)) for k in fields if k != "note"}
    print("  ".join(k.ljust(widths[k]) for k in widths))
    for r in rows:
        print("  ".join(r[k].ljust(widths[k]) for k in widths))


if __name__ == "__main__":
    main()
