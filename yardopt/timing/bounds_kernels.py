"""Compiled kernel of the cheap assignment bound (numba): a feasible dual by reduction,
read straight from a problem's shared matrices, without an ``n x n`` copy."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _row(matrix, start_row, service, closed, with_service, i, out):
    """Row ``i`` of one crane's tour matrix into ``out`` (travel, plus service; the
    start's row from ``start_row``; the return to node 0 free unless ``closed``; the
    diagonal forbidden)."""
    n = start_row.shape[0]
    big = np.iinfo(np.int64).max // 4
    for j in range(n):
        out[j] = start_row[j] if i == 0 else matrix[i, j]
    if with_service:
        for j in range(n):
            out[j] += service[j]
    if not closed:
        out[0] = 0
    out[i] = big


@njit(cache=True)
def reduction_dual(matrix, start_row, service, closed, with_service):
    """Row-then-column and column-then-row reduction of one crane's tour matrix: the
    larger of the two duals, a lower bound on every tour."""
    n = start_row.shape[0]
    big = np.iinfo(np.int64).max // 4
    row = np.empty(n, np.int64)
    rows = np.empty(n, np.int64)
    cols = np.full(n, big, np.int64)
    for i in range(n):
        _row(matrix, start_row, service, closed, with_service, i, row)
        low = big
        for j in range(n):
            c = row[j]
            if c < low:
                low = c
            if c < cols[j]:
                cols[j] = c
        rows[i] = low
    after_rows = np.full(n, big, np.int64)
    after_cols = np.empty(n, np.int64)
    for i in range(n):
        _row(matrix, start_row, service, closed, with_service, i, row)
        low = big
        r = rows[i]
        for j in range(n):
            c = row[j]
            if c - r < after_rows[j]:
                after_rows[j] = c - r
            if c - cols[j] < low:
                low = c - cols[j]
        after_cols[i] = low
    return max(rows.sum() + after_rows.sum(), cols.sum() + after_cols.sum())


@njit(cache=True)
def cheapest_in_kernel(matrices, matrix_of, start_travel, eligible):
    """``(N,)`` each node's cheapest way in: from any crane's start or any other node,
    on a crane that may serve both ends (node 0: 0)."""
    n_cranes, n = eligible.shape
    big = np.iinfo(np.int64).max // 4
    best = np.full(n, big, np.int64)
    for k in range(n_cranes):
        m = matrix_of[k]
        for j in range(1, n):
            if eligible[k, j] and start_travel[k, j] < best[j]:
                best[j] = start_travel[k, j]
        for i in range(1, n):
            if not eligible[k, i]:
                continue
            for j in range(1, n):
                if j != i and eligible[k, j] and matrices[m, i, j] < best[j]:
                    best[j] = matrices[m, i, j]
    best[0] = 0
    return best
