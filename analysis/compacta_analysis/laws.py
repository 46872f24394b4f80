"""Compaction laws of the paper's Sec. 4, written for the porosity E = 1 − ν (Eq. 1), and
their least-squares fits to E(σ̃) data.

- paper:     Ẽ = Ẽ_0 min(1, (σ̃/σ̃_c)^(−β)) with Ẽ = (E − E_min)/(1 − E) (Eq. 2), i.e.
             E = (E_min + Ẽ)/(1 + Ẽ); Ẽ_0 from the initial porosity E_0. Parameters E_min,
             σ̃_c, β (plateau, crossover, power law of Eq. 4 / Eq. 5).
- kawakita:  E = E_0 / ((1 − E_0) σ̃/σ̃* + 1)                  (Kawakita & Lüdde, Eq. 6)
- masteau:   (E/(1−E))^(1−a) − (E_0/(1−E_0))^(1−a) = σ̃/σ̃*   (Masteau et al., Eq. 7), a = 2
             or a free.
E_0 is the initial porosity of the packing (measured, not fitted). Fits minimise the squared
residuals of log10 E, the quantity the paper plots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy import optimize


def porosity_from_volume_excess(Et, E_min: float):
    """Eq. (2) solved for E: E = (E_min + Ẽ)/(1 + Ẽ)."""
    Et = np.asarray(Et, float)
    return (E_min + Et) / (1.0 + Et)


def volume_excess_from_porosity(E, E_min: float):
    """Eq. (2): Ẽ = (E − E_min)/(1 − E)."""
    E = np.asarray(E, float)
    return (E - E_min) / (1.0 - E)


def paper_law(sigma, E0: float, E_min: float, sigma_c: float, beta: float):
    Et0 = (E0 - E_min) / (1.0 - E0)
    s = np.asarray(sigma, float)
    Et = Et0 * np.minimum(1.0, (s / sigma_c) ** (-beta))
    return porosity_from_volume_excess(Et, E_min)


def kawakita(sigma, E0: float, sigma_star: float):
    """Eq. (6)."""
    return E0 / ((1.0 - E0) * np.asarray(sigma, float) / sigma_star + 1.0)


def masteau(sigma, E0: float, sigma_star: float, a: float = 2.0):
    """Eq. (7) solved for E: q = E/(1−E) = (q_0^(1−a) + σ̃/σ̃*)^(1/(1−a)), E = q/(1+q)."""
    q0 = E0 / (1.0 - E0)
    q = (q0 ** (1.0 - a) + np.asarray(sigma, float) / sigma_star) ** (1.0 / (1.0 - a))
    return q / (1.0 + q)


@dataclass
class LawFit:
    name: str
    params: dict[str, float]
    errors: dict[str, float]
    rms_log10: float  # rms of log10(E_data/E_model)
    residuals: np.ndarray  # log10(E_data) − log10(E_model), in the order of the data
    model: Callable[[np.ndarray], np.ndarray]


def _fit(name, names, f, sigma, E, p0, bounds):
    ls, lE = np.log10(sigma), np.log10(E)

    def resid(p):
        m = f(sigma, *p)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = lE - np.log10(np.where(m > 0, m, np.nan))
        return np.where(np.isfinite(r), r, 10.0)

    res = optimize.least_squares(resid, p0, bounds=bounds, x_scale="jac", max_nfev=20000)
    r = resid(res.x)
    dof = max(1, ls.size - len(p0))
    try:
        cov = np.linalg.inv(res.jac.T @ res.jac) * float(r @ r) / dof
        err = np.sqrt(np.diag(cov))
    except np.linalg.LinAlgError:
        err = np.full(len(p0), np.nan)
    p = res.x
    return LawFit(
        name=name,
        params={k: float(v) for k, v in zip(names, p)},
        errors={k: float(e) for k, e in zip(names, err)},
        rms_log10=float(np.sqrt(np.mean(r**2))),
        residuals=r,
        model=lambda s, p=p: f(np.asarray(s, float), *p),
    )


def fit_laws(sigma, E, E0: float, E_min_guess: float = 0.16) -> dict[str, LawFit]:
    """Fits the paper's law, Kawakita (Eq. 6) and Masteau (Eq. 7, a = 2 and a free) to the
    porosities E measured at stresses σ̃ (all points; E_0 = initial porosity)."""
    sigma = np.asarray(sigma, float)
    E = np.asarray(E, float)
    ok = (sigma > 0) & (E > 0) & (E < 1)
    sigma, E = sigma[ok], E[ok]
    s_mid = float(np.exp(np.mean(np.log(sigma))))
    fits = {}
    # Paper: log σ_c as the parameter keeps the fit well scaled across decades.
    fits["paper"] = _fit(
        "paper (power law with E_min)",
        ["E_min", "log10_sigma_c", "beta"],
        lambda s, Emin, lsc, b: paper_law(s, E0, Emin, 10**lsc, b),
        sigma,
        E,
        [min(E_min_guess, 0.9 * E.min()), math.log10(sigma.min()), 0.75],
        ([0.0, math.log10(sigma.min()) - 3, 0.01], [0.999 * E.min(), math.log10(sigma.max()), 5.0]),
    )
    fits["kawakita"] = _fit(
        "Kawakita (Eq. 6)",
        ["log10_sigma_star"],
        lambda s, ls: kawakita(s, E0, 10**ls),
        sigma,
        E,
        [math.log10(s_mid)],
        ([-12.0], [12.0]),
    )
    fits["masteau"] = _fit(
        "Masteau, a = 2 (Eq. 7)",
        ["log10_sigma_star"],
        lambda s, ls: masteau(s, E0, 10**ls, 2.0),
        sigma,
        E,
        [math.log10(s_mid)],
        ([-12.0], [12.0]),
    )
    fits["masteau_a"] = _fit(
        "Masteau, a free (Eq. 7)",
        ["log10_sigma_star", "a"],
        lambda s, ls, a: masteau(s, E0, 10**ls, a),
        sigma,
        E,
        [math.log10(s_mid), 2.0],
        ([-12.0, 1.05], [12.0, 50.0]),
    )
    return fits
