"""Dispatch rules the solvers share: zones of the rails, orders within a zone, and the
repair that makes an order respect its precedences.

The baselines are these rules alone (:func:`zoned`); ``fleet`` starts its search from
them and ``ortools`` from the zones in arrival order.

1. Zones (:func:`zones`). The rails are cut into one contiguous zone per crane with
   equal work (service plus cheapest travel), in rail order, so neighbours rarely meet:
   the zone partition terminals use for yard cranes (Ng 2005, EJOR 164). Moves at one
   position, and moves that wait for each other, stay together on one crane.
2. Orders within a zone: greedy (the move the crane can pick soonest next,
   :func:`greedy_order`), by arrival (:func:`arrival_order`) or by due time
   (:func:`due_order`).
3. Repair (:func:`respect_precedence`): the order changed as little as needed so that a
   move that waits for another comes after it.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from solvers.baselines_kernels import greedy_kernel
from yardopt.errors import UnsupportedProblem
from yardopt.timing.bounds import cheapest_in
from yardopt.timing.problem import Problem

Routes = tuple[tuple[int, ...], ...]
#: The orders a zone can be worked in (:data:`ORDERS`).
OrderName = Literal["greedy", "arrival", "due"]


def zones(problem: Problem) -> list[list[int]]:
    """Moves per crane: contiguous stretches of the rails with equal work.

    Moves are sorted by the middle of their pick-to-drop range; cuts fall only
    between different positions, and a move goes to its zone's crane if that
    crane can serve it, else to the nearest crane that can. Moves that wait for each
    other (a slot emptied, then filled) go to one crane together where one can take
    them all: split over two cranes, two such pairs in opposite orders deadlock.
    """
    k = problem.n_cranes
    nodes = np.arange(1, problem.n_nodes)
    if problem.pick_x.size:
        centre = (problem.pick_x[1:] + problem.drop_x[1:]) / 2
    else:
        centre = nodes.astype(float)
    work = problem.service.min(axis=0)[1:] + cheapest_in(problem)[1:]
    order = nodes[np.argsort(centre, kind="stable")]
    share = work[order - 1].cumsum() / max(work.sum(), 1e-9)
    zone = np.minimum((share * k - 1e-9).astype(int), k - 1)
    # a position is never split: every move there joins the first one's zone
    pos = centre[order - 1]
    for i in range(1, order.size):
        if pos[i] == pos[i - 1]:
            zone[i] = zone[i - 1]
    chosen = np.zeros(problem.n_nodes, np.int64)
    for node, z in zip(order, zone, strict=True):
        able = np.flatnonzero(problem.eligible[:, node])
        chosen[node] = z if problem.eligible[z, node] else able[np.argmin(np.abs(able - z))]
    for group in _precedence_groups(problem):
        able = np.flatnonzero(problem.eligible[:, group].all(axis=1))
        if able.size:  # the crane of the group's first move, or the nearest that can
            first = int(chosen[group[0]])
            chosen[group] = able[np.argmin(np.abs(able - first))]
    out: list[list[int]] = [[] for _ in range(k)]
    for node in order:
        out[int(chosen[node])].append(int(node))
    return out


def _precedence_groups(problem: Problem) -> list[list[int]]:
    """Moves linked by precedences (the connected components of the pairs), each group
    in file order."""
    pairs = problem.precedence
    if not pairs.size:
        return []
    n = problem.n_nodes
    links = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(links, directed=False)
    linked = np.unique(pairs)  # sorted: each group comes out in file order
    return [[int(v) for v in linked[label[linked] == group]] for group in np.unique(label[linked])]


def respect_precedence(route: Sequence[int], pairs: np.ndarray) -> list[int]:
    """``route`` reordered as little as needed so its own precedences hold (a stable
    topological sort keyed by position)."""
    rank = {node: i for i, node in enumerate(route)}
    preds: dict[int, set[int]] = {node: set() for node in route}
    succs: dict[int, list[int]] = {node: [] for node in route}
    for a, b in pairs.tolist():
        if a in rank and b in rank:
            preds[b].add(a)
            succs[a].append(b)
    ready = [(rank[v], v) for v in route if not preds[v]]
    heapq.heapify(ready)
    out = []
    while ready:
        _, v = heapq.heappop(ready)
        out.append(v)
        for w in succs[v]:
            preds[w].discard(v)
            if not preds[w]:
                heapq.heappush(ready, (rank[w], w))
    if len(out) != len(route):
        raise UnsupportedProblem("the precedences between moves contain a cycle")
    return out


def _by_keys(problem: Problem, nodes: Sequence[int], *keys: np.ndarray) -> list[int]:
    """``nodes`` sorted on ``keys`` (the last most significant, as for ``np.lexsort``)
    after position along the rails and file order."""
    chosen = np.asarray(nodes, np.int64)
    if chosen.size == 0:
        return []
    x = problem.pick_x[chosen] if problem.pick_x.size else chosen.astype(float)
    return [int(v) for v in chosen[np.lexsort((chosen, x, *(key[chosen] for key in keys)))]]


def arrival_order(problem: Problem, nodes: Sequence[int]) -> list[int]:
    """The moves by release time, ties by position along the rails, then file order."""
    return _by_keys(problem, nodes, problem.release)


def due_order(problem: Problem, nodes: Sequence[int]) -> list[int]:
    """The moves by due time (none: last), then release, then position along the rails."""
    return _by_keys(problem, nodes, problem.release, problem.due)


def greedy_order(problem: Problem, crane: int, nodes: Sequence[int] | np.ndarray) -> list[int]:
    """``nodes`` on crane ``crane`` from its start, next always the move it can pick
    soonest (release counted), ties to the shorter travel, then the lower node."""
    open_nodes = np.zeros(problem.n_nodes, np.bool_)
    open_nodes[np.asarray(nodes, np.int64)] = True
    open_nodes[0] = False
    route = greedy_kernel(
        problem.matrices[problem.matrix_of[crane]],
        problem.start_travel[crane],
        problem.service[crane],
        problem.release,
        open_nodes,
        0,
        int(problem.ready[crane]),
    )
    return [int(v) for v in route]


def greedy_route(problem: Problem, crane: int = 0) -> tuple[int, ...]:
    """The nearest-next route over every move crane ``crane`` may serve."""
    return tuple(greedy_order(problem, crane, np.flatnonzero(problem.eligible[crane])))


#: How a crane works the moves of its zone: ``(problem, crane, nodes) -> order``.
ORDERS: dict[OrderName, Callable[[Problem, int, Sequence[int]], list[int]]] = {
    "greedy": greedy_order,
    "arrival": lambda problem, crane, nodes: arrival_order(problem, nodes),
    "due": lambda problem, crane, nodes: due_order(problem, nodes),
}


def zoned(
    problem: Problem, order: OrderName, split: Sequence[Sequence[int]] | None = None
) -> Routes:
    """Each crane its zone (``split``, by default :func:`zones`), worked in ``order``
    (:data:`ORDERS`) and repaired to respect the precedences."""
    build = ORDERS[order]
    return tuple(
        tuple(respect_precedence(build(problem, k, list(nodes)), problem.precedence))
        for k, nodes in enumerate(zones(problem) if split is None else split)
    )


__all__ = [
    "ORDERS",
    "OrderName",
    "Routes",
    "arrival_order",
    "due_order",
    "greedy_order",
    "greedy_route",
    "respect_precedence",
    "zoned",
    "zones",
]
