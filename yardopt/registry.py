"""The solver registry: solvers are found by name through the ``yardopt.solvers`` entry
points, so ``yardopt`` imports no solver module (and no OR-Tools) until one is asked
for, and a package of its own can add a solver with one entry point.

The built-in solvers live in the ``solvers`` package; ``pyproject.toml`` names them.
"""

from __future__ import annotations

import functools
from importlib.metadata import entry_points
from typing import TYPE_CHECKING

from yardopt.errors import UnsupportedProblem

if TYPE_CHECKING:
    from yardopt.solver import Solver

#: The entry-point group solvers register under.
GROUP = "yardopt.solvers"


@functools.cache
def _load() -> tuple[dict[str, type[Solver]], dict[str, str]]:
    found: dict[str, type[Solver]] = {}
    broken: dict[str, str] = {}
    for point in sorted(entry_points(group=GROUP), key=lambda p: p.name):
        if point.name in found:
            continue  # the first installed wins, as for console scripts
        try:
            found[point.name] = point.load()
        except ImportError as err:  # a solver whose package is missing: say so, go on
            broken[point.name] = str(err)
    return found, broken


def solvers() -> dict[str, type[Solver]]:
    """Registered solvers by name."""
    found, _ = _load()
    if not found:
        raise UnsupportedProblem(
            "no solver is registered: install yardopt (pip install -e .) so its entry points exist"
        )
    return dict(found)


def unavailable() -> dict[str, str]:
    """Registered solvers that could not be loaded, with the reason."""
    return dict(_load()[1])


def get(name: str) -> type[Solver]:
    """The solver registered as ``name``."""
    table = solvers()
    if name not in table:
        missing = unavailable().get(name)
        if missing:
            raise UnsupportedProblem(f"solver {name!r} cannot be loaded: {missing}")
        raise UnsupportedProblem(f"unknown solver {name!r} (installed: {', '.join(sorted(table))})")
    return table[name]
