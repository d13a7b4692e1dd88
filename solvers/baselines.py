"""Baselines: the terminal's current practice and a greedy nearest-next rule.

They set the bar every optimiser must clear and give warm starts. Both are
deterministic and take no time limit; they make a plan for any objective (they do not
optimise it) and any number of cranes (each works its own zone of the rails).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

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


def _zoned(problem: Problem, order: str) -> tuple[tuple[int, ...], ...]:
    from solvers.fleet import arrival_order, respect_precedence, zones

    routes = []
    for k, nodes in enumerate(zones(problem)):
        ordered = greedy_order(problem, k, nodes) if order == "greedy" else arrival_order(
            problem, nodes
        )  # fmt: skip
        routes.append(tuple(respect_precedence(ordered, problem.precedence)))
    return tuple(routes)


class FCFS(SolverBase):
    """First come, first served: moves in release (truck-arrival) order, ties in file order.

    This is how a terminal works a train without an optimiser (Wang & Zhu 2014
    compare their ACO against it). With several cranes (or precedences) each crane
    works its own zone of the rails (:func:`solvers.fleet.zones`) in arrival order,
    ties by position.
    """

    name: ClassVar[str] = "fcfs"
    description: ClassVar[str] = "terminal order: by truck arrival, then file order"
    capabilities: ClassVar[Capabilities] = _ANY
    stochastic: ClassVar[bool] = False

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        if problem.n_cranes > 1 or problem.precedence.size:
            return context.result(
                _zoned(problem, "arrival"),
                message="each crane its zone, moves in release order",
                iterations=1,
            )
        nodes = np.arange(1, problem.n_nodes)
        order = nodes[np.argsort(problem.release[1:], kind="stable")]
        return context.result(
            (tuple(int(v) for v in order),),
            message="moves in release order, ties in file order",
            iterations=1,
        )


class NearestNeighbour(SolverBase):
    """Greedy: next, the move whose box the crane can pick soonest.

    Without release times this is the nearest-neighbour tour on empty travel;
    with them a truck not yet there is as far away as its wait. Ties go to
    the shorter travel, then file order. With several cranes (or precedences), each
    crane orders its own zone of the rails this way.
    """

    name: ClassVar[str] = "nearest"
    description: ClassVar[str] = "greedy: the move that can be picked soonest next"
    capabilities: ClassVar[Capabilities] = _ANY
    stochastic: ClassVar[bool] = False

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        if problem.n_cranes > 1 or problem.precedence.size:
            return context.result(
                _zoned(problem, "greedy"),
                message="each crane its zone, greedy earliest pick",
                iterations=1,
            )
        return context.result(
            (greedy_route(problem, crane=0),), message="greedy earliest pick", iterations=1
        )


def greedy_order(problem: Problem, crane: int, nodes: Sequence[int] | np.ndarray) -> list[int]:
    """``nodes`` on crane ``crane`` from its start, next always the move it can pick
    soonest (release counted), ties to the shorter travel, then the lower node."""
    from solvers.baselines_kernels import greedy_kernel

    open_nodes = np.zeros(problem.n_nodes, np.bool_)
    open_nodes[np.asarray(nodes, np.int64)] = True
    open_nodes[0] = False
    route = greedy_kernel(
        problem.matrices[problem.matrix_of[crane]],
        problem.start_travel[crane],
        problem.service[crane],
        problem.release,
        open_nodes,
        0,
        int(problem.ready[crane]),
    )
    return [int(v) for v in route]


def greedy_route(problem: Problem, crane: int = 0) -> tuple[int, ...]:
    """The nearest-next route over every move crane ``crane`` may serve."""
    return tuple(greedy_order(problem, crane, np.flatnonzero(problem.eligible[crane])))
