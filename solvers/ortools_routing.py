"""OR-Tools routing: the only module that imports ``ortools.constraint_solver``.

One vehicle per crane, all starting and ending at node 0 (each crane's row 0 is its
own start; returning is free on open yard paths). Arc costs are registered as
matrices, not Python callbacks (called millions of times). A "time" dimension carries
pick times when the objective needs them: transit ``i -> j`` is
``service[i] + travel[i, j]``, the crane may wait (slack). The objective's components
map onto OR-Tools' own: empty travel and tours are arc costs, the makespan is the
dimension's global span, truck waiting and lateness are soft upper bounds on the
cumuls (at the truck's arrival, at the due time less the move's service).

OR-Tools minimises one number: the levels of a lexicographic objective are weighted
:data:`LEVEL_BASE` apart, so an earlier level dominates in practice but not in
principle. Every plan is re-costed on the problem's own levels, and with several cranes
timed by the non-crossing dispatch (OR-Tools sees no interference). An iteration is a
solution found.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2

from solvers.dispatch import zoned
from yardopt.errors import UnsupportedProblem
from yardopt.result import Result, Status
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import NO_DUE, Problem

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
#: Weight ratio between consecutive levels of a lexicographic objective.
LEVEL_BASE = 100
#: Scale of fractional component weights (OR-Tools takes integer costs).
WEIGHT_SCALE = 100
#: Largest cranes x nodes^2 registered: each crane's two matrices go to OR-Tools as
#: Python lists (36 bytes an entry: 2,000 moves on 4 cranes is 1.2 GB of them).
MAX_MATRIX_ENTRIES = 2.5e7


def _enum(group: Any, name: str) -> int:
    return int(getattr(group, name.upper()))


class OrToolsRouting(SolverBase):
    """The ``ortools`` solver: OR-Tools routing, guided local search by default.

    Parameters
    ----------
    first_solution
        A ``FirstSolutionStrategy`` name, e.g. ``path_cheapest_arc``.
    metaheuristic
        A ``LocalSearchMetaheuristic`` name, e.g. ``guided_local_search``.
    """

    name: ClassVar[str] = "ortools"
    description: ClassVar[str] = "OR-Tools routing (guided local search), time windows"
    capabilities: ClassVar[Capabilities] = Capabilities(
        several_cranes=True,
        release_times=True,
        precedence=True,
        lexicographic=True,
        warm_start=True,
        held_cranes=True,
    )
    stochastic: ClassVar[bool] = False

    @classmethod
    def supports(cls, problem: Problem) -> str | None:
        reason = cls.capabilities.reason(cls.name, problem)
        if reason is None and problem.n_nodes**2 * problem.n_cranes > MAX_MATRIX_ENTRIES:
            reason = (
                f"ortools: {problem.n_moves} moves on {problem.n_cranes} crane(s) means "
                f"{problem.n_cranes} x {problem.n_nodes}^2 x 2 Python integers to register "
                f"(more than {MAX_MATRIX_ENTRIES:,.0f} x 2); use fleet (or aco for one crane)"
            )
        return reason

    def __init__(
        self, first_solution: str = "path_cheapest_arc", metaheuristic: str = "guided_local_search"
    ) -> None:
        try:
            self.first_solution = _enum(routing_enums_pb2.FirstSolutionStrategy, first_solution)
            self.metaheuristic = _enum(routing_enums_pb2.LocalSearchMetaheuristic, metaheuristic)
        except AttributeError as err:
            raise UnsupportedProblem(f"ortools: unknown strategy {err.args[0]}") from None
        self.strategy = f"{first_solution} + {metaheuristic}"

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        n, k = problem.n_nodes, problem.n_cranes
        manager = pywrapcp.RoutingIndexManager(n, k, 0)
        routing = pywrapcp.RoutingModel(manager)
        weights = _component_weights(problem)
        for crane in range(k):
            arc = np.zeros((n, n), np.int64)
            if "tour" in weights:
                arc += weights["tour"] * np.asarray(problem.cost(crane), np.int64)
            travel = problem.travel_matrix(crane)
            if not problem.closed:
                travel[:, 0] = 0
            # empty travel, if the objective does not weigh it, still guides the search
            arc += weights.get("empty_travel", 1) * travel
            index = routing.RegisterTransitMatrix(arc.tolist())
            routing.SetArcCostEvaluatorOfVehicle(index, crane)
        timed = problem.timed or k > 1 or problem.precedence.size > 0
        if timed and "tour" not in weights:
            self._time_dimension(problem, manager, routing, weights)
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
        params.time_limit.FromMilliseconds(
            int(1000 * context.seconds_left(DEFAULT_TIME_LIMIT, at_least=0.01))
        )
        found = [0]
        best: list[tuple[tuple[int, ...], ...]] = []

        def current_routes() -> list[list[int]]:
            out = []
            for crane in range(k):
                index, route = routing.Start(crane), []
                index = routing.NextVar(index).Value()
                while not routing.IsEnd(index):
                    route.append(manager.IndexToNode(index))
                    index = routing.NextVar(index).Value()
                out.append(route)
            return out

        def on_solution() -> None:
            # record yardopt's objective of the routes, not OR-Tools' weighted sum
            found[0] += 1
            routes = current_routes()
            if context.offer(problem.objective_value(routes), found[0]):
                # OR-Tools keeps the best of its own weighted sum; we keep ours
                best[:] = [tuple(tuple(r) for r in routes)]
            if context.stopped(found[0]):
                routing.solver().FinishCurrentSearch()

        routing.AddAtSolutionCallback(on_solution)
        # Ctrl-C between solutions: OR-Tools asks this limit as it searches
        routing.AddSearchMonitor(routing.solver().CustomLimit(lambda: context.interrupted))
        start = context.warm_start
        if start is None and (k > 1 or problem.precedence.size):
            # with precedences and crane ranges the first-solution heuristics can
            # fail; start from the zones-and-arrival plan instead
            start = zoned(problem, "arrival")
        if start is not None:
            routing.CloseModelWithParameters(params)
            initial = routing.ReadAssignmentFromRoutes(
                [[manager.NodeToIndex(v) for v in route] for route in start], True
            )
            solution = routing.SolveFromAssignmentWithParameters(initial, params)
        else:
            solution = routing.SolveWithParameters(params)
        status_name = routing_enums_pb2.RoutingSearchStatus.Value.Name(routing.status())
        if solution is None:
            if start is None:
                raise UnsupportedProblem(f"ortools found no solution ({status_name})")
            routes = tuple(tuple(int(v) for v in r) for r in start)
        else:
            routes = self._routes(problem, manager, routing, solution)
        for other in (*best, *([start] if start is not None else [])):
            if problem.objective_value(other) < problem.objective_value(routes):
                routes = tuple(tuple(int(v) for v in r) for r in other)
        status: Status = "infeasible" if _STATUS.get(status_name) == "infeasible" else "feasible"
        return context.result(
            routes,
            status=status,  # OR-Tools' "optimal" is for its own weighted sum
            message=f"{self.strategy}; {status_name}",
            iterations=found[0],
            # OR-Tools' own time limit ends it unless a criterion of ours did first
            stop_reason=None if context.stop_reason != "completed" else "time_limit",
        )

    @staticmethod
    def _time_dimension(
        problem: Problem, manager: Any, routing: Any, weights: dict[str, int]
    ) -> None:
        horizon = int(
            max(problem.release.max(), problem.ready.max())
            + sum(
                problem.service[c].sum() + problem.travel_matrix(c).max(axis=0).sum()
                for c in range(problem.n_cranes)
            )
            + 1
        )
        indices = []
        for crane in range(problem.n_cranes):
            transit = problem.travel_matrix(crane) + problem.service[crane][:, None]
            if not problem.closed:
                transit[:, 0] = problem.service[crane]
            indices.append(routing.RegisterTransitMatrix(transit.tolist()))
        routing.AddDimensionWithVehicleTransits(indices, horizon, horizon, True, "time")
        dimension = routing.GetDimensionOrDie("time")
        for crane in range(problem.n_cranes):  # busy when the plan begins (re-planning)
            dimension.CumulVar(routing.Start(crane)).SetMin(int(problem.ready[crane]))
        service = problem.service.min(axis=0)
        for node in range(1, problem.n_nodes):
            index = manager.NodeToIndex(node)
            dimension.CumulVar(index).SetMin(int(problem.release[node]))
            role = int(problem.truck_moves[node])
            if "truck_waiting" in weights and role:
                # waiting = pick - arrival (delivering) or drop - arrival (collecting)
                bound = int(problem.truck_arrival[node]) - (int(service[node]) if role == 2 else 0)
                dimension.SetCumulVarSoftUpperBound(index, max(bound, 0), weights["truck_waiting"])
            if "lateness" in weights and problem.due[node] < NO_DUE:
                latest = int(problem.due[node]) - int(service[node])
                dimension.SetCumulVarSoftUpperBound(index, max(latest, 0), weights["lateness"])
        for first, second in problem.precedence.tolist():
            routing.solver().Add(
                dimension.CumulVar(manager.NodeToIndex(second))
                >= dimension.CumulVar(manager.NodeToIndex(first)) + int(service[first])
            )
        if "makespan" in weights:
            dimension.SetGlobalSpanCostCoefficient(weights["makespan"])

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


def _component_weights(problem: Problem) -> dict[str, int]:
    """Integer OR-Tools weight of each component: its level's rank as a power of
    :data:`LEVEL_BASE`, times its own weight (scaled to an integer)."""
    levels = problem.objective.levels
    fractional = any(not float(w).is_integer() for level in levels for _, w in level)
    scale = WEIGHT_SCALE if fractional else 1
    out = {}
    for rank, level in enumerate(levels):
        factor = LEVEL_BASE ** (len(levels) - 1 - rank)
        for component, weight in level:
            out[component] = max(1, round(scale * weight)) * factor
    return out
