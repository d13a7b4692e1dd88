"""Several cranes on one pair of rails: zones, greedy starts, late acceptance over the
dispatch list.

The ``fleet`` solver decides which crane takes which move, in what order, and which of
two conflicting moves goes first, and times the plan interference-free
(:mod:`yardopt.timing.interference`).

1. Zones (:mod:`solvers.dispatch`). The rails are cut into one contiguous zone per
   crane with equal work (service plus cheapest travel), in rail order, so neighbours
   rarely meet: the zone partition terminals use for yard cranes (Ng 2005, EJOR 164)
   and the classic start for quay crane scheduling (Bierwirth & Meisel 2009).
   Moves at one position stay together, so their precedences stay on one crane.
2. Starts. Each crane orders its zone greedily (the move it can start soonest next,
   as ``nearest`` does), or in arrival order, or by due time (so trains' boxes come
   first); the best start, lexicographically on the objective, is kept, so the search
   never returns a plan worse than ``nearest``'s.
3. Late-acceptance hill climbing (Burke & Bykov 2017, EJOR 258) over the plan as one
   dispatch list with a crane per move (:mod:`solvers.fleet_kernels`): relocate a
   move within a window of places (keeping its crane or giving it another), swap two
   moves' places (who goes first at a conflict), give a move to another crane, or swap
   two moves' cranes. Every candidate is timed by the same dispatch the evaluator
   realises, re-timed only from the first changed place until the timing meets the
   current plan's again (and given up on the way once it cannot be accepted), so a
   step costs what it changes, not the size of the day. The search sweeps the list in
   half-overlapping windows of places (:class:`Sweep`, a rolling horizon over the
   plan, timed whole). After a stall the search restarts from the best plan with a
   kick (iterated local search, Lourenco, Martin & Stuetzle 2003).

Zones alone are interference-free only when cranes never need each other's
space; the search, timing every plan with the non-crossing dispatch, decides
when crossing a border pays for the waiting it causes.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np

from solvers.dispatch import ORDERS, Routes, zoned, zones
from solvers.fleet_kernels import (
    current_levels,
    full_timing,
    initial_clearance,
)
from solvers.fleet_windows import (
    BestPlan,
    PlanEngine,
    Walk,
    Windows,
    parallel_walks,
    sweep_windows,
)
from solvers.levels import LATENESS, N_COMPONENTS, read_only
from yardopt.errors import ScheduleError, UnsupportedProblem
from yardopt.objectives import OBJECTIVES, Cost
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.stop import MaxIterations
from yardopt.timing.interference import Rails
from yardopt.timing.interference_kernels import crossing_ticks
from yardopt.timing.problem import NO_DUE, Problem


class Engine:
    """One problem's arrays for the kernels, and the current plan (a dispatch list)."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        n, k = problem.n_nodes, problem.n_cranes
        if problem.rails is not None:
            rails = problem.rails
            holds = (rails.hold_until, rails.hold_park, rails.hold_low, rails.hold_high)
            extent = rails.extent
            safety, speed = float(rails.safety), float(rails.speed)
            pick_x = np.asarray(problem.pick_x, float)
            drop_x = np.asarray(problem.drop_x, float)
        else:  # one crane, nothing to meet: the clearance never binds
            zeros = np.zeros(k)
            holds = (problem.ready, zeros, zeros, zeros)
            extent, safety, speed = zeros, 0.0, 1.0
            pick_x = drop_x = np.zeros(n)
        lo, hi = np.minimum(pick_x, drop_x), np.maximum(pick_x, drop_x)
        horizon = crossing_ticks(pick_x, drop_x, extent, k, safety, speed) + 1 if n > 1 else 1
        until, park, low, high = (np.asarray(v) for v in holds)
        ptr, idx = problem.predecessors
        # every array read-only, whatever the problem's kind: numba compiles one
        # specialisation per mutability, and prepare() has compiled this one
        self.P = tuple(
            read_only(v)
            for v in (
                problem.matrices,
                problem.matrix_of,
                problem.start_travel,
                problem.service,
                problem.release,
                problem.due,
                problem.truck_moves.astype(np.int64),
                problem.truck_arrival,
                ptr,
                idx,
                pick_x,
                drop_x,
                lo,
                hi,
                safety,
                speed,
                int(horizon),
                initial_clearance(
                    pick_x,
                    lo,
                    hi,
                    until.astype(np.int64),
                    park.astype(float),
                    low.astype(float),
                    high.astype(float),
                    safety,
                    speed,
                    problem.eligible,
                ),
                problem.objective.matrix(),
                problem.reassign,
            )
        )
        m = n - 1
        self.S = (
            np.arange(1, n, dtype=np.int64),  # order
            np.zeros(n, np.int64),  # pos_of
            np.zeros(n, np.int64),  # crane_of
            np.zeros(n, np.int64),  # start
            np.zeros(n, np.int64),  # end
            np.zeros(n, np.int64),  # hop
            # a crane busy when the plan begins (re-planning) is free at ``ready``
            np.repeat(problem.ready[None, :].astype(np.int64), m + 1, axis=0),  # ck_ready
            np.zeros((m + 1, k), np.int64),  # ck_last
            np.zeros(n, np.int64),  # prev_on
            np.zeros(4, np.int64),  # totals
            np.zeros(m + 1, np.int64),  # pre_max
            np.zeros(m + 1, np.int64),  # suf_max
            np.zeros(m + 1, np.int64),  # suf_min_start
        )
        self.T = (
            np.zeros(n, np.int64),  # t_start
            np.zeros(n, np.int64),  # t_end
            np.zeros(n, np.int64),  # t_hop
            np.zeros(n, np.int64),  # stamp
            np.zeros((k, m), np.int64),  # tail
            np.zeros(k, np.int64),  # tail_len
            np.zeros(k, np.int64),  # ready
            np.zeros(k, np.int64),  # last
            np.zeros(1, np.int64),  # counter
            np.zeros(N_COMPONENTS),  # components
        )
        self.levels_count = problem.objective.matrix().shape[0]

    def twin(self) -> Engine:
        """An engine of the same problem with a plan of its own: the problem's arrays
        shared (read only), the plan and the trial's scratch copied."""
        twin = object.__new__(Engine)
        twin.problem, twin.P, twin.levels_count = self.problem, self.P, self.levels_count
        twin.S, twin.T = copy.deepcopy(self.S), copy.deepcopy(self.T)
        return twin

    def load(self, order: Sequence[int] | np.ndarray, crane_of: np.ndarray) -> bool:
        """Make ``order`` (every move once) on ``crane_of`` the current plan; False when
        the list breaks a precedence."""
        self.S[0][:] = np.asarray(order, np.int64)
        self.S[2][:] = crane_of
        return bool(full_timing(self.P, self.S, self.T))

    def load_routes(self, routes: Sequence[Sequence[int]], order: Sequence[int] | None) -> bool:
        """A plan given as routes (and a dispatch order, else the greedy dispatch's)."""
        crane_of = np.zeros(self.problem.n_nodes, np.int64)
        for k, route in enumerate(routes):
            crane_of[np.asarray(route, np.int64)] = k
        if order is None:
            try:
                timing = self.problem.interference_timing(routes, realise=False) if (
                    self.problem.rails is not None
                ) else None  # fmt: skip
            except ScheduleError:
                return False
            order = list(timing.order) if timing is not None else list(routes[0])
        return self.load(order, crane_of)

    def focus(self, late_weight: float = 10.0) -> np.ndarray:
        """Cumulative weight per place of the current list: what its move costs the
        objective's time components (its truck's wait, ``late_weight`` times its
        lateness), plus one."""
        problem = self.problem
        order, start, end = self.S[0], self.S[3], self.S[4]
        truck, arrival = problem.truck_moves[order], problem.truck_arrival[order]
        wait = np.where(truck == 1, start[order] - arrival, 0) + np.where(
            truck == 2, end[order] - arrival, 0
        )
        late = np.maximum(end[order] - problem.due[order], 0)
        weights = 1.0 + np.maximum(wait, 0) + late_weight * late
        return read_only(np.cumsum(weights))

    def levels(self) -> np.ndarray:
        out = np.empty(self.levels_count)
        current_levels(self.P, self.S, out)
        return out

    def cost(self) -> Cost:
        return Cost(self.levels(), self.problem.objective.level_names)

    def plan(self) -> tuple[Routes, tuple[int, ...]]:
        order = [int(v) for v in self.S[0]]
        crane_of = self.S[2]
        routes: list[list[int]] = [[] for _ in range(self.problem.n_cranes)]
        for node in order:
            routes[int(crane_of[node])].append(node)
        return tuple(tuple(r) for r in routes), tuple(order)


#: Steps a move must get for the long history to pay: between 1,500 (3 M steps on the
#: 2,003-move day, where the short one is well ahead) and 3,000 (6 M, where the long one
#: is); see :func:`default_history`.
LONG_STEPS_PER_MOVE = 2_500

#: The short history's length, and below how many steps a move it is shortened, a place
#: per how many steps a move (:func:`default_history`).
SHORT_HISTORY = 500
FEW_STEPS_PER_MOVE = 1_000
STEPS_PER_PLACE = 6

#: How much slower a step is with the long history than with the short one (the same
#: runs: 67.5 s against 43.3 s for 6 M steps, 89.4 s against 60.4 s for 10 M).
LONG_STEP_COST = 1.5

#: How often (a share of the time limit, at least :data:`CALIBRATION_SECONDS`) a
#: time-limited search on the short history measures its pace, to see whether the rest
#: of the time is long enough for the long history.
CALIBRATION_SHARE = 0.05
CALIBRATION_SECONDS = 1.0


def default_history(n_moves: int, steps: float | None) -> int:
    """Late acceptance's history for ``n_moves`` moves, given the steps the search will
    make (``None``: not known): ``5 n`` within 50..500, and within 50..2,000 for a day of
    up to 2,500 moves that gets at least :data:`LONG_STEPS_PER_MOVE` steps a move.

    A longer history explores more and converges later, and it takes more steps, each
    costing more: it pays only where a move gets many steps. Measured on the 2,003-move
    day on 4 cranes with the same steps: 500 is better up to about 4.5 M steps (3 M:
    363,952 s of truck waiting; 2,000 still at 866,072 s after 2 M and 440,393-592,149 s
    after 3-4 M in 60 s runs), 2,000 from 6 M on (278,025 against 335,565 s; 242,420
    against 324,056 s at 10 M; 230,250 s after 52.6 M in 300 s). With 10 M steps, 2,000
    against 500: 144.5 against 153.7 s mean truck wait on the 804-move day, 145.9
    against 156.1 s on a 1,455-move one; on the 5,000-move day on 6 cranes 500 against
    1,000: 133.7 against 191.4 s (5.8 M against 9.9 M steps in 60 s). In 1 s re-plans of
    500 open moves, 2,000 waited the trucks 2.4 to 6 times as long as 500
    (benchmarks/replan.py). (Before the history started afresh when a train was got on
    time, a history of 4,000 let truck waiting drift ninefold on the 804-move day while
    lateness was repaired.) The sweep restarts the history at each window (every
    ``dwell x span`` steps), so longer than that changes nothing. A run with an
    iteration limit is judged by its steps alone, so it stays the same on any machine;
    a time-limited one by the steps it forecasts (:func:`forecast_steps`), so that a
    slow or loaded machine does not get the long history it cannot use.

    Below :data:`FEW_STEPS_PER_MOVE` steps a move (a window of the sweep visited a few
    times only) a shorter history descends faster: a place of it per
    :data:`STEPS_PER_PLACE` steps a move, at least 50. Measured with the same steps
    (seed 0): the 20,000-move week on 6 cranes at 1.2 M steps (60 a move) 1,196.3 /
    1,383.4 / 1,522.3 / 1,649.0 s mean truck wait with 50 / 100 / 200 / 500 (`nearest`
    1,798.2 s); 5,000 moves x 4 cranes at 3 M (600 a move) 538.4 / 450.2 / 334.7 /
    357.6 s with 20 / 50 / 100 / 500; but the 5,000-move day on 6 cranes at 7 M (1,400 a
    move) 143.6 s with 240 against 136.0 s with 500, and the 2,003-move day at 7 M
    296.9 s with 390 against 294.6 s with 500.
    """
    longest: float = SHORT_HISTORY
    if steps is not None:
        per_move = steps / max(n_moves, 1)
        if per_move >= LONG_STEPS_PER_MOVE and n_moves <= 2500:
            longest = 2000
        elif per_move < FEW_STEPS_PER_MOVE:  # a run that visits each window a few times
            longest = min(SHORT_HISTORY, per_move / STEPS_PER_PLACE)
    return int(max(50, min(longest, 5 * n_moves)))


def forecast_steps(steps: int, seconds: float, seconds_left: float) -> float:
    """The steps a search with the long history will still make in ``seconds_left``,
    from ``steps`` made in ``seconds`` with the short one."""
    return steps / max(seconds, 1e-9) * max(seconds_left, 0.0) / LONG_STEP_COST


class Sweep:
    """The windows of places the search works on, in turn: ``span`` places at a time,
    each window half over the last (a rolling horizon over the dispatch list, in the
    order the moves are dispatched), ``dwell`` steps per place before it moves on, and
    back to the first window after the last.

    Why windows: at thousands of moves a step drawn anywhere in the day is compared,
    by late acceptance, with plans whose differences lie elsewhere, so the acceptance
    loosens with the size of the day; a window keeps the history about the same moves.
    The whole list is still timed as one plan (the re-timing runs on past the window as
    far as a change reaches), so windows never meet at a seam that is not validated.
    """

    def __init__(self, n_moves: int, span: int, dwell: int) -> None:
        self.windows = sweep_windows(n_moves, span)
        self.span = n_moves if span <= 0 else min(span, n_moves)
        self.dwell = dwell
        self.index = 0
        self.spent = 0

    @property
    def lo(self) -> int:
        return self.windows[self.index][0]

    @property
    def hi(self) -> int:
        return self.windows[self.index][1]

    def advance(self, steps: int) -> bool:
        """Count ``steps`` in the current window; True when the search moves on."""
        if len(self.windows) == 1:
            return False
        self.spent += steps
        if self.spent < self.dwell * self.span:
            return False
        self.index = (self.index + 1) % len(self.windows)
        self.spent = 0
        return True


def warm_up_problem(objective: str) -> Problem:
    """Three moves on two cranes on rails (a truck, a release, crane ranges), with the
    arrays every problem has (the integer types a built problem holds): a solve on it
    compiles the kernels every problem uses."""
    travel = np.array(
        [
            [[0, 0, 2, 4], [0, 0, 2, 4], [0, 2, 0, 2], [0, 4, 2, 0]],
            [[0, 3, 1, 1], [0, 0, 2, 4], [0, 2, 0, 2], [0, 4, 2, 0]],
        ],
        np.int64,
    )
    place = np.array([0.0, 1.0, 3.0, 5.0])
    return Problem.from_travel(
        travel,
        name="warm-up",
        service=np.array([[0, 3, 4, 5], [0, 3, 4, 5]], np.int64),
        release=np.array([0, 2, 0, 0], np.int64),
        due=np.full(4, NO_DUE, np.int64),
        eligible=np.array([[True, True, True, False], [True, False, True, True]]),
        objective=OBJECTIVES[objective],
        unit=1.0,
        move_ids=("0", "1", "2"),
        crane_ids=("0", "1"),
        truck_moves=np.array([0, 2, 0, 0], np.int8),
        rails=Rails(np.array([1.0, 4.0]), 2.0, 1.0, np.array([1.0, 3.0]), np.array([3.0, 5.0])),
        pick_x=place,
        drop_x=place,
        precedence=np.zeros((0, 2), np.int64),
    )


class Fleet(SolverBase):
    """The ``fleet`` solver; see the module docstring.

    An iteration is one late-acceptance step.

    Parameters
    ----------
    history
        Late acceptance's history length (default: :func:`default_history`, by the
        iteration limit; under a time limit the short one until the steps forecast
        for the rest of the time, at the pace of the last 5 % of it, ask for the long
        one).
    window
        How many places a move moves at most in one step (default: ``max(12, 6 K)``).
    chunk
        Steps per compiled call; the clock and Ctrl-C are looked at between calls.
    restart_after
        Steps without a new best before the search restarts from the best plan with
        a kick (default ``max(20000, 1000 n)``; 0: never).
    kick
        Share of the moves the kick relocates at random (at least two).
    span
        Places of the dispatch list per window of the sweep (:class:`Sweep`; 0: the
        whole list at once).
    dwell
        Steps per place a window gets before the sweep moves on.
    every
        How often (in places re-timed) a long re-timing looks whether its trial can
        still be accepted, and gives it up when not (0: never; see
        :func:`solvers.fleet_kernels.trial_levels`).
    threads
        Walks searched side by side, each on a thread, on windows of the list apart
        in the day (:mod:`solvers.fleet_windows`), where the list holds two windows a
        walk; 1 (the default): one walk. The plan depends on this number and the
        steps, not on the machine's cores. Not the default because it measured worse:
        at the same 15 M steps on 5,000 moves x 4 cranes two walks left 12 % more
        truck waiting than one (648,933 s against 578,992 s), for a wall time only
        1.13x shorter on 2 cores; ahead of convergence (1 M steps) they were 14 %
        better (see ``docs/scheduling.md``).
    keep_warm_start
        Search from the warm start even where a constructed start is better
        lexicographically; the constructed starts are still compared with the search's
        best at the end, so the result is never worse than they are. By default
        (``None``) it does so when the warm start comes with its dispatch order
        (``warm_order``, which this solver declares): that is the plan being worked,
        as a re-plan gives it. ``False`` always begins from the best start.
    """

    name: ClassVar[str] = "fleet"
    description: ClassVar[str] = (
        "zones, greedy starts, late acceptance over the dispatch list (several cranes)"
    )
    capabilities: ClassVar[Capabilities] = Capabilities(
        several_cranes=True,
        release_times=True,
        precedence=True,
        components=frozenset(
            {"makespan", "truck_waiting", "lateness", "empty_travel", "reassigned"}
        ),
        lexicographic=True,
        closed_tours=False,
        warm_start=True,
        warm_order=True,
        held_cranes=True,
    )
    kernels: ClassVar[str | None] = "fleet"
    stochastic: ClassVar[bool] = True

    def __init__(
        self,
        history: int | None = None,
        window: int | None = None,
        chunk: int = 2000,
        restart_after: int | None = None,
        kick: float = 0.1,
        keep_warm_start: bool | None = None,
        span: int = 400,
        dwell: int = 5,
        every: int = 2,
        threads: int = 1,
    ) -> None:
        for label, value in (("history", history), ("window", window)):
            if value is not None and (not isinstance(value, int) or value < 1):
                raise UnsupportedProblem(f"fleet: {label} must be a whole number >= 1")
        if chunk < 1:
            raise UnsupportedProblem("fleet: chunk must be >= 1")
        if restart_after is not None and restart_after < 0:
            raise UnsupportedProblem("fleet: restart_after must be >= 0")
        if not 0 <= kick <= 1:
            raise UnsupportedProblem("fleet: kick must lie in [0, 1]")
        if not isinstance(threads, int) or threads < 1:
            raise UnsupportedProblem("fleet: threads must be a whole number >= 1")
        for label, value in (("span", span), ("dwell", dwell), ("every", every)):
            if not isinstance(value, int) or value < 0 or (label == "dwell" and value < 1):
                raise UnsupportedProblem(f"fleet: {label} must be a whole number >= "
                                         f"{1 if label == 'dwell' else 0}")  # fmt: skip
        self.history = history
        self.window = window
        self.chunk = chunk
        self.restart_after = restart_after
        self.kick = kick
        self.keep_warm_start = keep_warm_start
        self.span = span
        self.dwell = dwell
        self.every = every
        self.threads = threads

    @classmethod
    def prepare(cls) -> None:
        """Compile the kernels on tiny problems (cached on disk by numba)."""
        for objective in ("makespan_waiting", "terminal"):
            stop = MaxIterations(10)
            stop.start()
            cls(chunk=10).solve(SolveContext(warm_up_problem(objective), cls.name, stop))

    def starts(self, problem: Problem) -> list[Routes]:
        """Zones with greedy, arrival and due-time orders."""
        split = zones(problem)
        return [zoned(problem, order, split) for order in ORDERS]

    @staticmethod
    def _best_of(
        engine: Engine, candidates: list[tuple[Routes, Any]]
    ) -> tuple[Cost, tuple[np.ndarray, np.ndarray]] | None:
        """The lexicographically best of the starting plans that load (``None``: none)."""
        best: tuple[Cost, tuple[np.ndarray, np.ndarray]] | None = None
        for routes, order in candidates:
            if engine.load_routes(routes, order):
                cost = engine.cost()
                if best is None or cost < best[0]:
                    best = cost, (engine.S[0].copy(), engine.S[2].copy())
        return best

    def _keeps_warm_start(self, context: SolveContext) -> bool:
        """Whether the search begins at the warm start (see ``keep_warm_start``)."""
        if self.keep_warm_start is not None:
            return self.keep_warm_start
        # the plan being worked, with its dispatch order (who yields): a start built
        # afresh may win on lateness and lose truck waiting that a search of a second
        # cannot win back (measured: a crane down for 30 min on a day of 2,003 moves,
        # 500 open: truck waiting 388,596 s from the best start, 134,186 s from the old
        # plan, both with no train late; benchmarks/replan.py)
        return context.warm_order is not None

    @staticmethod
    def _routes_alone_win(
        context: SolveContext, routes: Sequence[Sequence[int]], order: Sequence[int], steps: int
    ) -> bool:
        """Whether the warm start, timed as its routes alone time it (the greedy
        dispatch, not its own order), beats the search's plan. One more start, looked
        at only where the warm start came with its dispatch order: without one,
        ``context.result`` compares the same (it guards the warm start as given)."""
        if context.warm_start is None or context.warm_order is None:
            return False
        problem = context.problem
        alone = problem.objective_value(context.warm_start)
        if not alone < problem.objective_value(routes, order):
            return False
        context.offer(alone, steps)
        return True

    def _kick(self, engine: PlanEngine, rng: np.random.Generator) -> None:
        """Relocate a few moves at random (within a wide window, to any eligible crane);
        a draw that breaks a precedence is drawn again."""
        problem = engine.problem
        order = [int(v) for v in engine.S[0]]
        crane_of = engine.S[2].copy()
        count = max(2, round(self.kick * problem.n_moves))
        span = 4 * self._window(problem)
        for _ in range(20):
            trial, cranes = list(order), crane_of.copy()
            for _ in range(count):
                a = int(rng.integers(len(trial)))
                node = trial.pop(a)
                b = int(np.clip(a + rng.integers(-span, span + 1), 0, len(trial)))
                trial.insert(b, node)
                cranes[node] = int(rng.choice(np.flatnonzero(problem.eligible[:, node])))
            if engine.load(trial, cranes):
                return
        engine.load(order, crane_of)

    def _window(self, problem: Problem) -> int:
        return min(max(1, problem.n_moves - 1), self.window or max(12, 6 * problem.n_cranes))

    def _start(
        self, context: SolveContext, engine: Engine
    ) -> tuple[tuple[Cost, Any], tuple[Cost, Any] | None]:
        """The plan the search begins from (its cost and ``(order, crane_of)``), and a
        start built afresh to compare with at the end when a kept warm start was
        searched instead (``None`` otherwise)."""
        candidates: list[tuple[Routes, Any]] = [(r, None) for r in self.starts(context.problem)]
        fresh: tuple[Cost, tuple[np.ndarray, np.ndarray]] | None = None
        if context.warm_start is not None:
            warm = (context.warm_start, context.warm_order)
            if self._keeps_warm_start(context) and engine.load_routes(*warm):
                fresh = self._best_of(engine, candidates)
                candidates = [warm]
            else:
                candidates = [*candidates, warm]
        found_start = self._best_of(engine, candidates)
        if found_start is None:
            raise UnsupportedProblem("fleet: no starting plan respects the precedences")
        return found_start, fresh

    def _patience(self, problem: Problem) -> int:
        if self.restart_after is not None:
            return self.restart_after
        return max(20_000, 1000 * problem.n_moves)

    def _restart(self, walk: Walk, order: np.ndarray, crane_of: np.ndarray,
                 rng: np.random.Generator) -> None:  # fmt: skip
        """Load the best plan with a kick as ``walk``'s current one, its best kept."""
        walk.engine.load(order, crane_of)
        self._kick(walk.engine, rng)
        walk.current[:] = walk.engine.levels()
        walk.forget()
        walk.dirty[:] = 0, walk.engine.problem.n_moves - 1

    def _search_serial(
        self, context: SolveContext, walk: Walk, window: int, *, calibrate: bool
    ) -> tuple[int, int]:
        """The sweep with one walk (its best is the run's); returns the steps and the
        restarts. ``calibrate``: the walk's (short) history until the steps forecast
        for the rest of the time, at the pace of the last period, ask for the long one
        (:func:`default_history`), looked at every period (5 % of the time, at least
        :data:`CALIBRATION_SECONDS`); the short one is sized by each forecast too
        (shorter while it forecasts few steps a move: a train's repair at the start
        is slow). Resizing starts the history afresh, as each window of the sweep
        does."""
        problem = context.problem
        steps, last_best, restarts = 0, 0, 0
        period = max(CALIBRATION_SECONDS, CALIBRATION_SHARE * (context.time_left() or 0.0))
        mark = (context.elapsed(), 0)  # the pace is measured afresh each period
        patience = self._patience(problem)
        sweep = Sweep(problem.n_moves, self.span, self.dwell)
        repairs_lateness = bool(problem.objective.matrix()[0, LATENESS] > 0)
        # a start with a train late gets one chunk of repair even where the clock ran
        # out before the search began: else the plan kept is a start built afresh for
        # its lateness alone (a 1 s re-plan after a breakdown, the day's checks slow:
        # 397,150 s of truck waiting where one chunk of 2,000 steps, 10-40 ms, left
        # 103,598 s and the old plan re-timed 121,033 s with a train late)
        must = repairs_lateness and walk.engine.S[9][0] > 0 and context.iterations_left() != 0
        while problem.n_moves > 1 and (must or not context.stopped(steps)):
            must = False
            left = context.iterations_left()
            chunk = self.chunk if left is None else max(1, min(self.chunk, left))
            # a train late: the steps go to the late moves wherever they are in the day
            # (no sweep, lateness weighing a thousand times a truck's wait); measured on
            # 20,000 moves x 6 cranes, 60 s: no move late after 10 s of search instead
            # of 30 s, and 8 % less truck waiting at the end
            repairing = repairs_lateness and walk.engine.S[9][0] > 0
            lo, hi = (0, problem.n_moves) if repairing else (sweep.lo, sweep.hi)
            found = walk.walk(chunk, lo, hi, window, 1000.0 if repairing else 10.0, self.every)
            steps += chunk
            if calibrate and (steps == chunk or context.elapsed() - mark[0] >= period):
                # the pace of the first chunk, then of the last period (a train's repair,
                # without the look-ahead, is slower than what follows), until the rest
                # is long enough
                pace = forecast_steps(
                    steps - mark[1], context.elapsed() - mark[0], context.time_left() or 0.0
                )
                size = default_history(problem.n_moves, pace)
                if size > SHORT_HISTORY:  # the long one, for the rest of the run
                    walk.resize(size)
                    calibrate = False
                else:  # the short one by the run's steps, made and forecast at its pace
                    short = default_history(problem.n_moves, steps + pace * LONG_STEP_COST)
                    walk.resize(min(short, SHORT_HISTORY))
                mark = (context.elapsed(), steps)
            if sweep.advance(chunk):
                walk.forget()  # the history was the last window's
            if found:
                context.offer(Cost(walk.best, problem.objective.level_names), steps)
                last_best = steps
            elif patience and steps - last_best >= patience:
                self._restart(walk, walk.best_order, walk.best_crane, walk.rng)
                last_best, restarts = steps, restarts + 1
        return steps, restarts

    def _search_windows(
        self, context: SolveContext, walks: list[Walk], window: int
    ) -> tuple[BestPlan, int, int]:
        """The sweep with several walks side by side on windows apart in the day
        (:class:`solvers.fleet_windows.Windows`), joined after every round; while a
        train is late, one walk over the whole list, as the serial search repairs.
        Returns the best plan, the steps (of all walks) and the restarts."""
        problem = context.problem
        lead, kept = walks[0], BestPlan(walks[0])
        windows = Windows(walks, self.span)
        repairs_lateness = bool(problem.objective.matrix()[0, LATENESS] > 0)
        patience = self._patience(problem)
        steps = last_best = restarts = turn = spent = 0
        try:
            while not context.stopped(steps):
                left = context.iterations_left()
                improved = False
                if repairs_lateness and lead.current[0] > 0:
                    chunk = self.chunk if left is None else max(1, min(self.chunk, left))
                    if lead.walk(chunk, 0, problem.n_moves, window, 1000.0, self.every):
                        improved |= kept.take(lead.best, lead.best_order, lead.best_crane)
                    steps += chunk
                    windows.spread()
                else:
                    chunk = self.chunk if left is None else min(self.chunk, left // len(walks))
                    if chunk < 1:
                        break
                    taken, found = windows.round(turn, chunk, window, self.every)
                    steps += chunk * len(taken)
                    spent += chunk
                    if spent >= self.dwell * self.span:  # on to the next windows
                        turn, spent = turn + 1, 0
                    for w in found:
                        improved |= kept.take(walks[w].best, walks[w].best_order,
                                              walks[w].best_crane)  # fmt: skip
                    if len(found) > 1:  # the windows' best plans together
                        best_order, best_crane = windows.join(taken, current=False)
                        lead.engine.load(best_order, best_crane)
                        improved |= kept.take(lead.engine.levels(), best_order, best_crane)
                    windows.settle(taken)
                improved |= kept.take(lead.current, lead.engine.S[0], lead.engine.S[2])
                if improved:
                    context.offer(Cost(kept.best, problem.objective.level_names), steps)
                    last_best = steps
                elif patience and steps - last_best >= patience:
                    self._restart(lead, kept.best_order, kept.best_crane, lead.rng)
                    windows.spread()
                    last_best, restarts = steps, restarts + 1
        finally:
            windows.close()
        return kept, steps, restarts

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        engine = Engine(problem)
        (best_cost, best_plan), fresh = self._start(context, engine)
        engine.load(*best_plan)
        context.offer(best_cost, 0)
        size = self.history or default_history(problem.n_moves, context.iterations_left())
        walk = Walk(engine, size, context.rng())
        window = self._window(problem)
        threads = parallel_walks(problem.n_moves, self.span, self.threads)
        if threads > 1:
            walks = [walk] + [
                Walk(engine.twin(), size, np.random.default_rng((context.seed, w)))
                for w in range(1, threads)
            ]
            best: Walk | BestPlan
            best, steps, restarts = self._search_windows(context, walks, window)
        else:
            timed = self.history is None and context.iterations_left() is None
            steps, restarts = self._search_serial(
                context, walk, window, calibrate=timed and context.time_left() is not None
            )
            best = walk
        best_levels, best_order, best_crane = best.best, best.best_order, best.best_crane
        if fresh is not None and fresh[0] < Cost(best_levels, problem.objective.level_names):
            # the kept warm start's search ends worse than a start built afresh (a
            # train it could not get on time, say): the fresh start it is
            best_order, best_crane = fresh[1]
            context.offer(fresh[0], steps)
        engine.load(best_order, best_crane)
        routes, order = engine.plan()
        message = (
            f"late acceptance over the dispatch list, window {window}, "
            f"history {walk.history.shape[0]}, "
            f"{threads} walk{'s' if threads > 1 else ''}, {steps} steps, {restarts} restarts"
        )
        if self._routes_alone_win(context, routes, order, steps):
            assert context.warm_start is not None
            return context.result(
                context.warm_start, message=f"{message}; kept the warm start", iterations=steps
            )
        return context.result(routes, order=order, message=message, iterations=steps)
