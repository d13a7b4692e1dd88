"""The built-in solvers, one module per family, behind :mod:`yardopt.solver`'s protocol.

A solver sees only a :class:`yardopt.timing.problem.Problem` (integer matrices, release and
due times, the objective) through a :class:`yardopt.solver.SolveContext`, and returns
``context.result(...)``; it never sees the terminal or the physics. Each states what it
supports (``supports(problem)``), so callers skip it with a reason rather than fail.

:data:`SOLVERS` is the registry, found through the ``yardopt.solvers`` entry points
(:mod:`yardopt.registry`).
"""

from __future__ import annotations

from typing import Any

from yardopt.registry import solvers as _registered
from yardopt.solver import Callback, Capabilities, Progress, SolveContext, Solver, SolverBase
from yardopt.stop import (
    AnyOf,
    Deadline,
    MaxIterations,
    MaxRuntime,
    NoImprovement,
    StoppingCriterion,
)


def __getattr__(name: str) -> Any:
    # the registry loads solver modules, which import this package: build it on first use
    if name == "SOLVERS":
        return _registered()
    raise AttributeError(f"module 'solvers' has no attribute {name!r}")


__all__ = [
    "SOLVERS",
    "AnyOf",
    "Callback",
    "Capabilities",
    "Deadline",
    "MaxIterations",
    "MaxRuntime",
    "NoImprovement",
    "Progress",
    "SolveContext",
    "Solver",
    "SolverBase",
    "StoppingCriterion",
]
