"""The single-crane CP-SAT model: a circuit over the move graph.

Node 0 is the crane's fixed start; the return arc is free on open paths, so the circuit
is the crane's path. Additive objectives (a tour, empty travel, the makespan without
releases) are the chosen arcs' costs: a short ant colony run gives a hint and the
subtour-elimination LP (Dantzig, Fulkerson & Johnson cuts) a bound; arcs whose reduced
cost proves they lie in no tour better than the hint are dropped (reduced-cost fixing,
Balas & Toth 1985), and the bound is handed to CP-SAT. A hint whose cost meets the
bound is optimal. Timed objectives chain pick-time variables along the chosen arcs,
which makes the makespan, truck waiting and lateness exact.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from ortools.sat.python import cp_model

from solvers.aco import AntColony
from solvers.exact.common import solve_levels, waiting_and_lateness
from solvers.exact.twins import order_twins, ordered_route, twin_groups
from yardopt.result import Result
from yardopt.solver import SolveContext
from yardopt.stop import Deadline, NoImprovement
from yardopt.timing.bounds import subtour_lp
from yardopt.timing.problem import Problem

#: Share of the time left the hint may take (at most ``hint_seconds``).
HINT_SHARE = 1 / 4
#: Share of the budget the subtour LP may take (at most ``lp_seconds``).
LP_SHARE = 1 / 6


def hint_tour(context: SolveContext, seconds: float, end: Deadline) -> tuple[int, ...] | None:
    """The warm start, or the tour of a short ant colony run on a share of the time
    left until ``end``."""
    if context.warm_start is not None:
        return tuple(int(v) for v in context.warm_start[0])
    if seconds <= 0 or end.time_left() <= 0 or AntColony.supports(context.problem) is not None:
        return None
    # the colony usually has its best tour within a few dozen iterations: stop there
    stop = context.share(HINT_SHARE, seconds, of=end) | NoImprovement(30)
    return AntColony().solve(context.sub("aco", stop)).routes[0]


def path_bounded(problem: Problem) -> bool:
    """Whether the objective is at least the path's arc costs (``cost``: travel plus
    service), so the subtour LP bounds it and its reduced costs prune arcs: additive
    objectives, and the makespan with releases (waiting is never negative)."""
    return additive(problem) or problem.objective.only("makespan")


def additive(problem: Problem) -> bool:
    objective = problem.objective
    return (
        objective.only("tour")
        or objective.only("empty_travel")
        or (objective.only("makespan") and not problem.has_release_times)
    )


#: The most arcs a model orders twins on: the order is one constraint per arc (p43's
#: 1,806 arcs, without pruning: proven in 17 s instead of open at 60 s; rbg323's 104,006:
#: no solution in 60 s instead of a proof in 16 s, both on 2 workers).
TWIN_ARCS = 10_000

#: Seconds to build the CP-SAT model per arc (measured, 2-core x86_64, OR-Tools 9.15:
#: 4.7 s for the 202,950 arcs of 450 moves with truck arrivals, the timed model; about a
#: third of that for an additive objective), with a margin.
BUILD_SECONDS_TIMED = 25e-6
BUILD_SECONDS_ADDITIVE = 8e-6


def solve_circuit(
    context: SolveContext,
    *,
    end: Deadline,
    prune: bool,
    hint_seconds: float,
    workers: int,
    linearization: int,
    lp_seconds: float,
    twins: bool = True,
) -> Result:
    problem = context.problem
    budget = max(end.time_left(), 0.0)
    n = problem.n_nodes
    cost = (
        problem.travel_matrix(0) if problem.objective.only("empty_travel") else problem.cost(0)
    ).astype(np.int64)
    if not problem.closed:
        cost[:, 0] = 0
    hint = hint_tour(context, hint_seconds, end)
    if hint is not None:
        context.offer(problem.objective_value((hint,)))
    keep = ~np.eye(n, dtype=bool)
    message = []
    groups = twin_groups(cost) if twins and additive(problem) else []
    # the model's hint: the same tour with its twins in the order the model demands
    ordered = ordered_route(hint, groups) if hint is not None else None
    lp_bound = upper = None
    if prune and hint is not None and path_bounded(problem):
        if additive(problem):
            tour = np.array([0, *hint])
            upper = int(cost[tour, np.roll(tour, -1)].sum())
        else:
            upper = int(np.ceil(problem.objective_value((hint,))[0] - 1e-6))
        lp_time = min(lp_seconds, LP_SHARE * budget)
        value, reduced, cuts = subtour_lp(cost, time_limit=lp_time, stop_at=upper)
        lp_bound = int(np.ceil(value - 1e-6))  # costs are integers
        if lp_bound >= upper:
            return context.result(
                (hint,),
                status="optimal",
                bound=(float(upper),),
                message=f"the hint's cost {upper} equals the subtour LP bound ({len(cuts)} cuts)",
                stop_reason="completed",
            )
        keep &= value + reduced <= upper + 1e-6
        assert ordered is not None  # the hint's, relabelled
        for route in (hint, ordered):
            tour = np.array([0, *route])
            keep[tour, np.roll(tour, -1)] = True
        message.append(
            f"subtour LP bound {lp_bound} ({len(cuts)} cuts); {int(keep.sum())} of "
            f"{n * (n - 1)} arcs kept by reduced costs"
        )
    n_arcs = int(keep.sum())
    building = n_arcs * (BUILD_SECONDS_ADDITIVE if additive(problem) else BUILD_SECONDS_TIMED)
    left = end.time_left()
    if hint is not None and building > left:
        # the model could not even be built in the time left: the hint is the answer
        message.append(
            f"CP-SAT not run: a model of {n_arcs:,} arcs takes about {building:.1f} s to "
            f"build, {max(left, 0.0):.1f} s were left (the hint's plan)"
        )
        why = "interrupted" if context.interrupted else "time_limit"
        return context.result((hint,), message="; ".join(message), stop_reason=why)
    if n_arcs > TWIN_ARCS:
        groups = []  # the twins' order costs more than it saves on a model this large
    model, components, extract = _circuit_model(problem, cost, keep, ordered, groups, upper)
    if groups:
        message.append(
            f"{sum(map(len, groups))} twins in {len(groups)} groups visited in index order"
        )
    outcome = solve_levels(
        model, problem.objective, components, context, end=end, workers=workers,
        extract=extract, linearization=linearization, floor=lp_bound,
    )  # fmt: skip
    candidates = [r for r in (outcome.solution, hint) if r is not None]
    outcome.check(candidates)
    route = min(candidates, key=lambda r: problem.objective_value((r,)))
    levels = len(problem.objective.levels)
    proven = outcome.all_proven(levels)
    message.append(f"CP-SAT {outcome.status_text()}, {workers} workers")
    return context.result(
        (route,),
        status="optimal" if proven and route == outcome.solution else "feasible",
        bound=outcome.bound(levels),
        message="; ".join(message),
        iterations=outcome.solutions,
        stop_reason=outcome.stop_reason(levels),
    )


def _circuit_model(
    problem: Problem,
    cost: np.ndarray,
    keep: np.ndarray,
    hint: tuple[int, ...] | None,
    groups: list[list[int]],
    upper: int | None,
) -> tuple[cp_model.CpModel, dict[str, Any], Callable[[cp_model.CpSolver], tuple[int, ...]]]:
    """The circuit over the ``keep`` arcs, the objective's components over it (the arcs'
    costs, or pick times chained along them), the twins' order (:mod:`solvers.exact.twins`),
    the hint, and how to read a route."""
    model = cp_model.CpModel()
    arcs: dict[tuple[int, int], Any] = {}
    for i, j in zip(*np.nonzero(keep), strict=True):
        arcs[int(i), int(j)] = model.NewBoolVar(f"x{i}_{j}")
    model.AddCircuit([(i, j, lit) for (i, j), lit in arcs.items()])
    if groups:
        order_twins(model, arcs, problem.n_nodes, groups)
    if additive(problem):
        name = next(iter(problem.objective.uses))
        components = {name: sum(int(cost[i, j]) * lit for (i, j), lit in arcs.items())}
    else:
        components = _timing(model, problem, arcs, upper)
    if hint is not None:
        successor = dict(zip([0, *hint], [*hint, 0], strict=True))
        for (i, j), lit in arcs.items():
            model.AddHint(lit, successor[i] == j)

    def extract(solver: cp_model.CpSolver) -> tuple[int, ...]:
        successor = {i: j for (i, j), lit in arcs.items() if solver.BooleanValue(lit)}
        route, node = [], successor[0]
        while node != 0:
            route.append(node)
            node = successor[node]
        return tuple(route)

    return model, components, extract


def _timing(
    model: cp_model.CpModel,
    problem: Problem,
    arcs: dict[tuple[int, int], Any],
    upper: int | None,
) -> dict[str, Any]:
    """Pick times chained along the chosen arcs; the components as expressions. An
    ``upper`` bound on the makespan (the hint's, for that objective alone) caps the
    times: the enforced chains' linear relaxations are that much tighter."""
    travel = problem.travel_matrix(0)
    service, release = problem.service[0], problem.release
    horizon = int(release.max() + service.sum() + travel.max(axis=0).sum() + 1)
    if upper is not None and problem.objective.only("makespan"):
        # no plan as good as the hint ends later than it
        horizon = min(horizon, upper)
    pick = [model.NewIntVar(0, 0, "t0")] + [
        model.NewIntVar(int(release[j]), horizon, f"t{j}") for j in range(1, problem.n_nodes)
    ]
    for (i, j), lit in arcs.items():
        if j == 0:
            continue
        # arriving from i, the pick can start no earlier than i's end plus the trip
        ready = int(service[i]) + int(travel[i, j])
        model.Add(pick[j] >= pick[i] + ready).OnlyEnforceIf(lit)
    makespan = model.NewIntVar(0, horizon, "makespan")
    for j in range(1, problem.n_nodes):
        model.Add(makespan >= pick[j] + int(service[j]))
    # redundant but strong: waiting is never negative, so the makespan is at least the
    # chosen arcs' cost; the LP relaxation then knows the assignment bound
    cost = problem.cost(0)
    model.Add(makespan >= sum(int(cost[i, j]) * lit for (i, j), lit in arcs.items()))
    components: dict[str, Any] = {"makespan": makespan}
    uses = problem.objective.uses
    if "empty_travel" in uses:
        components["empty_travel"] = sum(
            int(travel[i, j]) * lit for (i, j), lit in arcs.items() if j != 0
        )
    ends = [pick[j] + int(service[j]) for j in range(problem.n_nodes)]
    components.update(waiting_and_lateness(model, problem, pick, ends, horizon))
    return components
