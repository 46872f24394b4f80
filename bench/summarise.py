#!/usr/bin/env python3
"""Medians and ratios of a side-by-side run (scripts/bench-side-by-side.sh).

usage: summarise.py RUNS.csv TABLE.csv [--doc docs/performance.md]

RUNS.csv has one row per measured key: machine,case,code,rep,key,value. TABLE.csv gets one row
per target of docs/performance.md: the medians over the repetitions of both codes, their ratio
(oriented so that larger is better for compacta), the goal and whether it is met. The table is
also printed. With --doc, the sections between the markers <!-- results:begin --> and
<!-- results:end --> (and targets:begin / targets:end) of that Markdown file are replaced by
the table of medians and by the targets, each met or missed by how much, and why.
Standard library only.
"""
import re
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


def fmt(x):
    return "?" if x is None else f"{x:.3g}"


def status(r):
    if not r["ratio"]:
        return "not measured"
    ratio, goal = float(r["ratio"]), float(r["goal"].split()[-1])
    if ratio >= goal:
        return "**met**"
    return f"missed by {goal / ratio:.2f}x" if ratio > 0 else "missed"


def markdown(machine, v, rows):
    cases = sorted({(case, code) for case, code, _ in v})
    keys = ("ms_per_step", "solver_ms_per_step", "contact_updates_per_s_solver",
            "contact_point_updates_per_s_velsolve", "rows", "contacts_touching", "wall_s",
            "peak_rss_kib", "mean_sweeps", "nu_final", "phi")
    out = [f"Machine `{machine}`, medians over the repetitions (the `n` column).", "",
           "| case | code | n | " + " | ".join(keys) + " |",
           "| --- | --- | ---: | " + " | ".join("---:" for _ in keys) + " |"]
    for case, code in cases:
        n = max(len(v.get((case, code, k), [])) for k in ("wall_s", "ms_per_step"))
        cells = []
        for k in keys:
            xs = v.get((case, code, k))
            cells.append(f"{statistics.median(xs):.4g}" if xs else "")
        out.append(f"| {case} | {code} | {n} | " + " | ".join(cells) + " |")
    targets = ["| target | case | quantity | compacta | peer | ratio | goal | status | why |",
               "| --- | --- | --- | ---: | ---: | ---: | --- | --- | --- |"]
    for r in rows:
        targets.append(f"| {r['target']} | {r['case']} | {r['quantity']} | {r['compacta']} | "
                       f"{r['peer']} {r['peer_value']} | {r['ratio']} | {r['goal']} | "
                       f"{status(r)} | {r['why']} |")
    return "\n".join(out), "\n".join(targets)


def fill(doc, section, text):
    begin, end = f"<!-- {section}:begin -->", f"<!-- {section}:end -->"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if not pattern.search(doc):
        raise SystemExit(f"no {begin} ... {end} markers")
    return pattern.sub(lambda _: f"{begin}\n{text}\n{end}", doc)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--doc")]
    doc = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--doc=")), None)
    if "--doc" in sys.argv:
        doc = sys.argv[sys.argv.index("--doc") + 1]
        args.remove(doc)
    sys.argv[1:] = args
    machine, v = load(sys.argv[1])

    def med(case, code, key):
        xs = v.get((case, code, key))
        return statistics.median(xs) if xs else None

    def reps(case, code, key):
        return len(v.get((case, code, key), []))

    rows = []

    def target(name, case, quantity, mine, peer, theirs, ratio, goal, note="", why=""):
        met = "" if ratio is None else ("yes" if ratio >= goal else "no")
        rows.append({"why": why,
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
        rows_per = ratio(med(case, "compacta", "rows"), med(case, "compacta", "contacts_touching"))
        target("solver contact updates/s >= 2x Box2D", f"{case} (N={n})",
               "touching contacts x sweeps / solver s", c, "box2d", b, ratio(c, b), 2.0,
               f"{reps(case, 'compacta', 'ms_per_step')} reps",
               f"the sweep also visits the open rows within the per-pair alert distance: "
               f"{fmt(rows_per)} rows per touching contact; per row see the next line")
        r = med(case, "compacta", "row_updates_per_s_solver")
        target("(same, every row the sweep visits)", f"{case} (N={n})",
               "contact rows x sweeps / solver s", r, "box2d", b, ratio(r, b), 2.0,
               "rows include pairs within the per-pair alert distance",
               "an open row costs 8 flops, a closed one about 60 in double precision against "
               "Box2D's 30 in float (see 'What limits the sweep')")
    # Whole step.
    for case, n in (("pile_settled_1000", "1e3"), ("pile_collapse_10000", "1e4"),
                    ("pile_collapse_40000", "4e4")):
        c = med(case, "compacta", "ms_per_step")
        b = med(case, "box2d", "ms_per_step")
        parts = {k: med(case, "compacta", f"prof_ms_{k}")
                 for k in ("search", "contacts", "solve", "resolve")}
        parts = {k: x for k, x in parts.items() if x is not None}  # no resolve in older runs
        why = ""
        if c and all(parts.get(k) for k in ("search", "contacts", "solve")):
            why = ("compacta's step: " + ", ".join(f"{k} {100 * x / c:.0f} %" for k, x in parts.items())
                   + " (resolve: stage 5b, rows for the pairs the solve would close)")
        target("step time <= 1/2 Box2D", f"{case} (N={n})", "ms per step (Box2D / compacta)",
               c, "box2d", b, ratio(b, c), 2.0, "", why)
    # Scaling of the cost per contact.
    a = med("pile_collapse_10000", "compacta", "us_per_step_per_contact")
    z = med("pile_collapse_wide_1000000", "compacta", "us_per_step_per_contact")
    target("step time per contact at 1e6 within 1.5x of 1e4", "pile_collapse 1e4 vs 1e6 (wide)",
           "us per step per touching contact (1e6 / 1e4, inverted)", z, "compacta 1e4", a,
           ratio(1.5 * a, z) if a and z else None, 1.0, "ratio = 1.5 x cost(1e4) / cost(1e6)",
           "at 1e6 the rows and bodies stream from DRAM every sweep; at 1e4 they sit "
           "in L3")
    # Memory per particle.
    for case, n in (("pile_collapse_wide_1000000", 1e6), ("pile_collapse_40000", 4e4)):
        kib = med(case, "compacta", "peak_rss_kib")
        per = None if kib is None else kib * 1024.0 / n
        b = med(case, "box2d", "peak_rss_kib")
        target("memory per particle <= 1 KiB", case, "peak RSS bytes / particle", per,
               "box2d" if b else "", None if b is None else b * 1024.0 / n,
               ratio(1024.0, per), 1.0, "whole process, contacts included",
               "every pair within its per-pair alert distance is a row (one copy: ContactRow "
               "and ContactInfo), plus the packed copy of the sweep (128 bytes) and the "
               "neighbour search's cells")
    # Siconos.
    c = med("pile_siconos_500", "compacta", "ms_per_step")
    s = med("pile_siconos_500", "siconos", "ms_per_step")
    target(">= 100x faster per step than Siconos", "pile N=500 (settled window)",
           "ms per step (Siconos / compacta)", c, "siconos", s, ratio(s, c), 100.0, "",
           "Siconos builds its interaction graph and a sparse Delassus matrix every step")
    # LAMMPS, shock compaction to rest.
    for sig in ("1", "10"):
        case = f"shock_{sig}"
        c = med(case, "compacta", "wall_s")
        l = med(case, "lammps", "wall_s")
        cap = med(case, "compacta", "steps_at_cap")
        sw = med(case, "compacta", "mean_sweeps")
        steps = med(case, "compacta", "steps")
        steps = "?" if steps is None else f"{steps:.0f}"
        target("shock compaction to rest faster than LAMMPS (soft)", f"N=1000, sigma~={sig}",
               "process wall s (LAMMPS / compacta)", c, "lammps", l, ratio(l, c), 1.0,
               f"mean sweeps/step {sw}, steps at cap {cap}, nu {med(case, 'compacta', 'nu_final')}"
               f" vs LAMMPS phi {med(case, 'lammps', 'phi')}",
               f"compacta's default solver (eps = 1e-3, dt = 1e-2, Newton correction) takes "
               f"{steps} steps of {fmt(sw)} Gauss-Seidel sweeps on "
               "average to cross the packing and settle (the slow error of the sweeps lies in the "
               "friction and rolling rows of the jammed block, docs/performance.md); LAMMPS does "
               "one force evaluation per (smaller) step")
    # Threads.
    one = med("pile_collapse_10000", "compacta", "solver_ms_per_step")
    many = med("pile_collapse_10000_threads", "compacta", "solver_ms_per_step")
    target("parallel sweep >= 1.7x on 2 cores", "pile_collapse_10000",
           "solver ms per step (1 thread / 2 threads)", many, "compacta 1 thread", one,
           ratio(one, many), 1.7, "",
           "a third of the solve is serial (strip build, gather, scatter, residual) and a row "
           "costs more on 2 threads (boundary bodies shared between the cores' caches); on a "
           "loaded machine the process does not get two cores (section 'The parallel sweep')")

    fields = ["target", "case", "quantity", "compacta", "peer", "peer_value", "ratio", "goal",
              "met", "note"]
    with open(sys.argv[2], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["machine"] + fields + ["why"])
        w.writeheader()
        for r in rows:
            w.writerow({"machine": machine, **r})
    if doc:
        results, targets = markdown(machine, v, rows)
        with open(doc) as f:
            text = f.read()
        text = fill(fill(text, "results", results), "targets", targets)
        with open(doc, "w") as f:
            f.write(text)
    widths = {k: max(len(k), *(len(r[k]) for r in rows)) for k in fields if k != "note"}
    print("  ".join(k.ljust(widths[k]) for k in widths))
    for r in rows:
        print("  ".join(r[k].ljust(widths[k]) for k in widths))


if __name__ == "__main__":
    main()
