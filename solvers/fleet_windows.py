"""The ``fleet`` search's walks, and windows of the dispatch list searched side by side.

A :class:`Walk` is one late-acceptance walk (Burke & Bykov 2017, EJOR 258) over an
engine's plan: its history, its current levels, its best plan. The serial search is one
walk moved by the sweep over the list.

:class:`Windows` runs several walks at once, each on its own engine (the problem's
arrays shared, read only), each in a window of places of the dispatch list that no
other walk's window overlaps. A walk only permutes the places of its window and
re-assigns their moves' cranes, so after a round the walks' windows are put together
into one list: the places of each window from its walk, the rest as they were. That
joined list is timed whole, like any plan, and every walk starts the next round from
it. The windows of a round lie apart in the day (half the sweep's windows between
them), so what one walk changes has mostly been absorbed by the time the next window
begins. This is the decomposition in time of rolling-horizon yard-crane scheduling (Li
et al. 2012, IJPE 139) with the windows searched in parallel and joined by the
non-crossing timing, as the windows of Froyland et al.'s (2008, OR Spectrum 30)
long-horizon model are, so a seam is never left unvalidated.

The kernels release the GIL, so the walks run on threads of one process: no copy of the
travel matrices, no start-up. The plan depends on the number of walks and the steps,
never on the machine's cores or clock (each walk has its own generator, from the run's
seed and its index).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from solvers.fleet_kernels import late_acceptance
from solvers.levels import lex_less


class Walk:
    """One late-acceptance walk over ``engine``'s current plan (see the module docstring).

    Parameters
    ----------
    engine
        A :class:`solvers.fleet.Engine` with a plan loaded.
    size
        The history's length.
    rng
        The walk's random numbers.
    """

    def __init__(self, engine, size: int, rng: np.random.Generator) -> None:
        self.engine = engine
        self.rng = rng
        self.current = engine.levels()
        self.best = self.current.copy()
        self.best_order = engine.S[0].copy()
        self.best_crane = engine.S[2].copy()
        self.history = np.tile(self.current, (size, 1))
        self.cursor = 0
        n = engine.problem.n_moves
        self.dirty = np.array([n, -1], np.int64)  # the current list is the best

    def walk(
        self, steps: int, lo: int, hi: int, window: int, late_weight: float, every: int
    ) -> bool:
        """``steps`` steps over places ``lo..hi - 1``; True when the best improved."""
        engine = self.engine
        uniforms = self.rng.random((steps, 5))
        self.cursor, found = late_acceptance(
            engine.P, engine.S, engine.T, engine.problem.eligible, window, uniforms,
            engine.focus(late_weight), lo, hi, self.history, self.cursor, self.current,
            self.best, self.best_order, self.best_crane, self.dirty, every,
        )  # fmt: skip
        return bool(found)

    def forget(self) -> None:
        """Start the history afresh at the current plan (a new window, a restart)."""
        self.history[:] = self.current

    def reload(self, order: np.ndarray, crane_of: np.ndarray, *, as_best: bool) -> None:
        """Make ``order`` on ``crane_of`` the current plan, with a fresh history; the
        best as well when ``as_best`` (else the best is kept, and the whole list marked
        as possibly different from it)."""
        self.engine.load(order, crane_of)
        self.current[:] = self.engine.levels()
        self.forget()
        n = order.size
        if as_best:
            self.best[:] = self.current
            self.best_order[:] = order
            self.best_crane[:] = crane_of
            self.dirty[:] = n, -1
        else:
            self.dirty[:] = 0, n - 1


class BestPlan:
    """The best plan of a search with several walks: its levels, list and cranes (the
    attributes a :class:`Walk` has for its own best)."""

    def __init__(self, walk: Walk) -> None:
        self.best = walk.best.copy()
        self.best_order = walk.best_order.copy()
        self.best_crane = walk.best_crane.copy()

    def take(self, levels: np.ndarray, order: np.ndarray, crane_of: np.ndarray) -> bool:
        """Keep a copy of the plan when it is lexicographically better; whether it was."""
        if not lex_less(levels, self.best):
            return False
        self.best[:] = levels
        self.best_order[:] = order
        self.best_crane[:] = crane_of
        return True


def sweep_windows(n_moves: int, span: int) -> list[tuple[int, int]]:
    """The sweep's windows of places, in turn (as :class:`solvers.fleet.Sweep` visits
    them): ``span`` places, each starting half a span after the last, the last one
    ending at the list's end."""
    if span <= 0 or span >= n_moves:
        return [(0, n_moves)]
    half = max(1, span // 2)
    windows, lo = [], 0
    while True:
        windows.append((lo, min(lo + span, n_moves)))
        if lo + span >= n_moves:
            return windows
        lo += half


def round_windows(windows: list[tuple[int, int]], walks: int, turn: int) -> list[tuple[int, int]]:
    """The windows the walks search in round ``turn``: walk ``w`` the sweep's window
    ``turn + w J / walks`` (of ``J``), spread evenly over the day; a window overlapping
    one taken before it in the round is left out (a short list: fewer walks)."""
    count = len(windows)
    taken: list[tuple[int, int]] = []
    for w in range(walks):
        lo, hi = windows[(turn + w * (count // walks)) % count]
        if all(hi <= a or lo >= b for a, b in taken):
            taken.append((lo, hi))
    return taken


def parallel_walks(n_moves: int, span: int, walks: int) -> int:
    """How many walks the sweep's windows hold apart: ``walks`` where the list has at
    least two windows per walk (so their windows never overlap), else 1."""
    count = len(sweep_windows(n_moves, span))
    return walks if walks > 1 and count >= 2 * walks else 1


class Windows:
    """Walks side by side on non-overlapping windows (see the module docstring).

    Parameters
    ----------
    walks
        The walks, each on its own engine (the problem's arrays shared); all with the
        same plan loaded.
    span
        The sweep's window length, in places.
    """

    def __init__(self, walks: list[Walk], span: int) -> None:
        self.walks = walks
        self.windows = sweep_windows(walks[0].engine.problem.n_moves, span)
        self.pool = ThreadPoolExecutor(max_workers=len(walks), thread_name_prefix="fleet")

    def close(self) -> None:
        self.pool.shutdown(wait=True)

    def round(
        self, turn: int, steps: int, window: int, every: int
    ) -> tuple[list[tuple[int, int]], list[int]]:
        """One round: every walk ``steps`` steps in its window of round ``turn``,
        together. Returns the windows searched (the first ``len(windows)`` walks') and
        the indices of the walks that found a better plan than they started from."""
        taken = round_windows(self.windows, len(self.walks), turn)
        jobs = [
            self.pool.submit(walk.walk, steps, lo, hi, window, 10.0, every)
            for walk, (lo, hi) in zip(self.walks, taken, strict=False)
        ]
        return taken, [w for w, job in enumerate(jobs) if job.result()]

    def reload(self, order: np.ndarray, crane_of: np.ndarray) -> None:
        """Every walk starts afresh from ``order`` on ``crane_of`` (timed on each walk's
        engine at once)."""
        jobs = [self.pool.submit(walk.reload, order, crane_of, as_best=True) for walk in self.walks]
        for job in jobs:
            job.result()

    def join(self, taken: list[tuple[int, int]], *, current: bool) -> tuple[np.ndarray, np.ndarray]:
        """The walks' plans put together: each window's places (and their moves'
        cranes) from the walk that searched it, the rest from the first walk (which
        changed only its own window). ``current``: the current plans, else the walks'
        best ones."""
        first = self.walks[0]
        order = (first.engine.S[0] if current else first.best_order).copy()
        crane_of = (first.engine.S[2] if current else first.best_crane).copy()
        for walk, (lo, hi) in zip(self.walks[1:], taken[1:], strict=False):
            source = walk.engine.S[0] if current else walk.best_order
            cranes = walk.engine.S[2] if current else walk.best_crane
            order[lo:hi] = source[lo:hi]
            crane_of[order[lo:hi]] = cranes[order[lo:hi]]
        return order, crane_of
