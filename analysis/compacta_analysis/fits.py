"""Power-law fits of compaction data and the crossover stress.

The paper's compaction laws are power laws of the volume excess in the dimensionless stress,
Ẽ ~ σ̃^(−β) (shock, Eq. 4) and Ẽ ~ σ̃^(−α) (quasi-static, Eq. 5), above a crossover from the
low-stress plateau Ẽ ≈ Ẽ_0 (no compaction below the consolidation stress of the initial
packing). Fits are straight lines in log10 y against log10 x.

Definitions used by every study (docs/studies.md):
- Fit range: the stresses above the crossover, chosen from the data as the highest stresses at
  which Ẽ has dropped to at most `drop`·Ẽ_0 (default drop = 1/2), i.e. the packing has lost at
  least half of its compactible volume; every higher stress must satisfy it as well.
- Range uncertainty: the largest change of the exponent when drop takes the values 0.3, 0.5,
  0.7 and when the highest stress is left out.
- Crossover stress σ̃_c: where the fitted power law meets the plateau, A σ̃_c^(−β) = Ẽ_0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

LN10 = math.log(10.0)


@dataclass(frozen=True)
class PowerLaw:
    """y = prefactor · x^exponent, fitted as a line in (log10 x, log10 y)."""

    exponent: float
    exponent_err: float  # standard error of the slope (scaled by the scatter)
    prefactor: float
    log10_prefactor_err: float
    n: int  # points used
    x_min: float
    x_max: float
    rms_log10: float  # rms residual of log10 y

    def __call__(self, x):
        return self.prefactor * np.asarray(x, dtype=float) ** self.exponent


def _weighted_line(lx, ly, sig):
    """Least squares ly = a + b·lx with standard deviations sig (None: equal weights). The
    covariance is scaled by the reduced chi-square (errors from the scatter, as
    curve_fit(absolute_sigma=False)); with no degree of freedom left the errors are NaN."""
    lx = np.asarray(lx, float)
    ly = np.asarray(ly, float)
    w = np.ones_like(lx) if sig is None else 1.0 / np.asarray(sig, float) ** 2
    A = np.column_stack([np.ones_like(lx), lx])
    Aw = A * w[:, None]
    normal = A.T @ Aw
    coef = np.linalg.solve(normal, Aw.T @ ly)
    resid = ly - A @ coef
    dof = lx.size - 2
    if dof > 0:
        chi2_red = float(np.sum(w * resid**2) / dof)
        cov = np.linalg.inv(normal) * chi2_red
    else:
        cov = np.full((2, 2), np.nan)
    return coef, cov, resid


def fit_power_law(x, y, yerr=None) -> PowerLaw:
    """Fits y = A x^p to the points with x > 0 and y > 0 (others are left out). yerr are
    standard deviations of y (converted to log10 errors yerr/(y ln10)); None = equal weights in
    log10 y. Needs two usable points; the exponent error needs three."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    ok = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    sig = None
    if yerr is not None:
        e = np.asarray(yerr, float)
        ok &= np.isfinite(e)
        sig_all = np.where(e > 0, e / (np.where(y > 0, y, 1.0) * LN10), np.nan)
        # Points without an error estimate get the median error of the others.
        good = np.isfinite(sig_all) & ok
        fill = np.median(sig_all[good]) if good.any() else 1.0
        sig = np.where(np.isfinite(sig_all), sig_all, fill)[ok]
    if np.count_nonzero(ok) < 2 or np.unique(x[ok]).size < 2:
        raise ValueError("a power-law fit needs at least two distinct positive points")
    lx, ly = np.log10(x[ok]), np.log10(y[ok])
    coef, cov, resid = _weighted_line(lx, ly, sig)
    return PowerLaw(
        exponent=float(coef[1]),
        exponent_err=float(math.sqrt(cov[1, 1])) if np.isfinite(cov[1, 1]) else math.nan,
        prefactor=float(10 ** coef[0]),
        log10_prefactor_err=float(math.sqrt(cov[0, 0])) if np.isfinite(cov[0, 0]) else math.nan,
        n=int(lx.size),
        x_min=float(x[ok].min()),
        x_max=float(x[ok].max()),
        rms_log10=float(np.sqrt(np.mean(resid**2))),
    )


def crossover_stress(law: PowerLaw, plateau: float) -> float:
    """σ̃_c where the power law A σ̃^p (p < 0) meets the plateau Ẽ_0: A σ̃_c^p = Ẽ_0."""
    if not (plateau > 0 and law.exponent < 0):
        return math.nan
    return float((plateau / law.prefactor) ** (1.0 / law.exponent))


def power_law_range(x, y, plateau: float, drop: float = 0.5) -> float:
    """Lowest x of the fit range: the smallest x such that y ≤ drop·plateau at x and at every
    larger x (NaN when even the largest x does not qualify). x need not be sorted."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    order = np.argsort(x)
    xs, ys = x[order], y[order]
    lo = math.nan
    for xi, yi in zip(xs[::-1], ys[::-1]):
        if not (yi <= drop * plateau):
            break
        lo = float(xi)
    return lo


@dataclass
class CrossoverFit:
    """Power law above the crossover with its uncertainties and the crossover stress."""

    law: PowerLaw  # Ẽ = A σ̃^(−β): law.exponent = −β
    plateau: float  # Ẽ_0
    drop: float
    beta: float
    beta_err_stat: float  # slope error of the main fit
    beta_err_range: float  # largest change over the fit-range variations
    sigma_c: float
    sigma_c_err_range: float
    # (drop, highest stresses left out) → fit, for every variation with enough points
    variations: dict[tuple[float, int], PowerLaw] = field(default_factory=dict)

    @property
    def beta_err(self) -> float:
        parts = [e for e in (self.beta_err_stat, self.beta_err_range) if np.isfinite(e)]
        return float(math.sqrt(sum(e * e for e in parts))) if parts else math.nan


def fit_above_crossover(
    x,
    y,
    plateau: float,
    yerr=None,
    drop: float = 0.5,
    drops: tuple[float, ...] = (0.3, 0.5, 0.7),
    trim_top: tuple[int, ...] = (0, 1),
    min_points: int = 3,
) -> CrossoverFit:
    """Fits Ẽ = A σ̃^(−β) on the range selected by power_law_range(drop) and repeats the fit
    for each drop in drops with the highest 0 or 1 distinct stresses left out; the spread of β
    over these variations is the range uncertainty. Raises ValueError when the main range has
    fewer than min_points distinct stresses."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    e = None if yerr is None else np.asarray(yerr, float)

    def fit(d: float, trim: int) -> PowerLaw | None:
        lo = power_law_range(x, y, plateau, d)
        if not np.isfinite(lo):
            return None
        xs = np.unique(x[x >= lo])
        if trim:
            xs = xs[:-trim] if xs.size > trim else xs[:0]
        if xs.size < min_points:
            return None
        sel = (x >= lo) & (x <= xs.max()) & (y > 0)
        return fit_power_law(x[sel], y[sel], None if e is None else e[sel])

    main = fit(drop, 0)
    if main is None:
        raise ValueError(
            f"fewer than {min_points} stresses with Ẽ ≤ {drop}·Ẽ_0 = {drop * plateau:.3g}: "
            "no power-law range above the crossover"
        )
    variations = {(d, t): v for d in drops for t in trim_top if (v := fit(d, t)) is not None}
    betas = np.array([-v.exponent for v in variations.values()])
    sigmas = np.array([crossover_stress(v, plateau) for v in variations.values()])
    beta = -main.exponent
    sc = crossover_stress(main, plateau)
    return CrossoverFit(
        law=main,
        plateau=plateau,
        drop=drop,
        beta=beta,
        beta_err_stat=main.exponent_err,
        beta_err_range=float(np.max(np.abs(betas - beta))) if betas.size else math.nan,
        sigma_c=sc,
        sigma_c_err_range=float(np.nanmax(np.abs(sigmas - sc))) if sigmas.size else math.nan,
        variations=variations,
    )


@dataclass(frozen=True)
class BrokenPowerLaw:
    """log y = log Ẽ_0 − β·max(0, log x − log x_c): a plateau, then a power law."""

    plateau: float
    x_c: float
    beta: float
    beta_err: float
    rms_log10: float

    def __call__(self, x):
        x = np.asarray(x, float)
        return self.plateau * np.minimum(1.0, (x / self.x_c) ** (-self.beta))


def fit_broken_power_law(x, y) -> BrokenPowerLaw:
    """Least-squares fit of a plateau joined to a power law at a knee x_c (all three free). The
    knee is found by minimising the residual over its position (for a fixed knee the model is
    linear); the β error comes from the linear fit at the optimal knee."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    ok = (x > 0) & (y > 0)
    lx, ly = np.log10(x[ok]), np.log10(y[ok])
    if np.unique(lx).size < 3:
        raise ValueError("a broken power law needs at least three distinct points")

    def solve(k: float):
        ramp = -np.maximum(0.0, lx - k)
        A = np.column_stack([np.ones_like(lx), ramp])
        coef, res, *_ = np.linalg.lstsq(A, ly, rcond=None)
        resid = ly - A @ coef
        return coef, float(resid @ resid), A, resid

    knees = np.linspace(lx.min(), lx.max(), 200)
    sse = np.array([solve(k)[1] for k in knees])
    i = int(np.argmin(sse))
    lo, hi = knees[max(i - 1, 0)], knees[min(i + 1, knees.size - 1)]
    best = optimize.minimize_scalar(lambda k: solve(k)[1], bounds=(lo, hi), method="bounded")
    k = float(best.x) if best.fun <= sse[i] else float(knees[i])
    coef, s, A, resid = solve(k)
    dof = lx.size - 3
    beta_err = math.nan
    if dof > 0 and np.linalg.matrix_rank(A) == 2:
        cov = np.linalg.inv(A.T @ A) * s / dof
        beta_err = float(math.sqrt(cov[1, 1]))
    return BrokenPowerLaw(
        plateau=float(10 ** coef[0]),
        x_c=float(10**k),
        beta=float(coef[1]),
        beta_err=beta_err,
        rms_log10=float(np.sqrt(np.mean(resid**2))),
    )


@dataclass(frozen=True)
class OffsetPowerLaw:
    """y = offset + A x^(−beta): a power-law approach to a floor (the paper's E_min form when
    Ẽ is measured against a V_min that the compaction does not reach)."""

    offset: float
    offset_err: float
    prefactor: float
    beta: float
    beta_err: float
    rms_log10: float

    def __call__(self, x):
        return self.offset + self.prefactor * np.asarray(x, float) ** (-self.beta)


def fit_offset_power_law(x, y, beta0: float = 0.75) -> OffsetPowerLaw:
    """Nonlinear least squares in log10 y of y = c + A x^(−β) with c ≥ 0, A > 0, β > 0."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    ok = (x > 0) & (y > 0)
    x, y = x[ok], y[ok]
    if np.unique(x).size < 4:
        raise ValueError("an offset power law needs at least four distinct points")

    def model(lx, c, la, b):
        return np.log10(c + 10 ** (la - b * lx))

    lx, ly = np.log10(x), np.log10(y)
    p0 = (0.5 * y.min(), float(np.log10(np.median(y)) + beta0 * np.median(lx)), beta0)
    popt, pcov = optimize.curve_fit(
        model, lx, ly, p0=p0, bounds=([0.0, -np.inf, 1e-3], [np.inf, np.inf, 10.0]), maxfev=20000
    )
    resid = ly - model(lx, *popt)
    perr = np.sqrt(np.diag(pcov)) if np.all(np.isfinite(pcov)) else np.full(3, np.nan)
    return OffsetPowerLaw(
        offset=float(popt[0]),
        offset_err=float(perr[0]),
        prefactor=float(10 ** popt[1]),
        beta=float(popt[2]),
        beta_err=float(perr[2]),
        rms_log10=float(np.sqrt(np.mean(resid**2))),
    )


def fit_proportional(x, y) -> tuple[float, float]:
    """y = k x through the origin by least squares: k = Σxy/Σx² and its standard error."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    sxx = float(x @ x)
    k = float(x @ y) / sxx
    dof = x.size - 1
    err = math.sqrt(float(np.sum((y - k * x) ** 2)) / dof / sxx) if dof > 0 else math.nan
    return k, err


def mean_sd_sem(values) -> tuple[float, float, float]:
    """Mean, sample standard deviation and standard error of the finite values."""
    v = np.asarray([a for a in values if a is not None and np.isfinite(a)], float)
    if v.size == 0:
        return math.nan, math.nan, math.nan
    if v.size == 1:
        return float(v[0]), math.nan, math.nan
    sd = float(np.std(v, ddof=1))
    return float(v.mean()), sd, sd / math.sqrt(v.size)
