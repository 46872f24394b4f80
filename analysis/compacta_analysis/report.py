"""Markdown and JSON output of a study: DIR/report.md, DIR/summary.json."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


def fmt(value: float, err: float | None = None, digits: int = 2) -> str:
    """'0.74 ± 0.05' with the value rounded to the error's significant digits (or `digits`
    significant digits without an error)."""
    if value is None or not np.isfinite(value):
        return "n/a"
    if err is None or not np.isfinite(err) or err <= 0:
        return f"{value:.{digits + 1}g}"
    # Two significant digits of the error, the value to the same decimal place.
    place = -int(math.floor(math.log10(err))) + 1
    if place <= 0:
        return f"{round(value, place):.0f} ± {round(err, place):.0f}"
    return f"{value:.{place}f} ± {err:.{place}f}"


def verdict(measured: float, err: float, expected: float, expected_tol: float = 0.0) -> str:
    """'agrees' when |measured − expected| ≤ 2·sqrt(err² + tol²), otherwise 'disagrees' with the
    distance in units of the combined uncertainty; 'not measured' for NaN."""
    if measured is None or not np.isfinite(measured):
        return "not measured"
    u = math.hypot(err if np.isfinite(err) else 0.0, expected_tol)
    d = abs(measured - expected)
    if u == 0:
        return "agrees" if d == 0 else "disagrees"
    if d <= 2 * u:
        return f"agrees ({d / u:.1f} σ)"
    return f"disagrees ({d / u:.1f} σ)"


@dataclass
class Claim:
    """One claim of the paper (PHYSICS.md §8) checked by a study."""

    claim: str
    paper: str
    measured: str
    figure: str
    verdict: str
    note: str = ""


@dataclass
class Report:
    title: str
    lines: list[str] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)

    def add(self, *text: str) -> None:
        self.lines.extend(text)

    def table(self, header: list[str], rows: list[list[Any]]) -> None:
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for r in rows:
            self.lines.append("| " + " | ".join(str(c) for c in r) + " |")
        self.lines.append("")

    def figure(self, name: str, caption: str) -> None:
        self.lines.append(f"![{caption}]({name}.png)")
        self.lines.append("")
        self.lines.append(f"*{caption}* ([pdf]({name}.pdf))")
        self.lines.append("")

    def claim(self, c: Claim) -> None:
        self.claims.append(c)

    def markdown(self) -> str:
        out = [f"# {self.title}", ""]
        if self.claims:
            out += ["## The paper's claims", ""]
            out.append("| claim | paper | measured | figure | verdict |")
            out.append("|---|---|---|---|---|")
            for c in self.claims:
                v = c.verdict + (f" — {c.note}" if c.note else "")
                out.append(f"| {c.claim} | {c.paper} | {c.measured} | {c.figure} | {v} |")
            out.append("")
        out += self.lines
        return "\n".join(out).rstrip() + "\n"


def _clean(obj: Any) -> Any:
    """JSON-safe: NaN/inf → null, numpy scalars → Python."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def write(out_dir: Path, report: Report, summary: dict[str, Any]) -> None:
    out_dir = Path(out_dir)
    (out_dir / "report.md").write_text(report.markdown())
    summary["claims"] = [dict(c.__dict__) for c in report.claims]  # also for the caller
    (out_dir / "summary.json").write_text(json.dumps(_clean(summary), indent=2) + "\n")
