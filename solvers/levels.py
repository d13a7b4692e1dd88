"""Compiled helpers shared by the solvers' kernels: plan components and objective levels.

Components are held in the order of :data:`yardopt.objectives.COMPONENTS` (the one
table of components, :data:`yardopt.objectives.COMPONENT_TABLE`); an objective's levels
are the rows of :meth:`yardopt.objectives.Objective.matrix` times that vector, compared
lexicographically. Integer components and integer weights make the comparisons exact.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from yardopt.objectives import COMPONENTS

# the kernels' indices of the components, from the one table (numba reads these module
# constants when it compiles; the kernel cache's stamp covers yardopt/objectives.py)
LATENESS = COMPONENTS.index("lateness")
WAITING = COMPONENTS.index("truck_waiting")
TRAVEL = COMPONENTS.index("empty_travel")
MAKESPAN = COMPONENTS.index("makespan")
TOUR = COMPONENTS.index("tour")
REASSIGNED = COMPONENTS.index("reassigned")
N_COMPONENTS = len(COMPONENTS)
#: The value of a plan that breaks a precedence (no level reaches it).
INFEASIBLE = 1e300


@njit(cache=True)
def levels_of(components, weights, out):
    """``out = weights @ components`` (levels of one plan)."""
    for i in range(weights.shape[0]):
        total = 0.0
        for c in range(components.shape[0]):
            if weights[i, c] != 0.0:
                total += weights[i, c] * components[c]
        out[i] = total


@njit(cache=True)
def lex_less(a, b):
    """Whether level vector ``a`` is lexicographically below ``b``."""
    for i in range(a.shape[0]):
        if a[i] < b[i]:
            return True
        if a[i] > b[i]:
            return False
    return False


@njit(cache=True)
def lex_leq(a, b):
    """Whether ``a`` is lexicographically at most ``b``."""
    return not lex_less(b, a)


def as_levels(values: np.ndarray) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def read_only(value: Any) -> Any:
    """A read-only view of an array (anything else as it is). Kernels get their inputs
    read-only whatever their origin: numba compiles one specialisation per mutability,
    and ``prepare()`` compiles this one."""
    if isinstance(value, np.ndarray):
        view = value.view()
        view.setflags(write=False)
        return view
    return value
