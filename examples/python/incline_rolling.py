"""A disk rolling down an incline against rolling friction, checked against the analytic
acceleration a = 2/3 g (sin theta - mu_r cos theta) (rolling without slipping, I = m r^2/2,
rolling torque at its bound mu_r r N; docs/physics.md M8).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/incline_rolling.py
"""

import argparse
import math
import os

import compacta

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", help="folder for incline.csv (optional)")
args = parser.parse_args()

g, theta, mu, mu_r = 9.81, 0.3, 0.5, 0.05
# The incline is the floor y = 0 under gravity tilted by theta: down the incline is +x.
settings = compacta.WorldSettings(time_step=1e-3, gravity=(g * math.sin(theta), -g * math.cos(theta)))
settings.solver.tolerance = 1e-12
world = compacta.World(settings)
world.add_wall(point=(0, 0), normal=(0, 1),
               material=compacta.Material(friction=mu, rolling_friction=mu_r))
disk = world.add_disk(position=(0.0, 1.0), radius=1.0, density=1.0)

rows = []
for n in range(1, 1001):
    world.step()
    if n % 100 == 0:
        rows.append((world.time, world.position(disk)[0], world.velocity(disk)[0],
                     world.angular_velocity(disk)))

a = 2.0 / 3.0 * g * (math.sin(theta) - mu_r * math.cos(theta))
t, x, v, w = rows[-1]
print(f"t = {t:.3f}: v = {v:.12f}, predicted a t = {a * t:.12f}; omega r = {-w:.12f}")
assert abs(v - a * t) < 1e-9 * g * t, "the disk must roll at 2/3 g (sin - mu_r cos)"
assert abs(v + w) < 1e-9 * g * t, "rolling without slipping: v = -omega r"
state = world.contacts().state[0]
assert state & compacta.CONTACT_ROLLING and not state & compacta.CONTACT_SLIDING
if args.out:
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "incline.csv"), "w") as f:
        f.write("time,x,vx,omega\n")
        f.writelines(",".join(f"{c:.17g}" for c in r) + "\n" for r in rows)
