"""Compiled kernel of the greedy baseline (numba): the nearest-next order in one pass
per step over the open moves, without a temporary per step."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def greedy_kernel(matrix, start_row, service, release, open_nodes, start, ready):
    """The move picked soonest next, from node ``start`` free at ``ready``, over
    ``open_nodes`` (a mask); ties
    to the shorter travel, then the lower node. ``matrix`` holds the travel between
    moves, ``start_row`` the travel from the crane's start (node 0)."""
    n = open_nodes.shape[0]
    remaining = 0
    for j in range(n):
        if open_nodes[j]:
            remaining += 1
    route = np.empty(remaining, np.int64)
    current = start
    clock = ready
    for step in range(remaining):
        best = -1
        best_pick = 0
        best_hop = 0
        for j in range(n):
            if not open_nodes[j]:
                continue
            hop = start_row[j] if current == 0 else matrix[current, j]
            pick = max(clock + hop, release[j])
            if best < 0 or pick < best_pick or (pick == best_pick and hop < best_hop):
                best, best_pick, best_hop = j, pick, hop
        route[step] = best
        open_nodes[best] = False
        clock = best_pick + service[best]
        current = best
    return route
