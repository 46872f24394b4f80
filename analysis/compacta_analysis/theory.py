"""The front theory of shock compaction (paper Secs. 5-8), as plain functions.

Symbols: ν solid fraction, Ẽ = ν_max/ν − 1 volume excess (Eq. 2), σ stress [force/length in
2D], ρ particle density [mass/length²], v piston velocity, V_min = particle area/ν_max.
Index 0: the initial packing (at rest, consolidation stress σ_0), 1: behind the acceleration
front (moving with the piston, stress σ_1 = piston stress), 2: behind the deceleration front
(at rest again, stress σ_2).
"""

from __future__ import annotations

import math
from typing import Callable

from scipy import integrate, optimize


def front_speed(v: float, nu0: float, nu1: float) -> float:
    """Speed of the acceleration front relative to the material at rest, from mass
    conservation, Eq. (8): v δt = δy (1 − ν_0/ν_1)  ⇒  u = δy/δt = v/(1 − ν_0/ν_1)."""
    return v / (1.0 - nu0 / nu1)


def piston_velocity(
    E0: float, E1: float, sigma1: float, sigma0: float, nu_max: float, rho: float = 1.0
) -> float:
    """Plateau velocity of the piston, Eq. (11): ρ v² = (Ẽ_0 − Ẽ_1)(σ_1 − σ_0)/ν_max."""
    return math.sqrt(max(0.0, (E0 - E1) * (sigma1 - sigma0) / (rho * nu_max)))


def volume_excess_behind_front(
    v: float, E0: float, sigma1: float, sigma0: float, nu_max: float, rho: float = 1.0
) -> float:
    """Eq. (11) solved for Ẽ_1 given the measured piston velocity v."""
    return E0 - rho * v * v * nu_max / (sigma1 - sigma0)


def slab_mass(nu0: float, area: float, dy: float, rho: float = 1.0) -> float:
    """Mass swept by the front in δy, Eq. (9): δM = ρ ν_0 A δy (A = L_x in 2D)."""
    return rho * nu0 * area * dy


def dissipation_acceleration_front(
    dM: float, v: float, sigma0: float, E0: float, E1: float, nu_max: float, rho: float = 1.0
) -> float:
    """Energy dissipated when the acceleration front sweeps the mass δM, Eq. (13):
    δE_diss = δM (v²/2 + σ_0 (Ẽ_0 − Ẽ_1)/(ρ ν_max))."""
    return dM * (0.5 * v * v + sigma0 * (E0 - E1) / (rho * nu_max))


def dissipation_deceleration_front(
    dM: float, v: float, sigma1: float, E1: float, E2: float, nu_max: float, rho: float = 1.0
) -> float:
    """Energy dissipated by the deceleration front on δM, Eq. (15):
    δE_diss = δM (v²/2 + σ_1 (Ẽ_1 − Ẽ_2)/(ρ ν_max))."""
    return dM * (0.5 * v * v + sigma1 * (E1 - E2) / (rho * nu_max))


def deceleration_front(
    E1: float,
    sigma1: float,
    v: float,
    nu_max: float,
    sigma_y: Callable[[float], float],
    rho: float = 1.0,
) -> tuple[float, float]:
    """Ẽ_2 and σ_2 behind the deceleration front, Eq. (14):
    ρ v² = (Ẽ_1 − Ẽ_2)(σ_2 − σ_1)/ν_max with σ_2 = σ_y(Ẽ_2) the quasi-static consolidation
    stress (a decreasing function of Ẽ, e.g. the power law of Eq. 19). Solved by bisection on
    0 < Ẽ_2 < Ẽ_1; returns (nan, nan) when there is no root in that interval."""
    target = rho * v * v

    def g(E2: float) -> float:
        return (E1 - E2) * (sigma_y(E2) - sigma1) / nu_max - target

    lo, hi = E1 * 1e-12, E1 * (1 - 1e-12)
    # g(hi) ≈ −ρv² < 0; g grows as Ẽ_2 → 0 where σ_y diverges.
    if not (g(lo) > 0 > g(hi)):
        return math.nan, math.nan
    E2 = optimize.brentq(g, lo, hi, xtol=1e-14 * max(E1, 1.0), maxiter=500)
    return float(E2), float(sigma_y(E2))


def shock_dissipation(sigma1: float, V_min: float, E0: float, E2: float) -> float:
    """Energy dissipated in shock compaction from Ẽ_0 to Ẽ_2 at constant piston stress,
    Eq. (16): E_diss = σ_1 V_min (Ẽ_0 − Ẽ_2) (= σ_1 ΔV, all the piston work once at rest)."""
    return sigma1 * V_min * (E0 - E2)


def quasistatic_dissipation(
    V_min: float, E2: float, E0: float, sigma_y: Callable[[float], float]
) -> float:
    """Energy dissipated in quasi-static compaction from Ẽ_0 to Ẽ_2, Eq. (17):
    E_diss = V_min ∫_{Ẽ_2}^{Ẽ_0} σ_y(Ẽ) dẼ."""
    value, _ = integrate.quad(sigma_y, E2, E0, limit=200)
    return V_min * float(value)


def power_law_consolidation_stress(C: float, alpha: float) -> Callable[[float], float]:
    """σ_y(Ẽ) = C Ẽ^(−1/α), the quasi-static law Eqs. (5), (19) written for the stress."""
    return lambda E: C * E ** (-1.0 / alpha)


def quasistatic_dissipation_power_law(
    V_min: float, E2: float, E0: float, C: float, alpha: float
) -> float:
    """Eq. (17) in closed form for σ_y = C Ẽ^(−1/α) (α ≠ 1):
    V_min C (Ẽ_0^(1−1/α) − Ẽ_2^(1−1/α))/(1 − 1/α)."""
    p = 1.0 - 1.0 / alpha
    return V_min * C * (E0**p - E2**p) / p


def beta_from_alpha(alpha: float, alpha_err: float = math.nan) -> tuple[float, float]:
    """β = α(1 + α), Eq. (20), with the propagated error (1 + 2α)·δα."""
    return alpha * (1.0 + alpha), (1.0 + 2.0 * alpha) * alpha_err


def alpha_from_beta(beta: float, beta_err: float = math.nan) -> tuple[float, float]:
    """The inverse of Eq. (20): α = (√(1 + 4β) − 1)/2, error δβ/(1 + 2α)."""
    alpha = 0.5 * (math.sqrt(1.0 + 4.0 * beta) - 1.0)
    return alpha, beta_err / (1.0 + 2.0 * alpha)


def volume_excess_after_acceleration(E0: float, E2: float, alpha: float) -> float:
    """Ẽ_1 in the limit of large piston stress, Eq. (24): Ẽ_1^(1/α + 1) ≈ Ẽ_2^(1/α) Ẽ_0."""
    return (E2 ** (1.0 / alpha) * E0) ** (1.0 / (1.0 / alpha + 1.0))
