"""compacta's scenario defaults and constants, read from the one C++ definition.

The numbers are defined once, in C++ (the scenario keys of run/scenario_keys.cpp with the
defaults of src/settings_fields.hpp and run/scenario.hpp; the constants of run/constants.hpp).
`compacta settings --json` prints them; compacta_defaults.json beside this file is that output,
checked in so that the package works without a built compacta or an importable `compacta`
module (--analyse-only, a cluster's login node, the fake compacta of the tests), and so that a
study's plan does not depend on which executable happens to be found. The C++ test
SettingsFields.AnalysisDefaultsAreTheSettingsJson fails when the file is not the executable's
output; regenerate it with

    build/release/apps/compacta settings --json > analysis/compacta_analysis/compacta_defaults.json
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

PATH = Path(__file__).resolve().with_name("compacta_defaults.json")

_DATA: dict[str, Any] = json.loads(PATH.read_text())

SCENARIO: dict[str, Any] = dict(_DATA["scenario"])  # "table.key" → default of the key
CONSTANTS: dict[str, Any] = dict(_DATA["constants"])

# ν of ballistic deposits that compacta uses to turn box.aspect_ratio into L_x; the studies use
# it for the deposit heights behind their time limits.
BALLISTIC_SOLID_FRACTION: float = float(CONSTANTS["ballistic_solid_fraction"])


def scenario(key: str) -> Any:
    """The default of a scenario key ("protocol.stress"); KeyError for a key compacta lacks."""
    try:
        return SCENARIO[key]
    except KeyError:
        raise KeyError(f"no scenario key {key!r} in {PATH.name}") from None


def get(sc: dict[str, Any], key: str) -> Any:
    """The value of a key in a scenario dictionary, compacta's default where it is not set."""
    node: Any = sc
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return scenario(key)
        node = node[part]
    return node
