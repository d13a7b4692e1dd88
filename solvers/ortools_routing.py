"""OR-Tools routing: the only module that imports ``ortools.constraint_solver``.

One vehicle per crane, all starting and ending at node 0 (each crane's row 0
is its own start; returning is free on open yard paths). Arc costs are
registered as matrices, not Python callbacks (called millions of times).
With release times a "time" dimension carries pick times: transit ``i -> j``
is ``service[i] + travel[i, j]``, the crane may wait (slack), and the
makespan is the dimension's global span. Truck waiting in the objective is a
soft upper bound at each truck's arrival.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2

from solvers import Callback, StoppingCriterion, Tracker, finish
from yardopt.errors import UnsupportedProblem
from yardopt.problem import Problem
from yardopt.result import Result

#: OR-Tools' search status -> yardopt status. The status enum moved to
#: ``routing_enums_pb2.RoutingSearchStatus`` in OR-Tools 9.12.
_STATUS = {
    "ROUTING_OPTIMAL": "optimal",
    "ROUTING_SUCCESS": "feasible",
    "ROUTING_PARTIAL_SUCCESS_LOCAL_OPTIMUM_NOT_REACHED": "feasible",
    "ROUTING_INFEASIBLE": "infeasible",
}
#: Seconds used when the caller sets no time limit (guided local search never ends).
DEFAULT_TIME_LIMIT = 10.0


def _enum(group: Any, name: str) -> int:
    return int(getattr(group, name.upper()))


class OrToolsRouting:
    """The ``ortools`` solver: OR-Tools routing, guided local search by default.

    With several cranes on the rails each crane is a vehicle; OR-Tools sees
    no interference, and the plan it returns is then timed (repaired) by the
    non-crossing dispatch of :mod:`yardopt.interference`, as is every
    solution its callback reports. Precedences become constraints between the
    time dimension's cumuls.

    Parameters
    ----------
    first_solution
        A ``FirstSolutionStrategy`` name, e.g. ``path_cheapest_arc``.
    metaheuristic
        A ``LocalSearchMetaheuristic`` name, e.g. ``guided_local_search``.
    """

    name: ClassVar[str] = "ortools"
    description: ClassVar[str] = "OR-Tools routing (guided local search), time windows"
    supports: ClassVar[frozenset[str]] = frozenset(
        {"release_times", "multi_crane", "interference", "precedence", "warm_start"}
    )
    stochastic: ClassVar[bool] = False

    def __init__(
        self, first_solution: str = "path_cheapest_arc", metaheuristic: str = "guided_local_search"
    ) -> None:
        try:
            self.first_solution = _enum(routing_enums_pb2.FirstSolutionStrategy, first_solution)
            self.metaheuristic = _enum(routing_enums_pb2.LocalSearchMetaheuristic, metaheuristic)
        except AttributeError as err:
            raise UnsupportedProblem(f"ortools: unknown strategy {err.args[0]}") from None
        self.strategy = f"{first_solution} + {metaheuristic}"

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        started = time.perf_counter()
        n, k = problem.n_nodes, problem.n_cranes
        manager = pywrapcp.RoutingIndexManager(n, k, 0)
        routing = pywrapcp.RoutingModel(manager)
        arc = problem.travel if problem.objective == "empty_travel" else None
        for crane in range(k):
            matrix = np.asarray(problem.cost(crane) if arc is None else arc[crane]).copy()
            if not problem.closed:
                matrix[:, 0] = 0
            index = routing.RegisterTransitMatrix(matrix.astype(np.int64).tolist())
            routing.SetArcCostEvaluatorOfVehicle(index, crane)
        timed = (
            problem.has_release_times
            or k > 1
            or problem.objective == "makespan_waiting"
            or problem.precedence.size > 0
        )
        if timed and (problem.objective != "empty_travel" or problem.precedence.size):
            self._time_dimension(problem, manager, routing)
        for node in range(1, n):
            allowed = [c for c in range(k) if problem.eligible[c, node]]
            if len(allowed) < k:
                # SetAllowedVehiclesForIndex's span argument does not bind in 9.15: remove
                # the other vehicles from the node's vehicle variable instead
                barred = [c for c in range(k) if c not in allowed]
                routing.VehicleVar(manager.NodeToIndex(node)).RemoveValues(barred)
        params = pywrapcp.DefaultRoutingSearchParameters()
        params.first_solution_strategy = self.first_solution
        params.local_search_metaheuristic = self.metaheuristic
        left = stop.time_left()
        params.time_limit.FromMilliseconds(
            int(1000 * (DEFAULT_TIME_LIMIT if left is None else max(left, 0.01)))
        )
        tracker = Tracker(self.name, callbacks)
        interrupted = [False]
        found = [0]

        def on_solution() -> None:
            # record yardopt's objective of the routes, not OR-Tools' (arcs plus span)
            found[0] += 1
            current = []
            for crane in range(k):
                index, route = routing.Start(crane), []
                index = routing.NextVar(index).Value()
                while not routing.IsEnd(index):
                    route.append(manager.IndexToNode(index))
                    index = routing.NextVar(index).Value()
                current.append(route)
            tracker.offer(float(problem.objective_value(current)), found[0])
            if interrupted[0]:
                routing.solver().FinishCurrentSearch()

        routing.AddAtSolutionCallback(on_solution)
        previous = signal.getsignal(signal.SIGINT)

        def on_interrupt(signum: int, frame: Any) -> None:
            interrupted[0] = True

        in_main = _in_main_thread()
        if in_main:
            signal.signal(signal.SIGINT, on_interrupt)
        if warm_start is None and (k > 1 or problem.precedence.size):
            # with precedences and crane ranges the first-solution heuristics can
            # fail; start from the zones-and-arrival plan instead
            from solvers.baselines import FCFS

            warm_start = FCFS().solve(problem).routes
        try:
            if warm_start is not None:
                routing.CloseModelWithParameters(params)
                initial = routing.ReadAssignmentFromRoutes(
                    [[manager.NodeToIndex(v) for v in route] for route in warm_start], True
                )
                solution = routing.SolveFromAssignmentWithParameters(initial, params)
            else:
                solution = routing.SolveWithParameters(params)
        finally:
            if in_main:
                signal.signal(signal.SIGINT, previous)
        status_name = routing_enums_pb2.RoutingSearchStatus.Value.Name(routing.status())
        if solution is None:
            if warm_start is not None:
                routes = tuple(tuple(int(v) for v in r) for r in warm_start)
            else:
                raise UnsupportedProblem(f"ortools found no solution ({status_name})")
        else:
            routes = self._routes(problem, manager, routing, solution)
        if warm_start is not None:  # never worse than the planner's order
            start_routes = tuple(tuple(int(v) for v in r) for r in warm_start)
            if problem.objective_value(start_routes) < problem.objective_value(routes):
                routes = start_routes
        reason = "interrupted" if interrupted[0] else "time_limit"
        return finish(
            self.name,
            problem,
            routes,
            started,
            tracker,
            status=_STATUS.get(status_name, "feasible"),
            stop_reason=reason,
            message=f"{self.strategy}; {status_name}",
            iterations=found[0],
            seed=seed,
        )

    @staticmethod
    def _time_dimension(problem: Problem, manager: Any, routing: Any) -> None:
        horizon = int(
            problem.release.max()
            + sum(
                problem.service[c].sum() + problem.travel[c].max(axis=0).sum()
                for c in range(problem.n_cranes)
            )
            + 1
        )
        indices = []
        for crane in range(problem.n_cranes):
            transit = (
                np.asarray(problem.travel[crane]) + np.asarray(problem.service[crane])[:, None]
            )
            if not problem.closed:
                transit[:, 0] = problem.service[crane]
            indices.append(routing.RegisterTransitMatrix(transit.astype(np.int64).tolist()))
        routing.AddDimensionWithVehicleTransits(indices, horizon, horizon, True, "time")
        dimension = routing.GetDimensionOrDie("time")
        for node in range(1, problem.n_nodes):
            index = manager.NodeToIndex(node)
            dimension.CumulVar(index).SetMin(int(problem.release[node]))
            role = int(problem.truck_moves[node])
            if problem.objective == "makespan_waiting" and role:
                # waiting = pick - release (delivering) or drop - release (collecting)
                bound = int(problem.release[node]) - (
                    int(problem.service[0, node]) if role == 2 else 0
                )
                dimension.SetCumulVarSoftUpperBound(
                    index, max(bound, 0), max(1, round(problem.waiting_weight))
                )
        service = problem.service.min(axis=0)
        for first, second in problem.precedence.tolist():
            routing.solver().Add(
                dimension.CumulVar(manager.NodeToIndex(second))
                >= dimension.CumulVar(manager.NodeToIndex(first)) + int(service[first])
            )
        if problem.objective != "empty_travel":
            dimension.SetGlobalSpanCostCoefficient(1)

    @staticmethod
    def _routes(
        problem: Problem, manager: Any, routing: Any, solution: Any
    ) -> tuple[tuple[int, ...], ...]:
        routes = []
        for crane in range(problem.n_cranes):
            index = routing.Start(crane)
            route = []
            index = solution.Value(routing.NextVar(index))
            while not routing.IsEnd(index):
                route.append(manager.IndexToNode(index))
                index = solution.Value(routing.NextVar(index))
            routes.append(tuple(int(v) for v in route))
        return tuple(routes)


def _in_main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()
