"""``held_karp``: exact dynamic programming for small problems, and the test oracle.

Bellman-Held-Karp dynamic programming over subsets (Held & Karp, J. SIAM 10
1962), exact for tours and for the makespan with release times (an earlier
finish at the same last move always dominates); for up to about 15 moves, and
an oracle for testing ``exact`` that shares nothing with it.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import Problem

#: Largest problem Held-Karp takes (2^n states).
HELD_KARP_LIMIT = 16


class HeldKarp(SolverBase):
    """The ``held_karp`` solver: exact dynamic programming for small problems."""

    name: ClassVar[str] = "held_karp"
    description: ClassVar[str] = (
        f"Held-Karp dynamic programming (exact, <= {HELD_KARP_LIMIT - 1} moves)"
    )
    # truck waiting and lateness break the dominance the recursion needs (an earlier
    # finish at the same last move need not be better)
    capabilities: ClassVar[Capabilities] = Capabilities(
        release_times=True,
        components=frozenset({"tour", "makespan", "empty_travel"}),
        optimality_proof=True,
        max_moves=HELD_KARP_LIMIT - 1,
    )
    stochastic: ClassVar[bool] = False

    def solve(self, context: SolveContext) -> Result:
        route = held_karp_route(context.problem)
        return context.result(
            (tuple(route),),
            status="optimal",
            message="dynamic programming over subsets",
            iterations=1,
            stop_reason="completed",
        )


def held_karp_route(problem: Problem) -> list[int]:
    """The optimal order by dynamic programming over (visited set, last node).

    Values are finishing times when release times apply (max-plus recursion),
    path costs otherwise; both are minimised per state.
    """
    n = problem.n_nodes
    m = n - 1  # nodes 1..m, bit b stands for node b + 1
    objective = problem.objective
    timed = problem.has_release_times and objective.only("makespan")
    if objective.only("empty_travel"):
        arc = problem.travel_matrix(0)
        step = np.zeros(n, dtype=np.int64)
    else:
        arc = problem.travel_matrix(0)
        step = np.asarray(problem.service[0], dtype=np.int64)
    if objective.only("tour"):
        arc = np.asarray(problem.cost(0), dtype=np.int64)
        step = np.zeros(n, dtype=np.int64)
    release = np.asarray(problem.release, dtype=np.int64) if timed else np.zeros(n, np.int64)
    inf = np.iinfo(np.int64).max // 4
    value = np.full((1 << m, m), inf, dtype=np.int64)
    parent = np.full((1 << m, m), -1, dtype=np.int64)
    for b in range(m):
        j = b + 1
        value[1 << b, b] = max(arc[0, j], release[j]) + step[j]
    nodes = np.arange(1, n)
    for subset in range(1, 1 << m):
        row = value[subset]
        if (row >= inf).all():
            continue
        inside = (subset >> np.arange(m)) & 1
        for bit in np.flatnonzero(inside == 0):
            b = int(bit)
            j = b + 1
            ends = np.maximum(row + arc[nodes, j], release[j]) + step[j]
            ends[row >= inf] = inf
            best = int(np.argmin(ends))
            target = subset | (1 << b)
            if ends[best] < value[target, b]:
                value[target, b] = ends[best]
                parent[target, b] = best
    full = (1 << m) - 1
    closing = arc[nodes, 0] if problem.closed else np.zeros(m, dtype=np.int64)
    last = int(np.argmin(value[full] + closing))
    route, subset = [], full
    while last >= 0:
        route.append(last + 1)
        previous = int(parent[subset, last])
        subset &= ~(1 << last)
        last = previous
    return route[::-1]
