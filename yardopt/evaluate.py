"""Schedule evaluation: move orders -> timeline DataFrame + KPIs, in seconds.

This is the single source of truth for what a plan costs. It works from the
instance and the travel-time model directly (not from the integer matrices
solvers see), so a solver's objective is re-costed independently of the
solver.

Timeline of one move, as the crane does it::

    start --empty travel--> arrive --wait for truck--> pick --lock + loaded
    travel--> drop --unlock--> end

The crane waits at the pick point when it arrives before the move's release
time (the truck is not there yet). A delivering truck waits from its arrival
(``release``, or 0 when none is given) to the pick; a collecting truck until
the drop is finished.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from yardopt.errors import UnsupportedProblem
from yardopt.model import Instance
from yardopt.motion import model_for
from yardopt.motion.travel import TravelTimeModel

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
    """A timed plan: ``timeline`` (one row per move) and its ``kpis``."""

    timeline: pd.DataFrame
    kpis: Mapping[str, float]


def _as_indices(instance: Instance, route: Sequence[int | str]) -> list[int]:
    return [instance.move_index(m) if isinstance(m, str) else int(m) for m in route]


def evaluate(
    instance: Instance,
    routes: Sequence[Sequence[int | str]],
    *,
    models: Sequence[TravelTimeModel] | None = None,
    objective: str = "makespan",
    waiting_weight: float = 1.0,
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
    objective, waiting_weight
        Which KPI is reported as ``objective`` (see :data:`yardopt.problem.OBJECTIVES`).

    Raises
    ------
    UnsupportedProblem
        If more than one crane has moves: interference between cranes on the
        same rails is not modelled by this evaluator.
    ValueError
        If the routes do not cover every move exactly once.
    """
    if len(routes) != len(instance.cranes):
        raise ValueError(f"expected {len(instance.cranes)} route(s), got {len(routes)}")
    orders = [_as_indices(instance, r) for r in routes]
    if sum(1 for r in orders if r) > 1:
        raise UnsupportedProblem(
            "several cranes with moves: interference-aware timing of "
            "cranes sharing the rails is not implemented yet"
        )
    flat = sorted(i for r in orders for i in r)
    if flat != list(range(instance.n_moves)):
        raise ValueError("routes must name every move exactly once")
    models = list(models) if models is not None else [model_for(c) for c in instance.cranes]
    frames = [_time_route(instance, k, order, models[k]) for k, order in enumerate(orders) if order]
    timeline = pd.concat(frames, ignore_index=True)[list(SCHEDULE_COLUMNS)]
    return Schedule(timeline, kpis(timeline, objective=objective, waiting_weight=waiting_weight))


def _time_route(
    instance: Instance, k: int, order: list[int], model: TravelTimeModel
) -> pd.DataFrame:
    crane = instance.cranes[k]
    idx = np.asarray(order, dtype=np.int64)
    picks, drops = instance.picks[idx], instance.drops[idx]
    origins = np.vstack([instance.crane_starts[k][None, :], drops[:-1]])
    empty = model.duration(crane, origins, picks, loaded=False)
    loaded = model.duration(crane, picks, drops, loaded=True)
    moves = [instance.moves[i] for i in order]
    release = np.array([m.release if m.release is not None else 0.0 for m in moves])
    due = np.array([m.due if m.due is not None else np.inf for m in moves])
    n = len(order)
    start, arrive, pick, drop, end = (np.empty(n) for _ in range(5))
    clock = 0.0
    for pos in range(n):  # the max() makes this a recursion, not a cumsum
        start[pos] = clock
        arrive[pos] = clock + empty[pos]
        pick[pos] = max(arrive[pos], release[pos])
        drop[pos] = pick[pos] + crane.lock_time + loaded[pos]
        end[pos] = clock = drop[pos] + crane.unlock_time
    role = np.array(
        [1 if m.origin.kind == "lane" else 2 if m.destination.kind == "lane" else 0 for m in moves]
    )
    truck_wait = np.where(role == 1, pick - release, np.where(role == 2, end - release, 0.0))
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
            "release": [m.release if m.release is not None else np.nan for m in moves],
            "due": [m.due if m.due is not None else np.nan for m in moves],
            "start": start,
            "empty_travel": empty,
            "arrive": arrive,
            "crane_wait": pick - arrive,
            "pick": pick,
            "loaded_travel": loaded,
            "drop": drop,
            "end": end,
            "truck_wait": np.where(role > 0, truck_wait, np.nan),
            "lateness": np.maximum(end - due, 0.0),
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


def kpis(
    timeline: pd.DataFrame, *, objective: str = "makespan", waiting_weight: float = 1.0
) -> dict[str, float]:
    """Key figures of a timed plan (seconds, metres, counts).

    ``truck_wait_*`` cover moves with a truck at one end; ``due_violations``
    counts moves finished after their due time.
    """
    gantry = (timeline["pick_x"] - timeline["from_x"]).abs()
    trolley = (timeline["pick_y"] - timeline["from_y"]).abs()
    truck = timeline["truck_wait"].dropna()
    lateness = timeline["lateness"]
    figures = {
        "makespan": float(timeline["end"].max()),
        "moves": float(len(timeline)),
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
        "truck_wait_total": float(truck.sum()) if len(truck) else 0.0,
        "truck_wait_mean": float(truck.mean()) if len(truck) else 0.0,
        "truck_wait_max": float(truck.max()) if len(truck) else 0.0,
        "due_violations": float((lateness > 1e-9).sum()),
        "lateness": float(lateness.sum()),
    }
    figures["objective"] = objective_of(figures, objective, waiting_weight)
    return figures


def objective_of(figures: Mapping[str, float], objective: str, waiting_weight: float) -> float:
    """The named objective from a KPI mapping."""
    if objective == "makespan":
        return figures["makespan"]
    if objective == "empty_travel":
        return figures["empty_travel"]
    if objective == "makespan_waiting":
        return figures["makespan"] + waiting_weight * figures["truck_wait_total"]
    raise ValueError(f"unknown objective {objective!r}")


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
    "truck_wait_total": "s",
    "truck_wait_mean": "s",
    "truck_wait_max": "s",
    "due_violations": "",
    "lateness": "s",
    "swing_overhead": "s",
    "objective": "",
}
