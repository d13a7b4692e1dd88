"""Lower bounds for every instance, cheap at thousands of moves.

The assignment relaxation drops the "one cycle" condition from the ATSP: every
node keeps one successor and one predecessor (Held & Karp's classic bound for
the ATSP; Balas & Toth 1985). It is solved exactly by
:func:`scipy.optimize.linear_sum_assignment`, and :func:`assignment_duals`
gives the LP's dual prices, whose reduced costs let an exact solver drop arcs
that no tour better than a known one can use.
"""

from __future__ import annotations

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
    """A lower bound on the problem's objective (single crane; integer units)."""
    if problem.n_cranes > 1:
        # every move is done by some crane: the cheapest crane's bound, shared, is not
        # valid for the makespan; stay safe with the release bound
        return float((problem.release[1:] + problem.service.min(axis=0)[1:]).max())
    return assignment_bound(problem)


def assignment_duals(cost: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """The assignment LP's value and dual prices ``u`` (rows), ``v`` (columns).

    Reduced costs ``cost - u[:, None] - v[None, :]`` are >= 0; an arc of reduced
    cost ``r`` lies only in tours costing at least ``value + r``.
    """
    n = cost.shape[0]
    big = np.asarray(cost, dtype=float).copy()
    np.fill_diagonal(big, FORBIDDEN)
    mask = ~np.eye(n, dtype=bool)
    rows, cols = np.nonzero(mask)
    m = rows.size
    # sum_j x_ij = 1 and sum_i x_ij = 1 as sparse equality rows
    from scipy.sparse import coo_matrix

    data = np.ones(2 * m)
    eq_rows = np.concatenate([rows, n + cols])
    eq_cols = np.concatenate([np.arange(m), np.arange(m)])
    a_eq = coo_matrix((data, (eq_rows, eq_cols)), shape=(2 * n, m)).tocsr()
    result = linprog(
        big[rows, cols], A_eq=a_eq, b_eq=np.ones(2 * n), bounds=(0, None), method="highs"
    )
    if result.status != 0:  # pragma: no cover - the assignment LP is always feasible
        raise RuntimeError(f"assignment LP failed: {result.message}")
    duals = result.eqlin.marginals
    return float(result.fun), duals[:n], duals[n:]
