"""A protocol of your own: cyclic loading of the piston, written in Python on the engine.

The box is the one `compacta run` would build from the scenario (compacta.compaction_world:
ballistic deposit, floor, piston resting on it, necks where disks touch); the loop then drives
the piston with sigma~(t) = sigma~_0 (1 + A sin(2 pi t / T)) and records the solid fraction.
The packing compacts in the first loading and creeps on in the later cycles. Writes cyclic.csv.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/cyclic_piston.py --out out/cyclic
"""

import argparse
import math
import os

import compacta

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/cyclic")
parser.add_argument("--cycles", type=int, default=3)
args = parser.parse_args()

scenario = compacta.Scenario()
for key, value in {"seed": 5, "packing.count": 40, "box.period_x": 12.0,
                   "solver.time_step": 1e-2, "piston.mass_ratio": 0.5}.items():
    scenario[key] = value
world, box = compacta.compaction_world(scenario)
period_x = world.settings.period_x
sigma_tilde_0, amplitude, period = 1.0, 0.5, 2.0

rows = []
nu0 = compacta.measure(world, box).nu
steps = round(args.cycles * period / world.settings.time_step)
for n in range(steps):
    sigma_tilde = sigma_tilde_0 * (1.0 + amplitude * math.sin(2.0 * math.pi * world.time / period))
    # The piston force is the stress times the box width: F = sigma L_x, sigma = sigma~ F_c / r.
    world.set_piston_force(box.piston, compacta.sigma(scenario, sigma_tilde) * period_x)
    world.step()
    if (n + 1) % 10 == 0:
        m = compacta.measure(world, box)
        rows.append((world.time, sigma_tilde, m.nu, m.piston_y, m.z))

os.makedirs(args.out, exist_ok=True)
with open(os.path.join(args.out, "cyclic.csv"), "w") as f:
    f.write("time,sigma_tilde_applied,nu,piston_y,z\n")
    f.writelines(",".join(f"{c:.17g}" for c in r) + "\n" for r in rows)
per_cycle = len(rows) // args.cycles
ends = [rows[(k + 1) * per_cycle - 1][2] for k in range(args.cycles)]
print(f"nu: initial {nu0:.4f}, at the end of each cycle " + ", ".join(f"{v:.4f}" for v in ends))
print(f"steps at the sweep cap: {world.run_stats.steps_at_cap} of {world.run_stats.steps}")
assert ends[0] > nu0, "the first loading compacts the deposit"
assert all(b >= a - 1e-3 for a, b in zip(ends, ends[1:])), "no cycle undoes the compaction"
