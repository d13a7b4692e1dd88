"""Baselines: the terminal's current practice and a greedy nearest-next rule.

They set the bar every optimiser must clear and give warm starts. Both are
deterministic and take no time limit.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from solvers import Callback, StoppingCriterion, Tracker, finish
from yardopt.problem import Problem
from yardopt.result import Result

#: What both baselines handle (several cranes through zones).
_FLEET = frozenset({"release_times", "multi_crane", "interference", "precedence"})
_OBJECTIVES = ("tour", "makespan", "empty_travel", "makespan_waiting", "truck_waiting", "lateness")


def _result(
    name: str,
    problem: Problem,
    routes: tuple[tuple[int, ...], ...],
    started: float,
    seed: int,
    callbacks: Sequence[Callback],
    message: str,
) -> Result:
    tracker = Tracker(name, callbacks)
    tracker.offer(problem.objective_value(routes), 0)
    return finish(name, problem, routes, started, tracker, message=message, iterations=1, seed=seed)


class FCFS:
    """First come, first served: moves in truck-arrival (release) order, ties in file order.

    This is how a terminal works a train without an optimiser (Wang & Zhu 2014
    compare their ACO against it). With several cranes each works its own zone
    of the rails (:func:`solvers.fleet.zones`) in arrival order, ties by position.
    """

    name: ClassVar[str] = "fcfs"
    description: ClassVar[str] = "terminal order: by truck arrival, then file order"
    supports: ClassVar[frozenset[str]] = _FLEET
    objectives: ClassVar[tuple[str, ...]] = _OBJECTIVES
    stochastic: ClassVar[bool] = False

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion | None = None,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        started = time.perf_counter()
        if problem.n_cranes > 1 or problem.precedence.size:
            from solvers.fleet import arrival_order, respect_precedence, zones

            routes = tuple(
                tuple(respect_precedence(arrival_order(problem, nodes), problem.precedence))
                for nodes in zones(problem)
            )
            return _result(
                self.name, problem, routes, started, seed, callbacks,
                "each crane its zone, moves in release order",
            )  # fmt: skip
        nodes = np.arange(1, problem.n_nodes)
        order = nodes[np.argsort(problem.release[1:], kind="stable")]
        return _result(
            self.name,
            problem,
            (tuple(int(v) for v in order),),
            started,
            seed,
            callbacks,
            "moves in release order, ties in file order",
        )


class NearestNeighbour:
    """Greedy: next, the move whose box the crane can pick soonest.

    Without release times this is the nearest-neighbour tour on empty travel;
    with them a truck not yet there is as far away as its wait. Ties go to
    the shorter travel, then file order. With several cranes, each crane orders
    its own zone of the rails this way.
    """

    name: ClassVar[str] = "nearest"
    description: ClassVar[str] = "greedy: the move that can be picked soonest next"
    supports: ClassVar[frozenset[str]] = _FLEET
    objectives: ClassVar[tuple[str, ...]] = _OBJECTIVES
    stochastic: ClassVar[bool] = False

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion | None = None,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        started = time.perf_counter()
        if problem.n_cranes > 1 or problem.precedence.size:
            from solvers.fleet import greedy_order, respect_precedence, zones

            routes = tuple(
                tuple(respect_precedence(greedy_order(problem, k, nodes), problem.precedence))
                for k, nodes in enumerate(zones(problem))
            )
            return _result(
                self.name, problem, routes, started, seed, callbacks,
                "each crane its zone, greedy earliest pick",
            )  # fmt: skip
        route = greedy_route(problem, crane=0)
        return _result(
            self.name, problem, (route,), started, seed, callbacks, "greedy earliest pick"
        )


def greedy_route(problem: Problem, crane: int = 0, start: int = 0) -> tuple[int, ...]:
    """The nearest-next route from ``start`` over every node crane ``crane`` may serve."""
    travel, service, release = problem.travel[crane], problem.service[crane], problem.release
    open_nodes = problem.eligible[crane].copy()
    open_nodes[0] = False
    open_nodes[start] = False
    current, clock, route = start, 0, []
    while open_nodes.any():
        candidates = np.flatnonzero(open_nodes)
        hop = travel[current, candidates]
        pick = np.maximum(clock + hop, release[candidates])
        best = candidates[np.lexsort((candidates, hop, pick))[0]]
        clock = int(max(clock + travel[current, best], release[best]) + service[best])
        route.append(int(best))
        open_nodes[best] = False
        current = best
    return tuple(route)
