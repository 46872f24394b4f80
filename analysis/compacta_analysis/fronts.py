"""Compaction fronts in the profiles of a shock run (paper Secs. 5-7, Figs. 8, 10, 11).

The acceleration front separates the compacted material moving with the piston (solid
fraction ν_1, velocity ≈ the piston's) from the material still at rest (ν_0) below it; after
it has reached the floor, the deceleration front runs back up from the floor and leaves
material at rest with ν_2 > ν_1 behind it. In both phases the material below the front is at
rest and the material above it moves with the piston, so one definition serves both:

  front height y_f(t): scanning the velocity profile from the piston down, the first height at
  which the mean vertical velocity falls below half the piston velocity (linear interpolation
  between bin centres); the floor (y = bin 0 centre) if it never does, NaN when the piston is
  (nearly) at rest.

The acceleration phase is the time the front needs to run down to the floor; the plateau
window is the part of it in which the front is between 80 % and 20 % of the height below the
piston (the piston has reached its plateau velocity and the front is away from both walls).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .data import Profiles


def front_height(y: np.ndarray, vy: np.ndarray, v_piston: float, min_speed: float = 1e-6) -> float:
    """Height of the velocity front in one profile (see the module text). v_piston < 0 for a
    compressing piston; y are the bin centres."""
    if not (abs(v_piston) > min_speed):
        return math.nan
    half = 0.5 * abs(v_piston)
    speed = np.asarray(vy, float) * math.copysign(1.0, v_piston)  # > 0: moving with the piston
    y = np.asarray(y, float)
    if speed[-1] < half:
        return float(y[-1])  # even the layer at the piston lags: the front is at the top
    for k in range(y.size - 1, 0, -1):
        if speed[k - 1] < half:  # speed[k] ≥ half by the scan so far
            f = (speed[k] - half) / (speed[k] - speed[k - 1])
            return float(y[k] - f * (y[k] - y[k - 1]))
    return float(y[0])


def heights_above_floor(p: Profiles, k: int) -> np.ndarray:
    """Bin centres of profile k measured from the floor (the lower edge of bin 0)."""
    y = p.y[k]
    return y - (y[0] - 0.5 * (y[1] - y[0]))


@dataclass
class FrontTrack:
    times: np.ndarray  # profile times
    height: np.ndarray  # front height y_f(t) above the floor [length]
    piston_y: np.ndarray  # piston height at those times
    v_piston: np.ndarray  # piston velocity at those times (< 0 while compressing)


def track_front(p: Profiles, series: dict[str, np.ndarray]) -> FrontTrack:
    """Front height in every profile; the piston height and velocity interpolated from the
    series at the profile times (heights from the floor)."""
    v = np.interp(p.times, series["time"], series["piston_vy"])
    yp = np.interp(p.times, series["time"], series["piston_y"])
    floor = np.array([p.y[k][0] - 0.5 * (p.y[k][1] - p.y[k][0]) for k in range(p.times.size)])
    h = np.array(
        [front_height(heights_above_floor(p, k), p.vy[k], v[k]) for k in range(p.times.size)],
        dtype=float,
    )
    return FrontTrack(p.times, h, yp - floor, v)


@dataclass
class AccelerationPhase:
    t_start: float  # window in which the front is between 80 % and 20 % below the piston
    t_end: float
    t_floor: float  # first profile time at which the front has reached the floor region
    v_plateau: float  # median piston speed in the window (> 0)
    v_plateau_sd: float
    front_speed: float  # −dy_f/dt in the window, lab frame (material below at rest)
    front_speed_err: float
    nu1: float  # mean ν between the front and the piston in the window
    nu1_sd: float


def acceleration_phase(track: FrontTrack, p: Profiles, margin: float = 2.0) -> AccelerationPhase:
    """Measures the acceleration front: the piston plateau velocity, the front speed and the
    solid fraction behind the front ν_1 (bins more than `margin` away from the front and from the
    piston). Raises ValueError when the front is not seen running down."""
    h, yp = track.height, track.piston_y
    depth = (yp - h) / yp  # fraction of the column the front has crossed
    ok = np.isfinite(h)
    in_window = ok & (depth >= 0.2) & (depth <= 0.8)
    reached = np.nonzero(ok & (h <= 0.1 * yp))[0]
    t_floor = float(track.times[reached[0]]) if reached.size else math.nan
    if np.isfinite(t_floor):
        in_window &= track.times < t_floor
    idx = np.nonzero(in_window)[0]
    if idx.size < 3:
        raise ValueError("the acceleration front is seen in fewer than 3 profiles")
    # Contiguous block from the first window time on (a later re-entry is the deceleration).
    stop = np.nonzero(np.diff(idx) > 1)[0]
    if stop.size:
        idx = idx[: stop[0] + 1]
    if idx.size < 3:
        raise ValueError("the acceleration front is seen in fewer than 3 consecutive profiles")
    t = track.times[idx]
    speeds = -track.v_piston[idx]
    A = np.column_stack([np.ones_like(t), t])
    coef, *_ = np.linalg.lstsq(A, h[idx], rcond=None)
    resid = h[idx] - A @ coef
    dof = t.size - 2
    slope_err = (
        math.sqrt(float(resid @ resid) / dof / float(np.sum((t - t.mean()) ** 2)))
        if dof > 0
        else math.nan
    )
    nus = []
    for k in idx:
        yk = heights_above_floor(p, k)
        sel = (yk > h[k] + margin) & (yk < yp[k] - margin)
        if sel.any():
            nus.append(float(np.mean(p.nu[k][sel])))
    return AccelerationPhase(
        t_start=float(t[0]),
        t_end=float(t[-1]),
        t_floor=t_floor,
        v_plateau=float(np.median(speeds)),
        v_plateau_sd=float(np.std(speeds, ddof=1)) if speeds.size > 1 else math.nan,
        front_speed=float(-coef[1]),
        front_speed_err=slope_err,
        nu1=float(np.mean(nus)) if nus else math.nan,
        nu1_sd=float(np.std(nus, ddof=1)) if len(nus) > 1 else math.nan,
    )


def bulk_solid_fraction(p: Profiles, k: int, lo: float = 0.1, hi: float = 0.9) -> float:
    """Mean ν of profile k over the bins between the fractions lo and hi of the height (away
    from the floor and the piston layers)."""
    nb = p.nu.shape[1]
    a, b = int(lo * nb), max(int(lo * nb) + 1, int(hi * nb))
    return float(np.mean(p.nu[k][a:b]))
