"""Scenario dictionaries and their TOML text.

A scenario is a nested dict with the keys of `compacta --help` (e.g. {"seed": 1,
"packing": {"kind": "ballistic", "count": 60}, "protocol": {"stress": 1.0}}); keys left out
take compacta's defaults. Python 3.11 reads TOML (tomllib) but cannot write it, so the small
writer below covers what scenarios need: integers, floats, booleans, strings, one level of
tables.
"""

from __future__ import annotations

import copy
import json
import math
import tomllib
from typing import Any


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"scenario values must be finite, got {v}")
        text = repr(v)
        # TOML floats need a fraction or an exponent: 5.0 stays "5.0", 1e-05 is valid as it is.
        return text
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a valid TOML basic string
    raise TypeError(f"unsupported scenario value {v!r}")


def to_toml(scenario: dict[str, Any], comment: str = "") -> str:
    """TOML text of a scenario: top-level keys first, then one [table] per nested dict."""
    lines = [f"# {line}" for line in comment.splitlines()] if comment else []
    tables = {k: v for k, v in scenario.items() if isinstance(v, dict)}
    for key, v in scenario.items():
        if not isinstance(v, dict):
            lines.append(f"{key} = {_value(v)}")
    for name, table in tables.items():
        lines.append("")
        lines.append(f"[{name}]")
        for key, v in table.items():
            if isinstance(v, dict):
                raise TypeError(f"nested table {name}.{key} is not supported")
            lines.append(f"{key} = {_value(v)}")
    return "\n".join(lines) + "\n"


def parse(text: str) -> dict[str, Any]:
    return tomllib.loads(text)


def merge(base: dict[str, Any], *overrides: dict[str, Any]) -> dict[str, Any]:
    """A copy of base with the tables of each override merged in (override wins)."""
    out = copy.deepcopy(base)
    for o in overrides:
        for key, v in o.items():
            if isinstance(v, dict):
                out.setdefault(key, {})
                out[key].update(copy.deepcopy(v))
            else:
                out[key] = v
    return out


def get(scenario: dict[str, Any], dotted: str, default: Any = None) -> Any:
    """scenario["a"]["b"] for "a.b", or default when it is not set."""
    node: Any = scenario
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node
