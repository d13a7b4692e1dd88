"""Lower bounds for every instance, cheap at thousands of moves.

The assignment relaxation drops the "one cycle" condition from the ATSP: every
node keeps one successor and one predecessor (Held & Karp's classic bound for
the ATSP; Balas & Toth 1985). It is solved exactly by
:func:`scipy.optimize.linear_sum_assignment`. :func:`subtour_lp` tightens it
with subtour cuts (the Held-Karp LP bound, Dantzig-Fulkerson-Johnson cuts);
its dual prices give reduced costs that let an exact solver drop arcs no tour
better than a known one can use.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

# networkx at import, not on a call's clock: its first import takes about 0.4 s
import networkx as nx
import numpy as np
from scipy.optimize import linear_sum_assignment, linprog

from yardopt.objectives import Cost, level_bounds, truck_waits
from yardopt.timing.bounds_kernels import cheapest_in_kernel, reduction_dual
from yardopt.timing.problem import Problem
from yardopt.timing.waiting_bound import chain_seconds, precedence_gaps, truck_chain_bound

#: Cost that forbids an arc (the diagonal) in the assignment.
FORBIDDEN = 1e15


def _tour_matrix(problem: Problem, crane: int = 0, *, travel_only: bool = False) -> np.ndarray:
    """The arcs a crane's tour pays: travel + service (or empty travel only), the return
    to the start free on open paths."""
    if travel_only:
        matrix = problem.travel_matrix(crane).astype(float)
        if not problem.closed:
            matrix[:, 0] = 0.0
    else:
        matrix = np.asarray(problem.cost(crane), dtype=float).copy()
    np.fill_diagonal(matrix, FORBIDDEN)
    return matrix


def assignment_bound(problem: Problem, crane: int = 0, *, travel_only: bool = False) -> float:
    """The assignment relaxation of one crane's tour (integer cost units): a lower bound
    on the tour (closed problems) or on the path's travel + service (open ones).

    For yard problems with release times the makespan is also at least each move's
    release plus its service, and waiting only adds: the larger bound is returned for
    the makespan.
    """
    matrix = _tour_matrix(problem, crane, travel_only=travel_only)
    rows, cols = linear_sum_assignment(matrix)
    bound = float(matrix[rows, cols].sum())
    if not travel_only and not problem.closed and problem.has_release_times:
        release_bound = float((problem.release[1:] + problem.service[crane, 1:]).max())
        bound = max(bound, release_bound)
    return bound


def several_cranes_travel_bound(problem: Problem) -> float:
    """Empty travel of several cranes: every move is entered once, from a crane's start
    or another move, and every start and move is left at most once (a rectangular
    assignment over each move's cheapest way in)."""
    k, n = problem.n_cranes, problem.n_nodes
    big = np.int64(FORBIDDEN)
    rows = np.empty((k + n - 1, n - 1), np.int64)
    for c in range(k):
        rows[c] = np.where(problem.eligible[c, 1:], problem.start_travel[c, 1:], big)
    inner = rows[k:]
    inner[:] = big
    for m in range(problem.matrices.shape[0]):
        cranes = np.flatnonzero(problem.matrix_of == m)
        able = problem.eligible[cranes, 1:]
        block = problem.matrices[m, 1:, 1:]
        if able.all():  # every crane of this kind may do every move: no mask to build
            np.minimum(inner, block, out=inner)
            continue
        for crane in cranes:  # the cheapest crane that may do both ends of the arc
            ok = problem.eligible[crane, 1:]
            masked = np.where(ok[:, None] & ok[None, :], block, big)
            np.minimum(inner, masked, out=inner)
    np.fill_diagonal(inner, big)
    r, col = linear_sum_assignment(rows)
    return float(rows[r, col].sum())


def cheapest_arcs_bound(problem: Problem) -> float:
    """Each move entered by its cheapest arc (from any start or move): a bound on empty
    travel that costs one pass over the matrices."""
    return float(cheapest_in(problem)[1:].sum())


def cheapest_in(problem: Problem) -> np.ndarray:
    """``(N,)`` each move's cheapest way in (from any start or move, on a crane that may
    serve both ends): one compiled pass, kept on the problem."""
    cached = getattr(problem, "_cheapest_in", None)
    if cached is None:
        cached = cheapest_in_kernel(
            problem.matrices, problem.matrix_of, problem.start_travel, problem.eligible
        )
        cached.setflags(write=False)
        object.__setattr__(problem, "_cheapest_in", cached)
    return cached


#: Seconds the assignment bounds may take when no time limit is given.
DEFAULT_BOUND_SECONDS = 5.0


def assignment_seconds(n: int) -> float:
    """A cautious forecast of one ``linear_sum_assignment`` on ``n`` moves: measured on
    the 2-core machine, 2.3 s at 2,000 moves, 33 s at 5,000, 234 s at 10,000 on mixed
    yard instances (far less on some days: it depends on the ties)."""
    return 2.3 * (max(n, 1) / 2000) ** 2.8


def reduction_bound(problem: Problem, crane: int = 0, *, travel_only: bool = False) -> float:
    """A feasible dual of one crane's assignment problem in one pass: reduce rows then
    columns (or columns then rows, whichever is higher). Within a few percent of the
    assignment bound on yard instances, ``O(n^2)`` and without a copy of the matrix."""
    return float(
        reduction_dual(
            problem.matrices[problem.matrix_of[crane]],
            problem.start_travel[crane],
            problem.service[crane],
            problem.closed,
            not travel_only and not problem.closed,
        )
    )


@dataclass
class _Bounding:
    """What the component bounds of one problem share: whether the assignment
    relaxations fit the time budget, and the earliest completion of every node
    (computed once, for whichever timed components ask for it)."""

    problem: Problem
    affordable: bool
    budget: float | None = None
    _done: np.ndarray | None = None

    @property
    def single(self) -> bool:
        """One crane and no move waiting for another: one crane's tour bounds it all."""
        return self.problem.n_cranes == 1 and not self.problem.precedence.size

    @property
    def done(self) -> np.ndarray:
        if self._done is None:
            self._done = earliest_completion(self.problem)
        return self._done

    @property
    def nodes(self) -> np.ndarray:
        return np.arange(1, self.problem.n_nodes)


def _tour_bound(b: _Bounding) -> tuple[float, str]:
    if b.affordable:
        return assignment_bound(b.problem), "assignment"
    return reduction_bound(b.problem), "assignment dual by reduction"


def _empty_travel_bound(b: _Bounding) -> tuple[float, str]:
    problem = b.problem
    if problem.n_cranes == 1:
        if b.affordable:
            return assignment_bound(problem, travel_only=True), "assignment"
        return reduction_bound(problem, travel_only=True), "assignment dual by reduction"
    if b.affordable:
        return several_cranes_travel_bound(problem), "assignment (several starts)"
    return cheapest_arcs_bound(problem), "cheapest arcs"


def _makespan_bound(b: _Bounding) -> tuple[float, str]:
    problem = b.problem
    if b.single and b.affordable:
        return assignment_bound(problem), "assignment, releases"
    if b.single:
        release = float((problem.release[1:] + problem.service[0, 1:]).max())
        return max(release, reduction_bound(problem)), "assignment dual by reduction, releases"
    return _shared_work_bound(problem, b.done), "earliest completion, shared work"


def _truck_waiting_bound(b: _Bounding) -> tuple[float, str]:
    problem, nodes = b.problem, b.nodes
    fastest = _fastest_service(problem)
    starts = b.done[nodes] - fastest[nodes]
    waits = truck_waits(
        problem.truck_moves[nodes], starts, b.done[nodes], problem.truck_arrival[nodes]
    )
    found = [
        (float(np.maximum(waits, 0).sum()), "earliest completion"),
        (queue_bound(problem), "trucks queueing for the cranes (SRPT)"),
    ]
    trucks = int((problem.truck_moves[1:] > 0).sum())
    if b.budget is None or chain_seconds(trucks) <= b.budget:
        chains = truck_chain_bound(problem, b.done - fastest, fastest)
        if chains is not None:
            found.append((chains, "each crane's trucks a chain (assignment, gantry travel)"))
    return max(found, key=lambda pair: pair[0])


def _lateness_bound(b: _Bounding) -> tuple[float, str]:
    late = np.maximum(b.done[b.nodes] - b.problem.due[b.nodes], 0)
    return float(late.sum()), "earliest completion"


#: The lower bound of each component (:data:`yardopt.objectives.COMPONENT_TABLE`): a
#: new component adds its bound here (``tests/test_bounds.py`` asks every component for
#: one, or a reason in :data:`UNBOUNDED`).
COMPONENT_BOUNDS: dict[str, Callable[[_Bounding], tuple[float, str]]] = {
    "tour": _tour_bound,
    "empty_travel": _empty_travel_bound,
    "makespan": _makespan_bound,
    "truck_waiting": _truck_waiting_bound,
    "lateness": _lateness_bound,
}
#: Components bounded by 0 only, and why.
UNBOUNDED: dict[str, str] = {
    "reassigned": "a re-plan may keep every work order on its crane",
}


def component_bounds(
    problem: Problem, *, time_budget: float | None = None
) -> tuple[dict[str, float], dict[str, str]]:
    """A lower bound on every component the objective uses (integer units), and the
    name of the method that gave each (:data:`COMPONENT_BOUNDS`).

    The assignment relaxations are solved only where their forecast
    (:func:`assignment_seconds`) fits ``time_budget`` (:data:`DEFAULT_BOUND_SECONDS`
    when ``None``); otherwise a reduction of the same matrix stands in (its dual in one
    pass), and the methods say which.
    """
    n = problem.n_moves
    budget = DEFAULT_BOUND_SECONDS if time_budget is None else time_budget
    shared = _Bounding(
        problem, affordable=n <= 300 or assignment_seconds(n) <= budget, budget=budget
    )
    values: dict[str, float] = {}
    methods: dict[str, str] = {}
    for component, bound in COMPONENT_BOUNDS.items():
        if component in problem.objective.uses:
            values[component], methods[component] = bound(shared)
    return values, methods


def queue_bound(problem: Problem) -> float:
    """Truck waiting when trucks queue for the cranes: the trucks' moves alone, on one
    machine as fast as all cranes together, scheduled preemptively shortest-remaining-
    first (SRPT: the least total completion time any schedule of them can have; Schrage
    1968). Each move is its cheapest way in and its fastest service; the way in may come
    before the truck (the crane waits at the lane), so the move is released its way in
    before the truck. Dropping the other moves and the cranes' places along the rails
    only relaxes the plan, so the waiting this implies bounds every plan's."""
    nodes = np.flatnonzero(problem.truck_moves[1:] > 0) + 1
    if nodes.size == 0:
        return 0.0
    speed = float(problem.n_cranes)
    way_in = cheapest_in(problem)[nodes].astype(float)
    work = (_fastest_service(problem)[nodes] + way_in) / speed
    truck_ready = problem.release[nodes].astype(float)
    release = np.maximum(truck_ready - way_in, 0.0)
    order = np.argsort(release, kind="stable")
    clock, total, i = 0.0, 0.0, 0
    queue: list[tuple[float, int]] = []
    count = nodes.size
    while i < count or queue:
        if not queue:
            clock = max(clock, release[order[i]])
        while i < count and release[order[i]] <= clock:
            heapq.heappush(queue, (work[order[i]], int(order[i])))
            i += 1
        remaining, job = heapq.heappop(queue)
        next_release = release[order[i]] if i < count else np.inf
        if clock + remaining <= next_release:
            clock += remaining
            total += clock  # the job completes
        else:
            heapq.heappush(queue, (remaining - (next_release - clock), job))
            clock = next_release
    # completion, on the fast machine, is no later than in any plan; a job's own service
    # at one crane's pace also bounds it from below: C_j >= r_j + p_j
    individual = float((truck_ready + _fastest_service(problem)[nodes]).sum())
    completions = max(total, individual)
    kind = problem.truck_moves[nodes]
    arrival = problem.truck_arrival[nodes].astype(float)
    service = _fastest_service(problem)[nodes].astype(float)
    # delivering trucks wait until the pick (completion minus service), collecting ones
    # until the end
    return max(0.0, completions - float(service[kind == 1].sum()) - float(arrival.sum()))


def lower_bound(problem: Problem, *, time_budget: float | None = None) -> Cost:
    """A lower bound on the problem's objective, one value per level (integer units)."""
    values, _ = component_bounds(problem, time_budget=time_budget)
    return level_bounds(problem.objective, values)


def _fastest_service(problem: Problem) -> np.ndarray:
    big = np.iinfo(np.int64).max // 4
    return np.where(problem.eligible, problem.service, big).min(axis=0)


def earliest_completion(problem: Problem) -> np.ndarray:
    """``(N,)`` a lower bound on each node's completion: release, the nearest crane's
    reach from its start (from when it is free: a re-plan's cranes are busy until
    now or later), the precedence chain, and the fastest service."""
    n = problem.n_nodes
    big = np.iinfo(np.int64).max // 4
    free = problem.ready if problem.ready.size else np.zeros(problem.n_cranes, np.int64)
    arrive = free[:, None] + problem.start_travel
    reach = np.where(problem.eligible, arrive, big).min(axis=0)
    service = _fastest_service(problem)
    start = np.maximum(problem.release, reach)
    done = start + service
    if problem.precedence.size:
        # between a move and its successor the gantry travels, or (on two cranes) the
        # first makes room for the second (:func:`precedence_gaps`)
        gaps = precedence_gaps(problem)
        graph = nx.DiGraph()
        graph.add_nodes_from(range(1, n))
        for (a, c), gap in zip(problem.precedence.tolist(), gaps.tolist(), strict=True):
            known = graph.get_edge_data(a, c)
            graph.add_edge(a, c, gap=gap if known is None else min(gap, known["gap"]))
        for node in nx.topological_sort(graph):  # a cycle raises: no schedule exists
            edges = graph.in_edges(node, data="gap")
            if edges:
                after = max(done[p] + gap for p, _, gap in edges)
                done[node] = max(start[node], after) + service[node]
    done[0] = 0
    return done


def _shared_work_bound(problem: Problem, done: np.ndarray) -> float:
    """Makespan of several cranes (after GCSPET.jl's bounds): the latest earliest
    completion, and the total work shared by the cranes, each move costing its fastest
    service plus its cheapest way in."""
    service = _fastest_service(problem)
    work = float((cheapest_in(problem)[1:] + service[1:]).sum())
    return max(float(done[1:].max()), float(np.ceil(work / problem.n_cranes)))


def _degree_rows(n: int) -> tuple[np.ndarray, np.ndarray, Any]:
    from scipy.sparse import coo_matrix

    rows, cols = np.nonzero(~np.eye(n, dtype=bool))
    m = rows.size
    a_eq = coo_matrix(
        (
            np.ones(2 * m),
            (np.concatenate([rows, n + cols]), np.concatenate([np.arange(m), np.arange(m)])),
        ),
        shape=(2 * n, m),
    ).tocsr()
    return rows, cols, a_eq


def assignment_duals(cost: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """The assignment LP's value and dual prices ``u`` (rows), ``v`` (columns).

    Reduced costs ``cost - u[:, None] - v[None, :]`` are >= 0; an arc of reduced
    cost ``r`` lies only in tours costing at least ``value + r``.
    """
    n = cost.shape[0]
    rows, cols, a_eq = _degree_rows(n)
    result = linprog(
        np.asarray(cost, float)[rows, cols],
        A_eq=a_eq,
        b_eq=np.ones(2 * n),
        bounds=(0, None),
        method="highs",
    )
    if result.status != 0:  # pragma: no cover - the assignment LP is always feasible
        raise RuntimeError(f"assignment LP failed: {result.message}")
    duals = result.eqlin.marginals
    return float(result.fun), duals[:n], duals[n:]


def _violated_cuts(
    n: int, rows: np.ndarray, cols: np.ndarray, x: np.ndarray, known: set[frozenset[int]]
) -> list[frozenset[int]]:
    """Node sets ``S`` (with node 0) whose outgoing flow ``x(delta+(S))`` is below 1."""
    support = nx.DiGraph()
    support.add_nodes_from(range(n))
    used = x > 1e-9
    for i, j, value in zip(rows[used], cols[used], x[used], strict=True):
        support.add_edge(int(i), int(j), capacity=float(value))
    found: list[frozenset[int]] = []
    components = list(nx.strongly_connected_components(support))
    if len(components) > 1:  # integral subtours: each component is a cut
        for part in components:
            side = frozenset(part) if 0 in part else frozenset(range(n)) - frozenset(part)
            if side not in known and side not in found:
                found.append(side)
        return found
    for target in range(1, n):
        value, (source_side, _) = nx.minimum_cut(support, 0, target)
        side = frozenset(source_side)
        if value < 1.0 - 1e-6 and side not in known and side not in found:
            found.append(side)
    return found


def subtour_lp(
    cost: np.ndarray, *, time_limit: float = 5.0, stop_at: float | None = None
) -> tuple[float, np.ndarray, list[frozenset[int]]]:
    """The subtour-elimination LP of the ATSP (Dantzig, Fulkerson & Johnson 1954), by cuts.

    Starting from the assignment LP, violated cuts ``x(delta+(S)) >= 1`` are found
    (strong components of the support, then minimum 0-t cuts with networkx) and added
    until none is violated, ``time_limit`` passes, or the value reaches ``stop_at``
    (a known tour's cost: the tour is then proven optimal).

    Returns
    -------
    value, reduced, cuts
        The LP value (a lower bound on every tour), the ``(n, n)`` reduced costs
        (``inf`` on the diagonal; a tour using arc ``(i, j)`` costs at least
        ``value + reduced[i, j]``), and the cuts' node sets ``S`` (each tour leaves
        every ``S`` at least once).
    """
    from scipy.sparse import csr_matrix, vstack

    started = time.perf_counter()
    n = cost.shape[0]
    rows, cols, a_eq = _degree_rows(n)
    c = np.asarray(cost, float)[rows, cols]
    cuts: list[frozenset[int]] = []
    cut_rows: list[Any] = []
    while True:
        a_ub = vstack(cut_rows).tocsr() if cut_rows else None
        b_ub = -np.ones(len(cut_rows)) if cut_rows else None
        result = linprog(
            c,
            A_ub=a_ub,
            b_ub=b_ub,
            A_eq=a_eq,
            b_eq=np.ones(2 * n),
            bounds=(0, None),
            method="highs",
        )
        if result.status != 0:  # pragma: no cover - the LP stays feasible
            raise RuntimeError(f"subtour LP failed: {result.message}")
        if stop_at is not None and result.fun >= stop_at - 1e-6:
            break
        if time.perf_counter() - started > time_limit:
            break
        new = _violated_cuts(n, rows, cols, result.x, set(cuts))
        if not new:
            break
        for side in new:
            members = np.zeros(n, dtype=bool)
            members[list(side)] = True
            leaving = (members[rows] & ~members[cols]).astype(float)
            cut_rows.append(csr_matrix(-leaving))
            cuts.append(side)
    reduced_arcs = c - a_eq.T @ result.eqlin.marginals
    if cut_rows:
        reduced_arcs -= vstack(cut_rows).tocsr().T @ result.ineqlin.marginals
    reduced = np.full((n, n), np.inf)
    reduced[rows, cols] = np.maximum(reduced_arcs, 0.0)
    return float(result.fun), reduced, cuts
