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
seed and its index). Side by side is an option (``Fleet(threads=2)``), not the default:
at convergence the joined walks measured worse than one walk given the same steps
(``docs/scheduling.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Protocol

import numpy as np

from solvers.fleet_kernels import late_acceptance
from solvers.levels import lex_less
from yardopt.timing.problem import Problem


class PlanEngine(Protocol):
    """What a walk needs of :class:`solvers.fleet.Engine` (which this module, below
    it, does not import): the problem, the compiled kernels' arrays, the current plan's
    levels, loading a plan, and where the plan costs."""

    @property
    def problem(self) -> Problem: ...
    @property
    def P(self) -> tuple[Any, ...]: ...
    @property
    def S(self) -> tuple[np.ndarray, ...]: ...
    @property
    def T(self) -> tuple[np.ndarray, ...]: ...
    def levels(self) -> np.ndarray: ...
    def load(self, order: Sequence[int] | np.ndarray, crane_of: np.ndarray) -> bool: ...
    def focus(self, late_weight: float) -> np.ndarray: ...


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

    def __init__(self, engine: PlanEngine, size: int, rng: np.random.Generator) -> None:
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

    def resize(self, size: int) -> None:
        """A history of ``size`` plans, started afresh at the current one."""
        if size != self.history.shape[0]:
            self.history = np.tile(self.current, (size, 1))
            self.cursor = 0

    def forget(self) -> None:
        """Start the history afresh at the current plan (a new window, a restart)."""
        self.history[:] = self.current

    def reload(self, order: np.ndarray, crane_of: np.ndarray) -> None:
        """Make ``order`` on ``crane_of`` the current and the best plan, with a fresh
        history."""
        self.engine.load(order, crane_of)
        self.restart_here()

    def copy_plan(self, other: Walk) -> None:
        """Make ``other``'s current plan, timed, this walk's current and best one (a
        copy of its state: no second timing of the same plan)."""
        for mine, theirs in zip(self.engine.S, other.engine.S, strict=True):
            mine[...] = theirs
        self.restart_here()

    def restart_here(self) -> None:
        """The current plan as the start of a new round: a fresh history, the best."""
        self.current[:] = self.engine.levels()
        self.forget()
        self.best[:] = self.current
        self.best_order[:] = self.engine.S[0]
        self.best_crane[:] = self.engine.S[2]
        self.dirty[:] = self.engine.S[0].size, -1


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

    def spread(self) -> None:
        """Every walk starts afresh from the first walk's current plan (copied, not
        timed again)."""
        first = self.walks[0]
        first.restart_here()
        for walk in self.walks[1:]:
            walk.copy_plan(first)

    def settle(self, taken: list[tuple[int, int]]) -> None:
        """After a round, every walk starts the next one from the walks' current plans
        joined (:meth:`join`), timed once on the first walk's engine and copied.

        A walk judged its changes against the other windows as they were; joined, what
        one window's changes leave for the next can cost more than the next one's
        changes saved. Keeping the join only where it was no worse than the best walk's
        own plan was tried and changed nothing measurable (5,000 moves x 4 cranes, 15 M
        steps: 648,933 s of truck waiting with and without it, one walk 578,992 s);
        that distance at convergence is why ``threads`` is 1 by default."""
        first = self.walks[0]
        first.reload(*self.join(taken, current=True))
        for walk in self.walks[1:]:
            walk.copy_plan(first)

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
