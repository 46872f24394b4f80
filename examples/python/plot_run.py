"""A run from Python and a plot of it: solid fraction and piston stress against time.

Runs a small shock compaction (the same code and bits as `compacta run`), reads series.csv and
summary.json back through compacta.RunFolder and writes run.png with matplotlib (Agg).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/plot_run.py --out out/plot
"""

import argparse
import os
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import compacta  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/plot")
args = parser.parse_args()

scenario = compacta.parse_scenario("""
seed = 2
[packing]
count = 30
[box]
period_x = 10.0
[protocol]
kind = "shock"
stress = 1.0
max_time = 30.0
[solver]
time_step = 1e-2
[output]
series_interval = 0.1
png = false
checkpoint_steps = 0
""")
run_dir = os.path.join(args.out, "run")
shutil.rmtree(run_dir, ignore_errors=True)
folder = compacta.run(scenario, run_dir)
series, summary = folder.series, folder.summary

fig, (ax_nu, ax_s) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
ax_nu.plot(series["time"], series["nu"])
ax_nu.set_ylabel("solid fraction $\\nu$")
ax_s.plot(series["time"], series["sigma_piston"] * compacta.sigma_tilde(scenario, 1.0),
          label="on the piston")
ax_s.plot(series["time"], series["sigma_tilde_applied"], "--", label="applied")
ax_s.set_ylabel("$\\tilde\\sigma = \\sigma r / F_c$")
ax_s.set_xlabel("time")
ax_s.legend()
fig.suptitle(f"shock, N = {summary['particles']}: final $\\nu$ = {summary['final']['nu']:.4f} "
             f"({summary['status']})")
png = os.path.join(args.out, "run.png")
fig.savefig(png, dpi=80)
print(f"{png}: {summary['steps']} steps, final nu {summary['final']['nu']:.4f}")
assert os.path.getsize(png) > 1000
