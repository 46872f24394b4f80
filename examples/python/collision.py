"""Two disks colliding head-on: Contact Dynamics makes the impact perfectly inelastic
(docs/physics.md §2), so they move on with the centre-of-mass velocity, momentum conserved and
the reduced-mass energy 1/2 mu (v1 - v2)^2 lost. With cohesion the touching pair forms a neck
that then holds it together against a pull below F_c.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/collision.py
"""

import argparse

import compacta

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", help="unused (the example prints its result)")
parser.parse_args()

settings = compacta.WorldSettings(time_step=1e-3)
settings.particle_material = compacta.Material(cohesion_force=1.0)
settings.solver.tolerance = 1e-12
world = compacta.World(settings)
a = world.add_disk(position=(0.0, 0.0), radius=1.0)
u1, u2 = 1.0, -0.25
b = world.add_disk(position=(2.5, 0.0), radius=1.0, density=2.0, velocity=(u2, 0.0))
world.set_velocity(a, (u1, 0.0))
m1, m2 = world.mass(a), world.mass(b)
p0 = m1 * u1 + m2 * u2
e0 = 0.5 * m1 * u1**2 + 0.5 * m2 * u2**2
loss = 0.5 * m1 * m2 / (m1 + m2) * (u1 - u2) ** 2

world.step(1000)
v1, v2 = world.velocity(a)[0], world.velocity(b)[0]
e1 = 0.5 * m1 * v1**2 + 0.5 * m2 * v2**2
contacts = world.contacts()
print(f"after: v1 = {v1:.12f}, v2 = {v2:.12f}, centre of mass {p0 / (m1 + m2):.12f}")
print(f"energy lost {e0 - e1:.12f}, 1/2 mu (u1 - u2)^2 = {loss:.12f}")
print(f"neck: {bool(contacts.neck[0])}")
assert abs(v1 - v2) < 1e-10 and abs(m1 * v1 + m2 * v2 - p0) < 1e-12
assert abs(e0 - e1 - loss) < 1e-10
assert contacts.neck[0]

# Pull them apart with a force below F_c: the neck holds.
world.set_external_force(b, (0.5, 0.0))
world.set_external_force(a, (-0.5, 0.0))
world.step(500)
gap = world.position(b)[0] - world.position(a)[0] - 2.0
print(f"pulled with 0.5 F_c: gap {gap:.3e}, neck {bool(world.contacts().neck[0])}")
assert abs(gap) < 1e-9 and world.contacts().neck[0]
