"""Several cranes on one pair of rails: non-crossing timing with a safety distance.

Cranes are numbered in their order along the rails (x). Adjacent cranes keep
at least ``Rails.safety`` between their gantry positions at every instant; so
cranes ``u < w`` keep ``safety * (w - u)``. While it serves a move a crane's
gantry sweeps from the move's pick x to its drop x; its *body* for that time
is the whole range ``[min, max]`` (the real path within it depends on the
motion profile, so the check is conservative). Between moves a crane moves
freely at up to ``Rails.speed`` and can be pushed out of the way.

Timing a plan (routes per crane) happens in two stages, both exact in integer
time units:

1. :func:`dispatch_kernel` (list scheduling). Moves are started one at a time, each
   as early as its crane, its release time, its predecessors and every move
   already started on another crane allow. For such a pair ``i`` (first, crane
   ``u``) and ``j`` (crane ``w``) whose bodies would come closer than
   ``safety * |u - w|``, ``j`` may start only once both cranes can have made
   room: ``s_j >= e_i + d / speed``, where ``d`` is the largest clearance
   distance of the two cranes and of any crane between them (which must get
   from one side of ``i`` to the other side of ``j``). This condition is
   necessary for any trajectory (Guo, Cheng, Wang & Boysen 2018, IJPR 56(16),
   Sec. 3; the same travel-time-dependent conflicts as Bierwirth & Meisel 2009
   for quay cranes), so the CP-SAT model built on it gives valid lower bounds.
2. :func:`realise_kernel` (trajectories). Given the start times, the pointwise
   lowest trajectory of each crane, left to right, is the smallest speed-limited
   function above its left neighbour's body plus the safety distance that
   passes through its own moves: a forward and a backward pass on the time
   grid (a distance transform). It exists exactly when the timing can be
   carried out. Cranes then move, right to left, as directly as they can
   toward their next move inside that corridor. When a timing cannot be
   realised (a push cascading over three cranes), the move that would be
   squeezed is delayed and the plan re-timed.

:func:`schedule` runs both and returns a :class:`Timing`: start/end per node,
the interference wait of each move, and piecewise-linear trajectories (``t``,
``x``, ``node``) per crane.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from yardopt.errors import ModelError, ScheduleError
from yardopt.timing.interference_kernels import (
    crossing_ticks,
    dispatch_kernel,
    realise_kernel,
    route_times,
)

#: Rounding slack for positions (metres or bays).
EPS = 1e-6
#: How many delay-and-retime rounds :func:`schedule` tries before giving up.
MAX_REPAIRS = 500


@dataclass(frozen=True, eq=False)
class Rails:
    """Where the cranes may be: the rails' reach per crane and the safety distance.

    Parameters
    ----------
    start_x
        ``(K,)`` gantry position of each crane at time 0, increasing.
    safety
        Least distance between the gantry positions of adjacent cranes.
    speed
        Gantry speed for clearance moves, in x units per time unit.
    x_min, x_max
        ``(K,)`` the part of the rails each crane may use. The effective ranges
        (:attr:`low`, :attr:`high`) also leave room for the cranes beside it.
    hold_since, hold_arrives, hold_until, hold_park, hold_low, hold_high
        ``(K,)`` what each crane is still busy with when the plan begins (re-planning,
        :class:`yardopt.model.Hold`; times in time units): from ``hold_since`` it runs
        from ``start_x`` to ``hold_park``, arriving at ``hold_arrives``, stands there
        until ``hold_until`` and occupies ``[hold_low, hold_high]`` meanwhile. By default
        every crane is free at ``start_x`` from time 0.
    """

    start_x: np.ndarray
    safety: float
    speed: float
    x_min: np.ndarray
    x_max: np.ndarray
    # None (the default) is filled in when built: every crane free at start_x from 0
    hold_since: np.ndarray = None  # type: ignore[assignment]
    hold_arrives: np.ndarray = None  # type: ignore[assignment]
    hold_until: np.ndarray = None  # type: ignore[assignment]
    hold_park: np.ndarray = None  # type: ignore[assignment]
    hold_low: np.ndarray = None  # type: ignore[assignment]
    hold_high: np.ndarray = None  # type: ignore[assignment]
    #: The effective range of each crane (set when built).
    low: np.ndarray = field(init=False, repr=False)
    high: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        start = np.asarray(self.start_x, float)
        k = start.size
        lo = np.broadcast_to(np.asarray(self.x_min, float), (k,)).copy()
        hi = np.broadcast_to(np.asarray(self.x_max, float), (k,)).copy()
        if not np.isfinite(self.safety) or self.safety < 0:
            raise ModelError("safety_distance", f"must be >= 0, got {self.safety}")
        if not np.isfinite(self.speed) or self.speed <= 0:
            raise ModelError("speed", f"must be > 0, got {self.speed}")
        if k > 1 and (np.diff(start) < self.safety - EPS).any():
            bad = int(np.flatnonzero(np.diff(start) < self.safety - EPS)[0])
            raise ModelError(
                f"cranes[{bad + 1}].start",
                f"x {start[bad + 1]:g} is closer than the safety distance {self.safety:g} "
                f"to crane {bad} at {start[bad]:g} (cranes are listed in rail order)",
            )
        for c in range(1, k):  # room for the neighbours on each side
            lo[c] = max(lo[c], lo[c - 1] + self.safety)
        for c in range(k - 2, -1, -1):
            hi[c] = min(hi[c], hi[c + 1] - self.safety)
        if ((start < lo - EPS) | (start > hi + EPS)).any():
            bad = int(np.flatnonzero((start < lo - EPS) | (start > hi + EPS))[0])
            raise ModelError(
                f"cranes[{bad}].start",
                f"x {start[bad]:g} is outside the crane's usable rails [{lo[bad]:g}, {hi[bad]:g}]",
            )
        for name, value in (("start_x", start), ("low", lo), ("high", hi)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

        def fill(name: str, given: object, kind: type) -> np.ndarray:
            value: np.ndarray = np.array(np.broadcast_to(np.asarray(given), (k,)), kind)
            value.setflags(write=False)
            object.__setattr__(self, name, value)
            return value

        def given(name: str, default: object) -> object:
            value = getattr(self, name)
            return default if value is None else value

        since = fill("hold_since", given("hold_since", 0), np.int64)
        arrives = fill("hold_arrives", given("hold_arrives", since), np.int64)
        fill("hold_until", given("hold_until", arrives), np.int64)
        park = fill("hold_park", given("hold_park", start), float)
        fill("hold_low", given("hold_low", np.minimum(start, park)), float)
        fill("hold_high", given("hold_high", np.maximum(start, park)), float)
        if (
            (self.hold_since > self.hold_arrives).any()
            or (self.hold_arrives > self.hold_until).any()
            or (self.hold_low > np.minimum(start, self.hold_park) + EPS).any()
            or (self.hold_high < np.maximum(start, self.hold_park) - EPS).any()
        ):
            raise ModelError("hold", "needs since <= arrives <= until and low <= x, park <= high")

    @property
    def n_cranes(self) -> int:
        return int(self.start_x.size)

    @property
    def held(self) -> bool:
        """Whether a crane is still busy when the plan begins (re-planning)."""
        return bool((self.hold_until > self.hold_since).any())

    @property
    def extent(self) -> np.ndarray:
        """Every rail position the cranes start from or hold (for crossing times)."""
        return np.concatenate([self.start_x, self.hold_low, self.hold_high])

    def can_hold(self, crane: int, lo: float, hi: float) -> bool:
        """Whether ``crane`` can sweep ``[lo, hi]`` with room for its neighbours."""
        return bool(self.low[crane] - EPS <= lo and hi <= self.high[crane] + EPS)


@dataclass(frozen=True, eq=False)
class Timing:
    """An interference-free timing of a multi-crane plan (integer time units).

    Attributes
    ----------
    start, end
        ``(N,)`` when each node's move starts (the pick) and ends; node 0 unused.
    free_start
        ``(N,)`` the start the crane, release and precedence alone would allow:
        ``start - free_start`` is the move's interference wait.
    order
        Nodes in the order they were dispatched.
    trajectories
        Per crane, arrays ``(t, x, node)``: the gantry position at breakpoints,
        linear in between; ``node`` is the move in progress (-1 none).
    repairs
        How many delay-and-retime rounds realisation needed.
    """

    start: np.ndarray
    end: np.ndarray
    free_start: np.ndarray
    crane: np.ndarray
    order: np.ndarray
    trajectories: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]
    repairs: int = 0

    @property
    def makespan(self) -> int:
        return int(self.end[1:].max()) if self.end.size > 1 else 0

    @property
    def interference_wait(self) -> np.ndarray:
        return self.start - self.free_start


def _pack(
    routes: Sequence[Sequence[int] | np.ndarray], n_cranes: int
) -> tuple[np.ndarray, np.ndarray]:
    lengths = np.array([len(r) for r in routes], np.int64)
    packed = np.zeros((n_cranes, max(1, int(lengths.max(initial=0)))), np.int64)
    for k, route in enumerate(routes):
        packed[k, : len(route)] = route
    return packed, lengths


def precedence_csr(n_nodes: int, pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Predecessors of each node in CSR form (``pairs[:, 0]`` before ``pairs[:, 1]``)."""
    pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
    order = np.argsort(pairs[:, 1], kind="stable")
    ptr = np.zeros(n_nodes + 1, np.int64)
    np.add.at(ptr, pairs[:, 1] + 1, 1)
    return np.cumsum(ptr), pairs[order, 0].copy()


def _compress(
    x: np.ndarray, routes: Sequence[int], start: np.ndarray, end: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Breakpoints of one crane's grid trajectory, with each move's start and end."""
    horizon = x.size - 1
    times: list[int] = [0]
    xs: list[float] = [float(x[0])]
    nodes: list[int] = [-1]
    cursor = 0
    spans = [(int(start[j]), int(end[j]), int(j)) for j in routes] + [(horizon, horizon, -1)]
    # every grid point where the slope changes, found once: a free stretch's turns are
    # those strictly inside it (its own differences are the same numbers)
    turning = np.flatnonzero(np.abs(np.diff(np.diff(x))) > 1e-9) + 1
    for s, e, j in spans:
        if s > cursor:  # free motion: the points where the slope changes
            lo, hi = np.searchsorted(turning, [cursor + 1, s])
            for t in turning[lo:hi].tolist():
                times.append(t)
                xs.append(float(x[t]))
                nodes.append(-1)
            if j < 0:
                times.append(s)
                xs.append(float(x[s]))
                nodes.append(-1)
        if j >= 0:
            times += [s, e]
            xs += [float(x[s]), float(x[e])]
            nodes += [j, j]
            cursor = e
    return np.array(times, np.int64), np.array(xs), np.array(nodes, np.int64)


def schedule(
    routes: Sequence[Sequence[int]],
    *,
    arc_travel: Sequence[Sequence[int] | np.ndarray],
    arc_service: Sequence[Sequence[int] | np.ndarray],
    release: np.ndarray,
    precedence: np.ndarray,
    pick_x: np.ndarray,
    drop_x: np.ndarray,
    rails: Rails,
    order: Sequence[int] | None = None,
    realise: bool = True,
) -> Timing:
    """Time a multi-crane plan interference-free (see the module docstring).

    Parameters
    ----------
    routes
        Per crane, its nodes (1-based) in order.
    arc_travel, arc_service
        Per crane, per position in its route: the empty travel before the move
        and the move's own duration (integer units).
    release
        ``(N,)`` earliest start per node.
    precedence
        ``(P, 2)`` node pairs: the first must end before the second starts.
    pick_x, drop_x
        ``(N,)`` gantry position where each move starts and ends.
    order
        A dispatch order to replay (e.g. from an exact model); greedy by default.
    realise
        Also build trajectories (and repair timings they cannot carry out).

    Raises
    ------
    ScheduleError
        If the routes contradict the precedences, or a timing cannot be repaired.
    """
    k = rails.n_cranes
    packed, lengths = _pack(routes, k)
    travel, _ = _pack(arc_travel, k)
    service, _ = _pack(arc_service, k)
    ptr, idx = precedence_csr(release.size, precedence)
    base = np.asarray(release, np.int64)
    rel = base.copy()
    fixed = np.asarray(order if order is not None else [], np.int64)
    pick = np.asarray(pick_x, float)
    drop = np.asarray(drop_x, float)
    delays: dict[int, int] = {}
    repairs = 0
    for repairs in range(MAX_REPAIRS + 1):  # noqa: B007 - the count is reported
        start, end, free, crane, dispatched, ok = dispatch_kernel(
            packed, lengths, travel, service, rel, base, ptr, idx, pick, drop,
            rails.start_x, rails.hold_until, rails.hold_park, rails.hold_low, rails.hold_high,
            float(rails.safety), float(rails.speed), fixed,
        )  # fmt: skip
        if not ok:
            raise ScheduleError(
                "the move orders contradict the precedences (or the dispatch order): "
                "no crane can start its next move"
            )
        if not realise:
            return Timing(start, end, free, crane, dispatched, (), 0)
        longest = crossing_ticks(
            pick, drop, rails.extent, k, float(rails.safety), float(rails.speed)
        )
        # a hold's ends are instants, not a busy span: between them it holds the same
        # range (and path) throughout, so a crane down for a week or a box stuck for a
        # day is cut short like any idle stretch (IdleTime), not realised tick by tick
        marks = np.concatenate([rails.hold_since, rails.hold_arrives, rails.hold_until])
        busy_start = np.concatenate([start[1:], marks])
        busy_end = np.concatenate([end[1:], marks])
        idle = IdleTime(busy_start, busy_end, longest + 2)
        short_start, short_end = idle.compress(start), idle.compress(end)
        x, bad_crane, bad_time, forward = realise_kernel(
            packed, lengths, short_start, short_end, pick, drop, rails.start_x,
            rails.low, rails.high, float(rails.safety), float(rails.speed),
            idle.compress(rails.hold_since), idle.compress(rails.hold_arrives),
            idle.compress(rails.hold_until), rails.hold_park, rails.hold_low, rails.hold_high,
        )  # fmt: skip
        if bad_crane < 0:
            break
        node = _culprit(packed, lengths, short_start, short_end, bad_crane, bad_time, forward)
        # double the delay on each repeat, but never beyond a full rail crossing
        delays[node] = min(max(1, 2 * delays.get(node, 0)), longest)
        rel[node] = start[node] + delays[node]
        fixed = dispatched  # keep the decisions; only the squeezed move moves
    else:
        raise ScheduleError(f"could not realise a non-crossing timing in {MAX_REPAIRS} repairs")
    trajectories = tuple(
        idle.expand(*_compress(x[c], [int(v) for v in routes[c]], short_start, short_end), x[c])
        for c in range(k)
    )
    return Timing(start, end, free, crane, dispatched, trajectories, repairs)


class IdleTime:
    """Stretches of time in which no crane is in a move, cut short for realisation.

    When no move is in progress for longer than ``keep`` ticks (a full rail crossing and
    a little), every crane can get from anywhere to anywhere: moving all cranes at once
    from one non-crossing configuration to another along straight lines keeps them
    apart (the gaps between neighbours are convex combinations of two admissible gaps).
    So each such stretch is realised as ``keep`` ticks, and the cranes then hold still
    until the stretch's real end. Realising costs the busy time, not the horizon: a
    truck booked for the year 2058 costs as much as one booked for the next minute.
    A crane held when the plan begins (re-planning) holds one range, and one path,
    between its hold's ends (since, arrives, until): those ends are instants here, not a
    busy span, so an outage of a week or a box stuck for a day is cut short the same way.
    """

    def __init__(self, starts: np.ndarray, ends: np.ndarray, keep: int) -> None:
        spans = sorted(zip(starts.tolist(), ends.tolist(), strict=True))
        cuts: list[tuple[int, int, int]] = []  # (real gap start, real gap end, ticks cut)
        covered = 0
        for s_i, e_i in spans:
            if s_i - covered > keep:
                cuts.append((covered, s_i, s_i - covered - keep))
            covered = max(covered, e_i)
        self.keep = keep
        self.cuts = cuts
        # where each gap's kept part ends, in compressed time
        self._gap_ends: list[int] = []
        removed = 0
        for a, _, cut in cuts:
            self._gap_ends.append(a - removed + keep)
            removed += cut

    def compress(self, times: np.ndarray) -> np.ndarray:
        """Real times (outside the cut stretches) on the compressed clock."""
        out = np.asarray(times, np.int64).copy()
        for _, b, cut in self.cuts:
            out[np.asarray(times) >= b] -= cut
        return out

    def expand(
        self, t: np.ndarray, x: np.ndarray, node: np.ndarray, grid: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A trajectory's breakpoints on the compressed clock, back on the real one: a
        point where each kept stretch ends, then the crane holds still until the
        stretch's real end."""
        if not self.cuts:
            return t, x, node
        times, xs, nodes = list(t.tolist()), list(x.tolist()), list(node.tolist())
        for g_end in self._gap_ends:
            if g_end not in times and g_end < grid.size:
                at = int(np.searchsorted(times, g_end))
                times.insert(at, g_end)
                xs.insert(at, float(grid[g_end]))
                nodes.insert(at, -1)
        out_t: list[int] = []
        out_x: list[float] = []
        out_n: list[int] = []
        gap = 0
        shift = 0
        for ti, xi, ni in zip(times, xs, nodes, strict=True):
            while gap < len(self.cuts) and ti >= self._gap_ends[gap]:
                cut = self.cuts[gap][2]
                if ti == self._gap_ends[gap]:
                    # the kept stretch ends: hold still until the real stretch ends
                    out_t.append(self._gap_ends[gap] + shift)
                    out_x.append(xi)
                    out_n.append(-1)
                shift += cut
                gap += 1
            out_t.append(ti + shift)
            out_x.append(xi)
            out_n.append(ni)
        return np.array(out_t, np.int64), np.array(out_x), np.array(out_n, np.int64)


def _culprit(
    routes: np.ndarray,
    lengths: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    crane: int,
    t: int,
    forward: bool,
) -> int:
    """The move to delay when crane ``crane`` is squeezed at time ``t``.

    If its left neighbour is in a move at ``t``, the squeezed crane's own move
    waits for it to finish; otherwise the neighbour is being pushed by a move
    still to come on its left, and that move (the soonest one) waits.
    """

    def busy(c: int) -> bool:
        return any(start[j] <= t and end[j] >= t for j in routes[c, : lengths[c]])

    def own() -> int:
        for p in range(lengths[crane]):
            j = routes[crane, p]
            if end[j] >= t:
                return int(j)
        return -1

    if forward and crane > 0 and busy(crane - 1) and own() >= 0:
        return own()
    best, node = None, -1
    for c in range(crane):
        for p in range(lengths[c]):
            j = routes[c, p]
            if start[j] >= t and (best is None or start[j] < best):
                best, node = start[j], int(j)
    if node < 0:
        node = own()
    if node < 0:
        raise ScheduleError(f"crane {crane} is squeezed at t={t} with no move to delay")
    return node


def prepare() -> None:
    """Compile (or load from the cache) the timing kernels on a tiny plan."""
    rails = Rails(np.array([0.0, 5.0]), 2.0, 1.0, np.zeros(2), np.full(2, 10.0))
    schedule(
        [[1], [2]],
        arc_travel=[[1], [1]],
        arc_service=[[2], [2]],
        release=np.array([0, 0, 30], np.int64),
        precedence=np.zeros((0, 2), np.int64),
        pick_x=np.array([0.0, 1.0, 6.0]),
        drop_x=np.array([0.0, 2.0, 7.0]),
        rails=rails,
    )
    route_times(
        np.ones(1, np.int64), np.ones(2, np.int64), np.zeros(2, np.int64), np.ones(1, np.int64), 0
    )
