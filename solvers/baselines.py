"""Baselines: the terminal's current practice and a greedy nearest-next rule.

They set the bar every optimiser must clear and give warm starts. Both are
deterministic and take no time limit; they make a plan for any objective (they do not
optimise it) and any number of cranes (each works its own zone of the rails).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from solvers.dispatch import OrderName, greedy_route, zoned
from yardopt.objectives import COMPONENTS
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import Problem

#: What both baselines handle (they do not optimise: any objective only scores them).
_ANY = Capabilities(
    several_cranes=True,
    release_times=True,
    precedence=True,
    lexicographic=True,
    held_cranes=True,
    components=frozenset(COMPONENTS),
)


class _Baseline(SolverBase):
    """A dispatch rule as a solver: with several cranes (or precedences) each crane
    works its own zone of the rails (:func:`solvers.dispatch.zones`) in :attr:`order`;
    one crane works every move by :meth:`one_crane`."""

    capabilities: ClassVar[Capabilities] = _ANY
    stochastic: ClassVar[bool] = False
    #: How each crane works its zone (:data:`solvers.dispatch.ORDERS`).
    order: ClassVar[OrderName]
    #: The result's message for zoned plans.
    zoned_message: ClassVar[str]

    def one_crane(self, problem: Problem) -> tuple[tuple[int, ...], str]:
        """The one crane's route over every move, and the result's message."""
        raise NotImplementedError

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        if problem.n_cranes > 1 or problem.precedence.size:
            routes, message = zoned(problem, self.order), self.zoned_message
        else:
            route, message = self.one_crane(problem)
            routes = (route,)
        return context.result(routes, message=message, iterations=1)


class FCFS(_Baseline):
    """First come, first served: moves in release (truck-arrival) order, ties in file order.

    This is how a terminal works a train without an optimiser (Wang & Zhu 2014
    compare their ACO against it). With several cranes (or precedences) each crane
    works its own zone of the rails (:func:`solvers.dispatch.zones`) in arrival order,
    ties by position.
    """

    name: ClassVar[str] = "fcfs"
    description: ClassVar[str] = "terminal order: by truck arrival, then file order"
    order: ClassVar[OrderName] = "arrival"
    zoned_message: ClassVar[str] = "each crane its zone, moves in release order"

    def one_crane(self, problem: Problem) -> tuple[tuple[int, ...], str]:
        nodes = np.arange(1, problem.n_nodes)
        order = nodes[np.argsort(problem.release[1:], kind="stable")]
        return tuple(int(v) for v in order), "moves in release order, ties in file order"


class NearestNeighbour(_Baseline):
    """Greedy: next, the move whose box the crane can pick soonest.

    Without release times this is the nearest-neighbour tour on empty travel;
    with them a truck not yet there is as far away as its wait. Ties go to
    the shorter travel, then file order. With several cranes (or precedences), each
    crane orders its own zone of the rails this way.
    """

    name: ClassVar[str] = "nearest"
    description: ClassVar[str] = "greedy: the move that can be picked soonest next"
    order: ClassVar[OrderName] = "greedy"
    zoned_message: ClassVar[str] = "each crane its zone, greedy earliest pick"

    def one_crane(self, problem: Problem) -> tuple[tuple[int, ...], str]:
        return greedy_route(problem, crane=0), "greedy earliest pick"
