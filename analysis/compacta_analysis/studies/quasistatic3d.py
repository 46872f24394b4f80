"""Quasi-static compaction of 3D ballistic deposits of spheres (issue 14, point 6; paper Secs.
7-8, Eqs. 5, 19, 20).

The 3D counterpart of the quasistatic study, with its protocol, rest criteria, numerics (ε =
SLOW_TOLERANCE, but Δt = SLOW_DT/4 for the quasi-static and the V_min runs: spheres need a
quarter of the disks' step, common.DT_FACTOR_3D) and analysis (quasistatic.specs_for, quasistatic.analyse): per seed
one deposit compacted by log-spaced stress levels σ̃ = σ r²/F_c (10⁻²…10^1.5, 3 per decade),
each relaxed to rest or to the level time, and a V_min run of the same packing for ν_max. α is
the exponent of Ẽ = A σ̃^(−α) above the crossover (Eq. 5; fits.fit_above_crossover, the fit of
the shock study: Ẽ ≤ Ẽ_0/2 and above, drop and top-trim variations), mean over seeds ±
standard error ⊕ fit-range spread. Eq. (20) predicts β = α(1 + α) for the shock exponent,
compared with the shock3d study's β when --shock DIR is given. The paper's α ≈ 1/2 comes from
3D experiments. 3D runs have no energy books, so the energy comparison of the 2D study is not
made.
"""

from __future__ import annotations

from ..runs import RunSpec
from . import common, quasistatic


def settings(quick: bool, demo: bool = False) -> dict:  # noqa: ARG001 (no demo size)
    """Full: N = 400 spheres, L_y/L_x = 1, M_p = 0.1 M (the 2D study's light piston), 3 seeds,
    11 levels 10⁻²…10^1.5, at most 100 time units each; quick: N = 40, one seed, 6 levels."""
    return {
        "count": 40 if quick else 400,
        "aspect_ratio": 1.0,
        "mass_ratio": 0.1,
        "seeds": [1] if quick else [1, 2, 3],
        "stress_start": 1e-2,
        "stress_end": 10**1.5,
        "levels": 6 if quick else 11,  # 1.4 (3) per decade
        "level_time": 100.0,
    }


DT = common.SLOW_DT * common.DT_FACTOR_3D  # Δt of the quasi-static and V_min runs [time]


def plan(quick: bool, demo: bool = False) -> list[RunSpec]:
    return quasistatic.specs_for(settings(quick, demo), dimension=3,
                                 solver={"time_step": DT, "tolerance": common.SLOW_TOLERANCE},
                                 vmin_dt=DT)


def run(ctx: common.Context) -> dict:
    specs = plan(ctx.quick)
    ctx.execute(specs, "quasistatic3d")
    return analyse(ctx, specs)


def analyse(ctx: common.Context, specs: list[RunSpec] | None = None) -> dict:
    s = settings(ctx.quick)
    return quasistatic.analyse(
        ctx, specs or plan(ctx.quick), s=s, dimension=3, study="quasistatic3d",
        shock_study="shock3d",
        title="Quasi-static compaction of 3D ballistic deposits of spheres (issue 14; paper "
              "Secs. 7-8)",
        intro=(f"Spheres, L_z = L_x, σ̃ = σ r²/F_c; μ = {common.MU:g}, μ_r = μ_o = "
               f"{common.MU_O_3D:g} ({common.ROLLING_LAW} law); Δt = {DT:g} (a quarter "
               f"of the 2D study's), ε = {common.SLOW_TOLERANCE:g} (as in 2D). No energy "
               "comparison: 3D runs have no energy books."))
