"""The studies, by name. Each module has run(ctx) -> summary dict (plan, execute, analyse) and
analyse(ctx) (analysis of the runs already in the folder)."""

from __future__ import annotations

import importlib
from types import ModuleType

NAMES = {
    "shock": "shock",
    "quasistatic": "quasistatic",
    "strain": "strain",
    "vmin": "vmin",
    "front": "front",
    "fractal": "fractal",
    "laws": "laws",
    "convergence": "convergence",
    "tiny": "tiny",
    "rolling": "rolling",
    "piston": "piston",
    "crossover": "crossover",
    "shock3d": "shock3d",
    "quasistatic3d": "quasistatic3d",
    "torque3d": "torque3d",
    "all": "suite",
}


class _Registry(dict):
    def __missing__(self, name: str) -> ModuleType:
        module = importlib.import_module(f"{__name__}.{NAMES[name]}")
        self[name] = module
        return module

    def __iter__(self):
        return iter(NAMES)

    def __contains__(self, name) -> bool:
        return name in NAMES

    def keys(self):
        return NAMES.keys()


STUDIES = _Registry()
