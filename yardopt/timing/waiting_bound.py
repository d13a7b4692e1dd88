"""A lower bound on the trucks' waiting that counts the gantry travel between trucks.

Each crane serves its truck moves one after another, so the truck moves of a plan lie on
at most ``K`` chains, one per crane, each begun at its crane's start. A truck move
``j`` that follows truck move ``i`` on a crane starts no earlier than ``i``'s earliest
end plus the least time from ``i``'s drop to ``j``'s pick
(:func:`~yardopt.timing.bounds_kernels.gap_kernel`: the direct travel, or a way out, a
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

from yardopt.timing.bounds_kernels import (
    gantry_speed_kernel,
    precedence_gap_kernel,
    truck_arc_kernel,
)
from yardopt.timing.problem import Problem

#: Cost of an arc no crane may drive (a finite stand-in: the assignment must stay feasible).
NO_ARC = 1e13
#: Moves above which the fastest gantry speed is not measured (an ``n^2`` pass over every
#: matrix): the distance bound is then left out (speed ``inf``).
MAX_SPEED_MOVES = 6000
#: Truck moves above which the assignment is not built (a ``(m + K) x m`` dense matrix;
#: the cheaper bounds stand in).
MAX_TRUCK_MOVES = 4000


def gantry_speed(problem: Problem) -> float:
    """The fastest gantry speed (x units per time unit) the problem's times admit, kept
    on the problem; ``inf`` (no distance bound) without rails (no positions) or above
    :data:`MAX_SPEED_MOVES` moves."""
    cached = getattr(problem, "_gantry_speed", None)
    if cached is None:
        if problem.rails is None or problem.n_moves > MAX_SPEED_MOVES:
            cached = np.inf
        else:
            cached = float(
                gantry_speed_kernel(
                    problem.matrices, problem.service, problem.pick_x, problem.drop_x
                )
            )
            # float noise: a time rounded to the unit must stay at least its distance
            cached *= 1.0 + 1e-9
        cached = float(cached)
        object.__setattr__(problem, "_gantry_speed", cached)
    return float(cached)


def precedence_gaps(problem: Problem) -> np.ndarray:
    """``(P,)`` for each precedence ``(i, j)`` the least time between ``i``'s end and
    ``j``'s pick: on one crane the gantry travel between them (the direct travel, or a
    service when moves come between, never faster than the gantry), on two the
    clearance the rails' timing demands of cranes whose bodies come closer than the
    safety distance; 0 without rails (where no crane waits for another)."""
    pairs = np.asarray(problem.precedence, np.int64).reshape(-1, 2)
    rails = problem.rails
    if rails is None or not pairs.size:
        return np.zeros(pairs.shape[0], np.int64)
    return np.asarray(
        precedence_gap_kernel(
            problem.matrices,
            problem.matrix_of,
            problem.service,
            problem.eligible,
            pairs,
            problem.pick_x,
            problem.drop_x,
            gantry_speed(problem),
            float(rails.safety),
            float(rails.speed),
        ),
        np.int64,
    )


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
    kind = problem.truck_moves[trucks].astype(np.int64)
    start = np.asarray(earliest, np.int64)[trucks]
    service = np.asarray(fastest, np.int64)[trucks]
    cost = truck_arc_kernel(
        problem.matrices,
        problem.matrix_of,
        problem.start_travel,
        problem.service,
        problem.eligible,
        problem.ready,
        trucks,
        start,
        kind,
        service,
        problem.pick_x if problem.rails is not None else np.zeros(problem.n_nodes),
        problem.drop_x if problem.rails is not None else np.zeros(problem.n_nodes),
        gantry_speed(problem),
        NO_ARC,
    )
    rows, cols = linear_sum_assignment(cost)
    chosen = cost[rows, cols]
    if (chosen >= NO_ARC).any():  # a move no crane may reach: no chain bound
        return None
    base = start - problem.truck_arrival[trucks] + np.where(kind == 2, service, 0)
    return float(base.sum() + chosen.sum())


def chain_seconds(trucks: int) -> float:
    """A cautious forecast of :func:`truck_chain_bound` on ``trucks`` truck moves,
    measured on the 2-core machine (0.25 s at 1,112 truck moves of a 2,003-move day,
    2.5 s at 2,741 of a 5,000-move one)."""
    return 0.25 * (max(trucks, 1) / 1112) ** 2.6
