"""What solvers see: integer travel/service matrices, release and due times.

A :class:`Problem` is an asymmetric TSP per crane in integer time units.
Node 0 is the crane's start; node ``i >= 1`` is move ``i - 1``. For crane
``k``, ``travel[k, i, j]`` is the empty travel from where node ``i`` leaves the
spreader (the crane's start, or move ``i - 1``'s drop) to move ``j - 1``'s
pick, and ``service[k, j]`` the lock + loaded travel + unlock of move
``j - 1``. The arc cost is ``travel + service``; returning to node 0 costs 0,
so a closed tour on :meth:`Problem.cost` is the crane's open path from its
fixed start.

Costs are integers in units of :attr:`Problem.unit` seconds (0.1 s for yard
instances), rounded once here so every solver optimises the same numbers.
TSPLIB instances (``closed=True``, ``unit=1``) carry the file's matrix as
``travel`` and no service.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from yardopt.errors import ModelError
from yardopt.interference import Rails, Timing, schedule
from yardopt.model import Instance, Move
from yardopt.motion import empty_matrix, loaded_times, model_for
from yardopt.motion.travel import TravelTimeModel

#: Seconds per integer cost unit for yard instances (deciseconds).
TIME_UNIT = 0.1
#: The "no due time" value in integer units.
NO_DUE = np.iinfo(np.int64).max // 4
#: Objectives a yard problem may ask for: makespan; empty travel; makespan plus
#: ``waiting_weight`` x total truck waiting (sojourn, Guo et al. 2018); total truck
#: waiting; total lateness past due times.
OBJECTIVES = ("makespan", "empty_travel", "makespan_waiting", "truck_waiting", "lateness")

Routes = tuple[tuple[int, ...], ...]


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Problem:
    """An integer routing problem: one asymmetric matrix per crane.

    Parameters
    ----------
    travel
        ``(K, N, N)`` empty-travel costs, ``N = n_moves + 1``; column 0 unused.
    service
        ``(K, N)`` lock + loaded travel + unlock per move; ``service[:, 0] == 0``.
    release, due
        ``(N,)`` earliest pick and latest drop per node (``NO_DUE`` for none).
    eligible
        ``(K, N)`` whether crane ``k`` may serve node ``j``.
    closed
        Whether the tour's return to node 0 is paid (TSPLIB); yard paths are open.
    objective
        One of :data:`OBJECTIVES` (or ``tour`` for a TSPLIB matrix).
    rails
        For cranes sharing the rails: start positions, safety distance, ranges.
        With rails, plans are timed interference-free (:mod:`yardopt.interference`).
    pick_x, drop_x
        ``(N,)`` gantry position where each move starts and ends (with ``rails``).
    precedence
        ``(P, 2)`` node pairs: the first move ends before the second starts.
    """

    name: str
    travel: np.ndarray
    service: np.ndarray
    release: np.ndarray
    due: np.ndarray
    eligible: np.ndarray
    closed: bool = False
    objective: str = "makespan"
    waiting_weight: float = 1.0
    unit: float = TIME_UNIT
    move_ids: tuple[str, ...] = ()
    crane_ids: tuple[str, ...] = ("crane",)
    truck_moves: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int8))
    optimum: float | None = None
    rails: Rails | None = None
    pick_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    drop_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    precedence: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))

    def __post_init__(self) -> None:
        if self.travel.ndim != 3 or self.travel.shape[1] != self.travel.shape[2]:
            raise ModelError("travel", f"must be (K, N, N), got {self.travel.shape}")
        k, n, _ = self.travel.shape
        if n < 2:
            raise ModelError("travel", "needs at least one move besides the start")
        for name, shape in (
            ("service", (k, n)),
            ("release", (n,)),
            ("due", (n,)),
            ("eligible", (k, n)),
        ):
            if getattr(self, name).shape != shape:
                raise ModelError(name, f"must have shape {shape}, got {getattr(self, name).shape}")
        if self.objective not in (*OBJECTIVES, "tour"):
            raise ModelError(
                "objective",
                f"unknown objective {self.objective!r} (one of {', '.join(OBJECTIVES)})",
            )
        if (self.travel < 0).any() or (self.service < 0).any():
            raise ModelError("travel", "costs must be >= 0")
        pairs = np.asarray(self.precedence, np.int64).reshape(-1, 2)
        if pairs.size and (
            (pairs < 1).any() or (pairs >= n).any() or (pairs[:, 0] == pairs[:, 1]).any()
        ):
            raise ModelError("precedence", "pairs must name two different moves 1..n")
        object.__setattr__(self, "precedence", _frozen(pairs))
        if self.rails is not None:
            if self.rails.n_cranes != k:
                raise ModelError("rails", f"describes {self.rails.n_cranes} cranes, not {k}")
            for name in ("pick_x", "drop_x"):
                value = np.asarray(getattr(self, name), float)
                if value.shape != (n,):
                    raise ModelError(name, f"must have shape {(n,)} with rails")
                object.__setattr__(self, name, _frozen(value))
        truck = self.truck_moves if self.truck_moves.size else np.zeros(n, dtype=np.int8)
        object.__setattr__(self, "truck_moves", _frozen(np.asarray(truck, np.int8)))
        if not self.move_ids:
            object.__setattr__(self, "move_ids", tuple(str(i) for i in range(1, n)))
        for name in ("travel", "service", "release", "due"):
            object.__setattr__(self, name, _frozen(np.asarray(getattr(self, name), np.int64)))
        object.__setattr__(self, "eligible", _frozen(np.asarray(self.eligible, bool)))
        costs = [self.travel[c] + self.service[c][None, :] for c in range(k)]
        for matrix in costs:
            if not self.closed:
                matrix[:, 0] = 0
            np.fill_diagonal(matrix, 0)
        object.__setattr__(self, "_costs", tuple(_frozen(m) for m in costs))

    # ------------------------------------------------------------------ sizes
    @property
    def n_moves(self) -> int:
        return self.travel.shape[1] - 1

    @property
    def n_nodes(self) -> int:
        return self.travel.shape[1]

    @property
    def n_cranes(self) -> int:
        return self.travel.shape[0]

    @property
    def has_release_times(self) -> bool:
        return bool((self.release[1:] > 0).any())

    @property
    def interference(self) -> bool:
        """Whether plans are timed with cranes sharing the rails (and precedences)."""
        return self.rails is not None

    @property
    def has_due_times(self) -> bool:
        return bool((self.due[1:] < NO_DUE).any())

    def cost(self, crane: int = 0) -> np.ndarray:
        """``(N, N)`` arc costs ``travel + service`` (return to node 0 free unless closed)."""
        return self._costs[crane]  # type: ignore[attr-defined]

    # ------------------------------------------------------------- evaluation
    def check_routes(self, routes: Sequence[Sequence[int]]) -> Routes:
        """Routes as a tuple per crane of 1-based nodes, each move exactly once.

        Raises
        ------
        ValueError
            If a node is missing, repeated, out of range or not eligible.
        """
        if len(routes) != self.n_cranes:
            raise ValueError(f"expected {self.n_cranes} route(s), got {len(routes)}")
        seen = np.zeros(self.n_nodes, dtype=np.int64)
        for k, route in enumerate(routes):
            nodes = np.asarray(route, dtype=np.int64)
            if nodes.size and (nodes.min() < 1 or nodes.max() >= self.n_nodes):
                raise ValueError(f"route {k} has a node outside 1..{self.n_moves}")
            if nodes.size and not self.eligible[k, nodes].all():
                raise ValueError(f"route {k} serves a move its crane cannot reach")
            np.add.at(seen, nodes, 1)
        if (seen[1:] != 1).any():
            bad = int(np.flatnonzero(seen[1:] != 1)[0]) + 1
            raise ValueError(f"node {bad} appears {seen[bad]} times")
        return tuple(tuple(int(v) for v in r) for r in routes)

    def timeline(self, route: Sequence[int], crane: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Pick start and end time (integer units) of each node on one crane's route."""
        travel, service, release = self.travel[crane], self.service[crane], self.release
        picks = np.empty(len(route), dtype=np.int64)
        ends = np.empty(len(route), dtype=np.int64)
        prev, clock = 0, 0
        for pos, node in enumerate(route):
            pick = max(clock + int(travel[prev, node]), int(release[node]))
            clock = pick + int(service[node])
            picks[pos], ends[pos], prev = pick, clock, node
        return picks, ends

    def truck_waiting(self, route: Sequence[int], picks: np.ndarray, ends: np.ndarray) -> int:
        """Total truck waiting on a route: arrival to pick (delivering truck) or to
        drop (collecting truck), for moves with a truck at one end."""
        nodes = np.asarray(route, np.int64)
        kind = self.truck_moves[nodes]
        release = self.release[nodes]
        return int((picks - release)[kind == 1].sum() + (ends - release)[kind == 2].sum())

    def interference_timing(
        self,
        routes: Sequence[Sequence[int]],
        order: Sequence[int] | None = None,
        *,
        realise: bool = True,
    ) -> Timing:
        """Interference-free timing of routes on the rails.

        See :func:`yardopt.interference.schedule`.
        """
        if self.rails is None:
            raise ModelError("rails", "this problem has no rails to time cranes on")
        travel, service = [], []
        for k, route in enumerate(routes):
            nodes = np.asarray([0, *route], np.int64)
            travel.append(self.travel[k][nodes[:-1], nodes[1:]])
            service.append(self.service[k][nodes[1:]])
        return schedule(
            routes,
            arc_travel=travel,
            arc_service=service,
            release=self.release,
            precedence=self.precedence,
            pick_x=self.pick_x,
            drop_x=self.drop_x,
            rails=self.rails,
            order=order,
            realise=realise,
        )

    def score(self, makespan: float, waiting: float, lateness: float) -> float:
        """The objective from its three timed ingredients (integer units)."""
        if self.objective == "makespan_waiting":
            return makespan + self.waiting_weight * waiting
        if self.objective == "truck_waiting":
            return waiting
        if self.objective == "lateness":
            return lateness
        return makespan

    def timed_value(self, start: np.ndarray, end: np.ndarray) -> float:
        """The objective of per-node start/end times (every node 1..n served)."""
        nodes = np.arange(1, self.n_nodes)
        kind = self.truck_moves[nodes]
        release = self.release[nodes]
        waiting = float(
            (start[nodes] - release)[kind == 1].sum() + (end[nodes] - release)[kind == 2].sum()
        )
        late = float(np.maximum(end[nodes] - self.due[nodes], 0).sum())
        return self.score(float(end[nodes].max()), waiting, late)

    def objective_value(
        self, routes: Sequence[Sequence[int]], order: Sequence[int] | None = None
    ) -> int | float:
        """The objective of complete routes, in integer units (``check_routes`` first).

        With rails, the routes are timed interference-free, dispatched in ``order``
        if given (see :meth:`interference_timing`).
        """
        if self.interference and self.objective != "empty_travel":
            timing = self.interference_timing(routes, order)
            value = self.timed_value(timing.start, timing.end)
            return int(value) if float(value).is_integer() else value
        if self.objective == "tour" or self.objective == "empty_travel":
            total = 0
            for k, route in enumerate(routes):
                nodes = np.asarray([0, *route] + ([0] if self.closed else []), np.int64)
                if self.objective == "tour":
                    total += int(self.cost(k)[nodes[:-1], nodes[1:]].sum())
                else:
                    total += int(self.travel[k][nodes[:-1], nodes[1:]].sum())
            return total
        makespan, waiting, late = 0, 0, 0
        for k, route in enumerate(routes):
            if not route:
                continue
            if not self.has_release_times and self.objective == "makespan":
                nodes = np.asarray([0, *route], np.int64)
                makespan = max(makespan, int(self.cost(k)[nodes[:-1], nodes[1:]].sum()))
                continue
            picks, ends = self.timeline(route, k)
            makespan = max(makespan, int(ends[-1]))
            waiting += self.truck_waiting(route, picks, ends)
            late += int(np.maximum(ends - self.due[np.asarray(route, np.int64)], 0).sum())
        value = self.score(makespan, waiting, late)
        return int(value) if float(value).is_integer() else value

    # ------------------------------------------------------------ construction
    @classmethod
    def from_matrix(
        cls,
        matrix: np.ndarray,
        name: str = "matrix",
        *,
        closed: bool = True,
        optimum: float | None = None,
        unit: float = 1.0,
    ) -> Problem:
        """A single-vehicle closed ATSP on an integer matrix (e.g. a TSPLIB file)."""
        matrix = np.asarray(matrix)
        if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
            raise ModelError("matrix", f"must be square, got shape {matrix.shape}")
        if not np.issubdtype(matrix.dtype, np.integer):
            if not np.allclose(matrix, np.rint(matrix)):
                raise ModelError("matrix", "must hold integers")
        travel = np.asarray(np.rint(matrix), np.int64).copy()
        np.fill_diagonal(travel, 0)
        n = travel.shape[0]
        return cls(
            name=name,
            travel=travel[None],
            service=np.zeros((1, n), np.int64),
            release=np.zeros(n, np.int64),
            due=np.full(n, NO_DUE, np.int64),
            eligible=np.ones((1, n), bool),
            closed=closed,
            objective="tour",
            unit=unit,
            optimum=optimum,
        )


def truck_role(move: Move) -> int:
    """1 if a truck delivers the box (waits until the pick), 2 if one collects it
    (waits until the drop), 0 if no truck is involved."""
    if move.origin.kind == "lane":
        return 1
    return 2 if move.destination.kind == "lane" else 0


def to_units(seconds: np.ndarray | float, unit: float = TIME_UNIT) -> np.ndarray:
    """Seconds rounded to integer cost units (the one place rounding happens)."""
    return np.asarray(np.rint(np.asarray(seconds, dtype=float) / unit), dtype=np.int64)


def build_problem(
    instance: Instance,
    *,
    objective: str = "makespan",
    waiting_weight: float = 1.0,
    models: Sequence[TravelTimeModel] | None = None,
) -> Problem:
    """Turn an instance into integer matrices with one travel-time model per crane.

    Parameters
    ----------
    models
        One travel-time model per crane; by default each crane's ``motion`` field
        picks it (:func:`yardopt.motion.model_for`).
    """
    if objective not in OBJECTIVES:
        raise ModelError(
            "objective", f"unknown objective {objective!r} (one of {', '.join(OBJECTIVES)})"
        )
    cranes = instance.cranes
    models = list(models) if models is not None else [model_for(c) for c in cranes]
    n = instance.n_moves
    travel = np.zeros((len(cranes), n + 1, n + 1), np.int64)
    service = np.zeros((len(cranes), n + 1), np.int64)
    for k, (crane, model) in enumerate(zip(cranes, models, strict=True)):
        origins = np.vstack([instance.crane_starts[k][None, :], instance.drops])
        travel[k, :, 1:] = to_units(empty_matrix(model, crane, origins, instance.picks))
        handling = crane.lock_time + crane.unlock_time
        service[k, 1:] = to_units(
            loaded_times(model, crane, instance.picks, instance.drops) + handling
        )
    release = np.zeros(n + 1, np.int64)
    due = np.full(n + 1, NO_DUE, np.int64)
    for i, move in enumerate(instance.moves, start=1):
        if move.release is not None:
            release[i] = to_units(move.release)
        if move.due is not None:
            due[i] = to_units(move.due)
    eligible = np.ones((len(cranes), n + 1), bool)
    for k, crane in enumerate(cranes):
        eligible[k, 1:] = [instance.crane_can_serve(crane, i) for i in range(n)]
    trucks = np.array([0] + [truck_role(m) for m in instance.moves], np.int8)
    rails, pick_x, drop_x = None, np.zeros(0), np.zeros(0)
    if len(cranes) > 1:
        rails = instance_rails(instance)
        pick_x = np.concatenate([[0.0], instance.picks[:, 0]])
        drop_x = np.concatenate([[0.0], instance.drops[:, 0]])
        body = np.minimum(pick_x, drop_x), np.maximum(pick_x, drop_x)
        for k in range(len(cranes)):
            eligible[k, 1:] &= [rails.can_hold(k, body[0][j], body[1][j]) for j in range(1, n + 1)]
        orphans = np.flatnonzero(~eligible[:, 1:].any(axis=0))
        if orphans.size:
            raise ModelError(
                f"moves[{orphans[0]}]",
                "no crane can serve it and leave room for the cranes beside it",
            )
    return Problem(
        name=instance.name,
        travel=travel,
        service=service,
        release=release,
        due=due,
        eligible=eligible,
        closed=False,
        objective=objective,
        waiting_weight=waiting_weight,
        unit=TIME_UNIT,
        move_ids=tuple(m.id for m in instance.moves),
        crane_ids=tuple(c.id for c in cranes),
        truck_moves=trucks,
        optimum=instance.best_known / TIME_UNIT if instance.best_known else None,
        rails=rails,
        pick_x=pick_x,
        drop_x=drop_x,
    )


def instance_rails(instance: Instance, unit: float = TIME_UNIT) -> Rails:
    """The rails of a multi-crane instance, speeds in metres per time unit.

    Clearance moves (a crane making room) are timed at the slowest crane's top
    gantry speed.
    """
    cranes = instance.cranes
    return Rails(
        start_x=np.array([c.start[0] for c in cranes], float),
        safety=float(instance.terminal.safety_distance or 0.0),
        speed=min(c.gantry.speed for c in cranes) * unit,
        x_min=np.array([c.reach.x_min for c in cranes], float),
        x_max=np.array([c.reach.x_max for c in cranes], float),
    )
