"""A lower bound on the trucks' waiting that counts the gantry travel between trucks.

Each crane serves its truck moves one after another, so the truck moves of a plan lie on
at most ``K`` chains, one per crane, each begun at its crane's start. A truck move
``j`` that follows truck move ``i`` on a crane starts no earlier than ``i``'s earliest
end plus the least time from ``i``'s drop to ``j``'s pick
(:func:`travel_gaps`: the direct travel, or a way out, a
service and a way in when other moves come between, never less than the rails' distance
at the fastest gantry speed the times admit plus a move's handling), and no earlier
than its own earliest start. Every plan thus gives each truck move one
predecessor (a crane's start, used once, or another truck move, used once) whose arc
costs at most the waiting the plan adds beyond the earliest start. The cheapest such
assignment is a lower bound on the added waiting: the assignment relaxation of the
asymmetric TSP (Balas & Toth 1985, in Lawler et al., *The Traveling Salesman Problem*,
ch. 10) with ``K`` copies of the depot, as for the asymmetric vehicle-routing problem
(Laporte, Mercure & Nobert 1986, *Networks* 16), the arc's delay as its cost. Chains of
delays are not carried on (each arc starts from its predecessor's earliest end), which
keeps it a relaxation: ``O((m + K) m)`` to build, an ``m x m`` assignment to solve.

References
----------
E. Balas and P. Toth, "Branch and bound methods", in E. L. Lawler, J. K. Lenstra,
A. H. G. Rinnooy Kan and D. B. Shmoys (eds.), The Traveling Salesman Problem, Wiley, 1985.

G. Laporte, H. Mercure and Y. Nobert, "An exact algorithm for the asymmetrical
capacitated vehicle routing problem", Networks 16(1), 33-46, 1986.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from yardopt.timing.problem import Problem

#: Cost of an arc no crane may drive (a finite stand-in: the assignment must stay feasible).
NO_ARC = 1e13
#: Moves above which the fastest gantry speed is not measured (an ``n^2`` pass over every
#: matrix): the distance bound is then left out (speed ``inf``).
MAX_SPEED_MOVES = 6000
#: Truck moves above which the assignment is not built (a ``(m + K) x m`` dense matrix;
#: the cheaper bounds stand in).
MAX_TRUCK_MOVES = 4000
#: Rows of a matrix read at once (bounds the temporaries at thousands of moves).
ROW_BLOCK = 512

_INF = np.int64(np.iinfo(np.int64).max // 4)


def gantry_speed(problem: Problem) -> float:
    """The fastest gantry speed (x units per time unit) the problem's times admit: the
    largest ``|x distance| / time`` over every empty travel (a drop to another move's
    pick) and every loaded move (its pick to its drop), on every matrix and crane.
    Every time is then at least its x distance over this speed, and so is every chain
    of them (the triangle inequality on the rails). ``inf`` (no distance bound) without
    rails, above :data:`MAX_SPEED_MOVES` moves, or where a time of 0 covers a distance.
    Kept on the problem."""
    cached = getattr(problem, "_gantry_speed", None)
    if cached is None:
        cached = _fastest_ratio(problem)
        object.__setattr__(problem, "_gantry_speed", cached)
    return float(cached)


def _fastest_ratio(problem: Problem) -> float:
    if problem.rails is None or problem.n_moves > MAX_SPEED_MOVES:
        return float("inf")
    pick, drop = problem.pick_x[1:], problem.drop_x[1:]
    n = pick.size
    fastest = 0.0
    for m in range(problem.matrices.shape[0]):
        for lo in range(0, n, ROW_BLOCK):
            hi = min(n, lo + ROW_BLOCK)
            distance = np.abs(drop[lo:hi, None] - pick[None, :])
            distance[np.arange(hi - lo), np.arange(lo, hi)] = 0.0  # a move never follows itself
            times = problem.matrices[m, 1 + lo : 1 + hi, 1:]
            moving = distance > 0
            if (moving & (times <= 0)).any():
                return float("inf")
            if moving.any():
                fastest = max(fastest, float((distance[moving] / times[moving]).max()))
    loaded = np.abs(drop - pick)
    moving = np.broadcast_to(loaded > 0, problem.service[:, 1:].shape)
    if (moving & (problem.service[:, 1:] <= 0)).any():
        return float("inf")
    if moving.any():
        fastest = max(
            fastest, float((loaded / np.maximum(problem.service[:, 1:], 1))[moving].max())
        )
    # float noise: a time rounded to the unit must stay at least its distance
    return fastest * (1.0 + 1e-9)


def _distance_time(distance: np.ndarray, speed: float, handling: float) -> np.ndarray:
    """The least whole time units to cover ``distance`` at ``speed``, plus ``handling``."""
    moving = distance / speed if 0.0 < speed < np.inf else np.zeros_like(distance)
    return np.ceil(moving + handling - 1e-6).astype(np.int64)


def _least_handling(problem: Problem, crane: int, speed: float) -> float:
    """The least time crane ``crane`` spends on a move beyond its gantry travel at
    ``speed`` (the lock, hoisting and unlock): a chain with a move between two others
    costs at least this beyond the x distance it covers."""
    able = np.flatnonzero(problem.eligible[crane, 1:]) + 1
    if not able.size:
        return 0.0
    service = problem.service[crane, able].astype(float)
    if 0.0 < speed < np.inf and problem.rails is not None:
        service = service - np.abs(problem.drop_x[able] - problem.pick_x[able]) / speed
    return max(0.0, float(service.min()))


def _ways_in_and_out(problem: Problem, kind: int) -> tuple[np.ndarray, np.ndarray]:
    """``(N,)`` the cheapest way out of and into every move on matrix ``kind`` (from or
    to any other move: a crane may do fewer, never cheaper); ``_INF`` at node 0."""
    n = problem.n_nodes
    matrix = problem.matrices[kind]
    out = np.full(n, _INF, np.int64)
    into = np.full(n, _INF, np.int64)
    for lo in range(1, n, ROW_BLOCK):
        hi = min(n, lo + ROW_BLOCK)
        block = matrix[lo:hi, 1:].astype(np.int64)
        block[np.arange(hi - lo), np.arange(lo - 1, hi - 1)] = _INF
        out[lo:hi] = block.min(axis=1)
        np.minimum(into[1:], block.min(axis=0), out=into[1:])
    return out, into


def _clearance_ticks(
    problem: Problem, u: int, w: int, first: np.ndarray, then: np.ndarray
) -> np.ndarray:
    """Time units the rails' timing keeps between the end of each ``first`` move on
    crane ``u`` and the start of the ``then`` move on crane ``w`` (0 where their bodies
    never come too close): :func:`yardopt.timing.interference_kernels.clearance` over
    the crane speed of the clearance moves, on arrays."""
    rails = problem.rails
    assert rails is not None
    pick, drop = problem.pick_x, problem.drop_x
    lo_i, hi_i = np.minimum(pick[first], drop[first]), np.maximum(pick[first], drop[first])
    lo_j, hi_j = np.minimum(pick[then], drop[then]), np.maximum(pick[then], drop[then])
    exit_i, entry_j = drop[first], pick[then]
    gap = rails.safety * abs(w - u)
    if u < w:
        free = hi_i + gap <= lo_j + 1e-9
        d = np.maximum(np.maximum(exit_i - (lo_j - gap), (hi_i + gap) - entry_j), 0.0)
        if w - u > 1:
            d = np.maximum(d, hi_i + gap - lo_j)
    else:
        free = hi_j + gap <= lo_i + 1e-9
        d = np.maximum(np.maximum((hi_j + gap) - exit_i, entry_j - (lo_i - gap)), 0.0)
        if u - w > 1:
            d = np.maximum(d, hi_j + gap - lo_i)
    ticks = np.where(d <= 1e-9, 0, np.ceil(d / rails.speed - 1e-9)).astype(np.int64)
    return np.where(free, 0, ticks)


def precedence_gaps(problem: Problem) -> np.ndarray:
    """``(P,)`` for each precedence ``(i, j)`` the least time between ``i``'s end and
    ``j``'s pick: on one crane the gantry travel between them (the direct travel, or a
    service when moves come between, never faster than the gantry), on two the
    clearance the rails' timing demands of cranes whose bodies come closer than the
    safety distance; 0 without rails (where no crane waits for another)."""
    pairs = np.asarray(problem.precedence, np.int64).reshape(-1, 2)
    if problem.rails is None or not pairs.size:
        return np.zeros(pairs.shape[0], np.int64)
    first, then = pairs[:, 0], pairs[:, 1]
    speed = gantry_speed(problem)
    distance = np.abs(problem.drop_x[first] - problem.pick_x[then])
    gaps = np.full(pairs.shape[0], _INF, np.int64)
    for k in range(problem.n_cranes):
        able = problem.eligible[k]
        both = able[first] & able[then]
        if not both.any():
            continue
        least = int(problem.service[k, 1:][able[1:]].min())
        # the ways in and out are left at 0 here: an n^2 pass at 20,000 moves
        around = np.maximum(
            least, _distance_time(distance, speed, _least_handling(problem, k, speed))
        )
        direct = problem.matrices[problem.matrix_of[k], first, then].astype(np.int64)
        gaps = np.where(both, np.minimum(gaps, np.minimum(direct, around)), gaps)
    for u in range(problem.n_cranes):
        for w in range(problem.n_cranes):
            ok = problem.eligible[u, first] & problem.eligible[w, then]
            if w == u or not ok.any():
                continue
            wait = _clearance_ticks(problem, u, w, first, then)
            gaps = np.where(ok, np.minimum(gaps, wait), gaps)
    return np.where(gaps >= _INF, 0, gaps)


def travel_gaps(problem: Problem, first: np.ndarray, then: np.ndarray) -> np.ndarray:
    """``(len(first), len(then))`` a lower bound on the time from each ``first`` move's
    end to each ``then`` move's pick when one crane does it after, with any moves
    between, on whichever crane: the direct travel, or a way out, at least one service
    and a way in, never less than the x distance at the fastest gantry speed plus a
    move's handling (each the least over the cranes and their matrices)."""
    direct = np.full((first.size, then.size), _INF, np.int64)
    around = np.full((first.size, then.size), _INF, np.int64)
    least = int(_fastest(problem)[1:].min())
    for kind in range(problem.matrices.shape[0]):
        out, into = _ways_in_and_out(problem, kind)
        np.minimum(direct, problem.matrices[kind][np.ix_(first, then)], out=direct)
        np.minimum(around, out[first][:, None] + least + into[then][None, :], out=around)
    if problem.rails is not None:
        speed = gantry_speed(problem)
        handling = min(_least_handling(problem, k, speed) for k in range(problem.n_cranes))
        distance = np.abs(problem.drop_x[first][:, None] - problem.pick_x[then][None, :])
        np.maximum(around, _distance_time(distance, speed, handling), out=around)
    return np.minimum(direct, around)


def _fastest(problem: Problem) -> np.ndarray:
    """``(N,)`` each node's fastest service on a crane that may do it."""
    return np.where(problem.eligible, problem.service, _INF).min(axis=0)


def _arc_costs(
    problem: Problem, trucks: np.ndarray, start: np.ndarray, fastest: np.ndarray
) -> np.ndarray:
    """``(K + m, m)`` the waiting truck move ``trucks[c]`` adds beyond its earliest
    start when its crane's previous truck move is row ``r`` (rows ``0..K-1``: the
    crane's start; row ``K + r``: truck move ``trucks[r]``, at its fastest service and
    the least travel of any crane, where some crane may do both); :data:`NO_ARC` where
    no crane may."""
    k_count, m = problem.n_cranes, trucks.size
    cost = np.full((k_count + m, m), NO_ARC)
    kinds = {int(kind): _ways_in_and_out(problem, int(kind)) for kind in set(problem.matrix_of)}
    for k in range(k_count):
        able = problem.eligible[k, trucks]
        if not able.any():
            continue
        into = kinds[int(problem.matrix_of[k])][1]
        least = int(problem.service[k, 1:][problem.eligible[k, 1:]].min())
        first_out = int(problem.start_travel[k, 1:][problem.eligible[k, 1:]].min())
        # from the crane's start: directly, or by way of other moves
        reach = np.minimum(problem.start_travel[k, trucks], first_out + least + into[trucks])
        wait = np.maximum(problem.ready[k] + reach - start, 0)
        wait = wait + np.where(
            problem.truck_moves[trucks] == 2, problem.service[k, trucks] - fastest, 0
        )
        cost[k] = np.where(able, wait, NO_ARC)
    gap = travel_gaps(problem, trucks, trucks)
    wait = np.maximum(start[:, None] + fastest[:, None] + gap - start[None, :], 0).astype(float)
    able = problem.eligible[:, trucks].astype(np.float32)
    fits = (able.T @ able) > 0.5  # some crane may do both
    np.fill_diagonal(fits, False)
    cost[k_count:] = np.where(fits, wait, NO_ARC)
    return cost


def truck_chain_bound(problem: Problem, earliest: np.ndarray, fastest: np.ndarray) -> float | None:
    """The trucks' waiting when each crane's truck moves form a chain (the module's
    relaxation): the waiting at each move's earliest start, plus the cheapest
    assignment of predecessors. ``None`` above :data:`MAX_TRUCK_MOVES` truck moves.

    Parameters
    ----------
    earliest
        ``(N,)`` a lower bound on every node's pick (release, crane reach, precedences).
    fastest
        ``(N,)`` each node's fastest service on a crane that may do it.

    Returns
    -------
    float or None
        A lower bound on the truck waiting of every plan (integer units), or ``None``
        when not computed (too many truck moves, or a truck move no crane may reach).
    """
    trucks = np.flatnonzero(problem.truck_moves[1:] > 0) + 1
    if trucks.size == 0:
        return 0.0
    if trucks.size > MAX_TRUCK_MOVES:
        return None
    kind = problem.truck_moves[trucks]
    start = np.asarray(earliest, np.int64)[trucks]
    service = np.asarray(fastest, np.int64)[trucks]
    cost = _arc_costs(problem, trucks, start, service)
    rows, cols = linear_sum_assignment(cost)
    chosen = cost[rows, cols]
    if (chosen >= NO_ARC).any():  # a move no crane may reach: no chain bound
        return None
    base = start - problem.truck_arrival[trucks] + np.where(kind == 2, service, 0)
    return float(base.sum() + chosen.sum())


def chain_seconds(trucks: int) -> float:
    """A cautious forecast of :func:`truck_chain_bound` on ``trucks`` truck moves,
    measured on the 2-core machine (0.3 s at 1,112 truck moves of a 2,003-move day,
    3.8 s at 2,741 of a 5,000-move one, most of it the assignment)."""
    return 0.4 * (max(trucks, 1) / 1112) ** 2.6
