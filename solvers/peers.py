"""External solvers run through the same protocol, for side-by-side benchmarks.

Optional (``pip install yardopt[peers]``); each says so when its package is missing:

``lkh``
    LKH-3 (Helsgaun) through ``elkai``. Its licence is non-commercial: a peer
    to compare against, never a dependency. elkai takes no time limit; it runs
    ``runs`` LKH trials.
``pyvrp``
    PyVRP (Wouda, Lan & Kool, INFORMS J. Comput. 2024) as a single-vehicle
    asymmetric TSP, stopped by its own ``MaxRuntime``.

Both take closed tours and yard problems whose objective is additive (empty travel, or
the makespan without release times), on the free-return matrix, which makes the closed
tour the crane's open path.
"""

from __future__ import annotations

import importlib.util
from typing import ClassVar

import numpy as np

from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import Problem

#: Seconds PyVRP runs when the caller sets no time limit (its search never ends).
DEFAULT_TIME_LIMIT = 10.0
#: Additive objectives only: a peer sees one matrix.
_PEER = Capabilities(components=frozenset({"tour", "empty_travel", "makespan"}))


def _matrix(problem: Problem) -> np.ndarray:
    if problem.objective.only("empty_travel"):
        matrix = problem.travel_matrix(0)
        if not problem.closed:
            matrix[:, 0] = 0
        return matrix
    return np.asarray(problem.cost(0))


class _Peer(SolverBase):
    package: ClassVar[str] = ""

    @classmethod
    def supports(cls, problem: Problem) -> str | None:
        if importlib.util.find_spec(cls.package) is None:
            return f"{cls.name} needs {cls.package}: pip install 'yardopt[peers]'"
        reason = cls.capabilities.reason(cls.name, problem)
        if reason is None and problem.objective.only("makespan") and problem.has_release_times:
            reason = f"{cls.name} sees one matrix: no release times"
        return reason


class Lkh(_Peer):
    """``lkh``: LKH-3 via elkai (non-commercial licence; a benchmark peer only)."""

    name: ClassVar[str] = "lkh"
    package: ClassVar[str] = "elkai"
    description: ClassVar[str] = "LKH-3 via elkai (peer; non-commercial licence; no time limit)"
    capabilities: ClassVar[Capabilities] = _PEER
    stochastic: ClassVar[bool] = False

    def __init__(self, runs: int = 10) -> None:
        self.runs = runs

    def solve(self, context: SolveContext) -> Result:
        import elkai  # optional (yardopt[peers]): supports() says when it is missing

        tour = elkai.DistanceMatrix(_matrix(context.problem).tolist()).solve_tsp(runs=self.runs)
        start = tour.index(0)
        ordered = tour[start:-1] + tour[:start] if tour[-1] == tour[0] else tour
        return context.result(
            (tuple(int(v) for v in ordered if v != 0),),
            message=f"elkai, {self.runs} LKH runs (non-commercial licence)",
            iterations=1,
            stop_reason="completed",
        )


class PyVrp(_Peer):
    """``pyvrp``: PyVRP's hybrid genetic search on a one-vehicle asymmetric TSP."""

    name: ClassVar[str] = "pyvrp"
    package: ClassVar[str] = "pyvrp"
    description: ClassVar[str] = "PyVRP hybrid genetic search (peer), one vehicle"
    capabilities: ClassVar[Capabilities] = _PEER
    stochastic: ClassVar[bool] = True

    def solve(self, context: SolveContext) -> Result:
        # optional (yardopt[peers]): supports() says when it is missing
        from pyvrp import Model
        from pyvrp.stop import MaxRuntime

        matrix = _matrix(context.problem)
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
        # PyVRP keeps its own clock: it gets the context's time left
        outcome = model.solve(
            stop=MaxRuntime(context.seconds_left(DEFAULT_TIME_LIMIT, at_least=0.01)),
            seed=context.seed,
            display=False,
        )
        # a client activity's idx counts clients from 0; node 0 is the one depot
        visits = [a.idx + 1 for a in outcome.best.routes()[0] if a.is_client()]
        return context.result(
            (tuple(int(v) for v in visits),),
            message=f"PyVRP, {outcome.num_iterations} iterations",
            iterations=int(outcome.num_iterations),
            stop_reason="time_limit",
        )
