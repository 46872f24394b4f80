"""What every study shares: the physical parameters, the stress-dependent numerical settings,
the run bookkeeping and the loading of finished runs.

Physical parameters (docs/studies.md; PHYSICS.md §4, defaults of compacta): Coulomb friction
μ = 0.3, rolling friction μ_r = 1 under the `neck` law (threshold μ_r r̄ min(R̂_n, F_c) on necked
contacts, none without a neck: docs/physics.md M8b; chosen by the rolling study, docs/studies.md),
cohesion F_c = 1 acting
within d_c = 10⁻³ r, frictionless non-cohesive floor and piston, no gravity, monodisperse disks
r = ρ = 1.

Numerical settings that depend on the piston stress σ̃ (rigid particles have no other stress
scale than F_c/r, so velocities scale as √(σ/ρ) (Eq. 11) and times as 1/√σ̃):
- shock time step Δt = Δt_0 · min(DT_LOW_CAP, σ̃^(−1/2)), Δt_0 = 10⁻²: the displacement per step
  v·Δt stays what it is at σ̃ = 1 (≈ 10⁻² r) for σ̃ ≥ 1/DT_LOW_CAP² = 1/4. Below, Δt stays at
  2·10⁻²: cohesion has a time scale of its own, √(m d_c/F_c) ≈ 0.056, and a step longer than
  that lets one step's cohesive impulse F_c Δt catch pairs that separate faster than the
  physical capture speed √(2 F_c d_c/m_eff) ≈ 0.036 (PHYSICS.md §5, "a too large Δt raises the
  effective cohesion"). A fixed Δt would let v·Δt grow as √σ̃ beyond the cohesion range.
- solver tolerance ε = 10⁻³ (relative impulse change), at most 1000 sweeps per step.
  The convergence study (`compacta study convergence`, N = 242, 5 seeds, σ̃ = 10⁻³…10²) checks
  Δt/2 and ε/100 against these, paired by seed (docs/studies.md, "Convergence").
- The strain-controlled and quasi-static studies keep Δt = SLOW_DT = 5·10⁻³ and
  ε = SLOW_TOLERANCE = 10⁻⁴, the settings they were checked with.
- rest criteria: piston speed < 10⁻² √σ̃ as a mean over 5 σ̃^(−1/2) time units (1000 steps for
  σ̃ ≥ 1; the settled rule, docs/formats.md), no kinetic-energy criterion. Scaled with the
  velocity and time scales, far below the compaction speed but above the residual jitter of a
  jammed packing (piston jitter 10⁻⁵…10⁻³). compacta's default speed 10⁻⁴ is never met at high
  stress and is met at low stress before the piston has started. The particles must carry the
  piston load within 25 % over the window (STUDY_BALANCE below).
- max_time: a run that creeps on longer stops with status "time_limit" (kept and flagged).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import data, defaults, runs, scenario_toml

# compacta's scenario defaults are the studies' physics and numerics (they were set from these
# studies: the rolling study chose μ_r and the law, the convergence study ε and Δt); they are
# read from compacta's one definition (defaults.py), not restated, and written into every
# study scenario so that a run's file says what it ran.
DT0 = defaults.scenario("solver.time_step")  # shock Δt at σ̃ = 1 [time] (10⁻²)
DT_LOW_CAP = 2.0  # below σ̃ = 1/DT_LOW_CAP², Δt stays at DT_LOW_CAP · DT0 (module text)
TOLERANCE = defaults.scenario("solver.tolerance")  # ε of the shocks, V_min and σ̃ → ∞ runs (10⁻³)
MAX_SWEEPS = defaults.scenario("solver.max_sweeps")  # 1000
SLOW_DT = 5e-3  # Δt of the strain-controlled and quasi-static studies [time]
# Spheres need a 4x finer step than disks: the 3D shocks at the 2D Δt(σ̃) moved ν by +0.004 when
# Δt was quartered, and Δt/4 agrees with Δt/8 within 0.001 in ν at σ̃ = 0.1 and 10 (5 seeds,
# docs/studies.md "3D time step"). Every Δt of the 3D shock studies is the 2D one times this.
DT_FACTOR_3D = 0.25
DT0_3D = DT0 * DT_FACTOR_3D  # 3D shock Δt at σ̃ = 1 [time] (2.5·10⁻³)
SLOW_TOLERANCE = 1e-4  # ε of the strain-controlled and quasi-static studies
# μ = 0.3, μ_r = 1, d_c = 10⁻³; μ_r and the law: the rolling study (docs/studies.md)
MU = defaults.scenario("particles.friction")
MU_R = defaults.scenario("particles.rolling_friction")
D_C = defaults.scenario("particles.cohesion_range")
F_C = defaults.scenario("particles.cohesion_force")  # 1: the force unit
# particles.rolling_law of the shocks, "neck" (docs/physics.md M8b; docs/studies.md, "The
# rolling law and μ_r")
ROLLING_LAW = defaults.scenario("particles.rolling_law")
# Solid fraction of a ballistic deposit for the deposit heights behind the time limits: the
# value compacta turns box.aspect_ratio into L_x with (0.33; the studies had 0.32 of their own
# before 2026-12-17, docs/studies.md).
NU_BALLISTIC = defaults.BALLISTIC_SOLID_FRACTION
# The same for ballistic deposits of spheres (0.14, docs/formats.md "3D runs"): L_x = L_z from N
# and box.aspect_ratio.
NU_BALLISTIC_3D = float(defaults.CONSTANTS["ballistic_solid_fraction_3d"])
# Torsion friction μ_o of the 3D studies (shock3d, quasistatic3d): μ_o = μ_r under the neck law,
# whose neck strength bounds both moments alike (docs/physics.md §7b). compacta's default is 0.
MU_O_3D = MU_R

PHYSICS = {
    "particles": {
        "friction": MU,
        "rolling_friction": MU_R,
        "cohesion_force": F_C,
        "cohesion_range": D_C,
    },
    "solver": {"tolerance": TOLERANCE, "max_sweeps": MAX_SWEEPS},
    "output": {"png": False, "progress": False, "vtk_interval": 0.0},
}


# compacta's own rest rule adds, by default, that every step of the rest window converged and
# that the particles carry the piston load within 5 %. At ε = 10⁻⁴ a jammed packing at high σ̃
# (and the σ̃ → ∞ limit) has the piston stress jittering by ±5–10 % from step to step and hits
# the 1000-sweep cap now and then (measured: 60 disks, σ̃ = 10⁴: balance 0.90…1.07, ~2 capped
# steps per 100), so those rules would keep such runs going to max_time while ν stays put to
# 10⁻⁷. The studies measure ν: they keep the piston-speed rule, drop the all-converged rule
# and accept a 25 % imbalance, which still refuses a gross one (an earlier loose run stopped
# with σ̃_y = 3.99 for σ̃ = 1). Every run's summary records piston_balance and the capped steps;
# the reports give the worst balance.
STUDY_BALANCE = {"rest_converged": False, "rest_stress_tolerance": 0.25}


def time_step(sigma: float, dt0: float = DT0) -> float:
    """Shock time step at σ̃ (module text): v·Δt fixed above σ̃ = 1/4, Δt ≤ 2 Δt_0 below."""
    return dt0 * min(DT_LOW_CAP, sigma**-0.5)


def rest_settings(sigma: float) -> dict[str, float]:
    """Rest criteria of a shock at σ̃ (see the module text): the piston speed stays below 1 % of
    √σ̃ (the plateau speed is ≈ 1.3 √σ̃, Eq. 11) for 5 σ̃^(−1/2) time units (1000 steps at
    σ̃ ≥ 1). No kinetic-energy criterion: a disk freed in a pore keeps its spin for ever (no
    contact, hence no rolling friction), with an energy that depends on the history (up to
    10⁻² σ̃ per disk seen), so any energy threshold either misses real motion or is never met;
    the volume, which is what the study measures, changes only with the piston."""
    return {
        "rest_energy": 1e12,
        "rest_velocity": 1e-2 * math.sqrt(sigma),
        "rest_time": 5.0 * sigma**-0.5,
        **STUDY_BALANCE,
    }


def ballistic(count: int, aspect_ratio: float, seed: int, mass_ratio: float,
              dimension: int = 2, torsion_friction: float = MU_O_3D) -> dict[str, Any]:
    """A ballistic deposit of N disks (dimension 2, the scenario of every 2D study, unchanged)
    or of N spheres (dimension 3: `dimension = 3` and particles.torsion_friction μ_o, which 2D
    scenarios do not carry)."""
    sc: dict[str, Any] = {
        "seed": seed,
        "packing": {"kind": "ballistic", "count": count},
        "box": {"aspect_ratio": float(aspect_ratio)},
        "piston": {"mass_ratio": float(mass_ratio)},
    }
    if dimension == 3:
        sc = {"dimension": 3, **sc, "particles": {"torsion_friction": float(torsion_friction)}}
    elif dimension != 2:
        raise ValueError(f"dimension {dimension}: 2 or 3")
    return sc


def deposit_height(count: int, aspect_ratio: float, nu: float | None = None,
                   dimension: int = 2) -> float:
    """Height H = (L_y/L_x) L_x of a ballistic deposit of N unit disks (area N π/ν = L_x H) or,
    in 3D, of N unit spheres (volume 4/3 π N/ν = L_x² H with L_z = L_x), ν the deposits' solid
    fraction (NU_BALLISTIC, NU_BALLISTIC_3D)."""
    if dimension == 3:
        volume = count * 4.0 / 3.0 * math.pi / (NU_BALLISTIC_3D if nu is None else nu)
        return aspect_ratio * (volume / aspect_ratio) ** (1.0 / 3.0)
    area = count * math.pi / (NU_BALLISTIC if nu is None else nu)
    return math.sqrt(area * aspect_ratio)


def particle_volume(count: int, dimension: int = 2) -> float:
    """Σ of the particle areas (2D, N π) or volumes (3D, 4/3 π N) of N unit particles."""
    return count * (4.0 / 3.0 * math.pi if dimension == 3 else math.pi)


def shock(packing: dict[str, Any], sigma: float, max_time: float, dt0: float = DT0, **extra):
    """A shock compaction at σ̃ with the stress-dependent settings."""
    sc = scenario_toml.merge(
        PHYSICS,
        packing,
        {"protocol": {"kind": "shock", "stress": float(sigma), "max_time": float(max_time)}},
        {"protocol": rest_settings(sigma)},
        {"solver": {"time_step": time_step(sigma, dt0)}},
        {"particles": {"rolling_law": ROLLING_LAW}},
    )
    return scenario_toml.merge(sc, extra) if extra else sc


def infinite_stress_limit(packing: dict[str, Any], max_time: float, cohesion: float = 1e-4,
                          dt0: float = DT0):
    """The σ̃ → ∞ limit of a shock: the same piston stress σ = 1 F_c⁰/r with the cohesion reduced
    to `cohesion` (σ̃ = σ r/F_c = 1/cohesion), Coulomb and rolling friction kept. Δt and the
    rest criteria are those of σ = 1 (compacta scales rest_energy by F_c r)."""
    sc = shock(packing, 1.0, max_time, dt0)
    return scenario_toml.merge(
        sc, {"particles": {"cohesion_force": cohesion}, "protocol": {"stress": 1.0 / cohesion}}
    )


VMIN_STRESS = 10.0  # σ̃ of the V_min runs (ν_max does not depend on it; the vmin study checks)


def vmin_rest_settings(sigma: float) -> dict[str, float]:
    """Rest criteria of the V_min runs: the piston speed alone (no energy, convergence or
    stress-balance criterion). The jammed frictional packing keeps the solver at its sweep
    cap, whose residual makes the piston jitter at ~10⁻³ √σ̃. The piston speed threshold
    3·10⁻³ √σ̃ is still ~10³ below the compaction speed (~√σ̃)."""
    return {
        "rest_energy": 1e6,
        "rest_velocity": 3e-3 * math.sqrt(sigma),
        "rest_time": 2.0 * sigma**-0.5,
        # ν_max is geometric: the frictional packing without cohesion keeps the solver at its
        # cap with the piston stress jittering by 10–100 %, yet the volume stays put. The
        # summary's piston_balance and steps_at_sweep_cap record how far from balance it was.
        "rest_converged": False,
        "rest_stress_tolerance": 1e9,
    }


def vmin(packing: dict[str, Any], max_time: float, sigma: float = VMIN_STRESS,
         dt0: float = SLOW_DT):
    """V_min run (cohesion and rolling friction off): without cohesion there is no stress
    scale, so σ̃ only sets the speed; the run keeps Δt = SLOW_DT (at σ̃ = 10 the step of
    1.6·10⁻² at σ̃ = 1; the convergence study checks Δt/2 and ε/100) and stops on the piston
    speed (vmin_rest_settings)."""
    return scenario_toml.merge(
        PHYSICS,
        packing,
        {"protocol": {"kind": "vmin", "stress": float(sigma), "max_time": float(max_time)}},
        {"protocol": vmin_rest_settings(sigma)},
        {"solver": {"time_step": dt0}},
    )


def sigma_id(sigma: float) -> str:
    return f"sig{math.log10(sigma):+.2f}"


def log_spaced(lo_exp: float, hi_exp: float, per_decade: int) -> list[float]:
    n = int(round((hi_exp - lo_exp) * per_decade)) + 1
    return [float(10 ** (lo_exp + k / per_decade)) for k in range(n)]


@dataclass
class Context:
    """A study's folder and how its runs are executed."""

    out: Path
    quick: bool = False
    jobs: int | None = None
    compacta: Path | None = None
    options: dict[str, Any] = field(default_factory=dict)
    log: Any = None
    analyse_only: bool = False
    mpi: Any = None  # an mpi_exec.Session on rank 0 of an MPI job: the runs go to its ranks
    heartbeat: float = runs.HEARTBEAT
    only: list[str] | None = None  # globs of run ids: run only those (--only)

    def run_dir(self, run_id: str) -> Path:
        return self.out / "runs" / run_id

    def execute(self, specs: list[runs.RunSpec], name: str) -> dict[str, runs.RunOutcome]:
        self.out.mkdir(parents=True, exist_ok=True)
        size = "quick" if self.quick else ("demo" if self.options.get("demo") else "full")
        runs.write_scenarios(self.out, specs, comment=f"compacta_analysis study {name} ({size})")
        if self.analyse_only:
            return {}
        if self.compacta is None:
            self.compacta = runs.find_compacta()
        if self.only:
            import fnmatch

            specs = [s for s in specs if any(fnmatch.fnmatchcase(s.id, g) for g in self.only)]
        if self.mpi is not None:
            return self.mpi.run_all(self.out, specs, self.compacta, log=self.log,
                                    heartbeat=self.heartbeat)
        return runs.run_all(self.out, specs, self.compacta, self.jobs, log=self.log,
                            heartbeat=self.heartbeat)

    def sub(self, name: str, **options) -> "Context":
        """A context for another study in DIR/<name> (for studies that need another's data)."""
        return Context(
            self.out / name,
            self.quick,
            self.jobs,
            self.compacta,
            {**self.options, **options},
            self.log,
            self.analyse_only,
            self.mpi,
            self.heartbeat,
            self.only,
        )


@dataclass
class Run:
    """A finished run, loaded."""

    spec: runs.RunSpec
    dir: Path
    summary: dict[str, Any]

    @property
    def status(self) -> str:
        return self.summary.get("status", "missing")

    @property
    def nu(self) -> float:
        return float(self.summary["final"]["nu"])

    @property
    def nu0(self) -> float:
        return float(self.summary["initial"]["nu"])

    @property
    def at_rest(self) -> bool:
        return bool(self.summary.get("at_rest", False))

    def series(self) -> dict[str, np.ndarray]:
        return data.read_series(self.dir)

    def profiles(self) -> data.Profiles:
        return data.read_profiles(self.dir)

    def levels(self) -> dict[str, np.ndarray]:
        return data.read_levels(self.dir)


def load(ctx: Context, specs: list[runs.RunSpec]) -> tuple[dict[str, Run], list[str]]:
    """The usable runs (status finished or time_limit) by id, and notes on the others."""
    out, notes = {}, []
    for s in specs:
        d = ctx.run_dir(s.id)
        try:
            summary = data.read_summary(d)
        except (OSError, ValueError):
            notes.append(f"{s.id}: no summary (not run or failed; see logs/{s.id}.log)")
            continue
        if summary.get("status") not in runs.DONE_STATUSES:
            notes.append(f"{s.id}: status {summary.get('status')} (left out)")
            continue
        out[s.id] = Run(s, d, summary)
    return out, notes


def read_study_summary(path: Path) -> dict[str, Any] | None:
    try:
        return json.loads((Path(path) / "summary.json").read_text())
    except (OSError, ValueError):
        return None


def balance_note(loaded: dict[str, Run], kinds: tuple[str, ...] = ("shock", "limit")) -> tuple[str, dict[str, Any]]:
    """How well the final states of the runs that came to rest carry the piston load
    (final.piston_balance = σ_piston/load; the rest rule bounds |σ_piston − load| by
    rest_stress_tolerance × max(load, F_c/r)), and how many steps of all runs hit the sweep cap.
    Runs of other kinds (V_min: no balance criterion) and runs stopped at max_time are left out
    of the balance range."""
    rest = [r for r in loaded.values()
            if r.at_rest and r.spec.meta.get("kind", "shock") in kinds]
    b = [r.summary.get("final", {}).get("piston_balance") for r in rest]
    b = [float(x) for x in b if x is not None]
    steps = sum(int(r.summary.get("steps", 0)) for r in loaded.values())
    capped = sum(int(r.summary.get("steps_at_sweep_cap", 0)) for r in loaded.values())
    info = {
        "piston_balance_min": min(b, default=None),
        "piston_balance_max": max(b, default=None),
        "runs_at_rest": len(b),
        "steps": steps,
        "steps_at_sweep_cap": capped,
    }
    if not b:
        return "", info
    text = (
        f"Final piston stress over applied stress (1 = balanced) of the {len(b)} shock runs that "
        f"came to rest: {min(b):.3f} … {max(b):.3f} (below σ̃ = 1 the tolerance is one of F_c/r, "
        f"not of the load). {capped} of {steps} steps of all runs "
        f"({100.0 * capped / max(steps, 1):.2g} %) stopped at the sweep cap. At ε = 10⁻⁴ the "
        "stresses of a resting jammed packing jitter by a few % from step to step; ν, which the "
        "study measures, does not."
    )
    return text, info


def wall_times(loaded: dict[str, Run]) -> dict[str, float]:
    w = [r.summary.get("wall_time_s", 0.0) for r in loaded.values()]
    return {"runs": len(w), "cpu_seconds_total": float(sum(w)), "longest_run_s": max(w, default=0)}


def cpu_count() -> int:
    return os.cpu_count() or 1
