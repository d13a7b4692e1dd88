"""The several-crane CP-SAT model: assignment, sequence, timing and non-crossing in one.

Per crane an optional circuit from its start over the moves it takes; start times
chained along the chosen arcs; precedences; and for every pair of moves whose bodies
would come too close on two cranes, a disjunction "one ends, and both cranes clear,
before the other starts" with the travel-dependent clearance time of
:mod:`yardopt.timing.interference` (the formulation of Guo, Cheng, Wang & Boysen 2018, IJPR
56(16)). These are necessary conditions for non-crossing trajectories, so the model's
optimum is a lower bound; its plan, dispatched in its start-time order and realised by
the same dispatch the evaluator uses, is proven optimal when its realised cost meets
that bound. A short ``fleet`` run gives the hint.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import numpy as np
from ortools.sat.python import cp_model

from solvers.exact.common import solve_levels, waiting_and_lateness
from yardopt.errors import UnsupportedProblem
from yardopt.result import Result
from yardopt.solver import SolveContext
from yardopt.timing.interference_kernels import clearance, ticks
from yardopt.timing.problem import Problem


def _hint(context: SolveContext, seconds: float, budget: float) -> Any:
    if context.warm_start is not None:
        return context.warm_start
    if seconds <= 0:
        return None
    from solvers.fleet import Fleet
    from yardopt.stop import MaxRuntime, NoImprovement

    quick = MaxRuntime(min(seconds, budget / 4)) | NoImprovement(50_000)
    quick.start()
    sub = SolveContext(context.problem, "fleet", quick, seed=context.seed)
    sub.interrupted = context.interrupted
    return Fleet().solve(sub).routes


def solve_fleet_model(
    context: SolveContext, *, budget: float, hint_seconds: float, workers: int
) -> Result:
    problem = context.problem
    started = time.perf_counter()
    if problem.rails is None:
        raise UnsupportedProblem("exact: several cranes need rails to be timed on")
    hint = _hint(context, hint_seconds, budget)
    if hint is not None:
        context.offer(problem.objective_value(hint))
    rails = problem.rails
    k, n = problem.n_cranes, problem.n_nodes
    travel, service, release = problem.travel, problem.service, problem.release
    pick, drop = problem.pick_x, problem.drop_x
    lo, hi = np.minimum(pick, drop), np.maximum(pick, drop)
    eligible = problem.eligible

    def clear(u: int, i: int, w: int, j: int) -> int:
        d = clearance(u, w, drop[i], lo[i], hi[i], pick[j], lo[j], hi[j], rails.safety)
        return -1 if d < 0 else int(ticks(d, rails.speed))

    pairs = []
    worst = 0
    for i in range(1, n):
        for j in range(i + 1, n):
            for u in range(k):
                for w in range(k):
                    if u == w or not (eligible[u, i] and eligible[w, j]):
                        continue
                    first, second = clear(u, i, w, j), clear(w, j, u, i)
                    if first >= 0:
                        pairs.append((i, j, u, w, first, second))
                        worst = max(worst, first, second)
    longest = service.max(axis=0)[1:] + travel.max(axis=(0, 1))[1:]
    horizon = int(release.max() + longest.sum() + worst * (n - 1) + 1)
    objective = problem.objective
    if (
        hint is not None
        and objective.levels[0]
        and set(objective.uses)
        <= {
            "makespan",
            "truck_waiting",
        }
        and not objective.lexicographic
        and ("makespan", 1.0) in objective.levels[0]
    ):
        # waiting is never negative: no better plan ends later than the hint's objective
        horizon = min(horizon, int(np.ceil(problem.objective_value(hint)[0])))
    model = cp_model.CpModel()
    begin = [model.NewIntVar(0, 0, "s0")] + [
        model.NewIntVar(int(release[j]), horizon, f"s{j}") for j in range(1, n)
    ]
    finish_at = [model.NewIntVar(0, 0, "e0")] + [
        model.NewIntVar(0, horizon, f"e{j}") for j in range(1, n)
    ]
    takes: dict[tuple[int, int], Any] = {}
    arcs: dict[tuple[int, int, int], Any] = {}
    makespan = model.NewIntVar(0, horizon, "makespan")
    for c in range(k):
        nodes = [j for j in range(1, n) if eligible[c, j]]
        idle = model.NewBoolVar(f"idle{c}")
        circuit = [(0, 0, idle)]
        for j in nodes:
            takes[c, j] = model.NewBoolVar(f"a{c}_{j}")
            circuit.append((j, j, takes[c, j].Not()))
            model.AddImplication(takes[c, j], idle.Not())
            model.Add(finish_at[j] == begin[j] + int(service[c, j])).OnlyEnforceIf(takes[c, j])
            # the crane's start may still be in the way of the others' moves
            for u in range(k):
                if u != c:
                    x0 = rails.start_x[u]
                    d = clearance(u, c, x0, x0, x0, pick[j], lo[j], hi[j], rails.safety)
                    if d >= 0:
                        model.Add(begin[j] >= int(ticks(d, rails.speed))).OnlyEnforceIf(takes[c, j])
        model.AddBoolOr([idle, *[takes[c, j] for j in nodes]])
        for i in [0, *nodes]:
            for j in [0, *nodes]:
                if i == j:
                    continue
                lit = model.NewBoolVar(f"x{c}_{i}_{j}")
                arcs[c, i, j] = lit
                circuit.append((i, j, lit))
                if j:
                    gap = int(travel[c, i, j])
                    model.Add(begin[j] >= finish_at[i] + gap).OnlyEnforceIf(lit)
        model.AddCircuit(circuit)
        # redundant: a crane's chosen arcs and services fit before the makespan
        model.Add(
            makespan
            >= sum(
                (int(travel[c, i, j]) + int(service[c, j])) * lit
                for (cc, i, j), lit in arcs.items()
                if cc == c and j
            )
        )
    for j in range(1, n):
        model.AddExactlyOne([takes[c, j] for c in range(k) if (c, j) in takes])
        model.Add(makespan >= finish_at[j])
    for first, second in problem.precedence.tolist():
        model.Add(begin[second] >= finish_at[first])
    order_of: dict[tuple[int, int], Any] = {}
    for i, j, u, w, first, second in pairs:
        if (i, j) not in order_of:
            order_of[i, j] = model.NewBoolVar(f"b{i}_{j}")
        before = order_of[i, j]
        both = [takes[u, i], takes[w, j]]
        model.Add(begin[j] >= finish_at[i] + first).OnlyEnforceIf([before, *both])
        model.Add(begin[i] >= finish_at[j] + second).OnlyEnforceIf([before.Not(), *both])
    _redundant(model, problem, begin, finish_at, takes, pairs)
    components = _components(model, problem, begin, finish_at, makespan, arcs, horizon)
    if hint is not None:
        _add_hint(model, problem, hint, takes, arcs, begin)

    def extract(solver: cp_model.CpSolver) -> tuple[tuple[tuple[int, ...], ...], tuple[int, ...]]:
        routes = []
        for c in range(k):
            successor = {i: j for (cc, i, j), lit in arcs.items()
                         if cc == c and solver.BooleanValue(lit)}  # fmt: skip
            route, node = [], successor.get(0, 0)
            while node != 0:
                route.append(node)
                node = successor[node]
            routes.append(tuple(route))
        times = [(solver.Value(begin[j]), solver.Value(finish_at[j]), j) for j in range(1, n)]
        return tuple(routes), tuple(j for _, _, j in sorted(times))

    left = budget - (time.perf_counter() - started)
    outcome = solve_levels(
        model, objective, components, context, budget=left, workers=workers, extract=extract,
        relaxed=True,
    )  # fmt: skip
    if outcome.infeasible:
        raise UnsupportedProblem("exact: the model is infeasible")
    message = [
        f"CP-SAT {'/'.join(outcome.statuses) or 'not run'}, {len(pairs)} crane-pair "
        f"conflicts, {workers} workers"
    ]
    candidates = []
    if outcome.solution is not None:
        candidates.append(outcome.solution)
    if hint is not None:
        candidates.append((tuple(tuple(r) for r in hint), None))
    if not candidates:
        raise UnsupportedProblem(
            f"exact: no solution within the time limit ({', '.join(outcome.statuses)})"
        )
    scored = [(problem.objective_value(r, o), i) for i, (r, o) in enumerate(candidates)]
    value, chosen = min(scored)
    context.offer(value, outcome.solutions)  # the realised plan's cost
    routes, order = candidates[chosen]
    levels = len(objective.levels)
    bound = None
    if outcome.bounds and outcome.bounds[0] is not None:
        known = [b if b is not None else 0.0 for b in outcome.bounds]
        bound = tuple(known + [0.0] * (levels - len(known)))
    all_proven = len(outcome.proven) == levels and all(outcome.proven)
    proven = (
        all_proven
        and bound is not None
        and all(v <= b + 1e-9 for v, b in zip(value, bound, strict=True))
    )
    if all_proven and not proven:
        message.append(f"the model's optimum {bound} needs {tuple(value)} once realised")
    return context.result(
        routes,
        status="optimal" if proven else "feasible",
        bound=bound,
        order=order,
        message="; ".join(message),
        iterations=outcome.solutions,
        stop_reason="interrupted"
        if outcome.interrupted
        else ("completed" if all_proven else "time_limit"),
    )


def _redundant(
    model: Any, problem: Problem, begin: Any, finish_at: Any, takes: Any, pairs: Any
) -> None:
    """Implied constraints that make the search and its bound stronger: each crane
    does one move at a time; at most K moves at once; and moves that conflict on
    every pair of cranes form cliques that never overlap (edge finding on them)."""
    import networkx as nx

    n, k = problem.n_nodes, problem.n_cranes
    service = problem.service
    eligible = problem.eligible
    intervals = []
    for j in range(1, n):
        able = [c for c in range(k) if (c, j) in takes]
        low, high = int(min(service[c, j] for c in able)), int(max(service[c, j] for c in able))
        size = model.NewIntVar(low, high, f"p{j}")
        intervals.append(model.NewIntervalVar(begin[j], size, finish_at[j], f"iv{j}"))
    for c in range(k):
        own = [
            model.NewOptionalIntervalVar(
                begin[j], int(service[c, j]), finish_at[j], takes[c, j], f"iv{c}_{j}"
            )
            for j in range(1, n)
            if (c, j) in takes
        ]
        model.AddNoOverlap(own)
    model.AddCumulative(intervals, [1] * len(intervals), k)
    conflicting: dict[tuple[int, int], int] = {}
    for i, j, _, _, _, _ in pairs:
        conflicting[i, j] = conflicting.get((i, j), 0) + 1
    graph = nx.Graph()
    for (i, j), count in conflicting.items():
        both = sum(
            1 for u in range(k) for w in range(k)
            if u != w and eligible[u, i] and eligible[w, j]
        )  # fmt: skip
        if count == both:  # on any two cranes these two moves conflict
            graph.add_edge(i, j)
    for added, clique in enumerate(nx.find_cliques(graph)):
        if added >= 500:
            break
        if len(clique) > 1:
            model.AddNoOverlap([intervals[j - 1] for j in clique])


def _components(
    model: Any, problem: Problem, begin: Any, finish_at: Any, makespan: Any, arcs: Any, horizon: int
) -> dict[str, Any]:
    """The plan components over the model's variables."""
    out: dict[str, Any] = {"makespan": makespan}
    uses = problem.objective.uses
    if "empty_travel" in uses:
        travel = problem.travel
        out["empty_travel"] = sum(
            int(travel[c, i, j]) * lit for (c, i, j), lit in arcs.items() if j
        )
    out.update(waiting_and_lateness(model, problem, begin, finish_at, horizon))
    return out


def _add_hint(model: Any, problem: Problem, hint: Any, takes: Any, arcs: Any, begin: Any) -> None:
    timing = problem.interference_timing(hint, realise=False)
    for c, route in enumerate(hint):
        chain = [0, *route, 0]
        nxt = dict(itertools.pairwise(chain))
        for (cc, i, j), lit in arcs.items():
            if cc == c:
                model.AddHint(lit, nxt.get(i) == j and (i in nxt))
        for (cc, j), lit in takes.items():
            if cc == c:
                model.AddHint(lit, j in route)
    for j in range(1, problem.n_nodes):
        model.AddHint(begin[j], int(timing.start[j]))
