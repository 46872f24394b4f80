"""Figure helpers: every figure is written as DIR/<name>.png and DIR/<name>.pdf."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]


def new(ncols: int = 1, nrows: int = 1, size=(5.6, 4.2), **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(size[0] * ncols, size[1] * nrows), **kw)
    return fig, axes


def save(fig, out_dir: Path, name: str) -> list[str]:
    """Writes name.png and name.pdf into out_dir; returns the file names. Figures made with
    constrained layout keep it; the others get tight_layout."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if not fig.get_constrained_layout():
        fig.tight_layout()
    files = []
    for ext in ("png", "pdf"):
        fig.savefig(out_dir / f"{name}.{ext}", dpi=150)
        files.append(f"{name}.{ext}")
    plt.close(fig)
    return files


def errorbars(ax, x, y, yerr=None, i: int = 0, label=None, **kw):
    """Markers with error bars (points with y ≤ 0 are left out on log axes)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    e = None if yerr is None else np.asarray(yerr, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ax.get_yscale() == "log":
        ok &= y > 0
    kw.setdefault("marker", MARKERS[i % len(MARKERS)])
    kw.setdefault("color", COLORS[i % len(COLORS)])
    kw.setdefault("linestyle", "none")
    kw.setdefault("capsize", 2)
    kw.setdefault("markersize", 5)
    if e is not None:
        e = np.where(np.isfinite(e), e, 0.0)[ok]
        if ax.get_yscale() == "log":
            # Keep the lower bar above zero on a log axis.
            lower = np.minimum(e, 0.95 * y[ok])
            e = np.vstack([lower, e])
    return ax.errorbar(x[ok], y[ok], yerr=e, label=label, **kw)


def line(ax, f, x_lo: float, x_hi: float, label=None, log: bool = True, **kw):
    """The curve y = f(x) between x_lo and x_hi (log-spaced on log axes)."""
    xs = np.geomspace(x_lo, x_hi, 100) if log else np.linspace(x_lo, x_hi, 100)
    kw.setdefault("color", "k")
    kw.setdefault("linewidth", 1.2)
    return ax.plot(xs, f(xs), label=label, **kw)


def slope_guide(ax, x0: float, y0: float, slope: float, decades: float, label: str, **kw):
    """A dashed reference line through (x0, y0) with the given log-log slope (e.g. the paper's
    −3/4), spanning `decades` decades of x."""
    xs = np.array([x0, x0 * 10**decades])
    kw.setdefault("color", "0.4")
    kw.setdefault("linestyle", "--")
    kw.setdefault("linewidth", 1.0)
    return ax.plot(xs, y0 * (xs / x0) ** slope, label=label, **kw)
