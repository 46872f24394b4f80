#!/usr/bin/python3
"""A stand-in for `compacta run` in the tests of the run logic and of the study pipeline.

  fake_compacta.py run SCENARIO --out DIR    a fresh run
  fake_compacta.py run --resume DIR          continue an interrupted one

Every call appends "fresh <DIR>" or "resume <DIR>" to $FAKE_COMPACTA_LOG. With
FAKE_COMPACTA_CRASH=1 a fresh run of a scenario with an odd seed stops after writing its
checkpoint (exit 1, no summary), as a killed run would. Finished runs get a summary.json whose
final solid fraction follows a known law, so that a study's analysis can be checked end to end:
vmin: ν = ν_max = 0.84; shock: Ẽ = min(Ẽ_0, 0.05 σ̃^(−3/4)) with Ẽ_0 = ν_max/ν_0 − 1, ν_0 = 0.32;
quasistatic: levels.csv with Ẽ = min(Ẽ_0, 0.05 σ̃^(−1/2)) and σ̃_x = 0.6 σ̃ at each level, and a
series.csv whose dissipated energy is the piston work Σ σ̃ ΔV of the levels (3D runs,
`dimension = 3`, have no energy books: their series.csv has the time alone). With
FAKE_COMPACTA_TORQUE="a_r,a_o,a_ro", 3D shocks under rolling_law "load" end at
ν − a_r μ_r − a_o μ_o − a_ro μ_r μ_o (μ_r, μ_o: particles.rolling_friction, torsion_friction).
"""

import json
import os
import sys
import tomllib
from pathlib import Path

# Keys a scenario leaves out take compacta's defaults, as they do in compacta.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from compacta_analysis import defaults  # noqa: E402

NU_MAX, NU0, A, BETA, ALPHA = 0.84, 0.32, 0.05, 0.75, 0.5


def log(line: str) -> None:
    path = os.environ.get("FAKE_COMPACTA_LOG")
    if path:
        with open(path, "a") as f:
            f.write(line + "\n")


def finish(run_dir: Path, scenario: dict) -> None:
    protocol = scenario.get("protocol", {})
    kind = defaults.get(scenario, "protocol.kind")
    sigma = float(defaults.get(scenario, "protocol.stress"))
    E0 = NU_MAX / NU0 - 1
    nu = NU_MAX if kind == "vmin" else NU_MAX / (1 + min(E0, A * sigma**-BETA))
    torque = os.environ.get("FAKE_COMPACTA_TORQUE")
    if (torque and kind == "shock" and defaults.get(scenario, "dimension") == 3
            and defaults.get(scenario, "particles.rolling_law") == "load"):
        a_r, a_o, a_ro = (float(x) for x in torque.split(","))
        mu_r = float(defaults.get(scenario, "particles.rolling_friction"))
        mu_o = float(defaults.get(scenario, "particles.torsion_friction"))
        nu -= a_r * mu_r + a_o * mu_o + a_ro * mu_r * mu_o
    summary = {
        "status": "finished",
        "at_rest": True,
        "protocol": kind,
        "particles": defaults.get(scenario, "packing.count"),
        "period_x": 20.0,
        "time": 1.0,
        "steps": 200,
        "steps_at_sweep_cap": 0,
        "mean_sweeps": 3.0,
        "wall_time_s": 0.01,
        "initial": {"nu": NU0, "z": 2.0},
        "final": {"nu": nu, "nu_max": NU_MAX if kind == "vmin" else None,
                  "sigma_tilde_applied": sigma, "dissipated_energy": 1.0},
    }
    if kind == "quasistatic":
        write_levels(run_dir, protocol, summary, defaults.get(scenario, "dimension"))
    (run_dir / "summary.json").write_text(json.dumps(summary))


def write_levels(run_dir: Path, protocol: dict, summary: dict, dimension: int = 2) -> None:
    sc = {"protocol": protocol}
    n = int(defaults.get(sc, "protocol.levels"))
    s0 = float(defaults.get(sc, "protocol.stress_start"))
    s1 = float(defaults.get(sc, "protocol.stress_end"))
    E0 = NU_MAX / NU0 - 1
    area = summary["particles"] * 3.141592653589793
    rows, series = [], ["time,dissipated_energy", "0,0"]
    work, V = 0.0, area / NU0
    for k in range(n):
        sigma = s0 * (s1 / s0) ** (k / (n - 1))
        nu = NU_MAX / (1 + min(E0, A * sigma**-ALPHA))
        work += sigma * (V - area / nu)
        V = area / nu
        rows.append(f"{k},{sigma},{k + 1.0},{nu},-1,{0.6 * sigma},{sigma},{sigma},3,3,1")
        series.append(f"{k + 1.0},{work}")
    (run_dir / "levels.csv").write_text(
        "level,sigma_tilde,time,nu,volume_excess,sigma_tilde_x,sigma_tilde_y,"
        "sigma_tilde_piston,z,z_no_rattlers,at_rest\n" + "\n".join(rows) + "\n")
    if dimension == 3:
        series = ["time"] + [line.split(",")[0] for line in series[1:]]
    (run_dir / "series.csv").write_text("\n".join(series) + "\n")


def main(argv: list[str]) -> int:
    if len(argv) >= 3 and argv[0] == "run" and argv[1] == "--resume":
        run_dir = Path(argv[2])
        log(f"resume {run_dir.name}")
        if not (run_dir / "checkpoint.bin").is_file():
            return 2
        scenario = tomllib.loads((run_dir / "scenario.toml").read_text())
        finish(run_dir, scenario)
        return 0
    if len(argv) >= 4 and argv[0] == "run" and argv[2] == "--out":
        scenario_path, run_dir = Path(argv[1]), Path(argv[3])
        log(f"fresh {run_dir.name}")
        if run_dir.exists() and any(run_dir.iterdir()):
            print(f"{run_dir}: output folder exists and is not empty", file=sys.stderr)
            return 2
        run_dir.mkdir(parents=True, exist_ok=True)
        text = scenario_path.read_text()
        (run_dir / "scenario.toml").write_text(text)
        scenario = tomllib.loads(text)
        (run_dir / "checkpoint.bin").write_bytes(b"COMPCK1")
        if os.environ.get("FAKE_COMPACTA_CRASH") == "1" and int(scenario.get("seed", 1)) % 2:
            return 1
        finish(run_dir, scenario)
        return 0
    print("usage: fake_compacta.py run SCENARIO --out DIR | run --resume DIR", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
