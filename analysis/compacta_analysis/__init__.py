"""compacta_analysis: the paper's results from one command each.

`python3 -m compacta_analysis study NAME --out DIR [--quick] [--jobs N] [--compacta PATH]`
writes one scenario per run, runs them with `compacta run` (skipping finished runs, resuming
interrupted ones), analyses the outputs and writes DIR/report.md, DIR/summary.json and figures.
See docs/studies.md.

Modules, one concept each:
  scenario_toml  the scenario dictionaries and their TOML text
  defaults       compacta's scenario defaults and constants (compacta_defaults.json, the
                 output of `compacta settings --json`)
  runs           planning, skipping, resuming and running compacta in parallel
  data           readers of summary.json, series.csv, profiles.csv, levels.csv
  fits           power laws in log-log, fit-range variations, the crossover stress
  laws           the empirical compaction laws of the paper's Sec. 4 (Eqs. 2, 6, 7)
  theory         the front theory of Secs. 6-8 (Eqs. 8, 11, 13-17, 20, 24)
  fronts         acceleration and deceleration fronts located in density/velocity profiles
  plots          figure helpers (png and pdf, log axes, error bars, fitted lines)
  report         markdown and json output of a study
  studies/       one module per study (shock, quasistatic, strain, vmin, front, fractal, laws,
                 convergence, all)
"""

__version__ = "0.1.0"
