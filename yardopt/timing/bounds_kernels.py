"""Compiled kernel of the cheap assignment bound (numba): a feasible dual by reduction,
read straight from a problem's shared matrices, without an ``n x n`` copy."""

from __future__ import annotations

import numpy as np
from numba import njit

from yardopt.timing.interference_kernels import clearance, ticks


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


@njit(cache=True)
def gantry_speed_kernel(matrices, service, pick_x, drop_x):
    """The fastest gantry speed the times admit (x units per time unit): the largest
    ``|x distance| / time`` over every empty travel (a drop to another move's pick) and
    every loaded move (its pick to its drop), on every matrix and crane. Every time in
    the problem is then at least its x distance over this speed, and so is every chain
    of them (the triangle inequality on the rails). ``inf`` when a time of 0 covers a
    distance (no speed bounds it)."""
    n = pick_x.shape[0]
    fastest = 0.0
    for m in range(matrices.shape[0]):
        for i in range(1, n):
            for j in range(1, n):
                if i == j:
                    continue
                d = abs(drop_x[i] - pick_x[j])
                if d <= 0.0:
                    continue
                t = matrices[m, i, j]
                if t <= 0:
                    return np.inf
                if d / t > fastest:
                    fastest = d / t
    for k in range(service.shape[0]):
        for j in range(1, n):
            d = abs(drop_x[j] - pick_x[j])
            if d <= 0.0:
                continue
            if service[k, j] <= 0:
                return np.inf
            if d / service[k, j] > fastest:
                fastest = d / service[k, j]
    return fastest


@njit(cache=True)
def _ways_in_and_out(matrix, eligible_k, n):
    """Crane ``k``'s cheapest way out of and into every move (from or to another move it
    may serve) on its matrix; ``big`` where there is none."""
    big = np.iinfo(np.int64).max // 4
    out = np.full(n, big, np.int64)
    into = np.full(n, big, np.int64)
    for i in range(1, n):
        if not eligible_k[i]:
            continue
        for j in range(1, n):
            if j == i or not eligible_k[j]:
                continue
            t = matrix[i, j]
            if t < out[i]:
                out[i] = t
            if t < into[j]:
                into[j] = t
    return out, into


@njit(cache=True)
def least_handling(service_k, eligible_k, pick_x, drop_x, speed):
    """The least time crane ``k`` spends on a move beyond its gantry travel at
    ``speed``: its service less the x distance over the fastest gantry speed (the lock,
    hoisting and unlock). A chain with a move between two others costs at least this
    beyond the x distance it covers. 0 when no move is eligible."""
    least = np.inf
    for j in range(1, service_k.shape[0]):
        if not eligible_k[j]:
            continue
        moving = 0.0
        if speed > 0.0 and speed < np.inf:
            moving = abs(drop_x[j] - pick_x[j]) / speed
        handling = service_k[j] - moving
        if handling < least:
            least = handling
    if least == np.inf or least < 0.0:
        return 0.0
    return least


@njit(cache=True)
def distance_time(x_from, x_to, speed, handling):
    """The least time to get from ``x_from`` to ``x_to`` at the fastest gantry speed,
    plus ``handling`` (0 for a direct travel, :func:`least_handling` past a move)."""
    if speed > 0.0 and speed < np.inf:
        return np.int64(np.ceil(abs(x_to - x_from) / speed + handling - 1e-6))
    return np.int64(np.ceil(handling - 1e-6))


@njit(cache=True)
def gap_kernel(matrix, i, j, out, into, least_service, geo):
    """A lower bound on the time from move ``i``'s end to move ``j``'s pick when a crane
    (its ``matrix``, ways ``out`` and ``into``) does ``j`` after ``i``, any moves
    between: the direct travel, or a way out of ``i``, at least one service and a way
    into ``j``, never less than ``geo`` (the x distance at the fastest gantry speed
    plus the least handling of a move between)."""
    direct = np.int64(matrix[i, j])
    around = out[i] + least_service + into[j]
    if geo > around:
        around = geo
    return direct if direct < around else around


@njit(cache=True)
def truck_arc_kernel(
    matrices, matrix_of, start_travel, service, eligible, ready, trucks, earliest, kind,
    fastest, pick_x, drop_x, speed, big,
):  # fmt: skip
    """``(K + m, m)`` the extra waiting of truck move ``trucks[c]`` beyond its earliest
    start when its crane's previous truck move is row ``r`` (rows ``0..K-1``: the crane's
    start; row ``K + r``: truck move ``trucks[r]``), the cheapest crane that may do both;
    ``big`` where none may. A collecting truck also waits out its crane's service beyond
    the fastest one."""
    n_cranes, n = eligible.shape
    m = trucks.shape[0]
    inf = np.iinfo(np.int64).max // 4
    cost = np.full((n_cranes + m, m), big, np.float64)
    for k in range(n_cranes):
        matrix = matrices[matrix_of[k]]
        el = eligible[k]
        out, into = _ways_in_and_out(matrix, el, n)
        least = inf
        first_out = inf
        for j in range(1, n):
            if el[j]:
                if service[k, j] < least:
                    least = service[k, j]
                if start_travel[k, j] < first_out:
                    first_out = start_travel[k, j]
        handling = least_handling(service[k], el, pick_x, drop_x, speed)
        for c in range(m):
            j = trucks[c]
            if not el[j]:
                continue
            extra = 0
            if kind[c] == 2:
                extra = service[k, j] - fastest[c]
            # from the crane's start: directly, or by way of other moves
            reach = start_travel[k, j]
            around = first_out + least + into[j]
            if around < reach:
                reach = around
            wait = ready[k] + reach - earliest[c]
            if wait < 0:
                wait = 0
            if wait + extra < cost[k, c]:
                cost[k, c] = wait + extra
            for r in range(m):
                i = trucks[r]
                if r == c or not el[i]:
                    continue
                geo = distance_time(drop_x[i], pick_x[j], speed, handling)
                gap = gap_kernel(matrix, i, j, out, into, least, geo)
                wait = earliest[r] + service[k, i] + gap - earliest[c]
                if wait < 0:
                    wait = 0
                if wait + extra < cost[n_cranes + r, c]:
                    cost[n_cranes + r, c] = wait + extra
    return cost


@njit(cache=True)
def precedence_gap_kernel(
    matrices, matrix_of, service, eligible, pairs, pick_x, drop_x, speed, safety,
    clear_speed,
):  # fmt: skip
    """``(P,)`` the least time between the end of ``pairs[p, 0]`` and the pick of
    ``pairs[p, 1]``: on one crane the travel between them (or a service, when moves come
    between; never faster than the gantry at ``speed``), on two the clearance the
    rails' timing asks between them (their bodies closer than the safety distance), the
    smaller over every crane, or pair of cranes, that may do them."""
    n_cranes, n = eligible.shape
    inf = np.iinfo(np.int64).max // 4
    p_count = pairs.shape[0]
    gaps = np.full(p_count, inf, np.int64)
    lo = np.minimum(pick_x, drop_x)
    hi = np.maximum(pick_x, drop_x)
    for k in range(n_cranes):
        matrix = matrices[matrix_of[k]]
        el = eligible[k]
        least = inf
        for j in range(1, n):
            if el[j] and service[k, j] < least:
                least = service[k, j]
        handling = least_handling(service[k], el, pick_x, drop_x, speed)
        for p in range(p_count):
            i, j = pairs[p, 0], pairs[p, 1]
            if not (el[i] and el[j]):
                continue
            # directly, or with a move between: at least its service, and never faster
            # than the gantry (the ways in and out are left at 0: n^2 at 20,000 moves)
            around = np.int64(least)
            geo = distance_time(drop_x[i], pick_x[j], speed, handling)
            if geo > around:
                around = geo
            gap = np.int64(matrix[i, j])
            if around < gap:
                gap = around
            if gap < gaps[p]:
                gaps[p] = gap
    for p in range(p_count):
        i, j = pairs[p, 0], pairs[p, 1]
        for u in range(n_cranes):
            if not eligible[u, i]:
                continue
            for w in range(n_cranes):
                if w == u or not eligible[w, j]:
                    continue
                d = clearance(u, w, drop_x[i], lo[i], hi[i], pick_x[j], lo[j], hi[j], safety)
                wait = ticks(d, clear_speed) if d >= 0 else 0
                if wait < gaps[p]:
                    gaps[p] = wait
    for p in range(p_count):
        if gaps[p] >= inf:
            gaps[p] = 0
    return gaps
