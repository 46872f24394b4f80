"""The engine through the Python API: analytic predictions (docs/physics.md) checked on World.

Implicit Euler is exact at the step times for velocities under constant forces, so the incline
predictions hold to round-off at every step; impacts are perfectly inelastic (Moreau-Jean with
the predicted gap, docs/physics.md §2), and every pair impulse conserves momentum.
"""

import math
import unittest

import numpy as np

import compacta

G = 9.81
RADIUS = 0.5  # r != 1 and m != 1, so a missing factor r or m shows
DENSITY = 2.0


def incline(theta, mu, dt=1e-3):
    """A disk resting on a floor under gravity tilted by theta: down the incline is +x."""
    ws = compacta.WorldSettings(time_step=dt, gravity=(G * math.sin(theta), -G * math.cos(theta)))
    ws.solver.tolerance = 1e-12
    w = compacta.World(ws)
    floor = w.add_wall(point=(0.0, 0.0), normal=(0.0, 1.0), material=compacta.Material(friction=mu))
    disk = w.add_disk(position=(0.0, RADIUS), radius=RADIUS, density=DENSITY)
    return w, floor, disk


class Incline(unittest.TestCase):
    STEPS = 300

    def check_every_step(self, theta, mu, a, alpha, sliding):
        for dt in (1e-2, 1e-3):
            w, floor, disk = incline(theta, mu, dt)
            v = w.velocities  # a view: it follows the steps without being fetched again
            for n in range(1, self.STEPS + 1):
                w.step()
                self.assertAlmostEqual(v[disk, 0], n * dt * a, delta=1e-10 * G * n * dt)
                self.assertAlmostEqual(v[disk, 1], 0.0, delta=1e-10 * G * n * dt)
                self.assertAlmostEqual(
                    w.angular_velocities[disk], n * dt * alpha, delta=1e-10 * G * n * dt / RADIUS
                )
            c = w.contacts()
            self.assertEqual(len(c), 1)
            self.assertEqual((int(c.a[0]), int(c.b[0])), (floor, disk))
            m = w.mass(disk)
            self.assertAlmostEqual(m, DENSITY * math.pi * RADIUS**2, places=14)
            self.assertAlmostEqual(c.force_n[0], m * G * math.cos(theta), delta=1e-9 * m * G)
            self.assertTrue(c.state[0] & compacta.CONTACT_CLOSED)
            self.assertEqual(bool(c.state[0] & compacta.CONTACT_SLIDING), sliding)

    def test_disk_rolls_without_slipping_at_two_thirds_g_sin_theta(self):
        # tan(theta) < 3 mu: (m + I/r^2) a = m g sin(theta), I = m r^2/2 => a = 2/3 g sin(theta),
        # omega = -v/r (t = z x n = -x, so rolling down the incline turns clockwise).
        theta, mu = 0.3, 0.5
        a = 2.0 / 3.0 * G * math.sin(theta)
        self.check_every_step(theta, mu, a, -a / RADIUS, sliding=False)

    def test_disk_slides_when_tan_theta_exceeds_three_mu(self):
        # R_t = mu N: a = g (sin - mu cos), I dw/dt = -r mu N => dw/dt = -2 mu g cos / r.
        theta, mu = 0.6, 0.1
        self.assertGreater(math.tan(theta), 3 * mu)
        a = G * (math.sin(theta) - mu * math.cos(theta))
        alpha = -2.0 * mu * G * math.cos(theta) / RADIUS
        self.check_every_step(theta, mu, a, alpha, sliding=True)


class Gravity(unittest.TestCase):
    def test_free_disk_falls_along_any_gravity_direction_with_v_equal_g_t(self):
        g = (0.6, 0.8)
        dt = 1e-2
        w = compacta.World(compacta.WorldSettings(time_step=dt, gravity=g))
        d = w.add_disk(position=(1.0, 2.0))
        w.step(50)
        np.testing.assert_allclose(w.velocity(d), (50 * dt * g[0], 50 * dt * g[1]), rtol=1e-13)
        # Implicit Euler: x_n = x_0 + g dt^2 n (n + 1) / 2.
        ramp = 0.5 * dt * dt * 50 * 51
        np.testing.assert_allclose(w.position(d), (1.0 + g[0] * ramp, 2.0 + g[1] * ramp), rtol=1e-13)


class Collision(unittest.TestCase):
    def test_head_on_pair_moves_on_with_common_velocity_losing_reduced_mass_energy(self):
        # Perfectly inelastic: after the impact both move with V = (m1 v1 + m2 v2)/(m1 + m2);
        # the kinetic energy lost is 1/2 mu (v1 - v2)^2, mu = m1 m2/(m1 + m2).
        ws = compacta.WorldSettings(time_step=1e-3)
        ws.solver.tolerance = 1e-13
        ws.solver.max_sweeps = 20000
        w = compacta.World(ws)
        v1, v2 = 1.5, -0.5
        a = w.add_disk(position=(0.0, 0.0), radius=1.0, density=1.0, velocity=(v1, 0.0))
        b = w.add_disk(position=(2.3, 0.0), radius=0.5, density=3.0, velocity=(v2, 0.0))
        m1, m2 = w.mass(a), w.mass(b)
        ke0 = 0.5 * (m1 * v1**2 + m2 * v2**2)
        w.step(500)
        vc = (m1 * v1 + m2 * v2) / (m1 + m2)
        np.testing.assert_allclose(w.velocities[[a, b], 0], [vc, vc], rtol=0, atol=1e-12)
        gap = w.positions[b, 0] - w.positions[a, 0] - 1.5
        self.assertAlmostEqual(gap, 0.0, delta=1e-12)
        ke = 0.5 * (m1 + m2) * vc**2
        self.assertAlmostEqual(ke0 - ke, 0.5 * m1 * m2 / (m1 + m2) * (v1 - v2) ** 2, delta=1e-12 * ke0)
        # Moving on together, touching, the pair carries no force.
        c = w.contacts()
        self.assertEqual(len(c), 1)
        self.assertAlmostEqual(c.force_n[0], 0.0, delta=1e-9)


class Momentum(unittest.TestCase):
    def test_cohesive_frictional_gas_in_a_periodic_box_conserves_momentum_every_step(self):
        # No walls, no gravity: the pair impulses (normal, tangential, rolling, cohesive) are
        # equal and opposite, so the total momentum stays what it was, step by step.
        rng = np.random.default_rng(7)
        ws = compacta.WorldSettings(time_step=1e-2, periodic_x=True, period_x=24.0)
        ws.particle_material = compacta.Material(friction=0.4, rolling_friction=0.1, cohesion_force=1.0)
        w = compacta.World(ws)
        for i in range(6):
            for j in range(5):
                w.add_disk(
                    position=(2.0 + 4.0 * i + rng.uniform(-0.5, 0.5), 2.0 + 2.2 * j),
                    radius=1.0,
                    velocity=tuple(rng.normal(0.0, 1.0, 2)),
                    angular_velocity=float(rng.normal()),
                )
        m = w.masses[w.disks]
        p0 = (m[:, None] * w.velocities[w.disks]).sum(axis=0)
        scale = (m[:, None] * np.abs(w.velocities[w.disks])).sum()
        closed = 0
        for _ in range(200):
            w.step()
            p = (m[:, None] * w.velocities[w.disks]).sum(axis=0)
            np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12 * scale)
            closed += w.last_step.closed
        self.assertGreater(closed, 0, "the disks must collide for the test to prove anything")


class Arrays(unittest.TestCase):
    def test_state_arrays_are_read_only_views_of_the_world(self):
        w = compacta.World(compacta.WorldSettings(gravity=(0.0, -1.0)))
        d = w.add_disk(position=(0.0, 5.0), radius=0.25)
        p = w.positions
        self.assertFalse(p.flags.writeable)
        self.assertTrue(np.shares_memory(p, w.positions))
        y0 = p[d, 1]
        w.step(10)
        self.assertLess(p[d, 1], y0)  # the same memory, moved by the steps
        self.assertEqual(w.radii[d], 0.25)
        self.assertEqual(w.kinds[d], int(compacta.BodyKind.disk))
        with self.assertRaises(IndexError):
            w.position(5)

    def test_save_and_load_state_continue_to_the_same_bits(self):
        def make():
            ws = compacta.WorldSettings(time_step=1e-2, gravity=(0.0, -1.0))
            ws.particle_material = compacta.Material(friction=0.3, cohesion_force=1.0)
            w = compacta.World(ws)
            w.add_wall()
            for k in range(5):
                w.add_disk(position=(0.3 * k, 1.0 + 2.1 * k))
            return w

        a, b = make(), make()
        a.step(100)
        b.load_state(a.save_state())
        a.step(100)
        b.step(100)
        self.assertEqual(a.positions.tobytes(), b.positions.tobytes())


class Documentation(unittest.TestCase):
    def test_every_setting_is_a_property_with_its_unit_and_default_in_the_docstring(self):
        classes = {
            "Material": compacta.Material,
            "SolverSettings": compacta.SolverSettings,
            "WorldSettings": compacta.WorldSettings,
        }
        rows = compacta.engine_settings()
        self.assertGreater(len(rows), 20)
        for row in rows:
            prop = getattr(classes[row["struct"]], row["name"])
            self.assertIn("[" + row["unit"] + "]", prop.__doc__)
            self.assertIn("default " + repr(row["default"]), prop.__doc__)
            # The default-constructed struct holds the listed default.
            value = getattr(classes[row["struct"]](), row["name"])
            self.assertEqual(repr(value), repr(row["default"]))

    def test_scenario_defaults_are_the_lists_and_say_why_they_are_not_the_engines(self):
        classes = {
            "Material": compacta.Material,
            "SolverSettings": compacta.SolverSettings,
            "WorldSettings": compacta.WorldSettings,
        }
        s = compacta.Scenario()
        differ = set()
        for row in compacta.engine_settings():
            prop = getattr(classes[row["struct"]], row["name"])
            if row["scenario_why"]:
                differ.add(row["name"])
                self.assertNotEqual(repr(row["scenario_default"]), repr(row["default"]))
                self.assertIn(repr(row["scenario_default"]), prop.__doc__)
                self.assertIn(row["scenario_why"], prop.__doc__)
            else:
                self.assertEqual(repr(row["scenario_default"]), repr(row["default"]))
            value = row["scenario_default"]
            if not row["key"] or not isinstance(value, (bool, int, float)) and not hasattr(value, "name"):
                continue
            plain = value.name if hasattr(value, "name") else value
            if row["struct"] == "Material":
                # particles.* take the scenario's default, the walls the engine's.
                self.assertEqual(s["particles." + row["key"]], plain, row["name"])
                engine = row["default"].name if hasattr(row["default"], "name") else row["default"]
                self.assertEqual(s["floor." + row["key"]], engine, row["name"])
            else:
                self.assertEqual(s[row["key"]], plain, row["name"])
        self.assertTrue({"friction", "tolerance", "time_step", "max_sweeps"} <= differ)

    def test_constants_are_the_runs_and_the_settings_json(self):
        import json

        self.assertEqual(compacta.constants.BALLISTIC_SOLID_FRACTION, 0.33)
        self.assertEqual(compacta.BALLISTIC_SOLID_FRACTION, compacta.constants.BALLISTIC_SOLID_FRACTION)
        data = json.loads(compacta.settings_json())
        self.assertEqual(data["constants"]["ballistic_solid_fraction"],
                         compacta.constants.BALLISTIC_SOLID_FRACTION)
        s = compacta.Scenario()
        self.assertEqual(data["scenario"], {k: s[k] for k in s.keys()})

    def test_help_of_world_names_its_methods_and_units(self):
        text = compacta.World.__doc__ + "".join(
            getattr(compacta.World, n).__doc__ or "" for n in dir(compacta.World) if not n.startswith("_")
        )
        for word in ("add_disk", "add_piston", "step", "[length]", "[force]", "view"):
            self.assertIn(word, text)

    def test_unknown_setting_is_refused(self):
        with self.assertRaises(AttributeError):
            compacta.WorldSettings(time_stpe=1e-3)

    def test_settings_outside_their_listed_range_are_refused(self):
        # The ranges of engine_settings(), as the scenario keys check them.
        with self.assertRaises(ValueError):
            compacta.Material(friction=-0.1)
        ws = compacta.WorldSettings()
        for name, bad in (("threads", 0), ("anderson_depth", 65), ("tolerance", float("nan"))):
            with self.assertRaises(ValueError, msg=name):
                setattr(ws.solver, name, bad)
        ws.solver.threads = 4
        self.assertEqual(ws.solver.threads, 4)


if __name__ == "__main__":
    unittest.main()
