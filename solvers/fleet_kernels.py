"""Compiled kernels of the multi-crane search (numba): scoring and late acceptance.

Plans are ``(K, n)`` arrays of 1-based nodes with a length per crane. The
timing is :func:`yardopt.interference.dispatch_kernel`, the same list
scheduling the evaluator realises, so the search optimises what is reported.
Random numbers come in as arrays from the caller's seeded generator.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from solvers.levels import (
    INFEASIBLE,
    LATENESS,
    MAKESPAN,
    N_COMPONENTS,
    TRAVEL,
    WAITING,
    levels_of,
    lex_leq,
    lex_less,
)
from yardopt.interference_kernels import dispatch_kernel


@njit(cache=True)
def _arcs(routes, lengths, matrices, matrix_of, start_travel, service, arc_travel, arc_service):
    for k in range(routes.shape[0]):
        prev = 0
        m = matrix_of[k]
        for p in range(lengths[k]):
            j = routes[k, p]
            arc_travel[k, p] = start_travel[k, j] if prev == 0 else matrices[m, prev, j]
            arc_service[k, p] = service[k, j]
            prev = j


@njit(cache=True)
def plan_levels(
    routes, lengths, matrices, matrix_of, start_travel, service, release, due, truck, arrival,
    pred_ptr, pred_idx, pick_x, drop_x, start_x, safety, speed, weights, timed,
    arc_travel, arc_service, out,
):  # fmt: skip
    """The objective's levels (``out``) of a plan under the interference-aware dispatch;
    every level ``INFEASIBLE`` when its orders contradict the precedences."""
    _arcs(routes, lengths, matrices, matrix_of, start_travel, service, arc_travel, arc_service)
    components = np.zeros(N_COMPONENTS)
    moving = 0
    for k in range(routes.shape[0]):
        for p in range(lengths[k]):
            moving += arc_travel[k, p]
    components[TRAVEL] = moving
    if timed:
        empty = np.zeros(0, np.int64)
        start, end, _, _, _, ok = dispatch_kernel(
            routes, lengths, arc_travel, arc_service, release, release, pred_ptr, pred_idx,
            pick_x, drop_x, start_x, safety, speed, empty,
        )  # fmt: skip
        if not ok:
            out[:] = INFEASIBLE
            return
        makespan, waiting, late = 0, 0, 0
        for j in range(1, release.shape[0]):
            makespan = max(makespan, end[j])
            if truck[j] == 1:
                waiting += start[j] - arrival[j]
            elif truck[j] == 2:
                waiting += end[j] - arrival[j]
            late += max(end[j] - due[j], 0)
        components[LATENESS] = late
        components[WAITING] = waiting
        components[MAKESPAN] = makespan
    levels_of(components, weights, out)


@njit(cache=True)
def _remove(routes, lengths, k, p):
    node = routes[k, p]
    for q in range(p, lengths[k] - 1):
        routes[k, q] = routes[k, q + 1]
    lengths[k] -= 1
    return node


@njit(cache=True)
def _insert(routes, lengths, k, p, node):
    for q in range(lengths[k], p, -1):
        routes[k, q] = routes[k, q - 1]
    routes[k, p] = node
    lengths[k] += 1


@njit(cache=True)
def _locate(uniform, lengths, total):
    """The crane and position of move number ``uniform * total`` over all routes."""
    flat = min(int(uniform * total), total - 1)
    crane = 0
    while flat >= lengths[crane]:
        flat -= lengths[crane]
        crane += 1
    return crane, flat


@njit(cache=True)
def late_acceptance(
    routes, lengths, history, cursor, uniforms, eligible,
    matrices, matrix_of, start_travel, service, release, due, truck, arrival, pred_ptr, pred_idx,
    pick_x, drop_x, start_x, safety, speed, weights, timed, current, best, best_routes,
    best_lengths,
):  # fmt: skip
    """``uniforms.shape[0]`` steps of late-acceptance hill climbing (Burke & Bykov 2017).

    A step relocates one move (to any eligible crane and position), swaps two moves,
    or reverses a stretch of one crane's order; the result is kept when it is no
    worse (lexicographically, on the objective's levels) than the current plan or than
    the plan ``len(history)`` steps ago. Works in place on ``routes``/``lengths``,
    ``current`` (its levels), ``best``/``best_routes``/``best_lengths`` and
    ``history``; returns the history cursor and whether the best improved.
    """
    n_cranes, width = routes.shape
    levels = weights.shape[0]
    arc_travel = np.zeros((n_cranes, width), np.int64)
    arc_service = np.zeros((n_cranes, width), np.int64)
    cost = np.empty(levels)
    trial = routes.copy()
    trial_len = lengths.copy()
    total = 0
    for k in range(n_cranes):
        total += lengths[k]
    cranes = np.empty(n_cranes, np.int64)
    found = False
    for step in range(uniforms.shape[0]):
        u = uniforms[step]
        trial[:, :] = routes
        trial_len[:] = lengths
        a, p = _locate(u[1], trial_len, total)  # a move drawn uniformly: its crane, position
        kind = u[0]
        if kind < 0.5:
            node = _remove(trial, trial_len, a, p)
            count = 0
            for k in range(n_cranes):
                if eligible[k, node]:
                    cranes[count] = k
                    count += 1
            b = cranes[min(int(u[2] * count), count - 1)]
            q = min(int(u[3] * (trial_len[b] + 1)), trial_len[b])
            if b == a and q == p:
                continue
            _insert(trial, trial_len, b, q, node)
        elif kind < 0.8:
            b, q = _locate(u[2], trial_len, total)
            x, y = trial[a, p], trial[b, q]
            if x == y or not eligible[a, y] or not eligible[b, x]:
                continue
            trial[a, p], trial[b, q] = y, x
        else:
            if trial_len[a] < 2:
                continue
            q = min(int(u[2] * trial_len[a]), trial_len[a] - 1)
            lo, hi = min(p, q), max(p, q)
            if hi - lo > 12:  # short stretches: sweeps turn, they are not rebuilt
                hi = lo + 12
            while lo < hi:
                trial[a, lo], trial[a, hi] = trial[a, hi], trial[a, lo]
                lo += 1
                hi -= 1
        plan_levels(
            trial, trial_len, matrices, matrix_of, start_travel, service, release, due, truck,
            arrival, pred_ptr, pred_idx, pick_x, drop_x, start_x, safety, speed, weights, timed,
            arc_travel, arc_service, cost,
        )  # fmt: skip
        slot = cursor % history.shape[0]
        if lex_leq(cost, current) or lex_leq(cost, history[slot]):
            routes[:, :] = trial
            lengths[:] = trial_len
            current[:] = cost
            if lex_less(cost, best):
                best[:] = cost
                best_routes[:, :] = trial
                best_lengths[:] = trial_len
                found = True
        history[slot, :] = current
        cursor += 1
    return cursor, found
