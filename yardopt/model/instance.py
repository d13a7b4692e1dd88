"""The instance: a terminal, its cranes and the moves to do, checked against each other."""

from __future__ import annotations

import datetime as dt
import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from yardopt.errors import ModelError
from yardopt.model.checks import non_negative, positive, unique
from yardopt.model.crane import Crane, Reach
from yardopt.model.move import Move
from yardopt.model.obstacles import CONTAINER_WIDTH, LONGEST_BOX
from yardopt.model.place import Place
from yardopt.model.terminal import Block, Terminal


@dataclass(frozen=True)
class Instance:
    """A terminal, its cranes and the moves to do: everything a plan needs.

    Attributes ``picks``, ``drops`` (``(n, 3)``) and ``crane_starts``
    (``(k, 3)``) are the resolved coordinates, read-only numpy arrays.
    """

    name: str
    terminal: Terminal
    cranes: tuple[Crane, ...]
    moves: tuple[Move, ...]
    description: str = ""
    assumptions: tuple[str, ...] = ()
    best_known: float | None = None
    metadata: dict[str, object] = field(default_factory=dict, compare=False, hash=False)
    #: ``(move, crane)`` pairs: work orders already given to the cranes' drivers (when
    #: re-planning); a plan that gives such a move to another crane pays
    #: ``reassign_cost`` seconds (counted with truck waiting) for each.
    work_orders: tuple[tuple[str, str], ...] = ()
    reassign_cost: float = 0.0
    #: When the instance's time 0 is on the clock (``None``: times are seconds from 0
    #: only); see :mod:`yardopt.model.clock`.
    start: dt.datetime | None = None
    #: ``(first, second)`` move indices: ``second`` drops where ``first`` picks, so
    #: ``first`` ends before ``second`` starts (derived when built).
    precedences: tuple[tuple[int, int], ...] = field(default=(), init=False)

    def __post_init__(self) -> None:
        self._check_contents()
        self._check_cranes_on_rails()
        non_negative(self.reassign_cost, "reassign_cost")
        object.__setattr__(
            self, "work_orders", tuple((str(m), str(c)) for m, c in self.work_orders)
        )
        picks, drops = self._resolve()
        object.__setattr__(self, "precedences", self._precedences())
        self._check_windows()
        self._check_cranes_serve(picks, drops)
        self._check_yard_state()
        self._check_paths()
        self._check_work_orders()
        object.__setattr__(self, "assumptions", tuple(self.assumptions))

    def _check_contents(self) -> None:
        """Cranes and moves there, each id once, each container moved once."""
        if not self.cranes:
            raise ModelError("cranes", "an instance needs at least one crane")
        if not self.moves:
            raise ModelError("moves", "an instance needs at least one move")
        if self.best_known is not None:
            positive(self.best_known, "best_known")
        unique((c.id for c in self.cranes), "cranes")
        unique((m.id for m in self.moves), "moves")
        containers: dict[str, int] = {}
        for i, move in enumerate(self.moves):
            if move.container in containers:
                raise ModelError(
                    f"moves[{i}].container",
                    f"container {move.container} is "
                    f"already moved by {self.moves[containers[move.container]].id}",
                )
            containers[move.container] = i

    def _check_cranes_on_rails(self) -> None:
        for i, crane in enumerate(self.cranes):
            if crane.reach.x_min < 0 or crane.reach.x_max > self.terminal.rails_length:
                raise ModelError(
                    f"cranes[{i}].reach.x",
                    f"extends beyond the rails (0 to {self.terminal.rails_length:g} m)",
                )
        if len(self.cranes) > 1:
            self._check_rail_order()

    def _precedences(self) -> tuple[tuple[int, int], ...]:
        """Each place dropped at and picked from by one move at most; the pairs of moves
        where one picks what the other drops onto."""
        dropped: dict[Place, int] = {}
        for i, move in enumerate(self.moves):
            if move.destination.kind == "lane":
                continue  # a lane position serves a new truck each time
            if move.destination in dropped:
                other = self.moves[dropped[move.destination]].id
                raise ModelError(
                    f"moves[{i}].destination",
                    f"{move.destination} is already the drop of move {other}",
                )
            dropped[move.destination] = i
        picked: dict[Place, int] = {}
        for i, move in enumerate(self.moves):
            if move.origin.kind == "lane":
                continue
            if move.origin in picked:
                other = self.moves[picked[move.origin]].id
                raise ModelError(
                    f"moves[{i}].origin", f"{move.origin} is already the pick of move {other}"
                )
            picked[move.origin] = i
        # a place that is one move's pick and another's drop: the box there leaves first
        # (each container moves once, so the dropped box cannot be the one picked)
        return tuple(sorted((picked[p], dropped[p]) for p in picked.keys() & dropped.keys()))

    def _check_cranes_serve(self, picks: np.ndarray, drops: np.ndarray) -> None:
        """Every move has a crane it may use that can lift its box and reach both ends:
        all moves at once, and the first that fails again alone, for its message (one
        move at a time took 25 ms of each build of a 2,003-move day, twice a re-plan)."""
        weight = np.array([m.weight for m in self.moves], float)
        capacity = np.array([c.capacity for c in self.cranes], float)
        capable = weight[None, :] <= capacity[:, None]  # (K, n)
        index = {c.id: k for k, c in enumerate(self.cranes)}
        named = np.ones(len(self.moves), bool)  # every crane it names exists
        for i, move in enumerate(self.moves):
            if move.cranes:
                allowed = np.zeros(len(self.cranes), bool)
                for c in move.cranes:
                    if c in index:
                        allowed[index[c]] = True
                    else:
                        named[i] = False
                capable[:, i] &= allowed
        served = named & capable.any(axis=0)
        for point in (picks, drops):
            inside = np.array([c.reach.covers(point) for c in self.cranes])
            low = np.array([point[:, 2] <= c.travel_height for c in self.cranes])
            served &= (capable & inside).any(axis=0) & (capable & low).any(axis=0)
        failing = np.flatnonzero(~served)
        if failing.size:
            self._check_crane_serves(int(failing[0]), picks, drops)

    def _check_crane_serves(self, i: int, picks: np.ndarray, drops: np.ndarray) -> None:
        """Move ``i`` has a crane it may use that can lift its box and reach both ends
        (each rule in turn, the first broken named)."""
        move = self.moves[i]
        crane_ids = {c.id for c in self.cranes}
        unknown = [c for c in move.cranes if c not in crane_ids]
        if unknown:
            raise ModelError(f"moves[{i}].cranes", f"no crane {unknown[0]!r} in the instance")
        capable = [
            c
            for c in self.cranes
            if move.weight <= c.capacity and (not move.cranes or c.id in move.cranes)
        ]
        if not capable:
            raise ModelError(
                f"moves[{i}].weight", f"{move.weight:g} t exceeds every crane's capacity"
            )
        for end, point in (("origin", picks[i]), ("destination", drops[i])):
            if not any(c.reach.contains(point[0], point[1]) for c in capable):
                raise ModelError(
                    f"moves[{i}].{end}",
                    f"{getattr(move, end)} at ({point[0]:g}, {point[1]:g}) is outside every "
                    "crane's reach",
                )
            if not any(point[2] <= c.travel_height for c in capable):
                raise ModelError(
                    f"moves[{i}].{end}",
                    f"{getattr(move, end)} at height {point[2]:g} m is above the cranes' "
                    "travel height",
                )

    def _check_yard_state(self) -> None:
        """A yard state stands below the lift height of every crane that reaches it, and
        holds every box the day's moves pick from or drop onto it."""
        for b, block in enumerate(self.terminal.blocks):
            for field_name, top, covers, what in _stack_tops(block, b):
                low = [c for c in self.cranes if c.travel_height < top and covers(c.reach)]
                if low:
                    raise ModelError(
                        field_name,
                        f"{what} {top:g} m high, above crane {low[0].id}'s lift height "
                        f"{low[0].travel_height:g} m",
                    )
        blocks = {b.id: b for b in self.terminal.blocks}
        for i, move in enumerate(self.moves):
            for end in ("origin", "destination"):
                place: Place = getattr(move, end)
                found = blocks.get(place.ref or "") if place.kind == "block" else None
                if found is None or found.stacks is None:
                    continue
                assert place.bay is not None and place.row is not None and place.tier is not None
                held = found.stack_tiers(place.bay, place.row)
                if place.tier > held:
                    raise ModelError(
                        f"moves[{i}].{end}",
                        f"{place} is above the yard state's {held} tier(s) there "
                        f"(terminal.blocks[{list(blocks).index(found.id)}].stacks)",
                    )

    def _check_paths(self) -> None:
        """A crane on the ``clearance`` path can carry a box over every obstacle in its
        reach below its lift height (its ``travel_height``)."""
        box = self.terminal.container_height
        for k, crane in enumerate(self.cranes):
            if crane.path != "clearance":
                continue
            # what the swept box can be over: the reach, widened by the longest box's
            # half and the farthest it may swing out
            reach, swing = crane.reach, max(crane.swing_out(True), crane.swing_out(False))
            wide_x, wide_y = LONGEST_BOX / 2 + swing, CONTAINER_WIDTH / 2 + swing
            inside = [
                o
                for o in self.terminal.obstacles.obstacles
                if o.x_max > reach.x_min - wide_x and o.x_min < reach.x_max + wide_x
                and o.y_max > reach.y_min - wide_y and o.y_min < reach.y_max + wide_y
            ]  # fmt: skip
            if not inside:
                continue
            tallest = max(inside, key=lambda o: o.top)
            need = tallest.top + box + crane.clearance
            if need > crane.travel_height + 1e-9:
                raise ModelError(
                    f"cranes[{k}].travel_height",
                    f"{crane.travel_height:g} m: the clearance path cannot carry a box over "
                    f"the {tallest.what} ({tallest.top:g} m + box {box:g} m + clearance "
                    f"{crane.clearance:g} m = {need:g} m)",
                )

    def _check_work_orders(self) -> None:
        move_ids, crane_ids = {m.id for m in self.moves}, {c.id for c in self.cranes}
        for i, (move_id, crane_id) in enumerate(self.work_orders):
            if move_id not in move_ids:
                raise ModelError(f"work_orders[{i}]", f"no move {move_id!r} in the instance")
            if crane_id not in crane_ids:
                raise ModelError(f"work_orders[{i}]", f"no crane {crane_id!r} in the instance")

    def window(self, move_index: int) -> tuple[float, float | None]:
        """``(release, due)`` of a move in seconds: its own, narrowed by the train it
        unloads or loads (no earlier than the arrival, due by the departure)."""
        return self._windows[move_index]

    @cached_property
    def _windows(self) -> tuple[tuple[float, float | None], ...]:
        """Every move's :meth:`window`, worked out once (the evaluator, the validator and
        the problem each ask for every move's)."""
        return tuple(self._window(i) for i in range(len(self.moves)))

    def _window(self, move_index: int) -> tuple[float, float | None]:
        move = self.moves[move_index]
        release = max(move.release or 0.0, move.not_before or 0.0)
        due = move.due
        for place in (move.origin, move.destination):
            train = self.terminal.train_at(place)
            if train is not None:
                release = max(release, train.arrival)
                due = train.departure if due is None else min(due, train.departure)
        return release, due

    def truck_arrival(self, move_index: int) -> float:
        """When the move's truck waiting begins: its truck's arrival (the move's own
        release), else when the move may start at all (a train's box: the train's
        arrival)."""
        move = self.moves[move_index]
        return move.release if move.release is not None else self.window(move_index)[0]

    def window_of_trains(self, move_index: int) -> float:
        """When the trains a move unloads or loads have arrived (0 without one)."""
        move = self.moves[move_index]
        trains = [self.terminal.train_at(p) for p in (move.origin, move.destination)]
        return max((t.arrival for t in trains if t is not None), default=0.0)

    def train_of(self, move_index: int) -> str | None:
        """The id of the train a move unloads or loads, if any."""
        move = self.moves[move_index]
        for place in (move.destination, move.origin):
            train = self.terminal.train_at(place)
            if train is not None:
                return train.id
        return None

    def _check_windows(self) -> None:
        if not self.terminal.trains:
            return
        for i, move in enumerate(self.moves):
            release, due = self.window(i)
            if move.not_before is not None:
                # waiting for a box still on a spreader (re-planning) may make it late;
                # only its truck and its train must leave it time
                release = max(move.release or 0.0, self.window_of_trains(i))
            if due is not None and due < release:
                raise ModelError(
                    f"moves[{i}]",
                    f"move {move.id} can start at {release:g} s at the earliest (its train "
                    f"or truck) but is due at {due:g} s",
                )

    def _check_rail_order(self) -> None:
        gap = self.terminal.safety_distance
        if gap is None:
            raise ModelError(
                "terminal.safety_distance", "is required when several cranes share the rails"
            )
        for i in range(1, len(self.cranes)):
            left, right = self.cranes[i - 1], self.cranes[i]
            if right.rail_x - left.rail_x < gap - 1e-9:
                where = "hold.x" if right.hold is not None else "start"
                raise ModelError(
                    f"cranes[{i}].{where}",
                    f"x {right.rail_x:g} m is not {gap:g} m (the safety distance) right of "
                    f"crane {left.id} at {left.rail_x:g} m; list cranes in rail order",
                )

    def _resolve(self) -> tuple[np.ndarray, np.ndarray]:
        picks = np.empty((len(self.moves), 3))
        drops = np.empty((len(self.moves), 3))
        for i, move in enumerate(self.moves):
            for end, out in (("origin", picks), ("destination", drops)):
                try:
                    out[i] = self.terminal.locate(getattr(move, end))
                except ModelError as err:
                    raise err.within(f"moves[{i}].{end}") from None
        picks.setflags(write=False)
        drops.setflags(write=False)
        object.__setattr__(self, "_points", (picks, drops))
        return picks, drops

    @property
    def picks(self) -> np.ndarray:
        """``(n, 3)`` spreader coordinates where each move picks its box."""
        return self._points[0]  # type: ignore[attr-defined]

    @property
    def drops(self) -> np.ndarray:
        """``(n, 3)`` spreader coordinates where each move drops its box."""
        return self._points[1]  # type: ignore[attr-defined]

    @cached_property
    def crane_starts(self) -> np.ndarray:
        starts = np.array([c.start for c in self.cranes], dtype=float)
        starts.setflags(write=False)
        return starts

    @property
    def n_moves(self) -> int:
        return len(self.moves)

    def move_index(self, move_id: str) -> int:
        """Position of the move ``move_id`` in :attr:`moves`."""
        index = self._move_index.get(move_id)
        if index is None:
            raise KeyError(f"no move {move_id!r} in instance {self.name}")
        return index

    @cached_property
    def _move_index(self) -> dict[str, int]:
        return {m.id: i for i, m in enumerate(self.moves)}

    @property
    def has_release_times(self) -> bool:
        return any(self.window(i)[0] > 0 for i in range(self.n_moves))

    def can_serve(self, crane: Crane) -> np.ndarray:
        """``(n,)`` :meth:`crane_can_serve` of every move at once."""
        weight = np.array([m.weight for m in self.moves], float)
        able = weight <= crane.capacity
        for i, move in enumerate(self.moves):
            if move.cranes and crane.id not in move.cranes:
                able[i] = False
        for p in (self.picks, self.drops):
            able &= crane.reach.covers(p) & (p[:, 2] <= crane.travel_height)
        return able

    def crane_can_serve(self, crane: Crane, move_index: int) -> bool:
        """Whether ``crane`` can lift this move's box at both of its ends."""
        move = self.moves[move_index]
        if move.weight > crane.capacity or (move.cranes and crane.id not in move.cranes):
            return False
        return all(
            crane.reach.contains(p[0], p[1]) and p[2] <= crane.travel_height
            for p in (self.picks[move_index], self.drops[move_index])
        )


def default_reach(terminal: Terminal, start_y: float) -> Reach:
    """A crane's reach when none is given: the whole rails, and across the span every
    track, lane and block (and its own start) with a metre to spare."""
    ys = [t.y for t in terminal.tracks] + [lane.y for lane in terminal.lanes]
    ys += [b.y for b in terminal.blocks] + [b.y + b.rows * b.row_pitch for b in terminal.blocks]
    ys.append(start_y)
    return Reach(0.0, float(terminal.rails_length), min(ys) - 1.0, max(ys) + 1.0)


def _stack_tops(block: Block, b: int) -> list[tuple[str, float, Callable[[Reach], bool], str]]:
    """A block's stacks as ``(field, top, reaches it?, what)``: each listed stack, or,
    without a yard state, the block as a whole (every stack full)."""
    if block.stacks is None:
        x0, x1 = block.x, block.x + block.bays * block.bay_pitch
        y0, y1 = block.y, block.y + block.rows * block.row_pitch

        def covers_block(r: Reach) -> bool:
            return x0 < r.x_max and r.x_min < x1 and y0 < r.y_max and r.y_min < y1

        top = block.ground_height + block.tiers * block.tier_height
        return [(f"terminal.blocks[{b}].tiers", top, covers_block, "its stacks stand")]
    out: list[tuple[str, float, Callable[[Reach], bool], str]] = []
    for i, (bay, row, tiers) in enumerate(block.stacks):
        x = block.x + (bay - 0.5) * block.bay_pitch
        y = block.y + (row - 0.5) * block.row_pitch
        out.append(
            (
                f"terminal.blocks[{b}].stacks[{i}]",
                block.ground_height + tiers * block.tier_height,
                functools.partial(_holds, x=x, y=y),
                f"the stack at bay {bay} row {row} stands",
            )
        )
    return out


def _holds(reach: Reach, *, x: float, y: float) -> bool:
    return reach.contains(x, y)
