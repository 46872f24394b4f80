"""Packings written as compacta CSV files (docs/packings.md §4) for packing.kind = "file".

rotated_fractal: the square-lattice fractal of docs/packings.md §2 (g × g blocks whose central
(g − 2)² sub-blocks are empty, at every level) turned by 45°. compacta's own fractal is axis
aligned: its outer block columns are continuous vertical columns of touching disks from the
floor to the piston, which carry any stress of a flat rigid piston with purely normal contact
forces, so that packing never collapses. Turned by 45°, every load path runs at ±45° and has to
get round the pores, as in the paper's fractal (Figs. 12-14: coordination 4, "pores of vastly
different sizes"). Site (i, j) of the pattern (periodic with S = b₀ gᵏ in i and j) sits at
x = (i − j)·√2 r, y = (i + j)·√2 r: horizontal rows n = i + j, neighbours (i ± 1, j), (i, j ± 1)
touch at ±45°. The pattern repeats in x with L_x = 2√2 S r; rows n₀ … n₀ + R − 1 are kept, the
lowest on the floor (y = r). Disks left without any neighbour by the cuts are dropped.
"""

from __future__ import annotations

import math
from pathlib import Path


def site_occupied(i: int, j: int, levels: int, generator: int, base_block: int) -> bool:
    """Occupancy of lattice site (i, j) ≥ 0 in the fractal of docs/packings.md §2: empty iff at
    some level both base-g digits of (i // b₀, j // b₀) lie in the interior 1 … g − 2."""
    a, b = i // base_block, j // base_block
    for _ in range(levels):
        da, db = a % generator, b % generator
        if 1 <= da <= generator - 2 and 1 <= db <= generator - 2:
            return False
        a //= generator
        b //= generator
    return True


def rotated_fractal(levels: int, generator: int, base_block: int = 1, rows: int | None = None,
                    radius: float = 1.0, first_row: int = 0):
    """Centres, radii and L_x of the 45°-rotated fractal (see the module text); rows defaults
    to S (about half the pattern's period in y: L_y/L_x ≈ 1/2); first_row = n₀, the pattern row
    that sits on the floor (another cut of the same infinite fractal: a different packing)."""
    S = base_block * generator**levels
    rows = S if rows is None else rows
    s2 = math.sqrt(2.0) * radius
    period_x = 2 * S * s2
    occupied = set()
    for n in range(rows):
        for d in range(-S, S):  # d = i − j; one period in x is 2S values of d
            m = n + first_row  # the row of the pattern
            if (m + d) % 2:
                continue
            i, j = (m + d) // 2, (m - d) // 2
            if site_occupied(i % S, j % S, levels, generator, base_block):
                occupied.add((n, d))

    def neighbours(n, d):
        for dn, dd in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            m, e = n + dn, d + dd
            e = (e + S) % (2 * S) - S  # periodic in d with period 2S
            if 0 <= m < rows and (m, e) in occupied:
                yield m, e

    keep = [(n, d) for n, d in sorted(occupied) if n == 0 or any(True for _ in neighbours(n, d))]
    # x = (i − j)√2 r = d √2 r, wrapped into [0, L_x).
    centres = [((d * s2) % period_x, radius + n * s2) for n, d in keep]
    return centres, [radius] * len(centres), period_x


def write_csv(path: Path, centres, radii, period_x: float, comment: str = "") -> None:
    lines = [f"# compacta packing, {len(centres)} disks"]
    if comment:
        lines += [f"# {c}" for c in comment.splitlines()]
    lines.append(f"# period_x = {period_x:.17g}")
    lines.append("x,y,radius")
    lines += [f"{x:.17g},{y:.17g},{r:.17g}" for (x, y), r in zip(centres, radii)]
    Path(path).write_text("\n".join(lines) + "\n")


def solid_fraction(centres, radii, period_x: float) -> float:
    top = max(y + r for (x, y), r in zip(centres, radii))
    return sum(math.pi * r * r for r in radii) / (period_x * top)
