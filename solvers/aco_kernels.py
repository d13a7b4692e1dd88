"""Compiled kernels of the ant colony solver (numba): construction, local search, timing.

Tours are cyclic arrays of node ids starting at node 0 (the crane's start, or
TSPLIB's first city); costs are integer matrices. Random numbers come in as
arrays drawn from the caller's seeded generator, so a run is reproducible.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from solvers.levels import (
    LATENESS,
    MAKESPAN,
    N_COMPONENTS,
    TOUR,
    TRAVEL,
    WAITING,
    levels_of,
    lex_less,
    read_only,
)

# --------------------------------------------------------------------------- construction


@njit(cache=True)
def _pick(weights, candidates, best_j, total, u_exploit, u_sample, q0):
    """The pseudo-random proportional rule: the best candidate with probability q0,
    else one drawn in proportion to its weight (roulette wheel)."""
    if u_exploit < q0 or total <= 0.0:
        return best_j
    target = u_sample * total
    acc = 0.0
    for c in range(weights.shape[0]):
        if weights[c] > 0.0:
            acc += weights[c]
            if acc >= target:
                return candidates[c]
    return best_j


@njit(cache=True)
def _weight(tau, static, travel, service, release, beta, timed, clock, i, j):
    """``tau * eta^beta`` for the arc ``i -> j``: ``static`` is the precomputed
    ``eta^beta`` of a candidate arc (negative: compute ``1 / (travel + 1)``); a timed
    heuristic counts the wait for the truck: ``eta = 1 / (max(travel, release - now) +
    service + 1)``."""
    if timed:
        ready = max(travel[i, j], release[j] - clock)
        return tau[i, j] * (1.0 / (ready + service[j] + 1.0)) ** beta
    if static >= 0.0:
        return tau[i, j] * static
    return tau[i, j] * (1.0 / (travel[i, j] + 1.0)) ** beta


@njit(cache=True)
def construct(
    tau, cand, eta, travel, service, release, beta, timed, q0, xi, tau0, local_update, uniforms
):
    """One ant's tour by the pseudo-random proportional rule (Dorigo & Gambardella 1997).

    ``eta[i, c]`` is the static heuristic ``eta^beta`` of candidate ``c`` of node ``i``
    (used unless ``timed``; ``travel`` gives it for other arcs); with
    probability ``q0`` the ant takes the best ``tau * eta^beta`` among its candidates,
    otherwise it samples them in proportion. With no unvisited candidate it takes the
    best of all unvisited nodes. ``local_update`` applies ACS's
    ``tau = (1 - xi) tau + xi tau0`` to each arc taken. With ``timed`` the ant keeps the
    clock (release times) and the heuristic is :func:`_weight`'s timed form.
    """
    n = tau.shape[0]
    k = cand.shape[1]
    tour = np.empty(n, dtype=np.int64)
    visited = np.zeros(n, dtype=np.bool_)
    weights = np.empty(k, dtype=np.float64)
    tour[0] = 0
    visited[0] = True
    current = 0
    clock = 0
    for step in range(1, n):
        total = 0.0
        best_w = -1.0
        best_j = -1
        for c in range(k):
            j = cand[current, c]
            if visited[j]:
                weights[c] = 0.0
                continue
            w = _weight(
                tau, eta[current, c], travel, service, release, beta, timed, clock, current, j
            )
            weights[c] = w
            total += w
            if w > best_w:
                best_w = w
                best_j = j
        if best_j < 0:
            for j in range(n):
                if not visited[j]:
                    w = _weight(tau, -1.0, travel, service, release, beta, timed, clock, current, j)
                    if w > best_w:
                        best_w = w
                        best_j = j
            chosen = best_j
        else:
            chosen = _pick(
                weights,
                cand[current],
                best_j,
                total,
                uniforms[2 * step],
                uniforms[2 * step + 1],
                q0,
            )
        if local_update:
            tau[current, chosen] = (1.0 - xi) * tau[current, chosen] + xi * tau0
        if timed:
            clock = max(clock + travel[current, chosen], release[chosen]) + service[chosen]
        tour[step] = chosen
        visited[chosen] = True
        current = chosen
    if local_update and not timed:  # the closing arc of a tour
        tau[current, 0] = (1.0 - xi) * tau[current, 0] + xi * tau0
    return tour


# --------------------------------------------------------------------------- costs


@njit(cache=True)
def tour_cost(cost, tour):
    """Closed-tour cost on ``cost`` (return to the start included)."""
    n = tour.shape[0]
    total = 0
    for i in range(n - 1):
        total += cost[tour[i], tour[i + 1]]
    return total + cost[tour[n - 1], tour[0]]


@njit(cache=True)
def tour_levels(travel, service, release, due, truck, arrival, tour, weights, out):
    """The objective's levels (``out``) of an open path from node 0, timed: each pick
    once the crane is there and the move released."""
    clock = 0
    waiting = 0
    late = 0
    moving = 0
    prev = 0
    for step in range(1, tour.shape[0]):
        j = tour[step]
        hop = travel[prev, j]
        moving += hop
        pick = max(clock + hop, release[j])
        clock = pick + service[j]
        if truck[j] == 1:
            waiting += pick - arrival[j]
        elif truck[j] == 2:
            waiting += clock - arrival[j]
        late += max(clock - due[j], 0)
        prev = j
    components = np.zeros(N_COMPONENTS)
    components[LATENESS] = late
    components[WAITING] = waiting
    components[TRAVEL] = moving
    components[MAKESPAN] = clock
    levels_of(components, weights, out)


# --------------------------------------------------------------------------- local search


@njit(cache=True)
def _move_segment(tour, pos, first, last, after):
    """Move the cyclic segment first..last (by node) to just after node ``after``,
    keeping its orientation; rebuild ``pos``."""
    n = tour.shape[0]
    out = np.empty(n, dtype=np.int64)
    p_first = pos[first]
    p_last = pos[last]
    seg_len = (p_last - p_first) % n + 1
    # walk the rest of the cycle from the node after the segment up to ``after``
    w = 0
    i = (p_last + 1) % n
    while True:
        node = tour[i]
        out[w] = node
        w += 1
        if node == after:
            break
        i = (i + 1) % n
    for s in range(seg_len):
        out[w] = tour[(p_first + s) % n]
        w += 1
    i = (pos[after] + 1) % n
    while w < n:
        out[w] = tour[i]
        w += 1
        i = (i + 1) % n
    # keep node 0 first, so open paths keep their fixed start
    shift = 0
    for s in range(n):
        if out[s] == 0:
            shift = s
            break
    for s in range(n):
        tour[s] = out[(s + shift) % n]
        pos[tour[s]] = s


@njit(cache=True)
def or3opt(cost, tour, cand_out, cand_in, max_passes):
    """Orientation-preserving 3-opt with neighbour lists and don't-look bits.

    The only pure 3-opt reconnection that reverses no segment moves a segment
    elsewhere unchanged (or-opt with segments of any length; the restricted 3-opt
    of Dorigo & Gambardella 1997 for the ATSP). Moves are found from the first
    added arc, kept only while the partial gain is positive (Lin & Kernighan's
    gain criterion), in both directions around each node. Improves ``tour`` in
    place and returns the total gain.
    """
    n = tour.shape[0]
    if n < 4:
        return 0
    pos = np.empty(n, dtype=np.int64)
    for i in range(n):
        pos[tour[i]] = i
    dlb = np.zeros(n, dtype=np.bool_)
    k_out = cand_out.shape[1]
    k_in = cand_in.shape[1]
    total_gain = 0
    for _ in range(max_passes):
        improved = False
        for start in range(n):
            a = tour[start]
            if dlb[a]:
                continue
            found = False
            # direction 1: a gets a new successor d; segment a1..b moves between e and f
            a1 = tour[(pos[a] + 1) % n]
            for ci in range(k_out):
                d = cand_out[a, ci]
                g1 = cost[a, a1] - cost[a, d]
                if g1 <= 0:
                    break
                if d == a1 or d == a:
                    continue
                b = tour[(pos[d] - 1) % n]
                rd = (pos[d] - pos[a]) % n
                for cj in range(k_in):
                    e = cand_in[a1, cj]
                    g2 = g1 + cost[b, d] - cost[e, a1]
                    if g2 <= 0:
                        break
                    re = (pos[e] - pos[a]) % n
                    if re < rd:
                        continue
                    f = tour[(pos[e] + 1) % n]
                    gain = g2 + cost[e, f] - cost[b, f]
                    if gain > 0:
                        _move_segment(tour, pos, a1, b, e)
                        for v in (a, a1, b, d, e, f):
                            dlb[v] = False
                        total_gain += gain
                        found = True
                        break
                if found:
                    break
            if not found:
                # direction 2: a gets a new predecessor d; segment a..x moves between d, d1
                a0 = tour[(pos[a] - 1) % n]
                for ci in range(k_in):
                    d = cand_in[a, ci]
                    g1 = cost[a0, a] - cost[d, a]
                    if g1 <= 0:
                        break
                    if d == a0 or d == a:
                        continue
                    d1 = tour[(pos[d] + 1) % n]
                    rd = (pos[d] - pos[a]) % n
                    for cj in range(k_in):
                        x = cand_in[d1, cj]
                        g2 = g1 + cost[d, d1] - cost[x, d1]
                        if g2 <= 0:
                            break
                        rx = (pos[x] - pos[a]) % n
                        if rx >= rd:
                            continue
                        x1 = tour[(pos[x] + 1) % n]
                        gain = g2 + cost[x, x1] - cost[a0, x1]
                        if gain > 0:
                            _move_segment(tour, pos, a, x, d)
                            for v in (a0, a, x, x1, d, d1):
                                dlb[v] = False
                            total_gain += gain
                            found = True
                            break
                    if found:
                        break
            if found:
                improved = True
            else:
                dlb[a] = True
        if not improved:
            break
    return total_gain


@njit(cache=True)
def _timeline(travel, service, release, due, truck, arrival, tour, at, delay_room, advance_room):
    """Cumulative figures after each position of ``tour``: ``at[s]`` holds the clock,
    truck waiting, lateness and empty travel so far (columns 0-3), and the suffix
    figures that price a time shift after position ``s`` in O(1) for the makespan:
    ``delay_room[s]``, the crane's waiting after ``s`` (a delay shrinks by it), and
    ``advance_room[s]``, the least slack to a release after ``s`` (an advance stops
    there; zero once the crane waits)."""
    n = tour.shape[0]
    clock = 0
    waiting = 0
    late = 0
    moving = 0
    at[0, 0] = 0
    at[0, 1] = 0
    at[0, 2] = 0
    at[0, 3] = 0
    crane_wait = np.zeros(n, dtype=np.int64)
    slack = np.zeros(n, dtype=np.int64)
    for s in range(1, n):
        j = tour[s]
        hop = travel[tour[s - 1], j]
        moving += hop
        arrive = clock + hop
        pick = max(arrive, release[j])
        crane_wait[s] = pick - arrive
        slack[s] = arrive - release[j] if arrive > release[j] else 0
        clock = pick + service[j]
        if truck[j] == 1:
            waiting += pick - arrival[j]
        elif truck[j] == 2:
            waiting += clock - arrival[j]
        late += max(clock - due[j], 0)
        at[s, 0] = clock
        at[s, 1] = waiting
        at[s, 2] = late
        at[s, 3] = moving
    delay_room[n - 1] = 0
    advance_room[n - 1] = np.iinfo(np.int64).max // 4
    for s in range(n - 2, -1, -1):
        delay_room[s] = delay_room[s + 1] + crane_wait[s + 1]
        advance_room[s] = min(advance_room[s + 1], slack[s + 1])


@njit(cache=True)
def _totals(at, n, components):
    components[LATENESS] = at[n - 1, 2]
    components[WAITING] = at[n - 1, 1]
    components[TRAVEL] = at[n - 1, 3]
    components[MAKESPAN] = at[n - 1, 0]
    components[TOUR] = 0.0


@njit(cache=True)
def _trial_node(tour, s, lo, hi, first, length, before):
    """Node at position ``s`` after moving ``tour[first:first+length]``: to just after
    position ``lo - 1`` when ``before`` (segment then ``tour[lo:first]``), else to just
    after position ``hi`` (``tour[first+length:hi+1]`` then the segment)."""
    if s < lo or s > hi:
        return tour[s]
    if before:
        if s - lo < length:
            return tour[first + s - lo]
        return tour[s - length]
    if s <= hi - length:
        return tour[s + length]
    return tour[first + s - (hi - length + 1)]


@njit(cache=True)
def timed_oropt(
    travel, service, release, due, truck, arrival, weights, tour, window, max_len, first_from,
    max_trials, best,
):  # fmt: skip
    """Or-opt for time-dependent objectives (release times, truck waiting, lateness).

    Moves segments of 1..``max_len`` moves to any position within ``window`` places,
    orientation kept; each trial is re-timed from its first changed position and
    cut short once its clock meets the old timeline again (everything after is then
    unchanged, so the suffix's waiting, lateness and travel are the old ones). First
    improvement, lexicographic on the objective's levels (``best`` holds them on
    return). Node 0, the fixed start, never moves.

    One pass from segment start ``first_from``, at most ``max_trials`` trials (a trial
    can cost the whole tour when the crane never waits, so the caller looks at the
    clock between calls). Returns the start to go on from (``n`` once the pass ended)
    and whether it improved the tour.
    """
    n = tour.shape[0]
    levels = weights.shape[0]
    at = np.empty((n, 4), dtype=np.int64)
    delay_room = np.empty(n, dtype=np.int64)
    advance_room = np.empty(n, dtype=np.int64)
    components = np.zeros(N_COMPONENTS)
    trial = np.empty(levels)
    _timeline(travel, service, release, due, truck, arrival, tour, at, delay_room, advance_room)
    _totals(at, n, components)
    levels_of(components, weights, best)
    makespan_only = levels == 1
    for c in range(N_COMPONENTS):
        if c != MAKESPAN and weights[0, c] != 0.0:
            makespan_only = False
    trials = 0
    improved = False
    for _ in range(1):
        for first in range(max(first_from, 1), n):
            if trials >= max_trials:
                return first, improved
            for length in range(1, max_len + 1):
                if first + length > n:
                    break
                last = first + length - 1
                for target in range(max(0, first - window), min(n - 1, last + window) + 1):
                    if target >= first - 1 and target <= last:
                        continue
                    trials += 1
                    before = target < first
                    lo = target + 1 if before else first
                    hi = last if before else target
                    clock = at[lo - 1, 0]
                    waiting = at[lo - 1, 1]
                    late = at[lo - 1, 2]
                    moving = at[lo - 1, 3]
                    prev = tour[lo - 1]
                    settled = False
                    for s in range(lo, n):
                        j = _trial_node(tour, s, lo, hi, first, length, before)
                        hop = travel[prev, j]
                        moving += hop
                        pick = max(clock + hop, release[j])
                        clock = pick + service[j]
                        if truck[j] == 1:
                            waiting += pick - arrival[j]
                        elif truck[j] == 2:
                            waiting += clock - arrival[j]
                        late += max(clock - due[j], 0)
                        prev = j
                        if s > hi and clock == at[s, 0]:
                            # the old timeline from here on: its suffix figures stand
                            components[LATENESS] = late + at[n - 1, 2] - at[s, 2]
                            components[WAITING] = waiting + at[n - 1, 1] - at[s, 1]
                            components[TRAVEL] = moving + at[n - 1, 3] - at[s, 3]
                            components[MAKESPAN] = at[n - 1, 0]
                            settled = True
                            break
                        if makespan_only and s > hi:
                            # past the region the order is the old one: the shift's fate
                            # is known from the suffix figures
                            shift = clock - at[s, 0]
                            if shift > 0:
                                shift = max(shift - delay_room[s], 0)
                            else:
                                shift = max(shift, -advance_room[s])
                            components[MAKESPAN] = at[n - 1, 0] + shift
                            settled = True
                            break
                    if not settled:
                        components[LATENESS] = late
                        components[WAITING] = waiting
                        components[TRAVEL] = moving
                        components[MAKESPAN] = clock
                    levels_of(components, weights, trial)
                    if lex_less(trial, best):
                        segment = tour[first : first + length].copy()
                        if before:
                            tour[lo + length : last + 1] = tour[lo:first].copy()
                            tour[lo : lo + length] = segment
                        else:
                            tour[first : hi - length + 1] = tour[last + 1 : hi + 1].copy()
                            tour[hi - length + 1 : hi + 1] = segment
                        _timeline(
                            travel, service, release, due, truck, arrival, tour, at,
                            delay_room, advance_room,
                        )  # fmt: skip
                        _totals(at, n, components)
                        levels_of(components, weights, best)
                        improved = True
                        break
    return n, improved


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel on a toy problem, with the
    argument types real problems pass."""
    n = 5
    # the types real problems pass: int32 matrices, float32 pheromone
    cost = read_only((np.arange(n * n, dtype=np.int64).reshape(n, n) % 7).astype(np.int32))
    tau = np.ones((n, n), np.float32)
    eta = read_only(np.ones((n, n)))
    cand = read_only(np.tile(np.arange(n, dtype=np.int64), (n, 1)))
    uniforms = np.full(2 * n, 0.5)
    release = read_only(np.zeros(n, dtype=np.int64))
    service = read_only(np.ones(n, dtype=np.int64))
    truck = read_only(np.zeros(n, dtype=np.int64))
    due = read_only(np.full(n, 10**9, dtype=np.int64))
    tour = construct(
        tau, cand, eta, cost, service, release, 2.0, False, 0.9, 0.1, 1.0, True, uniforms
    )
    construct(tau, cand, eta, cost, service, release, 2.0, True, 0.9, 0.1, 1.0, True, uniforms)
    or3opt(cost, tour, cand, cand, 1)
    tour_cost(cost, tour)
    for levels in (1, 2):
        weights = read_only(np.ones((levels, N_COMPONENTS)))
        out = np.empty(levels)
        tour_levels(cost, service, release, due, truck, release, tour, weights, out)
        timed_oropt(cost, service, release, due, truck, release, weights, tour, 2, 2, 1, 10**6, out)
