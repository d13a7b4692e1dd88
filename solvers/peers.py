"""External solvers run through the same protocol, for side-by-side benchmarks.

Optional (``pip install yardopt[peers]``) and registered only when importable:

``lkh``
    LKH-3 (Helsgaun) through ``elkai``. Its licence is non-commercial: a peer
    to compare against, never a dependency. elkai takes no time limit; it runs
    ``runs`` LKH trials.
``pyvrp``
    PyVRP (Wouda, Lan & Kool, INFORMS J. Comput. 2024) as a single-vehicle
    asymmetric TSP, stopped by its own ``MaxRuntime``.

Both take closed tours and yard problems without release times (on the free-return
matrix, which makes the closed tour the crane's open path).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from solvers import Callback, StoppingCriterion, Tracker, finish
from yardopt.problem import Problem
from yardopt.result import Result


def _matrix(problem: Problem) -> np.ndarray:
    if problem.objective == "empty_travel":
        matrix = np.asarray(problem.travel[0]).copy()
        if not problem.closed:
            matrix[:, 0] = 0
        return matrix
    return np.asarray(problem.cost(0))


def _result(
    name: str,
    problem: Problem,
    route: Sequence[int],
    started: float,
    seed: int,
    message: str,
    callbacks: Sequence[Callback],
    reason: str,
) -> Result:
    routes = (tuple(int(v) for v in route),)
    tracker = Tracker(name, callbacks)
    tracker.offer(problem.objective_value(routes), 1)
    return finish(
        name,
        problem,
        routes,
        started,
        tracker,
        stop_reason=reason,
        message=message,
        iterations=1,
        seed=seed,
    )


class Lkh:
    """``lkh``: LKH-3 via elkai (non-commercial licence; a benchmark peer only)."""

    name: ClassVar[str] = "lkh"
    description: ClassVar[str] = "LKH-3 via elkai (peer; non-commercial licence; no time limit)"
    supports: ClassVar[frozenset[str]] = frozenset()
    stochastic: ClassVar[bool] = False

    def __init__(self, runs: int = 10) -> None:
        self.runs = runs

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        import elkai

        started = time.perf_counter()
        tour = elkai.DistanceMatrix(_matrix(problem).tolist()).solve_tsp(runs=self.runs)
        start = tour.index(0)
        ordered = tour[start:-1] + tour[:start] if tour[-1] == tour[0] else tour
        return _result(
            self.name,
            problem,
            [v for v in ordered if v != 0],
            started,
            seed,
            f"elkai, {self.runs} LKH runs (non-commercial licence)",
            callbacks,
            "completed",
        )


class PyVrp:
    """``pyvrp``: PyVRP's hybrid genetic search on a one-vehicle asymmetric TSP."""

    name: ClassVar[str] = "pyvrp"
    description: ClassVar[str] = "PyVRP hybrid genetic search (peer), one vehicle"
    supports: ClassVar[frozenset[str]] = frozenset()
    stochastic: ClassVar[bool] = True

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        from pyvrp import Model
        from pyvrp.stop import MaxRuntime

        started = time.perf_counter()
        matrix = _matrix(problem)
        n = matrix.shape[0]
        model = Model()
        places = [model.add_location(x=0, y=0) for _ in range(n)]
        depot = model.add_depot(places[0])
        for place in places[1:]:
            model.add_client(place)
        model.add_vehicle_type(1, start_depot=depot, end_depot=depot)
        for i in range(n):
            for j in range(n):
                if i != j:
                    model.add_edge(places[i], places[j], distance=int(matrix[i, j]))
        left = stop.time_left()
        outcome = model.solve(
            stop=MaxRuntime(10.0 if left is None else max(left, 0.01)), seed=seed, display=False
        )
        # a client activity's idx counts clients from 0; node 0 is the one depot
        visits = [a.idx + 1 for a in outcome.best.routes()[0] if a.is_client()]
        return _result(
            self.name,
            problem,
            visits,
            started,
            seed,
            f"PyVRP, {outcome.num_iterations} iterations",
            callbacks,
            "time_limit",
        )
