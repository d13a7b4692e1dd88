"""Compiled kernels of the multi-crane timing (numba): dispatch and realisation.

:mod:`yardopt.timing.interference` drives them and documents the model; solvers that time
plans inside their own compiled loops (``solvers.fleet_kernels``) call
:func:`dispatch_kernel` directly, and the exact model prices conflicts with
:func:`clearance` and :func:`ticks`.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def clearance(u, w, exit_i, lo_i, hi_i, entry_j, lo_j, hi_j, safety):
    """Distance the cranes must cover between ``i`` ending on ``u`` and ``j`` starting
    on ``w``, or -1 when their bodies never come too close."""
    gap = safety * abs(w - u)
    if u < w:
        if hi_i + gap <= lo_j + 1e-9:
            return -1.0
        d = max(exit_i - (lo_j - gap), (hi_i + gap) - entry_j, 0.0)
        if w - u > 1:  # a crane in between must get from right of i to left of j
            d = max(d, hi_i + gap - lo_j)
        return d
    if hi_j + gap <= lo_i + 1e-9:
        return -1.0
    d = max((hi_j + gap) - exit_i, entry_j - (lo_i - gap), 0.0)
    if u - w > 1:
        d = max(d, hi_j + gap - lo_i)
    return d


@njit(cache=True)
def ticks(distance, speed):
    if distance <= 1e-9:
        return 0
    return int(np.ceil(distance / speed - 1e-9))


@njit(cache=True)
def crossing_ticks(pick_x, drop_x, extent, n_cranes, safety, speed):
    """Time to cross every move's range and ``extent`` (where the cranes start or hold),
    with room for all cranes: no clearance (nor repair delay) is ever longer. Node 0 is
    not a move."""
    hi = max(max(pick_x[1:].max(), drop_x[1:].max()), extent.max())
    lo = min(min(pick_x[1:].min(), drop_x[1:].min()), extent.min())
    return max(1, ticks(hi - lo + safety * n_cranes, speed))


@njit(cache=True)
def _crane_of(routes, lengths, n):
    """The crane of every node (-1: on no route)."""
    crane_of = np.full(n, -1, np.int64)
    for k in range(routes.shape[0]):
        for p in range(lengths[k]):
            crane_of[routes[k, p]] = k
    return crane_of


@njit(cache=True)
def _clear_of_holds(routes, lengths, hold_until, hold_park, hold_low, hold_high, pick_x, lo, hi,
                    safety, speed):  # fmt: skip
    """Per place of each route, the earliest its move can start with the other cranes'
    holds (what they are still busy with when the plan begins) cleared."""
    n_cranes = routes.shape[0]
    out = np.full(routes.shape, np.iinfo(np.int64).min, np.int64)
    for k in range(n_cranes):
        for p in range(lengths[k]):
            j = routes[k, p]
            for u in range(n_cranes):
                if u != k:
                    d = clearance(
                        u, k, hold_park[u], hold_low[u], hold_high[u], pick_x[j], lo[j], hi[j],
                        safety,
                    )  # fmt: skip
                    if d >= 0:
                        out[k, p] = max(out[k, p], hold_until[u] + ticks(d, speed))
    return out


# The dispatch keeps its loop over the moves whole: a compiled helper that takes arrays
# and runs once per move costs two reference counts per array on every call (numba
# inlines the code, not the counting), which measured twice the dispatch's time on a
# day of 800 moves. What runs once per call is cut out.
@njit(cache=True)
def dispatch_kernel(routes, lengths, arc_travel, arc_service, release, true_release, pred_ptr,
                    pred_idx, pick_x, drop_x, start_x, hold_until, hold_park, hold_low, hold_high,
                    safety, speed, order):  # fmt: skip
    """The dispatch (list scheduling; see the module docstring).

    ``release`` may include repair delays over ``true_release``, which alone counts
    toward ``free_start``. ``order`` (length 0 for greedy) fixes the dispatch order;
    greedily, the crane whose next move can start first goes next (ties to the lower
    crane index). Each crane ``u`` begins free at ``hold_until[u]`` and holds
    ``[hold_low[u], hold_high[u]]`` until then, leaving from ``hold_park[u]`` (its
    start when it is free from time 0): a move of another crane clears that as it
    clears a move. Returns ``start, end, free_start, crane, dispatched, ok``; ``ok`` is
    False when the routes contradict the precedences (a deadlock).
    """
    n_cranes = routes.shape[0]
    n = release.shape[0]
    start = np.zeros(n, np.int64)
    end = np.zeros(n, np.int64)
    free = np.zeros(n, np.int64)
    crane_of = _crane_of(routes, lengths, n)
    lo = np.minimum(pick_x, drop_x)
    hi = np.maximum(pick_x, drop_x)
    extent = np.concatenate((start_x, hold_low, hold_high))
    horizon = crossing_ticks(pick_x, drop_x, extent, n_cranes, safety, speed) + 1
    held = _clear_of_holds(
        routes, lengths, hold_until, hold_park, hold_low, hold_high, pick_x, lo, hi, safety, speed
    )
    done = np.zeros(n, np.bool_)
    ptr = np.zeros(n_cranes, np.int64)
    ready = hold_until.copy()
    est = np.full(n_cranes, -1, np.int64)  # cached earliest start of the next move
    dispatched = np.empty(n - 1, np.int64)
    for step in range(lengths.sum()):
        forced = -1
        if order.shape[0] > 0:
            j = order[step]
            forced = crane_of[j]
            if forced < 0 or ptr[forced] >= lengths[forced] or routes[forced, ptr[forced]] != j:
                return start, end, free, crane_of, dispatched[:step], False
        chosen = -1
        best = np.iinfo(np.int64).max
        for k in range(n_cranes):  # the crane whose next move can start first
            if ptr[k] >= lengths[k] or (forced >= 0 and k != forced):
                continue
            j = routes[k, ptr[k]]
            blocked = False
            b = max(ready[k] + arc_travel[k, ptr[k]], true_release[j])
            for q in range(pred_ptr[j], pred_ptr[j + 1]):
                if not done[pred_idx[q]]:
                    blocked = True
                    break
                b = max(b, end[pred_idx[q]])
            if blocked:
                continue
            free[j] = b
            b = max(b, release[j])  # a repair delay, not a free start
            if est[k] < 0:  # a new next move: check it against everything so far
                e = max(b, held[k, ptr[k]])
                for u in range(n_cranes):
                    if u == k:
                        continue
                    # a crane's moves end in route order; none that ended a full rail
                    # crossing ago can bind, so scan back from the latest
                    for p in range(ptr[u] - 1, -1, -1):
                        i = routes[u, p]
                        if end[i] + horizon <= e:
                            break
                        d = clearance(
                            u, k, drop_x[i], lo[i], hi[i], pick_x[j], lo[j], hi[j], safety
                        )
                        if d >= 0:
                            e = max(e, end[i] + ticks(d, speed))
                est[k] = e
            value = max(est[k], b)
            if value < best:
                best = value
                chosen = k
        if chosen < 0 or best == np.iinfo(np.int64).max:
            return start, end, free, crane_of, dispatched[:step], False
        k = chosen
        j = routes[k, ptr[k]]
        start[j] = best
        end[j] = best + arc_service[k, ptr[k]]
        done[j] = True
        dispatched[step] = j
        ready[k] = end[j]
        ptr[k] += 1
        est[k] = -1
        for w in range(n_cranes):  # the new move constrains every other crane's next one
            if w == k or ptr[w] >= lengths[w] or est[w] < 0:
                continue
            m = routes[w, ptr[w]]
            d = clearance(k, w, drop_x[j], lo[j], hi[j], pick_x[m], lo[m], hi[m], safety)
            if d >= 0:
                est[w] = max(est[w], end[j] + ticks(d, speed))
    return start, end, free, crane_of, dispatched, True


@njit(cache=True)
def _extent(leg, x, t, horizon, side):
    """Crane body toward a neighbour at grid point ``t`` on the interval before
    (``side`` 0) or after (1) it: the leg's range edge while a move is in
    progress there, else the position at ``t``. NaN when there is no interval."""
    iv = t - 1 if side == 0 else t
    if iv < 0 or iv >= horizon:
        return np.nan
    edge = leg[iv]
    return x[t] if np.isnan(edge) else edge


@njit(cache=True)
def _grid_horizon(routes, lengths, end, hold_until):
    """The last grid point any crane is busy at (at least 1)."""
    horizon = 1
    for k in range(routes.shape[0]):
        horizon = max(horizon, hold_until[k])
        if lengths[k] > 0:
            horizon = max(horizon, end[routes[k, lengths[k] - 1]])
    return horizon


@njit(cache=True)
def _pins(routes, lengths, start, end, pick_x, drop_x, start_x, hold_since, hold_arrives,
          hold_until, hold_park, hold_low, hold_high, horizon):  # fmt: skip
    """Where each crane must be at each grid point (``pin``; NaN: free to move) and the
    range its body occupies on each unit interval (``leg_lo``, ``leg_hi``; NaN: none):
    its hold, then its moves."""
    n_cranes = routes.shape[0]
    pin = np.full((n_cranes, horizon + 1), np.nan)
    leg_lo = np.full((n_cranes, horizon), np.nan)  # per unit interval (t, t + 1)
    leg_hi = np.full((n_cranes, horizon), np.nan)
    for k in range(n_cranes):
        pin[k, 0] = start_x[k]
        s, a, e = hold_since[k], hold_arrives[k], hold_until[k]
        pin[k, s] = start_x[k]
        for t in range(s + 1, e + 1):
            frac = 1.0 if t >= a else (t - s) / (a - s)
            pin[k, t] = start_x[k] + (hold_park[k] - start_x[k]) * frac
        for t in range(s, e):
            leg_lo[k, t] = hold_low[k]
            leg_hi[k, t] = hold_high[k]
        for p in range(lengths[k]):
            j = routes[k, p]
            s, e = start[j], end[j]
            for t in range(s, e + 1):
                frac = 0.0 if e == s else (t - s) / (e - s)
                pin[k, t] = pick_x[j] + (drop_x[j] - pick_x[j]) * frac
            for t in range(s, e):
                leg_lo[k, t] = min(pick_x[j], drop_x[j])
                leg_hi[k, t] = max(pick_x[j], drop_x[j])
    return pin, leg_lo, leg_hi


@njit(cache=True)
def _lowest_forward(k, lower, pin, leg_lo, leg_hi, low, safety, speed, horizon, tol):
    """Forward pass of crane ``k``'s lowest trajectory: clear of its left neighbour's
    lowest one and through its pins, at most ``speed`` down per tick. Returns the grid
    point where that fails, or -1."""
    g = lower[k]
    # the neighbour's rows taken once: a row view made inside the loop costs a reference
    # count per grid point (4 of them), 3.8x the pass's time at a day's 860,000 points
    # (and each value read once into a local: the writes to g could alias the rows)
    left_leg, left_x = leg_hi[max(k - 1, 0)], lower[max(k - 1, 0)]
    own_leg, own_pin, floor = leg_lo[k], pin[k], low[k]
    for t in range(horizon + 1):
        bound = floor
        ok = True
        if k > 0:
            for side in range(2):
                other = _extent(left_leg, left_x, t, horizon, side)
                if np.isnan(other):
                    continue
                own = own_leg[t - 1 if side == 0 else t]
                if not np.isnan(own):  # in a move: its range must clear
                    if own < other + safety - tol:
                        ok = False
                else:
                    bound = max(bound, other + safety)
        here = own_pin[t]
        if not np.isnan(here):
            if not ok or bound > here + tol:
                return t
            if t > 0 and g[t - 1] - speed > here + tol:
                return t
            g[t] = here
        else:
            if not ok:
                return t
            g[t] = bound if t == 0 else max(bound, g[t - 1] - speed)
    return -1


@njit(cache=True)
def _lowest(k, lower, pin, leg_lo, leg_hi, low, high, safety, speed, horizon, tol):
    """Crane ``k``'s lowest trajectory (into ``lower[k]``): the forward pass, then back
    so that it reaches each pin in time, and within its reach. Returns the grid point
    where that fails and whether it failed going forward, or ``(-1, True)``."""
    failed = _lowest_forward(k, lower, pin, leg_lo, leg_hi, low, safety, speed, horizon, tol)
    if failed >= 0:
        return failed, True
    g, own_pin, ceiling = lower[k], pin[k], high[k] + tol
    for t in range(horizon - 1, -1, -1):
        reach = g[t + 1] - speed
        here = own_pin[t]
        if np.isnan(here):
            g[t] = max(g[t], reach)
        elif reach > here + tol:
            return t, False
    for t in range(horizon + 1):
        if np.isnan(own_pin[t]) and g[t] > ceiling:
            return t, True
    return -1, True


@njit(cache=True)
def _room_left(k, x, pin, leg_lo, high, safety, speed, horizon, upper, neg_lo, neg_x):
    """Into ``upper``: the highest crane ``k`` may be at each grid point, below its
    right neighbour's trajectory (already placed in ``x``) and within its speed."""
    n_cranes = x.shape[0]
    right = k < n_cranes - 1
    own_leg, own_pin, ceiling = leg_lo[k], pin[k], high[k]  # rows once (_lowest_forward)
    if right:  # mirrored, so _extent gives the right neighbour's low edge
        right_leg, right_x = leg_lo[k + 1], x[k + 1]
        for iv in range(horizon):
            neg_lo[iv] = -right_leg[iv]
        for t in range(horizon + 1):
            neg_x[t] = -right_x[t]
    for t in range(horizon + 1):
        room = ceiling
        if right:
            for side in range(2):
                iv = t - 1 if side == 0 else t
                if iv < 0 or iv >= horizon or not np.isnan(own_leg[iv]):
                    continue
                other = -_extent(neg_lo, neg_x, t, horizon, side)
                room = min(room, other - safety)
        here = own_pin[t]
        upper[t] = room if np.isnan(here) else here
    for t in range(1, horizon + 1):
        if np.isnan(own_pin[t]):
            upper[t] = min(upper[t], upper[t - 1] + speed)
    for t in range(horizon - 1, -1, -1):
        if np.isnan(own_pin[t]):
            upper[t] = min(upper[t], upper[t + 1] + speed)


@njit(cache=True)
def _move_toward_pins(k, x, lower, upper, pin, start_x, speed, horizon, target):
    """Crane ``k``'s trajectory (into ``x[k]``): as directly as it can toward its next
    pin, inside ``[lower[k], upper]``."""
    own_pin, own_x, floor = pin[k], x[k], lower[k]  # rows once (_lowest_forward)
    nxt = np.nan  # after its last move a crane stays where it is
    for t in range(horizon, -1, -1):
        here = own_pin[t]
        if not np.isnan(here):
            nxt = here
        target[t] = nxt
    own_x[0] = start_x[k]
    for t in range(1, horizon + 1):
        here = own_pin[t]
        if not np.isnan(here):
            own_x[t] = here
        else:
            was = own_x[t - 1]
            goal = was if np.isnan(target[t]) else target[t]
            step = min(max(goal - was, -speed), speed)
            own_x[t] = min(max(was + step, floor[t]), upper[t])


@njit(cache=True)
def realise_kernel(
    routes,
    lengths,
    start,
    end,
    pick_x,
    drop_x,
    start_x,
    low,
    high,
    safety,
    speed,
    hold_since,
    hold_arrives,
    hold_until,
    hold_park,
    hold_low,
    hold_high,
):
    """Trajectories on the integer time grid for a fixed timing.

    Positions live on grid points; a move in progress occupies its whole range
    on the open unit intervals it spans, so two cranes may hand over a place at
    the same instant. A crane still busy when the plan begins (``hold_*``) is pinned
    to its hold's path and occupies the hold's range until it is free. Returns
    ``(x, failed_crane, failed_time, forward)``; ``x`` is ``(K, T + 1)`` and
    ``failed_crane`` is -1 when the timing is realisable.
    """
    n_cranes = routes.shape[0]
    horizon = _grid_horizon(routes, lengths, end, hold_until)
    pin, leg_lo, leg_hi = _pins(
        routes, lengths, start, end, pick_x, drop_x, start_x, hold_since, hold_arrives,
        hold_until, hold_park, hold_low, hold_high, horizon,
    )  # fmt: skip
    lower = np.empty((n_cranes, horizon + 1))
    x = np.empty((n_cranes, horizon + 1))
    tol = 1e-7
    # left to right: the lowest trajectory clear of the left neighbour
    for k in range(n_cranes):
        t, forward = _lowest(k, lower, pin, leg_lo, leg_hi, low, high, safety, speed, horizon, tol)
        if t >= 0:
            return x, k, t, forward
    # right to left: move toward the next move, inside [lowest, room left by the right]
    upper = np.empty(horizon + 1)
    target = np.empty(horizon + 1)
    neg_lo = np.empty(horizon)
    neg_x = np.empty(horizon + 1)
    for k in range(n_cranes - 1, -1, -1):
        _room_left(k, x, pin, leg_lo, high, safety, speed, horizon, upper, neg_lo, neg_x)
        _move_toward_pins(k, x, lower, upper, pin, start_x, speed, horizon, target)
    return x, -1, -1, True


@njit(cache=True)
def route_times(arc_travel, service, release, nodes, ready):
    """Pick and end times along one crane's route on its own (no other crane), from
    ``ready`` on: each pick as soon as the crane arrives and the move is released."""
    picks = np.empty(nodes.shape[0], np.int64)
    ends = np.empty(nodes.shape[0], np.int64)
    clock = ready
    for p in range(nodes.shape[0]):
        j = nodes[p]
        pick = max(clock + arc_travel[p], release[j])
        clock = pick + service[j]
        picks[p] = pick
        ends[p] = clock
    return picks, ends
