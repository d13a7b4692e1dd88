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

import time
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment, linprog

from yardopt.problem import Problem

#: Cost that forbids an arc (the diagonal) in the assignment.
FORBIDDEN = 1e15


def _tour_matrix(problem: Problem, crane: int = 0) -> np.ndarray:
    if problem.objective == "empty_travel":
        matrix = np.asarray(problem.travel[crane], dtype=float).copy()
        if not problem.closed:
            matrix[:, 0] = 0.0
    else:
        matrix = np.asarray(problem.cost(crane), dtype=float).copy()
    np.fill_diagonal(matrix, FORBIDDEN)
    return matrix


def assignment_bound(problem: Problem, crane: int = 0) -> float:
    """The assignment relaxation of one crane's tour (integer cost units).

    For yard problems with release times the makespan is also at least each
    move's release plus its service, and waiting only adds: the larger bound
    is returned.
    """
    matrix = _tour_matrix(problem, crane)
    rows, cols = linear_sum_assignment(matrix)
    bound = float(matrix[rows, cols].sum())
    if problem.objective in ("makespan", "makespan_waiting") and problem.has_release_times:
        release_bound = float((problem.release[1:] + problem.service[crane, 1:]).max())
        bound = max(bound, release_bound)
    return bound


def lower_bound(problem: Problem) -> float:
    """A lower bound on the problem's objective (integer units).

    One crane without precedences: :func:`assignment_bound`; otherwise
    :func:`fleet_bound`.
    """
    if (
        problem.n_cranes > 1
        or problem.precedence.size
        or problem.objective
        in (
            "truck_waiting",
            "lateness",
        )
    ):
        return fleet_bound(problem)
    return assignment_bound(problem)


def earliest_completion(problem: Problem) -> np.ndarray:
    """``(N,)`` a lower bound on each node's completion: release, the nearest crane's
    reach from its start, the precedence chain, and the fastest service."""
    import networkx as nx

    n = problem.n_nodes
    eligible = problem.eligible
    big = np.iinfo(np.int64).max // 4
    reach = np.where(eligible, problem.travel[:, 0, :], big).min(axis=0)
    service = np.where(eligible, problem.service, big).min(axis=0)
    start = np.maximum(problem.release, reach)
    done = start + service
    graph = nx.DiGraph()
    graph.add_nodes_from(range(1, n))
    graph.add_edges_from(map(tuple, problem.precedence.tolist()))
    for node in nx.topological_sort(graph):  # a cycle raises: no schedule exists
        preds = list(graph.predecessors(node))
        if preds:
            done[node] = max(start[node], max(done[p] for p in preds)) + service[node]
    done[0] = 0
    return done


def fleet_bound(problem: Problem) -> float:
    """A lower bound for several cranes (and precedences), after GCSPET.jl's bounds.

    Makespan: the latest earliest completion (:func:`earliest_completion`), and the
    total work shared by the cranes, each move costing its cheapest service plus its
    cheapest incoming travel. Truck waiting: each truck's wait from its earliest
    completion. Empty travel: each move's cheapest incoming travel.
    """
    eligible = problem.eligible
    big = np.iinfo(np.int64).max // 4
    incoming = problem.travel.astype(np.int64).copy()
    k, n, _ = incoming.shape
    incoming[:, np.arange(n), np.arange(n)] = big
    cheapest_in = np.where(eligible, incoming.min(axis=1), big).min(axis=0)[1:]
    if problem.objective == "empty_travel":
        return float(cheapest_in.sum())
    done = earliest_completion(problem)
    service = np.where(eligible, problem.service, big).min(axis=0)
    work = float((cheapest_in + service[1:]).sum())
    makespan = max(float(done[1:].max()), float(np.ceil(work / k)))
    nodes = np.arange(1, n)
    kind = problem.truck_moves[nodes]
    release = problem.release[nodes]
    starts = done[nodes] - service[nodes]
    waiting = float(
        np.maximum(starts - release, 0)[kind == 1].sum()
        + np.maximum(done[nodes] - release, 0)[kind == 2].sum()
    )
    late = float(np.maximum(done[nodes] - problem.due[nodes], 0).sum())
    return float(problem.score(makespan, waiting, late))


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
    import networkx as nx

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
) -> tuple[float, np.ndarray, int]:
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
