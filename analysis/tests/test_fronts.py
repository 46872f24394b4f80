"""Front finder and acceleration-phase measurement on synthetic profiles with known fronts."""

import math
import unittest

import numpy as np

from compacta_analysis import fronts
from compacta_analysis.data import Profiles


def synthetic(H0=100.0, v=1.0, nu0=0.3, nu1=0.6, bins=100, dt=2.0):
    """A sharp acceleration front: piston at H0 − v t, front at H0 − u t with u from Eq. (8);
    material above the front moves with −v and has ν1, below it is at rest with ν0."""
    u = v / (1 - nu0 / nu1)
    times, ys, nus, vys = [], [], [], []
    t = 0.0
    while H0 - u * t > 0:
        top = H0 - v * t
        front = H0 - u * t
        dy = top / bins
        y = (np.arange(bins) + 0.5) * dy
        times.append(t)
        ys.append(y)
        nus.append(np.where(y > front, nu1, nu0))
        vys.append(np.where(y > front, -v, 0.0))
        t += dt
    p = Profiles(np.array(times), np.array(ys), np.array(nus), np.array(vys))
    series = {"time": p.times, "piston_vy": np.full(p.times.size, -v),
              "piston_y": H0 - v * p.times}
    return p, series, u


class FrontHeight(unittest.TestCase):
    def test_half_velocity_crossing_is_interpolated(self):
        y = np.array([0.5, 1.5, 2.5, 3.5])
        vy = np.array([0.0, 0.0, -1.0, -1.0])  # half speed reached half-way between 1.5 and 2.5
        self.assertAlmostEqual(fronts.front_height(y, vy, -1.0), 2.0)

    def test_piston_at_rest_has_no_front(self):
        self.assertTrue(math.isnan(fronts.front_height(np.arange(3.0), np.zeros(3), 0.0)))

    def test_all_moving_puts_the_front_on_the_floor(self):
        self.assertEqual(fronts.front_height(np.arange(3.0) + 0.5, -np.ones(3), -1.0), 0.5)

    def test_lagging_top_layer_puts_the_front_at_the_piston(self):
        self.assertEqual(fronts.front_height(np.arange(3.0) + 0.5, np.zeros(3), -1.0), 2.5)


class AccelerationPhase(unittest.TestCase):
    def test_recovers_piston_speed_front_speed_and_nu1(self):
        p, series, u = synthetic()
        track = fronts.track_front(p, series)
        ph = fronts.acceleration_phase(track, p)
        self.assertAlmostEqual(ph.v_plateau, 1.0, places=12)
        self.assertAlmostEqual(ph.front_speed, u, delta=0.02 * u)  # bin resolution
        self.assertAlmostEqual(ph.nu1, 0.6, places=12)
        self.assertLess(ph.t_start, ph.t_end)

    def test_no_front_raises(self):
        p, series, _ = synthetic()
        series["piston_vy"] = np.zeros_like(series["piston_vy"])
        with self.assertRaises(ValueError):
            fronts.acceleration_phase(fronts.track_front(p, series), p)

    def test_bulk_solid_fraction_leaves_out_the_walls(self):
        p, _, _ = synthetic()
        self.assertAlmostEqual(fronts.bulk_solid_fraction(p, 0), 0.3)


if __name__ == "__main__":
    unittest.main()
