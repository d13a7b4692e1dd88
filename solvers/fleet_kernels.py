"""Compiled kernels of the multi-crane search (numba): a plan as one dispatch list.

A plan is a list of every move (the order in which moves are dispatched) and the crane
of each. Dispatching the list in order, each move starts as soon as its crane, its
release, its predecessors and every move already dispatched on another crane allow:
exactly :func:`yardopt.timing.interference_kernels.dispatch_kernel` with a forced order, the
timing the evaluator realises. Because the list also says which of two conflicting
moves goes first, searching it decides the priorities at conflicts (which crane yields),
not only each crane's sequence: a serial schedule-generation scheme, which can
represent an optimal schedule for these regular objectives.

The current plan keeps its state before every position (each crane's ready time and
last move), each move's predecessor on its crane and the plan's totals, so a change at
positions ``p..q`` is re-timed from ``p`` only, and stops as soon as the new timing meets
the old one again: every crane ready at the same time at the same place, and every move
whose timing changed long enough ago (a full rail crossing) to constrain no later move.
The rest of the plan is then the old one: the trial's components are the totals plus
what the re-timed moves changed, and committing it touches the re-timed places only
(and the running maxima as far as they change), so neither costs the size of the day.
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
#   8 prev_on (the move before each on its crane, 0: none), 9 totals (lateness,
#   waiting, travel, reassigned), 10 pre_max, 11 suf_max, 12 suf_min_start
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
    end, ck_last, prev_on = S[4], S[7], S[8]
    t_end, tail, tail_len = T[1], T[4], T[5]
    e = max(b, init_clear[k, j])
    for u in range(tail_len.shape[0]):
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
        i = ck_last[p, u]
        while i != 0:
            if end[i] + horizon <= e:
                break
            d = clearance(u, k, drop_x[i], lo[i], hi[i], pick_x[j], lo[j], hi[j], safety)
            if d >= 0:
                e = max(e, end[i] + ticks(d, speed))
            i = prev_on[i]
    return e


@njit(cache=True)
def _partial_levels(comp, late, waiting, moving, moved, latest, weights, out):
    comp[:] = 0.0
    comp[LATENESS] = late
    comp[WAITING] = waiting
    comp[TRAVEL] = moving
    comp[MAKESPAN] = latest
    comp[REASSIGNED] = moved
    levels_of(comp, weights, out)


@njit(cache=True)
def trial_levels(P, S, T, p, q, seg, seg_crane, out, limit, every):
    """The objective's levels (``out``) of the current plan with positions ``p..q``
    replaced by ``seg`` on cranes ``seg_crane``; re-timed from ``p`` until the timing
    meets the current one again. Returns the position it met it at (``N`` if never,
    -1 if the change breaks a precedence: ``out`` is then ``INFEASIBLE``).

    With ``every > 0``, every ``every`` places past ``p`` the levels so far (the
    re-timed moves' changes, the rest as it was) are compared with ``limit``; a trial
    already worse is given up (returns -2). A delay mostly grows as it travels down the
    list, so this rarely gives up a trial that would have ended below ``limit``, and
    it never accepts one that does not: it is a filter of the search, not of the
    costs, which stay exact for every trial run to its end."""
    matrices, matrix_of, start_travel, service = P[0], P[1], P[2], P[3]
    release, due, truck, arrival, pred_ptr, pred_idx = P[4], P[5], P[6], P[7], P[8], P[9]
    horizon, weights, reassign = P[16], P[18], P[19]
    order, pos_of, crane_of, start, end, hop_of = S[0], S[1], S[2], S[3], S[4], S[5]
    ck_ready, ck_last, totals, pre_max, suf_max = S[6], S[7], S[9], S[10], S[11]
    suf_min_start = S[12]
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
    # the totals, then what each re-timed move changes (the moves at places p..met - 1
    # are the same set before and after: the change permutes places p..q < met)
    late = totals[0]
    waiting = totals[1]
    moving = totals[2]
    moved = totals[3]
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
        old_k = crane_of[j]
        moving += hop - hop_of[j]
        moved += reassign[k, j] - reassign[old_k, j]
        late += max(e - due[j], 0) - max(end[j] - due[j], 0)
        waiting += _truck_wait(truck, arrival, j, s, e) - _truck_wait(
            truck, arrival, j, start[j], end[j]
        )
        latest = max(latest, e)
        if s != start[j] or k != crane_of[j] or hop != hop_of[j]:
            changed_end = max(changed_end, max(e, end[j]))
        if every > 0 and r > p and (r - p) % every == 0:
            _partial_levels(comp, late, waiting, moving, moved, max(latest, suf_max[r + 1]),
                            weights, out)  # fmt: skip
            if not lex_leq(out, limit):
                return -2
        if r >= q and r + 1 < n and changed_end + horizon <= suf_min_start[r + 1]:
            same = True
            for c in range(n_cranes):
                if ready[c] != ck_ready[r + 1, c] or last[c] != ck_last[r + 1, c]:
                    same = False
                    break
            if same:
                met = r + 1
                latest = max(latest, suf_max[met])
                break
    _partial_levels(comp, late, waiting, moving, moved, latest, weights, out)
    return met


@njit(cache=True)
def rebuild(S, start_pos, met):
    """Re-derive the current plan's bookkeeping (checkpoints, each move's predecessor
    on its crane, running maxima) after its times changed at positions
    ``start_pos..met - 1`` only (the rest kept its times): in full there, and beyond
    only as far as the running figures change. Beyond ``met`` every crane's ready time
    and last move are the old ones (that is where the timing met), so the checkpoints
    and the links of later moves stand."""
    order, pos_of, crane_of, start, end = S[0], S[1], S[2], S[3], S[4]
    ck_ready, ck_last, prev_on, pre_max, suf_max, suf_min_start = (
        S[6], S[7], S[8], S[10], S[11], S[12],
    )  # fmt: skip
    n = order.shape[0]
    n_cranes = ck_ready.shape[1]
    for r in range(start_pos, met):
        j = order[r]
        k = crane_of[j]
        pos_of[j] = r
        for c in range(n_cranes):
            ck_ready[r + 1, c] = ck_ready[r, c]
            ck_last[r + 1, c] = ck_last[r, c]
        prev_on[j] = ck_last[r, k]
        ck_ready[r + 1, k] = end[j]
        ck_last[r + 1, k] = j
        pre_max[r + 1] = max(pre_max[r], end[j])
    for r in range(met, n):  # the running maximum, until it is the old one again
        value = max(pre_max[r], end[order[r]])
        if value == pre_max[r + 1]:
            break
        pre_max[r + 1] = value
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
    order, crane_of, start, end, hop_of, totals = S[0], S[2], S[3], S[4], S[5], S[9]
    t_start, t_end, t_hop, comp = T[0], T[1], T[2], T[9]
    for r in range(p, q + 1):
        order[r] = seg[r - p]
        crane_of[seg[r - p]] = seg_crane[r - p]
    for r in range(p, met):
        j = order[r]
        start[j] = t_start[j]
        end[j] = t_end[j]
        hop_of[j] = t_hop[j]
    totals[0] = np.int64(comp[LATENESS])
    totals[1] = np.int64(comp[WAITING])
    totals[2] = np.int64(comp[TRAVEL])
    totals[3] = np.int64(comp[REASSIGNED])
    rebuild(S, p, met)


@njit(cache=True, nogil=True)
def full_timing(P, S, T):
    """Time the whole current list from scratch (after loading a plan)."""
    due, truck, arrival, reassign = P[5], P[6], P[7], P[19]
    order, crane_of, start, end, hop_of, totals = S[0], S[2], S[3], S[4], S[5], S[9]
    n = order.shape[0]
    seg = order.copy()
    seg_crane = np.empty(n, np.int64)
    for r in range(n):
        seg_crane[r] = crane_of[order[r]]
    out = np.empty(P[18].shape[0])
    # a trial over every position with no current timing to meet: mark all changed
    start[:] = -1
    met = trial_levels(P, S, T, 0, n - 1, seg, seg_crane, out, out, 0)
    if met < 0:
        return False
    t_start, t_end, t_hop = T[0], T[1], T[2]
    totals[:] = 0
    for r in range(n):
        j = order[r]
        start[j] = t_start[j]
        end[j] = t_end[j]
        hop_of[j] = t_hop[j]
        totals[0] += max(end[j] - due[j], 0)
        totals[1] += _truck_wait(truck, arrival, j, start[j], end[j])
        totals[2] += hop_of[j]
        totals[3] += reassign[crane_of[j], j]
    rebuild(S, 0, n)
    return True


@njit(cache=True, nogil=True)
def current_levels(P, S, out):
    comp = np.zeros(N_COMPONENTS)
    totals, pre_max = S[9], S[10]
    n = S[0].shape[0]
    comp[LATENESS] = totals[0]
    comp[WAITING] = totals[1]
    comp[TRAVEL] = totals[2]
    comp[MAKESPAN] = pre_max[n]
    comp[REASSIGNED] = totals[3]
    levels_of(comp, P[18], out)


# ------------------------------------------------------------------ the search


@njit(cache=True)
def _propose(S, eligible, window, u, focus, lo, hi, seg, seg_crane):
    """A random neighbour of the current list as ``(p, q)`` and the new ``seg`` /
    ``seg_crane`` for those positions, all within places ``lo..hi - 1``; ``q < p`` when
    the draw is void.

    Moves: relocate a move (keeping its crane, or with another), swap two moves'
    places (who goes first), give a move to another crane, swap two moves' cranes, or
    give a run of one crane's moves (up to ``4 window`` places from the drawn one) to
    another crane as a block: a crane's hour of work moved at once, as after a
    breakdown, where one move at a time would first have to cross the zone border
    alone.
    The place changed is drawn uniformly half the time, else from ``focus`` (a
    cumulative weight per place, e.g. how long its truck waits), so the search spends
    its steps where the plan costs.
    """
    order, crane_of = S[0], S[2]
    n = order.shape[0]
    n_cranes = eligible.shape[0]
    width = hi - lo
    if u[4] < 0.5 or focus.shape[0] != n:
        a = lo + min(int(u[1] * width), width - 1)
    else:
        below = focus[lo - 1] if lo > 0 else 0.0
        drawn = below + u[1] * (focus[hi - 1] - below)
        a = min(max(int(np.searchsorted(focus, drawn, side="right")), lo), hi - 1)
    offset = min(int(u[2] * (2 * window + 1)), 2 * window) - window
    b = min(max(a + offset, lo), hi - 1)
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
    if kind >= 0.8:  # a run of one crane's work to another (a crane's hour, a breakdown's)
        target = min(int(u[3] * n_cranes), n_cranes - 1)
        source = crane_of[j]
        if target == source:
            return 0, -1
        p = a
        q = min(hi - 1, a + int(u[2] * 4 * window))
        for r in range(p, q + 1):
            i = order[r]
            seg[r - p] = i
            move = crane_of[i] == source and eligible[target, i]
            seg_crane[r - p] = target if move else crane_of[i]
        return p, q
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


@njit(cache=True, nogil=True)
def late_acceptance(
    P, S, T, eligible, window, uniforms, focus, lo, hi, history, cursor, current, best,
    best_order, best_crane, dirty, every,
):  # fmt: skip
    """``uniforms.shape[0]`` steps of late-acceptance hill climbing (Burke & Bykov 2017)
    over places ``lo..hi - 1`` of the dispatch list (the rest is re-timed as the changes
    reach it): a neighbour is kept when it is no worse (lexicographically, on the
    objective's levels) than the current plan or than the plan ``len(history)`` steps
    ago. Works in place; returns the history cursor and whether the best improved.
    ``dirty``: the places where the current list may differ from the best one (first,
    last; empty when last < first), so that keeping a new best copies those only.
    ``every``: how often a long re-timing looks whether it can still be accepted
    (``trial_levels``; 0: never).
    """
    levels = P[18].shape[0]
    limit = np.empty(levels)
    seg = np.empty(4 * window + 2, np.int64)
    seg_crane = np.empty(4 * window + 2, np.int64)
    cost = np.empty(levels)
    found = False
    for step in range(uniforms.shape[0]):
        p, q = _propose(S, eligible, window, uniforms[step], focus, lo, hi, seg, seg_crane)
        if q < p:
            continue
        slot = cursor % history.shape[0]
        limit[:] = history[slot] if lex_leq(current, history[slot]) else current
        # while the first level is above zero (a train late) a repair may pass through
        # worse places on the way (the late moves further down finish earlier): no
        # look-ahead then. At zero it is exact on the first level (what is late so far
        # stays late), a filter on the others
        look = every if levels == 1 or current[0] <= 0.0 else 0
        met = trial_levels(P, S, T, p, q, seg, seg_crane, cost, limit, look)
        if met >= 0 and lex_leq(cost, limit):
            commit(P, S, T, p, q, seg, seg_crane, met)
            dirty[0] = min(dirty[0], p)
            dirty[1] = max(dirty[1], q)
            if levels > 1 and cost[0] < current[0]:
                # the most important level improved (a late train fixed): every plan in
                # the history is now worse than anything with the new value, and would
                # let the later levels drift at random; start the history afresh
                history[:, :] = cost
            current[:] = cost
            if lex_less(cost, best):
                best[:] = cost
                for r in range(dirty[0], dirty[1] + 1):
                    best_order[r] = S[0][r]
                    best_crane[S[0][r]] = S[2][S[0][r]]
                dirty[0] = S[0].shape[0]
                dirty[1] = -1
                found = True
        history[slot, :] = current
        cursor += 1
    return cursor, found
