"""Readers of a compacta run folder (docs: `compacta --help`, run/output_files.cpp).

  summary.json   status, initial.{nu,z}, final.{nu, nu_max, sigma_tilde_*, z, energies}, ...
  series.csv     time series, one row per output.series_interval
  profiles.csv   time, bin, y, nu, vy: solid fraction and mean vertical velocity per bin
                 (equal bins between floor and piston) at set times
  levels.csv     quasi-static protocol: the relaxed state of each stress level
Columns are returned as float numpy arrays keyed by the header names.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import scenario_toml


def read_summary(run_dir: Path) -> dict[str, Any]:
    return json.loads((Path(run_dir) / "summary.json").read_text())


def read_scenario(run_dir: Path) -> dict[str, Any]:
    """The resolved scenario of a run (every key, defaults included)."""
    return scenario_toml.parse((Path(run_dir) / "scenario.toml").read_text())


def read_table(path: Path) -> dict[str, np.ndarray]:
    """A CSV file with a header row as {column: float array}; empty arrays if no rows."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [r for r in reader if r]
    if not rows:
        return {h: np.zeros(0) for h in header}
    values = np.array(rows, dtype=float)
    if values.ndim == 1:
        values = values.reshape(1, -1)
    return {h: values[:, i] for i, h in enumerate(header)}


def read_series(run_dir: Path) -> dict[str, np.ndarray]:
    return read_table(Path(run_dir) / "series.csv")


def read_levels(run_dir: Path) -> dict[str, np.ndarray]:
    return read_table(Path(run_dir) / "levels.csv")


@dataclass
class Profiles:
    """profiles.csv as 2D arrays: row k is the profile at times[k], column b is bin b."""

    times: np.ndarray  # (T,)
    y: np.ndarray  # (T, B) bin centres [length]
    nu: np.ndarray  # (T, B) solid fraction
    vy: np.ndarray  # (T, B) mean vertical velocity [length/time]


def read_profiles(run_dir: Path) -> Profiles:
    t = read_table(Path(run_dir) / "profiles.csv")
    times = np.unique(t["time"])
    if times.size == 0:
        empty = np.zeros((0, 0))
        return Profiles(times, empty, empty, empty)
    bins = int(t["bin"].max()) + 1
    # Rows come in time order, bins 0..B-1 per time; a resumed run may repeat the profile of
    # its checkpoint time, so keep the last row written for each (time, bin).
    y = np.full((times.size, bins), np.nan)
    nu = np.full_like(y, np.nan)
    vy = np.full_like(y, np.nan)
    k = np.searchsorted(times, t["time"])
    b = t["bin"].astype(int)
    y[k, b] = t["y"]
    nu[k, b] = t["nu"]
    vy[k, b] = t["vy"]
    keep = ~np.isnan(nu).any(axis=1)
    return Profiles(times[keep], y[keep], nu[keep], vy[keep])


def volume_excess(nu: Any, nu_max: float) -> Any:
    """Ẽ = ν_max/ν − 1 (paper Eq. 2)."""
    return nu_max / np.asarray(nu, dtype=float) - 1.0
