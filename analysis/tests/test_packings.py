"""The 45°-rotated fractal packing: the lattice fractal's occupancy and density, touching
neighbours only at ±45°, no overlaps, a flat bottom row on the floor, a valid CSV file."""

import math
import tempfile
import unittest
from pathlib import Path

from compacta_analysis import packings


class RotatedFractal(unittest.TestCase):
    def test_site_occupancy_of_the_sierpinski_carpet(self):
        # g = 3, k = 1: only the centre of the 3 × 3 block is empty.
        grid = [[packings.site_occupied(i, j, 1, 3, 1) for j in range(3)] for i in range(3)]
        self.assertEqual(sum(map(sum, grid)), 8)
        self.assertFalse(grid[1][1])
        # Occupied share (m/g²)^k with m = 4(g − 1) (docs/packings.md §2).
        for g, k in ((3, 2), (4, 2), (5, 2)):
            S = g**k
            n = sum(packings.site_occupied(i, j, k, g, 1) for i in range(S) for j in range(S))
            self.assertEqual(n, (4 * (g - 1)) ** k)

    def test_geometry(self):
        c, r, lx = packings.rotated_fractal(2, 5, 1)
        self.assertEqual(len(c), 256)
        self.assertAlmostEqual(lx, 50 * math.sqrt(2), places=12)
        # Every disk touches only at distance 2r along ±45° and never overlaps.
        touching = [0] * len(c)
        for a in range(len(c)):
            for b in range(a + 1, len(c)):
                dx = (c[b][0] - c[a][0] + lx / 2) % lx - lx / 2
                dy = c[b][1] - c[a][1]
                d = math.hypot(dx, dy)
                self.assertGreater(d, 2 - 1e-9)
                if d < 2 + 1e-9:
                    self.assertAlmostEqual(abs(dx), abs(dy), places=9)
                    touching[a] += 1
                    touching[b] += 1
        on_floor = [abs(y - 1.0) < 1e-12 for _, y in c]
        self.assertTrue(all(t >= 1 or f for t, f in zip(touching, on_floor)))
        self.assertLessEqual(max(touching), 4)
        self.assertGreaterEqual(sum(on_floor), 5)  # the bottom row crosses pores
        self.assertAlmostEqual(packings.solid_fraction(c, r, lx), 0.3165, delta=0.001)

    def test_csv_file(self):
        c, r, lx = packings.rotated_fractal(1, 5, 1)
        with tempfile.TemporaryDirectory() as d:
            p = Path(d) / "f.csv"
            packings.write_csv(p, c, r, lx, "test")
            lines = p.read_text().splitlines()
            self.assertIn(f"# period_x = {lx:.17g}", lines)
            i = lines.index("x,y,radius")
            self.assertEqual(len(lines) - i - 1, len(c))


if __name__ == "__main__":
    unittest.main()
