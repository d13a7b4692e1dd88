"""Compiled kernels of the multi-crane search (numba): a plan as one dispatch list.

A plan is a list of every move (the order in which moves are dispatched) and the crane
of each. Dispatching the list in order, each move starts as soon as its crane, its
release, its predecessors and every move already dispatched on another crane allow:
exactly :func:`yardopt.timing.interference_kernels.dispatch_kernel` with a forced order, the
timing the evaluator realises. Because the list also says which of two conflicting
moves goes first, searching it decides the priorities at conflicts (which crane yields),
not only each crane's sequence: a serial schedule-generation scheme, which can
represent an optimal schedule for these regular objectives.

The current plan keeps its state before every position (each crane's ready time, last
move and route length) and prefix sums of its components, so a change at positions
``p..q`` is re-timed from ``p`` only, and stops as soon as the new timing meets the old
one again: every crane ready at the same time at the same place, and every move whose
timing changed long enough ago (a full rail crossing) to constrain no later move. The
rest of the plan is then the old one, and its components come from the prefix sums.
"Long enough" is measured against the earliest start of any move still to come in the
current plan: such a change can bind no later move, and the old binding ones are gone
with it.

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
    REASSIGNED,
    TRAVEL,
    WAITING,
    levels_of,
    lex_leq,
    lex_less,
)
from yardopt.timing.interference_kernels import clearance, ticks

# ------------------------------------------------------------------ the state of a plan
# Problem data ("P"), in this order, as a tuple:
#   0 matrices, 1 matrix_of, 2 start_travel, 3 service, 4 release, 5 due, 6 truck,
#   7 arrival, 8 pred_ptr, 9 pred_idx, 10 pick_x, 11 drop_x, 12 lo, 13 hi, 14 safety,
#   15 speed, 16 horizon, 17 init_clear, 18 weights, 19 reassign
# The current plan ("S"), as a tuple:
#   0 order, 1 pos_of, 2 crane_of, 3 start, 4 end, 5 hop, 6 ck_ready, 7 ck_last,
#   8 ck_len, 9 route, 10 pre, 11 pre_max, 12 suf_max, 13 suf_min_start
# Scratch of a trial ("T"), as a tuple:
#   0 t_start, 1 t_end, 2 t_hop, 3 stamp, 4 tail, 5 tail_len, 6 ready, 7 last,
#   8 counter (one-element array: the trial's stamp), 9 components


@njit(cache=True)
def _empty(matrices, matrix_of, start_travel, k, prev, j):
    if prev == 0:
        return start_travel[k, j]
    return matrices[matrix_of[k], prev, j]


@njit(cache=True)
def _truck_wait(truck, arrival, j, start, end):
    if truck[j] == 1:
        return start - arrival[j]
    if truck[j] == 2:
        return end - arrival[j]
    return 0


@njit(cache=True)
def initial_clearance(pick_x, lo, hi, until, park, low, high, safety, speed, eligible):
    """``(K, N)`` the earliest start of each move on each crane that the other cranes'
    holds allow (what they are busy with when the plan begins, or their start
    positions: they must make room first)."""
    n_cranes = until.shape[0]
    n = pick_x.shape[0]
    out = np.zeros((n_cranes, n), np.int64)
    for k in range(n_cranes):
        for j in range(1, n):
            if not eligible[k, j]:
                continue
            e = 0
            for u in range(n_cranes):
                if u != k:
                    d = clearance(u, k, park[u], low[u], high[u], pick_x[j], lo[j], hi[j], safety)
                    if d >= 0:
                        e = max(e, until[u] + ticks(d, speed))
            out[k, j] = e
    return out


@njit(cache=True)
def _start_of(P, S, T, p, j, k, b):
    """The earliest start of move ``j`` on crane ``k`` no earlier than ``b``, clear of
    every move dispatched before it on another crane (the trial's own first)."""
    pick_x, drop_x, lo, hi = P[10], P[11], P[12], P[13]
    safety, speed, horizon, init_clear = P[14], P[15], P[16], P[17]
    end, ck_len, route = S[4], S[8], S[9]
    t_end, tail, tail_len = T[1], T[4], T[5]
    e = max(b, init_clear[k, j])
    for u in range(route.shape[0]):
        if u == k:
            continue
        scan_prefix = True
        for idx in range(tail_len[u] - 1, -1, -1):
            i = tail[u, idx]
            if t_end[i] + horizon <= e:
                scan_prefix = False  # a crane's moves end in order: the rest ended earlier
                break
            d = clearance(u, k, drop_x[i], lo[i], hi[i], pick_x[j], lo[j], hi[j], safety)
            if d >= 0:
                e = max(e, t_end[i] + ticks(d, speed))
        if not scan_prefix:
            continue
        for idx in range(ck_len[p, u] - 1, -1, -1):
            i = route[u, idx]
            if end[i] + horizon <= e:
                break
            d = clearance(u, k, drop_x[i], lo[i], hi[i], pick_x[j], lo[j], hi[j], safety)
            if d >= 0:
                e = max(e, end[i] + ticks(d, speed))
    return e


@njit(cache=True)
def trial_levels(P, S, T, p, q, seg, seg_crane, out):
    """The objective's levels (``out``) of the current plan with positions ``p..q``
    replaced by ``seg`` on cranes ``seg_crane``; re-timed from ``p`` until the timing
    meets the current one again. Returns the position it met it at (``N`` if never,
    -1 if the change breaks a precedence: ``out`` is then ``INFEASIBLE``)."""
    matrices, matrix_of, start_travel, service = P[0], P[1], P[2], P[3]
    release, due, truck, arrival, pred_ptr, pred_idx = P[4], P[5], P[6], P[7], P[8], P[9]
    horizon, weights, reassign = P[16], P[18], P[19]
    order, pos_of, crane_of, start, end, hop_of = S[0], S[1], S[2], S[3], S[4], S[5]
    ck_ready, ck_last, pre, pre_max, suf_max = S[6], S[7], S[10], S[11], S[12]
    suf_min_start = S[13]
    t_start, t_end, t_hop, stamp, tail, tail_len = T[0], T[1], T[2], T[3], T[4], T[5]
    ready, last, counter, comp = T[6], T[7], T[8], T[9]
    n_cranes = ready.shape[0]
    n = order.shape[0]
    counter[0] += 1
    mark = counter[0]
    for k in range(n_cranes):
        ready[k] = ck_ready[p, k]
        last[k] = ck_last[p, k]
        tail_len[k] = 0
    late = pre[p, 0]
    waiting = pre[p, 1]
    moving = pre[p, 2]
    moved = pre[p, 3]
    latest = pre_max[p]
    changed_end = -1  # the latest end (new or old) of a move whose timing changed
    met = n
    for r in range(p, n):
        inside = r <= q
        j = seg[r - p] if inside else order[r]
        k = seg_crane[r - p] if inside else crane_of[j]
        hop = _empty(matrices, matrix_of, start_travel, k, last[k], j)
        b = max(ready[k] + hop, release[j])
        for x in range(pred_ptr[j], pred_ptr[j + 1]):
            i = pred_idx[x]
            if stamp[i] == mark:
                b = max(b, t_end[i])
            elif pos_of[i] < p:
                b = max(b, end[i])
            else:  # the predecessor comes later in the list: this order cannot be timed
                out[:] = INFEASIBLE
                return -1
        s = _start_of(P, S, T, p, j, k, b)
        e = s + service[k, j]
        t_start[j] = s
        t_end[j] = e
        t_hop[j] = hop
        stamp[j] = mark
        tail[k, tail_len[k]] = j
        tail_len[k] += 1
        ready[k] = e
        last[k] = j
        moving += hop
        moved += reassign[k, j]
        late += max(e - due[j], 0)
        waiting += _truck_wait(truck, arrival, j, s, e)
        latest = max(latest, e)
        if s != start[j] or k != crane_of[j] or hop != hop_of[j]:
            changed_end = max(changed_end, max(e, end[j]))
        if r >= q and r + 1 < n and changed_end + horizon <= suf_min_start[r + 1]:
            same = True
            for c in range(n_cranes):
                if ready[c] != ck_ready[r + 1, c] or last[c] != ck_last[r + 1, c]:
                    same = False
                    break
            if same:
                met = r + 1
                late += pre[n, 0] - pre[met, 0]
                waiting += pre[n, 1] - pre[met, 1]
                moving += pre[n, 2] - pre[met, 2]
                moved += pre[n, 3] - pre[met, 3]
                latest = max(latest, suf_max[met])
                break
    comp[:] = 0.0
    comp[LATENESS] = late
    comp[WAITING] = waiting
    comp[TRAVEL] = moving
    comp[MAKESPAN] = latest
    comp[REASSIGNED] = moved
    levels_of(comp, weights, out)
    return met


@njit(cache=True)
def rebuild(P, S, start_pos, met):
    """Re-derive the current plan's bookkeeping (checkpoints, routes, prefix and suffix
    figures) after its times changed at positions ``start_pos..met - 1`` only (the rest
    kept its times): in full there, and beyond only what the change shifts (route
    lengths where a move changed crane, prefix sums, suffix figures below)."""
    due, truck, arrival, reassign = P[5], P[6], P[7], P[19]
    order, pos_of, crane_of, start, end, hop_of = S[0], S[1], S[2], S[3], S[4], S[5]
    ck_ready, ck_last, ck_len, route, pre, pre_max, suf_max = (
        S[6], S[7], S[8], S[9], S[10], S[11], S[12],
    )  # fmt: skip
    suf_min_start = S[13]
    n = order.shape[0]
    n_cranes = ck_ready.shape[1]
    old_len = ck_len[met].copy()
    for r in range(start_pos, met):
        j = order[r]
        k = crane_of[j]
        pos_of[j] = r
        for c in range(n_cranes):
            ck_ready[r + 1, c] = ck_ready[r, c]
            ck_last[r + 1, c] = ck_last[r, c]
            ck_len[r + 1, c] = ck_len[r, c]
        route[k, ck_len[r, k]] = j
        ck_len[r + 1, k] = ck_len[r, k] + 1
        ck_ready[r + 1, k] = end[j]
        ck_last[r + 1, k] = j
        pre[r + 1, 0] = pre[r, 0] + max(end[j] - due[j], 0)
        pre[r + 1, 1] = pre[r, 1] + _truck_wait(truck, arrival, j, start[j], end[j])
        pre[r + 1, 2] = pre[r, 2] + hop_of[j]
        pre[r + 1, 3] = pre[r, 3] + reassign[k, j]
        pre_max[r + 1] = max(pre_max[r], end[j])
    # beyond ``met`` times, cranes' ready times and last moves are the old ones; route
    # lengths differ only for cranes that gained or lost a move
    moved = False
    for c in range(n_cranes):
        if ck_len[met, c] != old_len[c]:
            moved = True
    if met < n:
        for r in range(met, n):
            j = order[r]
            k = crane_of[j]
            pos_of[j] = r
            if moved:
                for c in range(n_cranes):
                    ck_len[r + 1, c] = ck_len[r, c]
                route[k, ck_len[r, k]] = j
                ck_len[r + 1, k] = ck_len[r, k] + 1
            pre[r + 1, 0] = pre[r, 0] + max(end[j] - due[j], 0)
            pre[r + 1, 1] = pre[r, 1] + _truck_wait(truck, arrival, j, start[j], end[j])
            pre[r + 1, 2] = pre[r, 2] + hop_of[j]
            pre[r + 1, 3] = pre[r, 3] + reassign[k, j]
            pre_max[r + 1] = max(pre_max[r], end[j])
    if met >= n:
        suf_max[n] = 0
        suf_min_start[n] = np.iinfo(np.int64).max // 4
    for r in range(min(met, n) - 1, -1, -1):
        new_max = max(suf_max[r + 1], end[order[r]])
        new_min = min(suf_min_start[r + 1], start[order[r]])
        if r < start_pos and new_max == suf_max[r] and new_min == suf_min_start[r]:
            break  # below the change the figures are as they were
        suf_max[r] = new_max
        suf_min_start[r] = new_min


@njit(cache=True)
def commit(P, S, T, p, q, seg, seg_crane, met):
    """Make the trial just evaluated (``trial_levels``) the current plan."""
    order, crane_of, start, end, hop_of = S[0], S[2], S[3], S[4], S[5]
    t_start, t_end, t_hop = T[0], T[1], T[2]
    for r in range(p, q + 1):
        order[r] = seg[r - p]
        crane_of[seg[r - p]] = seg_crane[r - p]
    for r in range(p, met):
        j = order[r]
        start[j] = t_start[j]
        end[j] = t_end[j]
        hop_of[j] = t_hop[j]
    rebuild(P, S, p, met)


@njit(cache=True)
def full_timing(P, S, T):
    """Time the whole current list from scratch (after loading a plan)."""
    order, crane_of, start, end, hop_of = S[0], S[2], S[3], S[4], S[5]
    n = order.shape[0]
    seg = order.copy()
    seg_crane = np.empty(n, np.int64)
    for r in range(n):
        seg_crane[r] = crane_of[order[r]]
    out = np.empty(P[18].shape[0])
    # a trial over every position with no current timing to meet: mark all changed
    start[:] = -1
    met = trial_levels(P, S, T, 0, n - 1, seg, seg_crane, out)
    if met < 0:
        return False
    t_start, t_end, t_hop = T[0], T[1], T[2]
    for r in range(n):
        j = order[r]
        start[j] = t_start[j]
        end[j] = t_end[j]
        hop_of[j] = t_hop[j]
    rebuild(P, S, 0, n)
    return True


@njit(cache=True)
def current_levels(P, S, out):
    comp = np.zeros(N_COMPONENTS)
    pre, pre_max = S[10], S[11]
    n = S[0].shape[0]
    comp[LATENESS] = pre[n, 0]
    comp[WAITING] = pre[n, 1]
    comp[TRAVEL] = pre[n, 2]
    comp[MAKESPAN] = pre_max[n]
    comp[REASSIGNED] = pre[n, 3]
    levels_of(comp, P[18], out)


# ------------------------------------------------------------------ the search


@njit(cache=True)
def _propose(S, eligible, window, u, focus, seg, seg_crane):
    """A random neighbour of the current list as ``(p, q)`` and the new ``seg`` /
    ``seg_crane`` for those positions; ``q < p`` when the draw is void.

    Moves: relocate a move (keeping its crane, or with another), swap two moves'
    places (who goes first), give a move to another crane, or swap two moves' cranes.
    The place changed is drawn uniformly half the time, else from ``focus`` (a
    cumulative weight per place, e.g. how long its truck waits), so the search spends
    its steps where the plan costs.
    """
    order, crane_of = S[0], S[2]
    n = order.shape[0]
    n_cranes = eligible.shape[0]
    if u[4] < 0.5 or focus.shape[0] != n:
        a = min(int(u[1] * n), n - 1)
    else:
        a = min(int(np.searchsorted(focus, u[1] * focus[n - 1], side="right")), n - 1)
    offset = min(int(u[2] * (2 * window + 1)), 2 * window) - window
    b = min(max(a + offset, 0), n - 1)
    kind = u[0]
    j = order[a]
    if kind < 0.35 or kind >= 0.85:  # relocate, maybe onto another crane
        if a == b and kind < 0.35:
            return 0, -1
        p, q = min(a, b), max(a, b)
        w = 0
        if a < b:
            for r in range(a + 1, b + 1):
                seg[w] = order[r]
                w += 1
            seg[w] = j
        else:
            seg[w] = j
            w += 1
            for r in range(b, a):
                seg[w] = order[r]
                w += 1
        for r in range(q - p + 1):
            seg_crane[r] = crane_of[seg[r]]
        if kind >= 0.85:
            target = min(int(u[3] * n_cranes), n_cranes - 1)
            if target == crane_of[j] or not eligible[target, j]:
                return 0, -1
            for r in range(q - p + 1):
                if seg[r] == j:
                    seg_crane[r] = target
        return p, q
    if kind < 0.6:  # swap two places
        if a == b:
            return 0, -1
        p, q = min(a, b), max(a, b)
        for r in range(p, q + 1):
            seg[r - p] = order[r]
            seg_crane[r - p] = crane_of[order[r]]
        seg[0], seg[q - p] = seg[q - p], seg[0]
        seg_crane[0], seg_crane[q - p] = seg_crane[q - p], seg_crane[0]
        return p, q
    if kind < 0.75:  # another crane, same place
        target = min(int(u[3] * n_cranes), n_cranes - 1)
        if target == crane_of[j] or not eligible[target, j]:
            return 0, -1
        seg[0] = j
        seg_crane[0] = target
        return a, a
    # swap the cranes of two moves
    i = order[b]
    ki, kj = crane_of[i], crane_of[j]
    if ki == kj or not eligible[ki, j] or not eligible[kj, i]:
        return 0, -1
    p, q = min(a, b), max(a, b)
    for r in range(p, q + 1):
        seg[r - p] = order[r]
        seg_crane[r - p] = crane_of[order[r]]
    seg_crane[a - p] = ki
    seg_crane[b - p] = kj
    return p, q


@njit(cache=True)
def late_acceptance(
    P, S, T, eligible, window, uniforms, focus, history, cursor, current, best, best_order,
    best_crane,
):  # fmt: skip
    """``uniforms.shape[0]`` steps of late-acceptance hill climbing (Burke & Bykov 2017)
    over the dispatch list: a neighbour is kept when it is no worse (lexicographically,
    on the objective's levels) than the current plan or than the plan ``len(history)``
    steps ago. Works in place; returns the history cursor and whether the best improved.
    """
    levels = P[18].shape[0]
    seg = np.empty(2 * window + 2, np.int64)
    seg_crane = np.empty(2 * window + 2, np.int64)
    cost = np.empty(levels)
    found = False
    for step in range(uniforms.shape[0]):
        p, q = _propose(S, eligible, window, uniforms[step], focus, seg, seg_crane)
        if q < p:
            continue
        met = trial_levels(P, S, T, p, q, seg, seg_crane, cost)
        slot = cursor % history.shape[0]
        if met >= 0 and (lex_leq(cost, current) or lex_leq(cost, history[slot])):
            commit(P, S, T, p, q, seg, seg_crane, met)
            if levels > 1 and cost[0] < current[0]:
                # the most important level improved (a late train fixed): every plan in
                # the history is now worse than anything with the new value, and would
                # let the later levels drift at random; start the history afresh
                history[:, :] = cost
            current[:] = cost
            if lex_less(cost, best):
                best[:] = cost
                best_order[:] = S[0]
                best_crane[:] = S[2]
                found = True
        history[slot, :] = current
        cursor += 1
    return cursor, found
