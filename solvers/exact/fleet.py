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
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np
from ortools.sat.python import cp_model

from solvers.exact.common import LevelOutcome, solve_levels, waiting_and_lateness
from solvers.fleet import Fleet
from yardopt.errors import UnsupportedProblem
from yardopt.result import Result
from yardopt.solver import SolveContext
from yardopt.stop import Deadline, NoImprovement
from yardopt.timing.interference_kernels import clearance, ticks
from yardopt.timing.problem import Problem

#: Share of the time left the hint may take (at most ``hint_seconds``).
HINT_SHARE = 1 / 4


def _hint(context: SolveContext, seconds: float, end: Deadline) -> Any:
    """The warm start, or the plan of a short ``fleet`` run on a share of the time left
    until ``end``."""
    if context.warm_start is not None:
        return context.warm_start
    if seconds <= 0:
        return None
    quick = context.share(HINT_SHARE, seconds, of=end) | NoImprovement(50_000)
    return Fleet().solve(context.sub("fleet", quick)).routes


#: A pair of moves that conflict on two cranes: ``(i, j, u, w, first, second)``, ``i``
#: on crane ``u`` and ``j`` on ``w``; ``first`` (``second``) ticks must pass between the
#: end of ``i`` (``j``) and the start of the other when it goes first.
Conflict = tuple[int, int, int, int, int, int]


@dataclass
class _Model:
    """The CP-SAT model and its variables: per node its start (``begin``) and end, per
    crane and node whether the crane takes it, per crane the arcs of its circuit."""

    model: cp_model.CpModel
    n_cranes: int
    begin: list[Any]
    finish_at: list[Any]
    makespan: Any
    takes: dict[tuple[int, int], Any] = field(default_factory=dict)
    arcs: dict[tuple[int, int, int], Any] = field(default_factory=dict)

    def extract(
        self, solver: cp_model.CpSolver
    ) -> tuple[tuple[tuple[int, ...], ...], tuple[int, ...]]:
        """The solution's routes, and its moves in start-time order (the dispatch)."""
        routes = []
        for c in range(self.n_cranes):
            successor = {i: j for (cc, i, j), lit in self.arcs.items()
                         if cc == c and solver.BooleanValue(lit)}  # fmt: skip
            route, node = [], successor.get(0, 0)
            while node != 0:
                route.append(node)
                node = successor[node]
            routes.append(tuple(route))
        n = len(self.begin)
        times = [
            (solver.Value(self.begin[j]), solver.Value(self.finish_at[j]), j) for j in range(1, n)
        ]
        return tuple(routes), tuple(j for _, _, j in sorted(times))


def solve_fleet_model(
    context: SolveContext, *, end: Deadline, hint_seconds: float, workers: int
) -> Result:
    """The several-crane model solved until ``end`` (a share of it for the hint); the
    better of its plan, realised, and the hint's."""
    problem = context.problem
    if problem.rails is None:
        raise UnsupportedProblem("exact: several cranes need rails to be timed on")
    hint = _hint(context, hint_seconds, end)
    if hint is not None:
        context.offer(problem.objective_value(hint))
    pairs, worst = _conflicts(problem)
    horizon = _horizon(problem, hint, worst)
    m = _variables(problem, horizon)
    for c in range(problem.n_cranes):
        _crane_circuit(m, problem, c)
    _assignment_and_order(m, problem, pairs)
    _redundant(m.model, problem, m.begin, m.finish_at, m.takes, pairs)
    components = _components(m.model, problem, m.begin, m.finish_at, m.makespan, m.arcs, horizon)
    if hint is not None:
        _add_hint(m.model, problem, hint, m.takes, m.arcs, m.begin)
    outcome = solve_levels(
        m.model, problem.objective, components, context, end=end, workers=workers,
        extract=m.extract, relaxed=True,
    )  # fmt: skip
    message = f"{len(pairs)} crane-pair conflicts, {workers} workers"
    return _fleet_result(context, outcome, hint, message)


def _conflicts(problem: Problem) -> tuple[list[Conflict], int]:
    """Every pair of moves whose bodies come too close on two cranes, with the ticks
    between them either way, and the longest of those."""
    rails = problem.rails
    assert rails is not None
    k, n = problem.n_cranes, problem.n_nodes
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
    return pairs, worst


def _horizon(problem: Problem, hint: Any, worst: int) -> int:
    """A time by which some optimal plan has ended: every move one after the other, each
    after the longest clearance; the hint's makespan where the objective allows."""
    service, travel, release = problem.service, problem.travel, problem.release
    longest = service.max(axis=0)[1:] + travel.max(axis=(0, 1))[1:]
    horizon = int(release.max() + longest.sum() + worst * (problem.n_nodes - 1) + 1)
    objective = problem.objective
    if (
        hint is not None
        and objective.levels[0]
        and set(objective.uses) <= {"makespan", "truck_waiting"}
        and not objective.lexicographic
        and ("makespan", 1.0) in objective.levels[0]
    ):
        # waiting is never negative: no better plan ends later than the hint's objective
        horizon = min(horizon, int(np.ceil(problem.objective_value(hint)[0])))
    return horizon


def _variables(problem: Problem, horizon: int) -> _Model:
    """A model with each node's start and end (node 0: the cranes' start) and the
    makespan."""
    model = cp_model.CpModel()
    n, release = problem.n_nodes, problem.release
    begin = [model.NewIntVar(0, 0, "s0")] + [
        model.NewIntVar(int(release[j]), horizon, f"s{j}") for j in range(1, n)
    ]
    finish_at = [model.NewIntVar(0, 0, "e0")] + [
        model.NewIntVar(0, horizon, f"e{j}") for j in range(1, n)
    ]
    makespan = model.NewIntVar(0, horizon, "makespan")
    return _Model(model, problem.n_cranes, begin, finish_at, makespan)


def _crane_circuit(m: _Model, problem: Problem, c: int) -> None:
    """Crane ``c``'s optional circuit from its start over the moves it takes (idle if
    none), its moves' durations, and its start out of the way of the others' moves."""
    rails = problem.rails
    assert rails is not None
    model, begin, finish_at, takes, arcs = m.model, m.begin, m.finish_at, m.takes, m.arcs
    travel, service, pick = problem.travel, problem.service, problem.pick_x
    lo, hi = np.minimum(pick, problem.drop_x), np.maximum(pick, problem.drop_x)
    nodes = [j for j in range(1, problem.n_nodes) if problem.eligible[c, j]]
    idle = model.NewBoolVar(f"idle{c}")
    circuit = [(0, 0, idle)]
    for j in nodes:
        takes[c, j] = model.NewBoolVar(f"a{c}_{j}")
        circuit.append((j, j, takes[c, j].Not()))
        model.AddImplication(takes[c, j], idle.Not())
        model.Add(finish_at[j] == begin[j] + int(service[c, j])).OnlyEnforceIf(takes[c, j])
        # the crane's start may still be in the way of the others' moves
        for u in range(problem.n_cranes):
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
        m.makespan
        >= sum(
            (int(travel[c, i, j]) + int(service[c, j])) * lit
            for (cc, i, j), lit in arcs.items()
            if cc == c and j
        )
    )


def _assignment_and_order(m: _Model, problem: Problem, pairs: list[Conflict]) -> None:
    """Each move on one crane, before the makespan, after its predecessors; of two
    conflicting moves on two cranes, one ends and both cranes clear before the other
    starts."""
    model, begin, finish_at, takes = m.model, m.begin, m.finish_at, m.takes
    for j in range(1, problem.n_nodes):
        model.AddExactlyOne([takes[c, j] for c in range(problem.n_cranes) if (c, j) in takes])
        model.Add(m.makespan >= finish_at[j])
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


def _fleet_result(context: SolveContext, outcome: LevelOutcome, hint: Any, about: str) -> Result:
    """The better of the model's plan (realised by the dispatch in its start-time order)
    and the hint's; optimal when the realised cost meets the model's bound."""
    problem = context.problem
    candidates = []
    if outcome.solution is not None:
        candidates.append(outcome.solution)
    if hint is not None:
        candidates.append((tuple(tuple(r) for r in hint), None))
    outcome.check(candidates)
    message = [f"CP-SAT {outcome.status_text()}, {about}"]
    scored = [(problem.objective_value(r, o), i) for i, (r, o) in enumerate(candidates)]
    value, chosen = min(scored)
    context.offer(value, outcome.solutions)  # the realised plan's cost
    routes, order = candidates[chosen]
    levels = len(problem.objective.levels)
    bound = outcome.bound(levels)
    all_proven = outcome.all_proven(levels)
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
        stop_reason=outcome.stop_reason(levels),
    )


def _redundant(
    model: Any, problem: Problem, begin: Any, finish_at: Any, takes: Any, pairs: Any
) -> None:
    """Implied constraints that make the search and its bound stronger: each crane
    does one move at a time; at most K moves at once; and moves that conflict on
    every pair of cranes form cliques that never overlap (edge finding on them)."""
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
