"""The plan being worked, checked against the day before the rest is planned again.

A plan given to :func:`~yardopt.day.replanning.replan` may be edited by hand or come
from another day. :func:`check_plan` reads its content against the day as it stands, so
that a plan which does not fit is a user error naming the row and the field (exit 2)
rather than a re-planned day the final check finds invalid (a bug):

- every row has a move, a crane, and finite numbers where numbers go (``seq`` a whole
  number), and times in their order (start, arrive, pick, drop, end);
- every move of the day at most once, each on a crane of the day that can lift it, at
  the day's places (container, origin, destination, ``pick_x`` ... ``drop_z``); a move
  the day no longer has only as one an event took out (cancelled, dropped);
- per crane, ``seq`` once each and the moves one after another, never overlapping;
- the trajectories (needed with several cranes) on the day's cranes, and no move under
  way on them before ``now`` that the schedule does not have picked by then;
- the moves picked before ``now`` (what the re-plan keeps) pass the independent validator
  (:func:`yardopt.timing.validate.schedule_problems`) against the day: travel times,
  reach, each crane's order from its start, and with several cranes their trajectories
  (speeds, the safety distance, each move at its places at its times).

It also drops the boxes of a train reported gone (:func:`without_gone_trains`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from itertools import pairwise

import numpy as np
import pandas as pd

from yardopt.day.events import DayState, Event
from yardopt.errors import ModelError
from yardopt.io.schedule import PLAN_COLUMNS, Plan
from yardopt.model import Move
from yardopt.timing.validate import schedule_problems

#: Columns that must hold finite numbers in every row.
NUMBERS = tuple(c for c in PLAN_COLUMNS if c not in ("crane", "move"))
#: Columns that, where a plan has them, hold a finite number or nothing.
OPTIONAL_NUMBERS = ("arrive", "from_x", "from_y", "from_z", "delay", "empty_travel")
#: A row's times, in the order they must come.
TIMES = ("start", "arrive", "pick", "drop", "end")
#: Text columns that, where a plan has them, must say what the day says.
TEXTS = ("container", "origin", "destination")
#: Tolerance (s) for times, as the validator's.
TOLERANCE = 1e-6
#: Tolerance (m) for positions, as the validator's.
PLACE_TOLERANCE = 1e-3
#: A pick this close before ``now`` is a move picked (kept), as the residual has it.
PICKED = 1e-9


def _finite(
    frame: pd.DataFrame, column: str, row: Callable[[int], str], *, blank_ok: bool = False
) -> np.ndarray:
    """``frame[column]`` as floats, each finite (a blank allowed where ``blank_ok``);
    else the error names the row (``row(position)``) and the column."""
    values = pd.to_numeric(frame[column], errors="coerce").to_numpy(float)
    bad = ~np.isfinite(values)
    if blank_ok:
        bad &= frame[column].notna().to_numpy()  # an empty cell: not there
    if bad.any():
        pos = int(np.flatnonzero(bad)[0])
        raise ModelError(
            f"{row(pos)}.{column}", f"{frame[column].iloc[pos]!r} is not a finite number"
        )
    return values


def check_plan(
    day: DayState, plan: Plan, events: Sequence[Event] = (), *, validate: bool = True
) -> tuple[DayState, Plan]:
    """The plan checked against the day (see the module docstring), and the day without
    the boxes of trains reported gone.

    Parameters
    ----------
    events
        The events known (those after ``day.now`` are ignored): which trains are reported
        to have left (:func:`without_gone_trains`).
    validate
        Also validate the moves picked before ``now`` (off for a caller that validates
        the realised day, as :func:`yardopt.day.simulation.simulate` does).

    Returns
    -------
    tuple[DayState, Plan]
        The day, and the plan with its times and positions as floats.

    Raises
    ------
    ModelError
        One line naming the row (``row N (move M)``, the header is row 1) and the
        field, or the validator's first finding on the moves picked before ``now``.
    """
    schedule = _parsed(plan.schedule)
    _rows_fit_the_day(day, schedule)
    _one_after_another(schedule)
    trajectories = _trajectories(day, plan.trajectories, schedule)
    checked = Plan(schedule, trajectories)
    picked_after_release(day, schedule[schedule["pick"] < day.now - PICKED])
    if validate:
        _started_valid(day, checked)
    return without_gone_trains(day, schedule, events), checked


# ---------------------------------------------------------------- the rows on their own


def _row(schedule: pd.DataFrame, pos: int) -> str:
    """A row as a message names it: its line in the file (the header is row 1) and its
    move."""
    move = schedule["move"].iloc[pos]
    return f"row {pos + 2}" + ("" if pd.isna(move) else f" (move {move})")


def _parsed(raw: pd.DataFrame) -> pd.DataFrame:
    """The schedule with ``move`` and ``crane`` as text and its numbers as floats, each
    checked (one line naming the row and the column)."""
    if not isinstance(raw, pd.DataFrame):
        raise ModelError("plan", f"the schedule must be a table, got {type(raw).__name__}")
    if not len(raw):
        raise ModelError(
            "plan", "has no moves: nothing to re-plan from (plan the day: yardopt solve --out)"
        )
    missing = [c for c in PLAN_COLUMNS if c not in raw]
    if missing:
        raise ModelError(missing[0], "column missing (a schedule from yardopt solve --out)")
    schedule = raw.reset_index(drop=True).copy()
    for column in ("move", "crane"):
        text = schedule[column]
        blank = text.isna().to_numpy() | (text.astype(str).str.strip() == "").to_numpy()
        if blank.any():
            pos = int(np.flatnonzero(blank)[0])
            raise ModelError(f"{_row(schedule, pos)}.{column}", "is empty")
        schedule[column] = text.astype(str)
    for column in (*NUMBERS, *(c for c in OPTIONAL_NUMBERS if c in schedule)):
        schedule[column] = _finite(schedule, column, lambda pos: _row(schedule, pos),
                                   blank_ok=column in OPTIONAL_NUMBERS)  # fmt: skip
    seq = schedule["seq"].to_numpy(float)
    bad = (seq < 0) | (seq != np.round(seq))
    if bad.any():
        pos = int(np.flatnonzero(bad)[0])
        raise ModelError(f"{_row(schedule, pos)}.seq", f"{seq[pos]:g} is not a whole number >= 0")
    schedule["seq"] = seq.astype(np.int64)
    if "arrive" not in schedule:  # an older plan: the crane waited at the pick, if at all
        schedule["arrive"] = schedule["pick"]
    schedule["arrive"] = schedule["arrive"].fillna(schedule["pick"])
    return schedule


def _rows_fit_the_day(day: DayState, schedule: pd.DataFrame) -> None:
    """Each move once, of the day (or taken out by an event), on a crane of the day that
    can lift it, at the day's places."""
    inst = day.instance
    moves = schedule["move"]
    twice = moves.duplicated().to_numpy()
    if twice.any():
        pos = int(np.flatnonzero(twice)[0])
        first = int(np.flatnonzero((moves == moves.iloc[pos]).to_numpy())[0])
        raise ModelError(f"{_row(schedule, pos)}.move", f"is also in row {first + 2}")
    cranes = {c.id: c for c in inst.cranes}
    known = {m.id: i for i, m in enumerate(inst.moves)}
    out = set(day.cancelled)
    # every move at once per crane (crane_can_serve a row took 26 ms of a 2,003-move day)
    able = {c.id: inst.can_serve(c) for c in inst.cranes}
    for pos, (move_id, crane_id) in enumerate(
        zip(moves.to_numpy(object), schedule["crane"].to_numpy(object), strict=True)
    ):
        if crane_id not in cranes:
            raise ModelError(f"{_row(schedule, pos)}.crane", f"no crane {crane_id!r} in the day")
        if move_id not in known and move_id not in out:
            raise ModelError(
                f"{_row(schedule, pos)}.move",
                f"no move {move_id!r} in the day (a plan of another day?)",
            )
        if move_id in known and not able[crane_id][known[move_id]]:
            raise ModelError(
                f"{_row(schedule, pos)}.crane",
                f"crane {crane_id} cannot reach or lift move {move_id}",
            )
    _at_the_days_places(day, schedule, known)


def _at_the_days_places(day: DayState, schedule: pd.DataFrame, known: Mapping[str, int]) -> None:
    """The container, the places and the positions of each row as the day has its move
    (a row edited by hand must not pass as the day's)."""
    inst = day.instance
    mine = np.flatnonzero(schedule["move"].isin(known.keys()).to_numpy())
    index = np.array([known[m] for m in schedule["move"].iloc[mine]], np.int64)
    for column in (c for c in TEXTS if c in schedule):
        want = np.array([_text_of(inst.moves[i], column) for i in index], dtype=object)
        text = schedule[column].to_numpy(object)[mine]
        bad = np.array([str(a) != b for a, b in zip(text, want, strict=True)], bool)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise ModelError(
                f"{_row(schedule, int(mine[k]))}.{column}", f"{text[k]!r} is not {want[k]!r}"
            )
    for end, places in (("pick", inst.picks), ("drop", inst.drops)):
        for axis, column in enumerate(f"{end}_{a}" for a in "xyz"):
            claimed = schedule[column].to_numpy(float)[mine]
            actual = places[index, axis] if len(index) else np.zeros(0)
            bad = np.abs(claimed - actual) > PLACE_TOLERANCE
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                raise ModelError(
                    f"{_row(schedule, int(mine[k]))}.{column}",
                    f"{claimed[k]:g} is not where move {inst.moves[index[k]].id} is "
                    f"{'picked' if end == 'pick' else 'put down'} ({actual[k]:g})",
                )


def _text_of(move: Move, column: str) -> str:
    """A move's container or place as a schedule writes it."""
    if column == "container":
        return move.container
    return (move.origin if column == "origin" else move.destination).label


def _one_after_another(schedule: pd.DataFrame) -> None:
    """Each row's times in their order, and per crane its moves by ``seq`` one after
    another (``seq`` once each)."""
    for before, after in pairwise(TIMES):
        early = schedule[after].to_numpy(float) < schedule[before].to_numpy(float) - TOLERANCE
        if early.any():
            pos = int(np.flatnonzero(early)[0])
            raise ModelError(
                f"{_row(schedule, pos)}.{after}",
                f"{schedule[after].iloc[pos]:g} s is before its {before} at "
                f"{schedule[before].iloc[pos]:g} s",
            )
    if (schedule["start"].to_numpy(float) < -TOLERANCE).any():
        pos = int(np.flatnonzero(schedule["start"].to_numpy(float) < -TOLERANCE)[0])
        raise ModelError(f"{_row(schedule, pos)}.start", "is before the day begins (0 s)")
    order = schedule.sort_values(["crane", "seq"], kind="stable")
    crane = order["crane"].to_numpy()
    same = crane[1:] == crane[:-1]
    seq = order["seq"].to_numpy()
    twice = same & (seq[1:] == seq[:-1])
    if twice.any():
        k = int(np.flatnonzero(twice)[0])
        pos, first = int(order.index[k + 1]), int(order.index[k])
        raise ModelError(
            f"{_row(schedule, pos)}.seq",
            f"crane {crane[k]} has seq {seq[k]} in row {first + 2} too",
        )
    ends = order["end"].to_numpy(float)
    starts = order["start"].to_numpy(float)
    overlap = same & (starts[1:] < ends[:-1] - TOLERANCE)
    if overlap.any():
        k = int(np.flatnonzero(overlap)[0])
        pos, prev = int(order.index[k + 1]), int(order.index[k])
        raise ModelError(
            f"{_row(schedule, pos)}.start",
            f"{starts[k + 1]:g} s, before crane {crane[k]}'s move before it (seq {seq[k]}, "
            f"{_row(schedule, prev)}) ends at {ends[k]:g} s",
        )


# ---------------------------------------------------------------- the trajectories


def _trajectories(
    day: DayState, raw: pd.DataFrame | None, schedule: pd.DataFrame
) -> pd.DataFrame | None:
    """The trajectories (needed with several cranes), on the day's cranes, with finite
    times and positions, and no move under way on them before ``now`` that the schedule
    does not have picked by then."""
    if raw is None:
        if len(day.instance.cranes) > 1:
            raise ModelError(
                "trajectories",
                "several cranes share the rails: the plan's trajectories are needed "
                "(<plan>.trajectories.csv beside it, as yardopt solve --out writes)",
            )
        return None
    missing = [c for c in ("crane", "t", "x", "move") if c not in raw]
    if missing:
        raise ModelError(f"trajectories.{missing[0]}", "column missing")
    paths = raw.reset_index(drop=True).copy()
    paths["crane"] = paths["crane"].astype(str)
    paths["move"] = paths["move"].fillna("").astype(str).replace("nan", "")
    for column in ("t", "x"):
        paths[column] = _finite(paths, column, lambda pos: f"trajectories row {pos + 2}")
    cranes = {c.id for c in day.instance.cranes}
    unknown = sorted(set(paths["crane"].to_numpy(object)) - cranes)
    if unknown:
        raise ModelError("trajectories.crane", f"no crane {unknown[0]!r} in the day")
    now = day.now
    picked = set(schedule["move"][schedule["pick"] < now - PICKED].to_numpy(object))
    for crane, rows in paths.groupby("crane", sort=False):
        t, node = rows["t"].to_numpy(float), rows["move"].to_numpy(str)
        busy = (node[:-1] == node[1:]) & ~np.isin(node[:-1], ("", "-1"))
        early = np.flatnonzero(busy & (t[:-1] < now - TOLERANCE))
        for p in early:
            if node[p] not in picked:
                raise ModelError(
                    f"trajectories row {int(rows.index[p]) + 2}.move",
                    f"move {node[p]} is under way on crane {crane} from {t[p]:g} s, but the "
                    f"schedule does not have it picked before {now:g} s",
                )
    return paths


# ---------------------------------------------------------------- what the re-plan keeps


def picked_after_release(day: DayState, started: pd.DataFrame) -> None:
    """No move picked before the events let it start (a train said to arrive after its
    boxes were picked contradicts what was done).

    Raises
    ------
    ModelError
        Naming the move, its pick and its release as the events have it.
    """
    inst = day.instance
    known = {m.id for m in inst.moves}
    for move_id, pick in zip(
        started["move"].to_numpy(object), started["pick"].to_numpy(float), strict=True
    ):
        if move_id not in known:
            continue  # a move taken out by an event: the residual says which
        release = inst.window(inst.move_index(move_id))[0]
        if pick < release - 1e-6:
            raise ModelError(
                "events",
                f"move {move_id} was picked at {pick:g} s, before the events let it start "
                f"({release:g} s: its truck's or train's arrival)",
            )


def _started_valid(day: DayState, plan: Plan) -> None:
    """The moves picked before ``now`` against the day, by the independent validator: a
    day of those moves alone, the trajectories' other moves seen as free travel."""
    schedule, now = plan.schedule, day.now
    started = schedule[schedule["pick"] < now - PICKED]
    ids = set(started["move"]) & {m.id for m in day.instance.moves}
    if not ids:
        return  # nothing kept (a cancelled move picked is the residual's to refuse)
    started = started[started["move"].isin(ids)]
    try:
        kept = replace(
            day.instance,
            moves=tuple(m for m in day.instance.moves if m.id in ids),
            work_orders=(),
        )
    except ModelError as err:  # the day held them all, so a part of it holds them too
        raise ModelError("plan", f"the moves picked before {now:g} s: {err}") from None
    paths = plan.trajectories
    if paths is not None:
        paths = paths.assign(move=paths["move"].where(paths["move"].isin(ids), ""))
    problems = schedule_problems(kept, started, trajectories=paths)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ModelError("", f"the moves picked before {now:g} s: {problems[0]}{more}")


def without_gone_trains(day: DayState, schedule: pd.DataFrame, events: Sequence[Event]) -> DayState:
    """The day without the boxes of each train reported gone that the plan had not
    picked before ``now``: dropped with a note, to rebook, never planned onto a wagon
    that has left.

    A train is reported gone by a ``train_departure`` learnt when it left or after
    (``at`` at or before the event's ``time``). A departure learnt beforehand is the
    time the train is due to leave: if its boxes are not done by then it waits for them
    and the plan is late (as a train without events), which the notes say.
    """
    now = day.now
    last: dict[str, Event] = {}
    for e in sorted((e for e in events if e.time <= now), key=lambda e: e.time):
        if e.kind == "train_departure" and e.train is not None:
            last[e.train] = e  # the events apply in time order: the last one holds
    gone = {t for t, e in last.items() if e.begins <= e.time + 1e-9}
    inst = day.instance
    picked = set(schedule["move"][schedule["pick"] < now - PICKED].to_numpy(object))
    dropped: list[str] = []
    notes = list(day.notes)
    waiting: dict[str, int] = {}
    trains = {t.id: t for t in inst.terminal.trains}
    for i, move in enumerate(inst.moves):
        train_id = inst.train_of(i)
        if train_id is None or move.id in picked:
            continue
        train = trains[train_id]
        if train_id in gone:
            dropped.append(move.id)
            notes.append(
                f"move {move.id}: train {train_id} left at {train.departure:g} s without it: "
                "dropped from the plan (rebook the box)"
            )
        elif train.departure < now:
            waiting[train_id] = waiting.get(train_id, 0) + 1
    for train_id, count in waiting.items():
        notes.append(
            f"train {train_id} was due to leave before {now:g} s with {count} boxes still to "
            "do: it waits for them (a train_departure learnt when it left drops them)"
        )
    if not dropped:
        return replace(day, notes=tuple(notes))
    out = set(dropped)
    try:
        rest = replace(
            inst,
            moves=tuple(m for m in inst.moves if m.id not in out),
            work_orders=tuple(w for w in inst.work_orders if w[0] not in out),
        )
    except ModelError as err:
        raise ModelError(
            "events", f"{err} (after dropping the boxes of the trains that have left)"
        ) from None
    return replace(day, instance=rest, notes=tuple(notes), cancelled=(*day.cancelled, *dropped))


__all__ = ["check_plan", "picked_after_release", "without_gone_trains"]
