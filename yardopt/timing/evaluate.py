"""Schedule evaluation: move orders -> timeline DataFrame + KPIs, in seconds.

This is the single source of truth for what a plan costs. It works from the
instance and the travel-time model directly (not from the integer matrices
solvers see), so a solver's objective is re-costed independently of the
solver.

Timeline of one move, as the crane does it::

    start --empty travel--> arrive --wait for truck--> pick --lock + loaded
    travel--> drop --unlock--> end

The crane waits at the pick point when it arrives before the move's release
time (the truck, or the train, is not there yet). A delivering truck waits from its
arrival (the move's ``release``, or 0 when none is given) to the pick; a collecting
truck until the drop is finished. A move to or from a train's wagon is released at the
train's arrival and due at its departure (:meth:`yardopt.model.Instance.window`).

Several cranes on one pair of rails are timed by
:func:`yardopt.timing.interference.schedule` on a 0.1 s grid (each duration from the
travel-time model rounded up), so they never cross nor come closer than the
terminal's safety distance; ``interference_wait`` is the part of a crane's
wait caused by the others, and the schedule carries every crane's gantry
trajectory.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from yardopt.model import Crane, Instance, clock
from yardopt.motion import models_for
from yardopt.motion.kinematic import hoist_legs
from yardopt.motion.paths import ClearancePathModel
from yardopt.motion.travel import SAME_SPOT, TravelTimeModel
from yardopt.objectives import KPI_OF, truck_waits
from yardopt.timing.interference import schedule as time_on_rails
from yardopt.timing.problem import TIME_UNIT, instance_rails, to_units

#: Columns of a schedule DataFrame, in order (times in s, positions in m).
SCHEDULE_COLUMNS = (
    "crane",
    "seq",
    "move",
    "container",
    "kind",
    "origin",
    "destination",
    "truck",
    "train",
    "release",
    "due",
    "start",
    "empty_travel",
    "arrive",
    "crane_wait",
    "pick",
    "loaded_travel",
    "drop",
    "end",
    "truck_wait",
    "lateness",
    "interference_wait",
    "empty_lift",
    "empty_lower",
    "loaded_lift",
    "loaded_lower",
    "from_x",
    "from_y",
    "from_z",
    "pick_x",
    "pick_y",
    "pick_z",
    "drop_x",
    "drop_y",
    "drop_z",
)


@dataclass(frozen=True)
class Schedule:
    """A timed plan: ``timeline`` (one row per move) and its ``kpis``.

    ``trajectories`` (several cranes only): columns crane, t (s), x (m) and move
    (the move in progress, empty when none) at each breakpoint of each crane's
    gantry path, linear in between.
    """

    timeline: pd.DataFrame
    kpis: Mapping[str, float]
    trajectories: pd.DataFrame | None = None


def _as_indices(instance: Instance, route: Sequence[int | str]) -> list[int]:
    return [instance.move_index(m) if isinstance(m, str) else int(m) for m in route]


def evaluate(
    instance: Instance,
    routes: Sequence[Sequence[int | str]],
    *,
    models: Sequence[TravelTimeModel] | None = None,
    order: Sequence[int | str] | None = None,
    trajectories: bool = True,
) -> Schedule:
    """Time each crane's move order and compute the plan's KPIs.

    Parameters
    ----------
    instance
        The terminal, cranes and moves.
    routes
        One sequence per crane of move ids or 0-based move indices.
    models
        Travel-time model per crane; by default from each crane's ``motion``.
    order
        With several cranes: the order moves are dispatched in (move ids or 0-based
        indices), e.g. from an exact model; by default the next move that can
        start first goes first.
    trajectories
        With several cranes: also build the cranes' trajectories (and repair the rare
        timing they cannot carry out); without, only the dispatch's times, for a
        quick comparison.

    Raises
    ------
    ValueError
        If the routes do not cover every move exactly once.
    """
    if len(routes) != len(instance.cranes):
        raise ValueError(f"expected {len(instance.cranes)} route(s), got {len(routes)}")
    orders = [_as_indices(instance, r) for r in routes]
    flat = sorted(i for r in orders for i in r)
    if flat != list(range(instance.n_moves)):
        raise ValueError("routes must name every move exactly once")
    models = list(models) if models is not None else models_for(instance)
    legs = [_legs(instance, k, order, models[k]) for k, order in enumerate(orders)]
    paths = None
    if len(instance.cranes) > 1 or instance.precedences:
        frames, paths = _time_on_rails(instance, orders, legs, order, trajectories)
        if len(instance.cranes) == 1:
            paths = None  # one crane never meets another: no trajectories to check
    else:
        frames = [_time_route(instance, legs[0])] if orders[0] else []
    timeline = pd.concat([f for f in frames if len(f)], ignore_index=True)
    timeline = timeline[list(SCHEDULE_COLUMNS)]
    figures = kpis(timeline)
    timeline = planner_columns(instance, timeline)
    if instance.work_orders:
        figures.update(reassignments(instance, timeline))
    return Schedule(timeline, figures, paths)


def planner_columns(instance: Instance, timeline: pd.DataFrame) -> pd.DataFrame:
    """``timeline`` with what the planner reads beside the evaluator's columns: clock
    times (when the instance has a start) and each move's own fields
    (:attr:`~yardopt.model.Move.metadata`; ``meta_<name>`` where a name is taken)."""
    if instance.start is not None:
        timeline = clock.with_clock(timeline, instance.start)
    if any(m.metadata for m in instance.moves):
        fields = {m.id: dict(m.metadata) for m in instance.moves}
        names = dict.fromkeys(k for m in instance.moves for k, _ in m.metadata)
        ids = timeline["move"].astype(str)
        extra = {
            (name if name not in timeline.columns else f"meta_{name}"): [
                fields.get(i, {}).get(name, "") for i in ids
            ]
            for name in names
        }
        timeline = pd.concat([timeline, pd.DataFrame(extra, index=timeline.index)], axis=1)
    return timeline


def reassignments(instance: Instance, timeline: pd.DataFrame) -> dict[str, float]:
    """Work orders (:attr:`Instance.work_orders`) a plan gives to another crane: how
    many, and their price in seconds (``reassign_cost`` each)."""
    crane_of = dict(
        zip(
            timeline["move"].astype(str).to_numpy(object),
            timeline["crane"].astype(str).to_numpy(object),
            strict=True,
        )
    )
    moved = sum(1 for m, c in instance.work_orders if crane_of.get(m, c) != c)
    return {"reassigned_moves": int(moved), "reassigned": moved * instance.reassign_cost}


@dataclass(frozen=True)
class _Legs:
    """One crane's moves in order with their places and untimed durations (s)."""

    k: int
    order: list[int]
    origins: np.ndarray
    picks: np.ndarray
    drops: np.ndarray
    empty: np.ndarray
    loaded: np.ndarray
    phases: dict[str, np.ndarray] | None = None

    def hoisting(self, crane: Crane) -> dict[str, np.ndarray]:
        """Seconds of each leg spent lifting at its start and lowering at its end
        (the whole leg when pick and drop share a spot: a straight hoist); a model that
        overlaps hoist and travel says how long the hoist runs alone at each end."""
        if self.phases is not None:
            return self.phases
        out = {}
        for name, frm, to, speed in (
            ("empty", self.origins, self.picks, crane.hoist.speed_empty),
            ("loaded", self.picks, self.drops, crane.hoist.speed_loaded),
        ):
            lift, lower, direct = hoist_legs(crane, frm, to, speed)
            same = (np.abs(to[:, 0] - frm[:, 0]) < SAME_SPOT) & (
                np.abs(to[:, 1] - frm[:, 1]) < SAME_SPOT
            )
            out[f"{name}_lift"] = np.where(same, direct, lift)
            out[f"{name}_lower"] = np.where(same, 0.0, lower)
        return out


def _legs(instance: Instance, k: int, order: list[int], model: TravelTimeModel) -> _Legs:
    crane = instance.cranes[k]
    idx = np.asarray(order, dtype=np.int64)
    picks, drops = instance.picks[idx], instance.drops[idx]
    origins = np.vstack([instance.crane_starts[k][None, :], drops[:-1]])
    if not order:
        return _Legs(k, order, origins[:0], picks, drops, np.zeros(0), np.zeros(0))
    empty = model.duration(crane, origins, picks, loaded=False)
    loaded = model.duration(crane, picks, drops, loaded=True)
    phases = None
    if isinstance(model, ClearancePathModel):
        phases = {}
        for name, frm, to in (("empty", origins, picks), ("loaded", picks, drops)):
            lift, lower = model.phases(crane, frm, to, loaded=name == "loaded")
            phases[f"{name}_lift"], phases[f"{name}_lower"] = lift, lower
    return _Legs(k, order, origins, picks, drops, np.atleast_1d(empty), np.atleast_1d(loaded),
                 phases)  # fmt: skip


def _time_route(instance: Instance, legs: _Legs) -> pd.DataFrame:
    crane = instance.cranes[legs.k]
    release = np.array([instance.window(i)[0] for i in legs.order])
    n = len(legs.order)
    pick, end = np.empty(n), np.empty(n)
    # a crane still busy when the plan begins starts its first travel when it is free,
    # in the integer units solvers plan in (rounded up)
    clock = _ready_seconds(crane)
    for pos in range(n):  # the max() makes this a recursion, not a cumsum
        pick[pos] = max(clock + legs.empty[pos], release[pos])
        end[pos] = clock = pick[pos] + crane.lock_time + legs.loaded[pos] + crane.unlock_time
    return _frame(instance, legs, pick, end, np.zeros(n))


def _ready_seconds(crane: Crane) -> float:
    return float(to_units(crane.ready)) * TIME_UNIT if crane.ready > 0 else 0.0


def _time_on_rails(
    instance: Instance,
    orders: list[list[int]],
    legs: list[_Legs],
    order: Sequence[int | str] | None,
    realise: bool = True,
) -> tuple[list[pd.DataFrame], pd.DataFrame | None]:
    unit = TIME_UNIT

    # round up: never faster than the model
    def ticks(seconds: np.ndarray | list[float]) -> list[int]:
        return [int(v) for v in np.ceil(np.asarray(seconds, float) / unit - 1e-9)]

    travel, service = [], []
    for lg in legs:
        crane = instance.cranes[lg.k]
        travel.append(ticks(lg.empty))
        service.append(ticks(lg.loaded + crane.lock_time + crane.unlock_time))
    release = np.zeros(instance.n_moves + 1, np.int64)
    release[1:] = ticks([instance.window(i)[0] for i in range(instance.n_moves)])
    precedence = np.asarray(instance.precedences, np.int64).reshape(-1, 2) + 1
    x = np.concatenate([[0.0], instance.picks[:, 0]]), np.concatenate([[0.0], instance.drops[:, 0]])
    dispatch = None if order is None else [i + 1 for i in _as_indices(instance, order)]
    timing = time_on_rails(
        [[i + 1 for i in o] for o in orders],
        arc_travel=travel,
        arc_service=service,
        release=release,
        precedence=precedence,
        pick_x=x[0],
        drop_x=x[1],
        rails=instance_rails(instance),
        order=dispatch,
        realise=realise,
    )
    frames = []
    for lg in legs:
        nodes = np.asarray(lg.order, np.int64) + 1
        pick, end = timing.start[nodes] * unit, timing.end[nodes] * unit
        wait = timing.interference_wait[nodes] * unit
        frames.append(_frame(instance, lg, pick, end, wait))
    if not realise:
        return frames, None
    ids = np.array(["", *(m.id for m in instance.moves)], dtype=object)  # node 0: none
    cranes, t, xs, moves = [], [], [], []
    for lg, (ti, xi, ni) in zip(legs, timing.trajectories, strict=True):
        cranes += [instance.cranes[lg.k].id] * len(ti)
        t.append(np.asarray(ti) * unit)
        xs.append(np.asarray(xi, float))
        moves.append(ids[np.maximum(np.asarray(ni, np.int64), 0)])
    if not cranes:
        return frames, pd.DataFrame([], columns=["crane", "t", "x", "move"])
    paths = pd.DataFrame(
        {
            "crane": np.array(cranes, dtype=object),
            "t": np.concatenate(t),
            "x": np.concatenate(xs),
            "move": np.concatenate(moves),
        }
    )
    return frames, paths


def _frame(
    instance: Instance, legs: _Legs, pick: np.ndarray, end: np.ndarray, interference: np.ndarray
) -> pd.DataFrame:
    """The timeline rows of one crane from its pick and end times."""
    crane = instance.cranes[legs.k]
    moves = [instance.moves[i] for i in legs.order]
    n = len(moves)
    windows = [instance.window(i) for i in legs.order]
    release = np.array([w[0] for w in windows])
    due = np.array([w[1] if w[1] is not None else np.inf for w in windows])
    arrival = np.array([instance.truck_arrival(i) for i in legs.order])
    start = np.concatenate([[_ready_seconds(crane)], end[:-1]]) if n else np.zeros(0)
    empty, loaded = legs.empty, legs.loaded
    arrive = start + empty
    drop = pick + crane.lock_time + loaded
    origins, picks, drops = legs.origins, legs.picks, legs.drops
    role = np.array([m.truck_role for m in moves], np.int8)
    return pd.DataFrame(
        {
            "crane": crane.id,
            "seq": np.arange(n),
            "move": [m.id for m in moves],
            "container": [m.container for m in moves],
            "kind": [m.kind for m in moves],
            "origin": [m.origin.label for m in moves],
            "destination": [m.destination.label for m in moves],
            "truck": [m.truck or "" for m in moves],
            "train": [instance.train_of(i) or "" for i in legs.order],
            "release": release,
            "due": np.where(np.isinf(due), np.nan, due),
            "start": start,
            "empty_travel": empty,
            "arrive": arrive,
            "crane_wait": pick - arrive,
            "pick": pick,
            "loaded_travel": loaded,
            "drop": drop,
            "end": end,
            "truck_wait": np.where(role > 0, truck_waits(role, pick, end, arrival), np.nan),
            "lateness": np.maximum(end - due, 0.0),
            "interference_wait": interference,
            **legs.hoisting(crane),
            "from_x": origins[:, 0],
            "from_y": origins[:, 1],
            "from_z": origins[:, 2],
            "pick_x": picks[:, 0],
            "pick_y": picks[:, 1],
            "pick_z": picks[:, 2],
            "drop_x": drops[:, 0],
            "drop_y": drops[:, 1],
            "drop_z": drops[:, 2],
        }
    )


def train_side(instance: Instance, move_index: int) -> int:
    """+1 for a loading move (onto a flatcar), -1 for unloading (off one), 0 otherwise."""
    move = instance.moves[move_index]
    on, off = move.destination.kind == "flatcar", move.origin.kind == "flatcar"
    return int(on) - int(off)


def double_cycles(instance: Instance, routes: Sequence[Sequence[int | str]]) -> int:
    """Double cycles in a plan: a crane's consecutive unload and load (either order), so
    it carries a box on both legs between the train and the trucks or the yard
    (Goodchild & Daganzo 2006, Transp. Sci. 40(4)). Pairs do not overlap."""
    count = 0
    for route in routes:
        sides = [train_side(instance, i) for i in _as_indices(instance, route)]
        pos = 0
        while pos + 1 < len(sides):
            if sides[pos] * sides[pos + 1] == -1:
                count += 1
                pos += 2
            else:
                pos += 1
    return count


def single_cycle_routes(
    instance: Instance, routes: Sequence[Sequence[int | str]]
) -> list[list[int]]:
    """The same moves on the same cranes done single-cycle: each crane unloads first,
    then loads (each group, and the other moves, in the plan's order)."""
    out = []
    for route in routes:
        order = _as_indices(instance, route)
        rank = {-1: 0, 0: 1, 1: 2}
        out.append(sorted(order, key=lambda i: rank[train_side(instance, i)]))
    return out


def kpis(timeline: pd.DataFrame) -> dict[str, float]:
    """Key figures of a timed plan (seconds, metres, counts).

    ``truck_wait_*`` cover moves with a truck at one end; ``due_violations``
    counts moves finished after their due time, ``late_trains`` the trains that leave
    late (a train leaves when its last box is on or off).
    """
    gantry = (timeline["pick_x"] - timeline["from_x"]).abs()
    trolley = (timeline["pick_y"] - timeline["from_y"]).abs()
    truck = timeline["truck_wait"].dropna()
    lateness = timeline["lateness"]
    late_trains = timeline.loc[(lateness > 1e-9) & (timeline["train"] != ""), "train"]
    figures = {
        "makespan": float(timeline["end"].max()),
        "moves": len(timeline),
        "empty_travel": float(timeline["empty_travel"].sum()),
        "empty_travel_mean": float(timeline["empty_travel"].mean()),
        "empty_gantry_m": float(gantry.sum()),
        "empty_trolley_m": float(trolley.sum()),
        "loaded_travel": float(timeline["loaded_travel"].sum()),
        "handling": float(
            (
                (timeline["end"] - timeline["drop"])
                + (timeline["drop"] - timeline["pick"] - timeline["loaded_travel"])
            ).sum()
        ),
        "crane_wait": float(timeline["crane_wait"].sum()),
        "interference_wait": float(timeline["interference_wait"].sum()),
        "truck_wait_total": float(truck.sum()) if len(truck) else 0.0,
        "truck_wait_mean": float(truck.mean()) if len(truck) else 0.0,
        "truck_wait_p95": float(truck.quantile(0.95)) if len(truck) else 0.0,
        "truck_wait_max": float(truck.max()) if len(truck) else 0.0,
        "due_violations": int((lateness > 1e-9).sum()),
        "late_trains": int(late_trains.nunique()),
        "lateness": float(lateness.sum()),
    }
    return figures


def components(figures: Mapping[str, float]) -> dict[str, float]:
    """The objective components (seconds) of a plan's KPIs."""
    return {c: float(figures[k]) for c, k in KPI_OF.items() if k in figures}


#: KPIs that count things (printed as whole numbers).
COUNTS = frozenset({"moves", "due_violations", "late_trains", "double_cycles", "reassigned_moves"})


def is_count(key: str) -> bool:
    return key in COUNTS


#: Units of each KPI for printing.
KPI_UNITS = {
    "makespan": "s",
    "moves": "",
    "empty_travel": "s",
    "empty_travel_mean": "s",
    "empty_gantry_m": "m",
    "empty_trolley_m": "m",
    "loaded_travel": "s",
    "handling": "s",
    "crane_wait": "s",
    "interference_wait": "s",
    "truck_sojourn_total": "",
    "truck_sojourn_mean": "",
    "truck_wait_total": "s",
    "truck_wait_mean": "s",
    "truck_wait_max": "s",
    "truck_wait_p95": "s",
    "due_violations": "",
    "late_trains": "",
    "lateness": "s",
    "swing_overhead": "s",
    "double_cycles": "",
    "double_cycle_saving": "s",
    "reassigned_moves": "",
    "reassigned": "s",
}
