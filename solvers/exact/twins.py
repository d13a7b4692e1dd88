"""Symmetry breaking for twin nodes of an additive circuit model.

Two nodes are twins when they have the same costs to and from every other node and
the same cost between them (TSPLIB's p43 has 13 groups of 2-4 such nodes, rbg323 and
br17 have them too). Relabelling twins in a tour leaves its cost unchanged, so some
optimal tour visits each group's members in index order: the model may demand that
order. Without it CP-SAT proves each bound once per permutation of the groups
(p43: 6^7 x 24 x 2^6, about 4 * 10^8 copies of every subtree).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np
from ortools.sat.python import cp_model


def twin_groups(cost: np.ndarray) -> list[list[int]]:
    """Groups of at least two twin nodes (node 0, the crane's start, in none), each in
    index order.

    Twins have the same row and the same column as multisets (each one's cost to the
    other stands where the other has its diagonal), so only nodes with equal sorted
    rows and columns are compared: ``O(n^2 log n)``, where comparing every pair took 1 s
    at 450 nodes on the solve's clock. Being twins is transitive (``i ~ j`` and
    ``j ~ k`` give equal rows, columns and mutual costs for ``i`` and ``k``), so
    comparing with a group's first member is enough.
    """
    n = cost.shape[0]
    plain = np.array(cost, copy=True)
    np.fill_diagonal(plain, 0)
    signature = np.concatenate([np.sort(plain, axis=1), np.sort(plain.T, axis=1)], axis=1)
    alike: dict[bytes, list[int]] = {}
    for i in range(1, n):
        alike.setdefault(signature[i].tobytes(), []).append(i)
    groups: list[list[int]] = []
    for candidates in alike.values():
        found: list[list[int]] = []
        for i in candidates:
            for group in found:
                if _twins(cost, i, group[0]):
                    group.append(i)
                    break
            else:
                found.append([i])
        groups += [g for g in found if len(g) > 1]
    return sorted(groups)


def _twins(cost: np.ndarray, i: int, j: int) -> bool:
    """Whether ``i`` and ``j`` have the same costs to and from every other node and the
    same cost between them."""
    other = np.ones(cost.shape[0], dtype=bool)
    other[[i, j]] = False
    return bool(
        cost[i, j] == cost[j, i]
        and np.array_equal(cost[i, other], cost[j, other])
        and np.array_equal(cost[other, i], cost[other, j])
    )


def ordered_route(route: Sequence[int], groups: list[list[int]]) -> tuple[int, ...]:
    """``route`` with each group's members relabelled into index order along it (the
    same cost: a hint that satisfies :func:`order_twins`)."""
    out = list(route)
    for group in groups:
        members = set(group)
        places = [k for k, node in enumerate(out) if node in members]
        for k, node in zip(places, sorted(group), strict=True):
            out[k] = node
    return tuple(out)


def order_twins(
    model: cp_model.CpModel, arcs: dict[tuple[int, int], Any], n: int, groups: list[list[int]]
) -> None:
    """Demand that each group's members are visited in index order; the arcs this
    rules out (a later twin straight before an earlier one, or first after the start)
    are fixed to false as well, which presolve removes at once."""
    # each node's place on the path from node 0 (a chain along the chosen arcs)
    place = [model.NewConstant(0)] + [model.NewIntVar(1, n - 1, f"pos{j}") for j in range(1, n)]
    for (i, j), lit in arcs.items():
        if j != 0:
            model.Add(place[j] == place[i] + 1).OnlyEnforceIf(lit)
    for group in groups:
        for earlier, later in itertools.pairwise(group):
            model.Add(place[earlier] < place[later])
        for k, later in enumerate(group):
            for earlier in group[:k]:
                if (later, earlier) in arcs:
                    model.Add(arcs[later, earlier] == 0)
            if k and (0, later) in arcs:
                model.Add(arcs[0, later] == 0)
