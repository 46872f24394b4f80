"""The 3D engine through the Python API: analytic predictions (docs/physics.md) checked on World3.

As in 2D, implicit Euler is exact at the step times for velocities under constant forces, so
the incline and torsion predictions hold to the solver's tolerance at every step. A solid
sphere has I = 2/5 m r^2: rolling without slipping gives a = 5/7 g sin(theta) (a disk, 2/3),
torsion friction T_o = mu_o r m g decelerates a spin about the normal at 5 mu_o g / (2 r).
"""

import math
import unittest

import numpy as np

import compacta

G = 9.81
RADIUS = 0.5  # r != 1 and m != 1, so a missing factor r or m shows
DENSITY = 2.0
TOL = 1e-9  # relative to the scene's own scale (g t, m g, ...), far above the solver's 1e-10


def settings(dt, gravity=(0.0, -G)):
    ws = compacta.WorldSettings(time_step=dt, gravity=gravity)
    ws.solver.tolerance = 1e-10
    ws.solver.max_sweeps = 20000
    return ws


def sphere_mass(r=RADIUS, rho=DENSITY):
    return 4.0 / 3.0 * math.pi * rho * r**3


class Incline(unittest.TestCase):
    def test_sphere_rolls_without_slipping_at_five_sevenths_g_sin_theta(self):
        # The plane tilted by theta about z (normal (-sin, cos, 0)), gravity -y: down the slope
        # is s = (-cos, -sin, 0). tan(theta) < 7/2 mu: (m + I/r^2) a = m g sin(theta), I = 2/5
        # m r^2 => a = 5/7 g sin(theta); rolling: omega = n x v / r; the friction m g sin - m a
        # = 2/7 m g sin(theta) acts up the slope, R_n = m g cos(theta).
        theta, mu = 0.3, 0.5
        self.assertLess(math.tan(theta), 3.5 * mu)
        n = np.array([-math.sin(theta), math.cos(theta), 0.0])
        s = np.array([-math.cos(theta), -math.sin(theta), 0.0])
        a = 5.0 / 7.0 * G * math.sin(theta)
        for dt in (1e-2, 1e-3):
            w = compacta.World3(settings(dt))
            plane = w.add_plane(point=(0.0, 0.0, 0.0), normal=tuple(n),
                                material=compacta.Material(friction=mu))
            ball = w.add_sphere(position=RADIUS * n, radius=RADIUS, density=DENSITY)
            m = w.mass(ball)
            self.assertAlmostEqual(m, sphere_mass(), places=13)
            self.assertAlmostEqual(w.inertia(ball), 0.4 * m * RADIUS**2, places=13)
            v = w.velocities  # a view: it follows the steps without being fetched again
            omega = w.angular_velocities
            for k in range(1, 301):
                w.step()
                expected_v = k * dt * a * s
                scale = G * k * dt
                np.testing.assert_allclose(v[ball], expected_v, rtol=0, atol=TOL * scale,
                                           err_msg=f"dt {dt} step {k}")
                np.testing.assert_allclose(omega[ball], np.cross(n, expected_v) / RADIUS,
                                           rtol=0, atol=TOL * scale / RADIUS,
                                           err_msg=f"dt {dt} step {k}")
            cs = w.contacts()
            self.assertEqual(len(cs), 1)
            c = cs[0]
            self.assertIsInstance(c, compacta.ContactView3)
            self.assertEqual({c.a, c.b}, {plane, ball})
            self.assertAlmostEqual(c.force_n, m * G * math.cos(theta), delta=TOL * m * G)
            self.assertTrue(c.state & compacta.CONTACT_CLOSED)
            self.assertFalse(c.state & compacta.CONTACT_SLIDING)
            self.assertAlmostEqual(np.linalg.norm(c.force_t), 2.0 / 7.0 * m * G * math.sin(theta),
                                   delta=TOL * m * G)
            # Newton on the sphere: the contact force plus gravity is m a.
            np.testing.assert_allclose(np.array(w.contact_force_on(ball)) + m * np.array([0, -G, 0]),
                                       m * a * s, rtol=0, atol=TOL * m * G)
            # Its torque about the centre, from the contact point -r n: I alpha.
            alpha = np.cross(n, a * s) / RADIUS
            np.testing.assert_allclose(w.contact_torque_on(ball), w.inertia(ball) * alpha, rtol=0,
                                       atol=TOL * m * G * RADIUS)


class Torsion(unittest.TestCase):
    def test_torsion_friction_decelerates_a_spin_about_the_normal_at_mu_o_r_m_g_over_i(self):
        # A sphere on a floor spinning about y at omega_0: T_o = -mu_o r m g about y, so omega_k =
        # omega_0 - k dt mu_o r m g / I until it stops (no reversal); the centre never moves.
        mu_o, w0, dt = 0.1, 5.0, 1e-3
        w = compacta.World3(settings(dt))
        floor = w.add_plane(point=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0),
                            material=compacta.Material(friction=0.5, torsion_friction=mu_o))
        ball = w.add_sphere(position=(1.0, RADIUS, -2.0), radius=RADIUS, density=DENSITY,
                            angular_velocity=(0.0, w0, 0.0))
        m, inertia = w.mass(ball), w.inertia(ball)
        decel = mu_o * RADIUS * m * G / inertia
        self.assertAlmostEqual(decel, 2.5 * mu_o * G / RADIUS, delta=1e-12 * decel)
        t_stop = w0 / decel
        k_stop = math.ceil(t_stop / dt)
        for k in range(1, k_stop + 200):
            w.step()
            expected = w0 - k * dt * decel if k < k_stop else 0.0
            np.testing.assert_allclose(w.angular_velocity(ball), (0.0, expected, 0.0), rtol=0,
                                       atol=TOL * w0, err_msg=f"step {k}")
            (c,) = w.contacts()
            self.assertEqual((c.a, c.b), (floor, ball))
            self.assertAlmostEqual(c.force_n, m * G, delta=TOL * m * G)
            if k < k_stop:
                self.assertAlmostEqual(c.torque_o, -mu_o * RADIUS * m * G, delta=TOL * m * G * RADIUS)
                self.assertEqual(c.state, compacta.CONTACT_CLOSED | compacta.CONTACT_TWISTING)
            elif k > k_stop:
                self.assertAlmostEqual(c.torque_o, 0.0, delta=TOL * m * G * RADIUS)
                self.assertEqual(c.state, compacta.CONTACT_CLOSED)
        np.testing.assert_allclose(w.position(ball), (1.0, RADIUS, -2.0), rtol=0, atol=1e-12)


class Gravity(unittest.TestCase):
    def test_free_sphere_falls_along_gravity_in_the_xy_plane_with_v_equal_g_t(self):
        g = (0.6, 0.8)
        dt = 1e-2
        w = compacta.World3(compacta.WorldSettings(time_step=dt, gravity=g))
        b = w.add_sphere(position=(1.0, 2.0, 3.0), angular_velocity=(0.5, -1.0, 2.0))
        stats = w.step(50)
        self.assertIsInstance(stats, compacta.StepStats)
        self.assertEqual(w.run_stats.steps, 50)
        self.assertAlmostEqual(w.time, 50 * dt, places=12)
        np.testing.assert_allclose(w.velocity(b), (50 * dt * g[0], 50 * dt * g[1], 0.0), rtol=1e-13)
        # Implicit Euler: x_n = x_0 + g dt^2 n (n + 1) / 2; z and the spin untouched.
        ramp = 0.5 * dt * dt * 50 * 51
        np.testing.assert_allclose(w.position(b), (1.0 + g[0] * ramp, 2.0 + g[1] * ramp, 3.0),
                                   rtol=1e-13)
        self.assertEqual(w.angular_velocity(b), (0.5, -1.0, 2.0))
        q = w.orientation(b)
        self.assertEqual(len(q), 4)
        self.assertAlmostEqual(sum(x * x for x in q), 1.0, places=12)
        self.assertNotAlmostEqual(q[0], 1.0, places=3)  # it turned
        self.assertEqual(w.contacts(), [])

    def test_an_external_force_accelerates_at_f_over_m_along_z(self):
        dt = 1e-2
        w = compacta.World3(compacta.WorldSettings(time_step=dt, gravity=(0.0, 0.0)))
        b = w.add_sphere(position=(0.0, 0.0, 0.0), radius=RADIUS, density=DENSITY)
        w.set_external_force(b, force=(0.0, 0.0, 3.0), torque=np.array([0.0, 0.0, 1.0]))
        w.step(10)
        np.testing.assert_allclose(w.velocity(b), (0.0, 0.0, 10 * dt * 3.0 / w.mass(b)), rtol=1e-13)
        np.testing.assert_allclose(w.angular_velocity(b), (0.0, 0.0, 10 * dt / w.inertia(b)),
                                   rtol=1e-13)


class Piston(unittest.TestCase):
    def test_velocity_driven_piston_moves_at_its_velocity(self):
        dt = 1e-2
        w = compacta.World3(compacta.WorldSettings(time_step=dt, gravity=(0.0, -1.0)))
        w.add_plane()
        p = w.add_piston(y=10.0, mass=2.0, drive=compacta.PistonDrive.velocity, velocity=-0.5)
        w.step(20)
        np.testing.assert_allclose(w.position(p), (0.0, 10.0 - 0.5 * 20 * dt, 0.0), rtol=1e-13)
        w.set_piston_velocity(p, 0.0)
        w.step(5)
        self.assertAlmostEqual(w.position(p)[1], 9.9, places=12)

    def test_force_driven_piston_rests_on_a_sphere_on_the_floor(self):
        # Piston of mass M pushed down by F onto a sphere on the floor: the floor carries
        # m g + M g + F, the piston contact M g + F.
        dt, big_m, f = 1e-3, 2.0, 3.0
        w = compacta.World3(settings(dt, gravity=(0.0, -1.0)))
        floor = w.add_plane()
        ball = w.add_sphere(position=(0.0, 1.0, 0.0))
        p = w.add_piston(y=2.0, mass=big_m, force=f)
        w.step(50)
        by_pair = {(c.a, c.b): c for c in w.contacts()}
        self.assertEqual(len(by_pair), 2)
        (floor_contact,) = [c for c in by_pair.values() if floor in (c.a, c.b)]
        (piston_contact,) = [c for c in by_pair.values() if p in (c.a, c.b)]
        m = w.mass(ball)
        self.assertAlmostEqual(floor_contact.force_n, m + big_m + f, delta=1e-8)
        self.assertAlmostEqual(piston_contact.force_n, big_m + f, delta=1e-8)
        np.testing.assert_allclose(w.contact_force_on(p), (0.0, big_m + f, 0.0), atol=1e-8)
        self.assertAlmostEqual(w.position(p)[1], 2.0, delta=1e-9)


class Momentum(unittest.TestCase):
    def test_cohesive_frictional_gas_periodic_in_x_and_z_conserves_momentum_every_step(self):
        # No planes, no gravity: the pair impulses (normal, tangential, rolling, torsion,
        # cohesive) are equal and opposite, across the periodic x and z boundaries too.
        rng = np.random.default_rng(11)
        ws = compacta.WorldSettings(time_step=1e-2, periodic_x=True, period_x=12.0)
        ws.particle_material = compacta.Material(friction=0.4, rolling_friction=0.1,
                                                 torsion_friction=0.1, cohesion_force=1.0)
        w = compacta.World3(ws, period_z=12.0)
        for i in range(3):
            for j in range(3):
                for k in range(3):
                    w.add_sphere(position=(2.0 + 4.0 * i + rng.uniform(-0.5, 0.5), 2.0 + 2.2 * j,
                                           2.0 + 4.0 * k + rng.uniform(-0.5, 0.5)),
                                 velocity=rng.normal(0.0, 1.0, 3),
                                 angular_velocity=rng.normal(0.0, 1.0, 3))
        m = w.masses[w.spheres]
        p0 = (m[:, None] * w.velocities[w.spheres]).sum(axis=0)
        scale = (m[:, None] * np.abs(w.velocities[w.spheres])).sum()
        closed = 0
        for _ in range(200):
            w.step()
            p = (m[:, None] * w.velocities[w.spheres]).sum(axis=0)
            np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12 * scale)
            closed += w.last_step.closed
            self.assertTrue(np.all((w.positions[:, 0] >= 0) & (w.positions[:, 0] < 12.0)))
            self.assertTrue(np.all((w.positions[:, 2] >= 0) & (w.positions[:, 2] < 12.0)))
        self.assertGreater(closed, 0, "the spheres must collide for the test to prove anything")


class Refusals(unittest.TestCase):
    def test_accelerated_solvers_are_refused(self):
        ws = compacta.WorldSettings()
        ws.solver.method = compacta.SolverMethod.strips
        compacta.World3(ws)  # the strip sweep is done in 3D
        ws = compacta.WorldSettings()
        ws.solver.acceleration = compacta.SolverAcceleration.anderson
        with self.assertRaises(ValueError):
            compacta.World3(ws)
        compacta.World3(compacta.WorldSettings())  # the defaults are accepted

    def test_bad_arguments_are_refused(self):
        with self.assertRaises(ValueError):
            compacta.World3(compacta.WorldSettings(), period_z=-1.0)
        w = compacta.World3(compacta.WorldSettings(), period_z=10.0)
        with self.assertRaises(ValueError):
            w.add_sphere(position=(0, 0, 0), radius=0.0)
        with self.assertRaises(ValueError):  # periodic z: planes horizontal
            w.add_plane(point=(0, 0, 0), normal=(0, 0, 1))
        b = w.add_sphere(position=(0, 0, 0))
        with self.assertRaises(ValueError):
            w.set_piston_force(b, 1.0)
        with self.assertRaises(IndexError):
            w.position(1)
        with self.assertRaises(TypeError):
            w.add_sphere(position=(0, 0))  # a Vec3 is three numbers


class Arrays(unittest.TestCase):
    def make(self):
        rng = np.random.default_rng(3)
        w = compacta.World3(compacta.WorldSettings(time_step=1e-2, gravity=(0.0, -1.0)), period_z=0.0)
        w.add_plane()
        for k in range(5):
            w.add_sphere(position=(2.5 * k, 1.0 + 0.1 * k, -0.5 * k), radius=0.5 + 0.1 * k,
                         density=1.0 + k, velocity=tuple(rng.normal(size=3)),
                         angular_velocity=rng.normal(size=3))
        return w

    def test_state_arrays_have_shape_n_by_3_and_match_the_accessors(self):
        w = self.make()
        w.step(20)
        n = w.body_count
        self.assertEqual(n, 6)
        for name in ("positions", "velocities", "angular_velocities"):
            self.assertEqual(getattr(w, name).shape, (n, 3), name)
        self.assertEqual(w.orientations.shape, (n, 4))
        for name in ("radii", "masses", "inertias", "kinds"):
            self.assertEqual(getattr(w, name).shape, (n,), name)
        np.testing.assert_array_equal(w.spheres, [1, 2, 3, 4, 5])
        self.assertEqual(w.kinds[0], int(compacta.BodyKind.wall))
        for b in range(n):
            self.assertEqual(tuple(w.positions[b]), w.position(b))
            self.assertEqual(tuple(w.velocities[b]), w.velocity(b))
            self.assertEqual(tuple(w.angular_velocities[b]), w.angular_velocity(b))
            self.assertEqual(tuple(w.orientations[b]), w.orientation(b))
            self.assertEqual(w.radii[b], w.radius(b))
            self.assertEqual(w.masses[b], w.mass(b))
            self.assertEqual(w.inertias[b], w.inertia(b))
        self.assertEqual(w.radii[3], 0.7)
        self.assertAlmostEqual(w.masses[3], sphere_mass(0.7, 3.0), places=12)

    def test_state_arrays_are_read_only_views_of_the_world(self):
        w = self.make()
        p = w.positions
        self.assertFalse(p.flags.writeable)
        self.assertTrue(np.shares_memory(p, w.positions))
        y0 = p[5, 1]
        w.step(10)
        self.assertNotEqual(p[5, 1], y0)  # the same memory, moved by the steps
        with self.assertRaises(ValueError):
            p[5, 1] = 0.0
        w.set_velocity(5, velocity=np.array([1.0, 2.0, 3.0]), angular_velocity=(4.0, 5.0, 6.0))
        self.assertEqual(tuple(w.velocities[5]), (1.0, 2.0, 3.0))
        self.assertEqual(tuple(w.angular_velocities[5]), (4.0, 5.0, 6.0))

    def test_periodic_z_wraps_the_centres_into_the_box(self):
        w = compacta.World3(compacta.WorldSettings(periodic_x=True, period_x=8.0), period_z=10.0)
        self.assertEqual(w.period_z, 10.0)
        b = w.add_sphere(position=(9.0, 1.0, 12.5))
        np.testing.assert_allclose(w.position(b), (1.0, 1.0, 2.5), rtol=0, atol=1e-12)


class Documentation(unittest.TestCase):
    def test_help_of_world3_names_its_methods_and_units(self):
        text = compacta.World3.__doc__ + "".join(
            getattr(compacta.World3, n).__doc__ or "" for n in dir(compacta.World3) if not n.startswith("_")
        )
        for word in ("add_sphere", "add_plane", "add_piston", "step", "(w, x, y, z)", "[length]",
                     "[force]", "[force length]", "[mass/length^3]", "view"):
            self.assertIn(word, text)


if __name__ == "__main__":
    unittest.main()
