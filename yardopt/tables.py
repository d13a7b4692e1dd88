"""The tables users are shown, as numbers: KPIs, the objective's levels, each crane's
work order, the trains.

Each is a :class:`pandas.DataFrame` of numbers and names, nothing formatted (no
thousands separators, no rounding, no ``HH:MM:SS``): the command line, the HTML
report, the workbook and :meth:`Result.summary <yardopt.result.Result.summary>`
format them (:mod:`yardopt.formatting`), and a service can send them as they are.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import pandas as pd

from yardopt.objectives import lexicographic_gap
from yardopt.timing.bounds import earliest_completion
from yardopt.timing.evaluate import KPI_UNITS, is_count
from yardopt.timing.problem import Problem

if TYPE_CHECKING:
    from yardopt.model import Instance, Move
    from yardopt.result import Result

#: The columns of :func:`kpi_table` before the results' own.
KPI_COLUMNS = ("kpi", "unit", "count")
#: The column of :func:`kpi_table` comparing two results.
CHANGE = "change (%)"


def kpi_table(results: Mapping[str, Result], *, units: bool = True) -> pd.DataFrame:
    """The KPIs of one plan, or of several side by side.

    Parameters
    ----------
    results
        The plans by the name each column gets (a solver's name, ``whole day``); the
        first one's KPIs give the rows, in the evaluator's order.
    units
        ``False`` for results in a file's own time units (GCSPET): no unit is given.

    Returns
    -------
    pandas.DataFrame
        One row per KPI: ``kpi`` (its name), ``unit`` (``s``, ``m`` or empty),
        ``count`` (whether it counts things: moves, late trains), then one column of
        values per result (NaN where a result lacks that KPI) and, with exactly two
        results, ``change (%)``: the first against the second in per cent of the
        second, NaN where the second is not positive (a change is a share of a
        positive baseline only).
    """
    names = list(results)
    clash = set(names) & {*KPI_COLUMNS, CHANGE}
    if clash:
        raise ValueError(f"kpi_table: a result may not be named {sorted(clash)[0]!r}")
    keys = list(results[names[0]].kpis or {}) if names else []
    frame = pd.DataFrame(
        {
            "kpi": pd.Series(keys, dtype=object),
            "unit": pd.Series([KPI_UNITS.get(k, "") if units else "" for k in keys], dtype=object),
            "count": pd.Series([is_count(k) for k in keys], dtype=bool),
        }
    )
    for name in names:
        kpis = results[name].kpis or {}
        frame[name] = pd.Series([kpis.get(k, math.nan) for k in keys], dtype=float)
    if len(names) == 2:
        new, base = frame[names[0]], frame[names[1]]
        # the same arithmetic as the scalar 100 * (new - base) / base, so a change
        # rounds the same wherever it is printed
        frame[CHANGE] = (100 * (new - base) / base).where(base > 0)
    return frame


def level_table(result: Result) -> pd.DataFrame:
    """The plan's cost level by level, most important first, in the user's units
    (seconds for yard plans): ``level``, ``value``, ``bound`` (NaN without one) and
    ``gap``, the level's own relative gap to its bound (``inf`` over a zero bound;
    NaN without a bound)."""
    shown = result.in_seconds()
    cost, bound = shown.cost, shown.bound
    rows = []
    for i, (name, value) in enumerate(zip(cost.names, cost, strict=True)):
        low = math.nan if bound is None else float(bound[i])
        gap = lexicographic_gap((value,), (low,)) if bound is not None else None
        rows.append((name, float(value), low, math.nan if gap is None else gap))
    return pd.DataFrame(rows, columns=["level", "value", "bound", "gap"]).astype(
        {"level": object, "value": float, "bound": float, "gap": float}
    )


#: A work order's columns, in order (``start clock`` and ``end clock`` only where the
#: plan has clock times, ``track`` only where the instance is given).
WORK_ORDER_COLUMNS = ("#", "move", "container", "from", "to", "start", "end", "start clock",
                      "end clock", "truck", "track", "truck wait (s)", "late (s)")  # fmt: skip


def work_orders(result: Result, instance: Instance | None = None) -> dict[str, pd.DataFrame]:
    """Per crane (in the schedule's order), its moves in order: what a driver's paper
    says, as numbers.

    Columns (:data:`WORK_ORDER_COLUMNS`): ``#`` (1, 2, ...), ``move``, ``container``,
    ``from``, ``to``, ``start`` (when the crane picks the box up) and ``end``, in
    seconds from the plan's time 0; where the instance has a ``start``, ``start
    clock`` and ``end clock``, the same as time-zone-aware date-times; ``truck``
    (empty: none); with ``instance``, ``track`` (the track of a move that serves a
    train, else empty); ``truck wait (s)`` (NaN: no truck) and ``late (s)``, how long
    after its due time the move ends (0 when on time).

    Raises
    ------
    ValueError
        If the result has no schedule.
    """
    timeline = result.schedule
    if timeline is None:
        raise ValueError("report: the result has no schedule")
    index = {} if instance is None else {m.id: m for m in instance.moves}
    out = {}
    for crane, rows in timeline.groupby(timeline["crane"].astype(str), sort=False):
        rows = rows.sort_values("seq")
        table: dict[str, Any] = {
            "#": rows["seq"].to_numpy() + 1,
            "move": rows["move"].astype(str).to_numpy(),
            "container": rows["container"].astype(str).to_numpy(),
            "from": rows["origin"].astype(str).to_numpy(),
            "to": rows["destination"].astype(str).to_numpy(),
            "start": rows["pick"].to_numpy(float),
            "end": rows["end"].to_numpy(float),
        }
        if "pick_clock" in rows:
            table["start clock"] = rows["pick_clock"].to_numpy()
            table["end clock"] = rows["end_clock"].to_numpy()
        table["truck"] = rows["truck"].fillna("").astype(str).to_numpy()
        if instance is not None:
            table["track"] = [_track(instance, index.get(str(m))) for m in rows["move"]]
        table["truck wait (s)"] = rows["truck_wait"].to_numpy(float)
        table["late (s)"] = rows["lateness"].to_numpy(float)
        out[str(crane)] = pd.DataFrame(table)
    return out


def _track(instance: Instance, move: Move | None) -> str:
    if move is None:
        return ""
    for place in (move.origin, move.destination):
        track = instance.terminal.track_at(place)
        if track is not None:
            return track
    return ""


def train_table(instance: Instance, problem: Problem, schedule: pd.DataFrame) -> pd.DataFrame:
    """One row per train: when it may leave, when its last box is done in the plan, how
    late that is, and why: ``earliest_finish`` is when its last box could be done at
    the earliest in any plan (its releases, the cranes' reach, the slots' order), so a
    train late although it could finish in time is late for the plan's choices (crane
    capacity, conflicts), and one whose earliest finish is past its departure cannot
    leave on time in any plan.

    Columns: ``train``, ``track``, ``arrival``, ``departure``, ``moves``, ``finish``,
    ``earliest_finish``, ``late`` (seconds), ``late_moves`` (how many of its moves end
    past their due time) and ``why`` (empty for a train on time)."""
    earliest = earliest_completion(problem) * problem.unit
    index = {m.id: i for i, m in enumerate(instance.moves)}
    rows = []
    # each train's rows in one pass (a filter per train was trains x moves)
    groups = dict(tuple(schedule.groupby("train", sort=False)))
    for train in instance.terminal.trains:
        mine = groups.get(train.id)
        if mine is None or mine.empty:
            continue
        finish = float(mine["end"].max())
        could = max(float(earliest[index[m] + 1]) for m in mine["move"])
        late = max(0.0, finish - train.departure)
        if late <= 1e-9:
            why = ""
        elif could > train.departure + 1e-9:
            why = "cannot leave on time in any plan: its boxes cannot all be done by then"
        else:
            why = "could leave on time: this plan gives its boxes to the cranes too late"
        rows.append(
            {
                "train": train.id,
                "track": train.track,
                "arrival": train.arrival,
                "departure": train.departure,
                "moves": len(mine),
                "finish": finish,
                "earliest_finish": could,
                "late": late,
                "late_moves": int((mine["lateness"] > 1e-9).sum()),
                "why": why,
            }
        )
    return pd.DataFrame(rows)
