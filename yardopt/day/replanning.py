"""Re-planning during the day: the rest of the day planned again from where it stands.

:func:`replan` takes the day's instance, the plan being worked (a schedule, with the
cranes' trajectories when several share the rails), the events known so far
(:mod:`yardopt.day.events`) and the time ``now``, and returns the whole day: the moves
picked before ``now`` as they were done (crane and times kept; a move still under way
finishes, later if it was reported delayed), the rest planned again by a solver from
where every crane stands at ``now``, warm-started from the old plan.

The rest of the day is an ordinary :class:`~yardopt.model.Instance` (the *residual*):
its moves are the open ones; each crane carries a :class:`~yardopt.model.Hold` (what
it is still busy with, where it is, an outage) and starts from where it last put a box
down; a move waiting for a box still on a spreader gets ``not_before``; the old plan's
work orders for the next ``horizon`` seconds become the residual's ``work_orders``, each
priced ``stability`` seconds of truck waiting when given to another crane (objective
``replan``). Every solver that declares re-planning (``held_cranes``) plans it; the
whole day is then checked by the validator against the day as it stands, outages
included.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yardopt.day.events import DayState, Event, apply_events
from yardopt.errors import ModelError, ScheduleError, SolverError
from yardopt.io.atomic import regular_file
from yardopt.model import Hold, Instance, Move
from yardopt.objectives import truck_waits
from yardopt.result import Result
from yardopt.timing.evaluate import SCHEDULE_COLUMNS, kpis, planner_columns

#: Seconds per move of the day kept back from the solver for merging and validating the
#: whole day (measured, 2-core x86_64: 0.06 s for a day of 804 moves on 3 cranes, 0.13 to
#: 0.17 s for 2,003 moves on 4; with a margin).
MERGE_SECONDS_PER_MOVE = 1e-4
#: The columns a plan needs (a schedule written by ``yardopt solve --out`` has them).
PLAN_COLUMNS = (
    "crane", "seq", "move", "start", "pick", "drop", "end",
    "pick_x", "pick_y", "pick_z", "drop_x", "drop_y", "drop_z",
)  # fmt: skip
#: A crane's empty travel under way: began, arrives, pick position, travel booked earlier.
Leg = tuple[float, float, tuple[float, float, float], float]
#: The objective of a re-plan unless the caller names another.
DEFAULT_OBJECTIVE = "replan"


@dataclass(frozen=True)
class Plan:
    """A plan being worked: its schedule (the columns ``yardopt solve --out`` writes)
    and, with several cranes, their trajectories (crane, t, x, move)."""

    schedule: pd.DataFrame
    trajectories: pd.DataFrame | None = None

    @classmethod
    def of(cls, plan: Any) -> Plan:
        """A :class:`Plan` from a :class:`~yardopt.result.Result`, a schedule DataFrame,
        a ``(schedule, trajectories)`` pair or a plan."""
        if isinstance(plan, Plan):
            return plan
        if isinstance(plan, Result):
            if plan.schedule is None:
                raise ModelError("plan", "the result has no schedule (solve a yard instance)")
            return cls(plan.schedule, plan.trajectories)
        if isinstance(plan, pd.DataFrame):
            return cls(plan)
        if isinstance(plan, tuple) and len(plan) == 2:
            return cls(plan[0], plan[1])
        raise ModelError(
            "plan", f"must be a Result, a schedule or a Plan, got {type(plan).__name__}"
        )


def read_plan(path: str | Path) -> Plan:
    """A schedule CSV written by ``yardopt solve --out`` (and its ``.trajectories.csv``)."""
    path = regular_file(path)
    try:
        schedule = pd.read_csv(path, keep_default_na=False, na_values=[""])
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ModelError("", f"not a readable CSV file: {err}".splitlines()[0], str(path)) from None
    missing = [c for c in PLAN_COLUMNS if c not in schedule]
    if missing:
        raise ModelError(
            missing[0], "column missing (a schedule from yardopt solve --out)", str(path)
        )
    schedule["move"] = schedule["move"].astype(str)
    schedule["crane"] = schedule["crane"].astype(str)
    beside = path.with_name(path.stem + ".trajectories.csv")
    trajectories = None
    if beside.is_file():
        trajectories = pd.read_csv(beside, keep_default_na=False, na_values=[])
        trajectories["move"] = trajectories["move"].astype(str).replace("nan", "")
        trajectories["crane"] = trajectories["crane"].astype(str)
    return Plan(schedule, trajectories)


@dataclass(frozen=True)
class Residual:
    """The rest of the day at ``now``: what stays as it was and what is planned again.

    Attributes
    ----------
    instance
        The open moves on cranes holding what they are busy with (``None`` when
        nothing is left to plan).
    frozen
        The old plan's rows of the moves picked before ``now``, delays applied.
    warm_start
        The old plan's order per crane over the open moves (new moves appended).
    order
        The old plan's dispatch order over the open moves.
    cut
        Per crane, the time from which the new plan's trajectory replaces the old one.
    positions
        Per crane, its gantry position at ``now``.
    new_moves
        The open moves the old plan did not have.
    work_orders
        The old plan's ``(move, crane)`` pairs picked within the horizon.
    lead
        Per crane, the empty travel it did before ``now`` toward a pick it has not
        reached (booked on its first new move).
    """

    instance: Instance | None
    frozen: pd.DataFrame
    warm_start: tuple[tuple[str, ...], ...]
    order: tuple[str, ...]
    cut: Mapping[str, float]
    positions: Mapping[str, float]
    new_moves: tuple[str, ...] = ()
    work_orders: tuple[tuple[str, str], ...] = ()
    lead: Mapping[str, float] = field(default_factory=dict)


def residual(
    day: DayState,
    plan: Plan,
    *,
    stability: float = 300.0,
    horizon: float = 3600.0,
    slack: float = 0.0,
) -> Residual:
    """Split ``plan`` at ``day.now`` into what stays and what is planned again.

    Raises
    ------
    ModelError
        If the plan does not fit the day (an unknown move, a cancelled move already
        picked, a delay reported after the crane has gone on).
    """
    inst, now = day.instance, day.now
    schedule = plan.schedule.copy()
    schedule["move"] = schedule["move"].astype(str)
    schedule["crane"] = schedule["crane"].astype(str)
    cranes = {c.id: c for c in inst.cranes}
    unknown = sorted(set(schedule["crane"]) - set(cranes))
    if unknown:
        raise ModelError("plan", f"crane {unknown[0]} is not in the day")
    moves = {m.id: m for m in inst.moves}
    started = schedule[schedule["pick"] < now - 1e-9].copy()
    for move_id in started["move"]:
        if move_id not in moves:
            why = "cancelled" if move_id in day.cancelled else "not in the day"
            raise ModelError("plan", f"move {move_id} was picked before {now:g} s but is {why}")
    schedule = schedule[
        schedule["move"].isin(moves.keys()) | schedule["move"].isin(started["move"])
    ]
    started = _delayed(started, day.delays)
    frozen_ids = set(started["move"])
    for move_id in day.delays:
        if move_id not in frozen_ids:
            raise ModelError("events", f"move {move_id} is reported delayed but has not started")
    for move_id, pick in zip(started["move"], started["pick"].astype(float), strict=True):
        release = inst.window(inst.move_index(move_id))[0]
        if pick < release - 1e-6:
            raise ModelError(
                "events",
                f"move {move_id} was picked at {pick:g} s, before the events let it start "
                f"({release:g} s: its truck's or train's arrival)",
            )
    by_crane = {c: rows.sort_values("seq") for c, rows in started.groupby("crane")}
    active = {c: [(a, b) for k, a, b in day.outages if k == c and a <= now < b] for c in cranes}
    for k, a, _ in day.outages:
        if a > now:
            raise ModelError(
                "events",
                f"crane {k} is out of service from {a:g} s, after {now:g} s: re-plan when it "
                "begins (yardopt replan --now)",
            )
    for k, a, b in day.outages:
        during = (started["pick"] >= a - 1e-9) & (started["pick"] < b - 1e-9)
        rows = started[(started["crane"] == k) & during]
        if len(rows):
            first = rows.sort_values("pick").iloc[0]
            raise ModelError(
                "events",
                f"crane {k} is out of service from {a:g} s, but the plan has it pick move "
                f"{first['move']} at {float(first['pick']):g} s: re-plan at {a:g} s",
            )
    new_cranes, cut, positions, lead = [], {}, {}, {}
    unstarted = plan.schedule[~plan.schedule["move"].astype(str).isin(frozen_ids)]
    for crane in inst.cranes:
        rows = by_crane.get(crane.id)
        last = rows.iloc[-1] if rows is not None and len(rows) else None
        out_until = max((b for _, b in active[crane.id]), default=now)
        leg = _leg_at(unstarted, crane.id, now)
        start, hold, cut[crane.id], travelled = _crane_at(
            crane, now, last, leg, out_until, plan.trajectories
        )
        lead[crane.id] = travelled
        positions[crane.id] = hold.x
        new_cranes.append(replace(crane, start=start, hold=_on_grid(hold)))
    open_moves = [m for m in inst.moves if m.id not in frozen_ids]
    ends = dict(zip(started["move"], started["end"].astype(float), strict=True))
    waits: dict[str, float] = {}
    for first, second in inst.precedences:
        before, after = inst.moves[first].id, inst.moves[second].id
        if before in ends and after not in frozen_ids and ends[before] > now:
            waits[after] = max(waits.get(after, 0.0), ends[before])
    open_moves = [replace(m, not_before=max(waits[m.id], m.not_before or 0.0)) if m.id in waits
                  else m for m in open_moves]  # fmt: skip
    if slack > 0:
        open_moves = [_early(inst, m, slack) for m in open_moves]
    old = schedule[~schedule["move"].isin(frozen_ids)]
    old = old[old["move"].isin({m.id for m in open_moves})]
    soon = old[(old["pick"] >= now - 1e-9) & (old["pick"] <= now + horizon)]
    work_orders = tuple(zip(soon["move"], soon["crane"], strict=True))
    warm = {c.id: list(old[old["crane"] == c.id].sort_values("seq")["move"]) for c in inst.cranes}
    order = list(old.sort_values(["pick", "crane"])["move"])
    planned = set(old["move"])
    new_moves = tuple(m.id for m in open_moves if m.id not in planned)
    frozen = _with_day_columns(inst, started)
    if not open_moves:
        return Residual(None, frozen, (), (), cut, positions, new_moves, (), lead)
    rest = replace(
        inst,
        cranes=tuple(new_cranes),
        moves=tuple(open_moves),
        work_orders=work_orders if stability > 0 else (),
        reassign_cost=float(stability),
    )
    for move_id in new_moves:
        crane_id = _crane_for(rest, rest.move_index(move_id), positions)
        warm[crane_id].append(move_id)
        order.append(move_id)
    return Residual(
        rest,
        frozen,
        tuple(tuple(warm[c.id]) for c in inst.cranes),
        tuple(order),
        cut,
        positions,
        new_moves,
        work_orders,
        lead,
    )


def _early(instance: Instance, move: Move, slack: float) -> Move:
    """The move due ``slack`` seconds before its due time or its train's departure (but
    not before it can start): the plan keeps that much time in hand for what the day
    may still bring; the whole day is judged on the real times."""
    release, due = instance.window(instance.move_index(move.id))
    if due is None:
        return move
    release = max(release, move.not_before or 0.0)
    return replace(move, due=max(due - slack, release))


def _delayed(started: pd.DataFrame, delays: Mapping[str, float]) -> pd.DataFrame:
    """The started rows with the reported delays applied: each move ends (and drops)
    later by its delay less what the plan already holds of it (column ``delay``)."""
    out = started.copy()
    if "delay" not in out:
        out["delay"] = 0.0
    out["delay"] = out["delay"].fillna(0.0).astype(float)
    for move_id, total in delays.items():
        rows = out.index[out["move"] == move_id]
        if not len(rows):
            continue
        i = rows[0]
        extra = float(total) - float(out.at[i, "delay"])
        if extra <= 1e-9:
            continue  # the plan already has it
        crane, seq = out.at[i, "crane"], out.at[i, "seq"]
        later = out[(out["crane"] == crane) & (out["seq"] > seq)]
        if len(later):
            raise ModelError(
                "events",
                f"move {move_id} is reported delayed after crane {crane} went on to move "
                f"{later.iloc[0]['move']}",
            )
        for column in ("drop", "end"):  # a stuck twistlock: handling, not travel
            out.at[i, column] = float(out.at[i, column]) + extra
        out.at[i, "delay"] = float(total)
    return out


def _crane_at(
    crane: Any,
    now: float,
    last: pd.Series | None,
    leg: Leg | None,
    out_until: float,
    trajectories: pd.DataFrame | None,
) -> tuple[tuple[float, float, float], Hold, float, float]:
    """Where a crane stands at ``now`` and what it is still busy with: the residual's
    start (where its next empty travel leaves from) and hold, the time from which the
    new plan's path replaces the old, and the seconds of empty travel it has done
    toward a pick it has not reached (booked on its next move)."""
    start = crane.start if last is None else (
        float(last["drop_x"]), float(last["drop_y"]), float(last["drop_z"])
    )  # fmt: skip
    if last is not None and float(last["end"]) > now + 1e-9:  # a move under way
        x_now = _gantry_at(trajectories, crane.id, now, last, start[0])
        end = float(last["end"])
        low = min(float(last["pick_x"]), float(last["drop_x"]), x_now)
        high = max(float(last["pick_x"]), float(last["drop_x"]), x_now)
        return start, Hold(now, max(end, out_until), x_now, start[0], end, low, high), end, 0.0
    if leg is None:  # standing where it put the last box down (or making room)
        x_now = _gantry_at(trajectories, crane.id, now, None, start[0])
        travelled = 0.0
    else:
        began, arrives, target, booked = leg
        if now >= arrives - 1e-9:  # waiting at the pick
            x_now = _gantry_at(trajectories, crane.id, now, None, target[0])
            return (
                (x_now, target[1], target[2]),
                _stands(now, x_now, out_until),
                now,
                arrives - began + booked,
            )
        if trajectories is None and out_until <= now:
            # one crane on its way: it gets there (one rest-to-rest motion), so the new
            # plan leaves from a crane standing still
            x_now = start[0] + (target[0] - start[0]) * (now - began) / max(arrives - began, 1e-9)
            lo, hi = min(x_now, target[0]), max(x_now, target[0])
            return (
                target,
                Hold(now, arrives, x_now, target[0], arrives, lo, hi),
                now,
                arrives - began + booked,
            )
        # on its way, with others on the rails (they plan around where it is; the
        # interference model's gantry moves at top speed), or stopped by a breakdown
        fallback = start[0] + (target[0] - start[0]) * (now - began) / max(arrives - began, 1e-9)
        x_now = _gantry_at(trajectories, crane.id, now, None, fallback)
        travelled = now - began + booked
    return (x_now, start[1], start[2]), _stands(now, x_now, out_until), now, travelled


def _stands(now: float, x: float, out_until: float) -> Hold:
    """A crane standing at ``x``: free at ``now``, or out of service until ``out_until``."""
    return Hold(now, out_until, x, x, now, x, x) if out_until > now else Hold.free(now, x)


def _on_grid(hold: Hold) -> Hold:
    """The hold with its ends rounded up to the solvers' time unit, as they see it (a
    crane is never free earlier than it is)."""
    from yardopt.timing.problem import TIME_UNIT, to_units

    arrives, until = (float(to_units(t)) * TIME_UNIT for t in (hold.arrives, hold.until))
    return replace(hold, arrives=max(arrives, hold.since), until=max(until, arrives, hold.since))


def _leg_at(schedule: pd.DataFrame, crane: str, now: float) -> Leg | None:
    """The empty travel a crane began before ``now`` for a move not yet picked: when it
    began, when it gets there, the pick position and the travel an earlier re-plan
    booked on it (``None`` if there is none)."""
    mine = schedule[schedule["crane"].astype(str) == crane]
    mine = mine[(mine["start"] < now - 1e-9) & (mine["pick"] >= now - 1e-9)]
    if not len(mine):
        return None
    row = mine.sort_values("seq").iloc[0]
    arrives = float(row["arrive"]) if "arrive" in row else float(row["pick"])
    target = (float(row["pick_x"]), float(row["pick_y"]), float(row["pick_z"]))
    began, booked = float(row["start"]), 0.0
    if "empty_travel" in row and math.isfinite(float(row["empty_travel"])):
        # travel an earlier re-plan booked on this row, done before the row's start
        booked = max(0.0, float(row["empty_travel"]) - (arrives - began))
    return began, arrives, target, booked


def _gantry_at(
    trajectories: pd.DataFrame | None,
    crane: str,
    now: float,
    last: pd.Series | None,
    fallback: float,
) -> float:
    """Where a crane's gantry is at ``now``: on its trajectory, else (one crane) along
    the move under way or where it last put a box down."""
    if trajectories is not None and len(trajectories):
        rows = trajectories[trajectories["crane"].astype(str) == crane]
        if len(rows):
            return float(np.interp(now, rows["t"].to_numpy(float), rows["x"].to_numpy(float)))
    if last is not None and float(last["end"]) > now > float(last["pick"]):
        frac = (now - float(last["pick"])) / (float(last["end"]) - float(last["pick"]))
        return float(last["pick_x"]) + (float(last["drop_x"]) - float(last["pick_x"])) * frac
    return float(fallback)


def _crane_for(instance: Instance, i: int, positions: Mapping[str, float]) -> str:
    """The crane a new move goes to in the warm start: the nearest that may do it."""
    from yardopt.timing.problem import instance_rails

    pick, drop = instance.picks[i, 0], instance.drops[i, 0]
    rails = instance_rails(instance) if len(instance.cranes) > 1 else None
    able = [
        (abs(positions[c.id] - pick), k, c.id)
        for k, c in enumerate(instance.cranes)
        if instance.crane_can_serve(c, i)
        and (rails is None or rails.can_hold(k, min(pick, drop), max(pick, drop)))
    ]
    if not able:
        raise ModelError("events", f"no crane can do the new move {instance.moves[i].id}")
    return min(able)[2]


def _with_day_columns(instance: Instance, rows: pd.DataFrame) -> pd.DataFrame:
    """Rows done under earlier knowledge, with release, due, truck waiting and lateness
    as the day now knows them."""
    out = rows.copy()
    if not len(out):
        return out
    index = {m.id: i for i, m in enumerate(instance.moves)}
    where = [index[str(m)] for m in out["move"]]
    windows = [instance.window(i) for i in where]
    moves = [instance.moves[i] for i in where]
    release = np.array([w[0] for w in windows])
    due = np.array([np.nan if w[1] is None else w[1] for w in windows])
    arrival = np.array([instance.truck_arrival(i) for i in where])
    role = np.array([m.truck_role for m in moves], np.int8)
    pick, end = out["pick"].to_numpy(float), out["end"].to_numpy(float)
    out["release"] = release
    out["due"] = due
    out["lateness"] = np.where(np.isnan(due), 0.0, np.maximum(end - np.nan_to_num(due), 0.0))
    out["truck_wait"] = np.where(role > 0, truck_waits(role, pick, end, arrival), np.nan)
    return out


def merge(
    day: DayState, plan: Plan, rest: Residual, result: Result | None
) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The whole day: the frozen rows, then the new plan's (and the trajectories)."""
    frames = [rest.frozen]
    if result is not None and result.schedule is not None:
        new = result.schedule.copy()
        done = rest.frozen.groupby("crane").size() if len(rest.frozen) else pd.Series(dtype=int)
        new["seq"] = new["seq"] + new["crane"].map(lambda c: int(done.get(c, 0)))
        _book_lead(new, rest.lead)
        # due times and lateness as the day has them (a re-plan may plan to finish early)
        frames.append(_with_day_columns(day.instance, new))
    timeline = pd.concat([f for f in frames if len(f)], ignore_index=True)
    # what each move took longer than planned (so a later re-plan does not add it again)
    timeline["delay"] = timeline["delay"].fillna(0.0) if "delay" in timeline else 0.0
    columns = [*SCHEDULE_COLUMNS, "delay"]
    timeline = timeline[columns].sort_values(["crane", "seq"], kind="stable")
    timeline = timeline.reset_index(drop=True)
    timeline = planner_columns(day.instance, timeline)
    paths = None
    if plan.trajectories is not None and (result is None or result.trajectories is not None):
        paths = _merge_paths(day, plan, rest, result)
    return timeline, paths


def _book_lead(new: pd.DataFrame, lead: Mapping[str, float]) -> None:
    """Book on each crane's first new move the empty travel it did before ``now``
    toward a pick it did not reach (the residual starts it where it stood, which no
    whole-day row would otherwise count)."""
    for crane, travelled in lead.items():
        rows = new.index[new["crane"] == crane]
        if travelled > 0 and len(rows):
            i = new.loc[rows, "seq"].idxmin()
            new.at[i, "empty_travel"] = float(new.at[i, "empty_travel"]) + travelled


def _merge_paths(day: DayState, plan: Plan, rest: Residual, result: Result | None) -> pd.DataFrame:
    assert plan.trajectories is not None
    old = plan.trajectories
    new = result.trajectories if result is not None else None
    pieces = []
    for crane in day.instance.cranes:
        before = old[old["crane"].astype(str) == crane.id]
        t, x = before["t"].to_numpy(float), before["x"].to_numpy(float)
        mine = rest.frozen[rest.frozen["crane"] == crane.id]
        last = mine.sort_values("seq").iloc[-1] if len(mine) else None
        cut = rest.cut[crane.id]
        if last is not None and float(last["end"]) > day.now + 1e-9:  # a move under way
            pick = float(last["pick"])
            head = before[before["t"] <= pick + 1e-9]
            tail = pd.DataFrame(
                {"crane": [crane.id], "t": [float(last["end"])], "x": [float(last["drop_x"])],
                 "move": [str(last["move"])]}
            )  # fmt: skip
            pieces += [head, tail]
        else:
            # up to and with ``now``: a move that ends at ``now`` keeps its end point,
            # one the old plan picks at ``now`` is the new plan's (its pick point goes)
            done = set(rest.frozen["move"].astype(str)) if len(rest.frozen) else set()
            at_now = (before["t"] - day.now).abs() <= 1e-9
            marked = before["move"].fillna("").astype(str)
            keep = (before["t"] < day.now - 1e-9) | (at_now & ((marked == "") | marked.isin(done)))
            head = before[keep]
            pieces.append(head)
            if not len(head) or float(head["t"].iloc[-1]) < day.now - 1e-9:
                x_now = float(np.interp(day.now, t, x)) if len(t) else rest.positions[crane.id]
                pieces.append(pd.DataFrame({"crane": [crane.id], "t": [day.now], "x": [x_now],
                                            "move": [""]}))  # fmt: skip
        if new is not None:
            # the new path from the cut (the hold's own path in between is the new plan's)
            after = new[new["crane"].astype(str) == crane.id]
            at_cut = (after["t"] - cut).abs() <= 1e-9
            marks = after["move"].fillna("").astype(str) != ""  # a move picked at the cut
            pieces.append(after[(after["t"] > cut + 1e-9) | (at_cut & marks)])
        else:  # nothing left to plan: the crane stays where it is
            pieces.append(pd.DataFrame({"crane": [crane.id], "t": [cut], "x": [
                float(last["drop_x"]) if last is not None and float(last["end"]) > day.now
                else rest.positions[crane.id]], "move": [""]}))  # fmt: skip
    out = pd.concat([p for p in pieces if len(p)], ignore_index=True)
    out["move"] = out["move"].fillna("").astype(str).replace("nan", "")
    return out[["crane", "t", "x", "move"]]


def replan(
    instance: Instance,
    plan: Any,
    events: Sequence[Event] = (),
    now: float = 0.0,
    *,
    solver: str = "fleet",
    time_limit: float | None = 1.0,
    max_iterations: int | None = None,
    seed: int = 0,
    objective: str | None = None,
    stability: float = 300.0,
    horizon: float = 3600.0,
    slack: float = 0.0,
    options: Mapping[str, Any] | None = None,
    callbacks: Sequence[Any] = (),
    started: float | None = None,
    checked: bool = True,
) -> Result:
    """Plan the rest of the day at ``now`` (see the module docstring).

    Parameters
    ----------
    instance
        The day as it was planned (its moves, trains and trucks' appointments).
    plan
        The plan being worked: a :class:`~yardopt.result.Result`, a schedule
        DataFrame (one crane), a ``(schedule, trajectories)`` pair or a :class:`Plan`.
    events
        What has changed (:mod:`yardopt.day.events`); those dated after ``now`` are not
        known yet and are left out.
    now
        The time of the re-plan (s, the day's clock).
    solver
        A solver that declares re-planning (``fleet``, ``nearest``, ``fcfs``,
        ``ortools``), or ``static``: the old plan's order kept, re-timed.
    time_limit
        Wall seconds for the whole call, the merge and validation included.
    max_iterations
        The solver's iteration limit (with ``time_limit=None``: a reproducible plan).
    stability
        Seconds of truck waiting each work order of the next ``horizon`` seconds is
        worth keeping on its crane (0: no price for moving them).
    slack
        Plan every open move with a due time (a train's departure) to end this many
        seconds early, so the plan keeps time in hand for breakdowns and delays still
        to come; lateness in the result is against the real times.
    checked
        Validate the whole day (and the new plan); off only for a caller that validates
        what it builds from the result (:func:`yardopt.day.simulation.simulate` checks the
        realised day).

    Returns
    -------
    Result
        The new plan of the open moves (``routes``, ``cost``: the residual's), with
        ``schedule``, ``trajectories`` and ``kpis`` of the whole day, validated; the
        message says what was kept and what changed.
    """
    started = time.perf_counter() if started is None else started
    if not (isinstance(now, int | float) and math.isfinite(now) and now >= 0):
        raise ModelError("now", f"must be a time >= 0 (s), got {now!r}")
    if stability < 0 or not math.isfinite(stability):
        raise ModelError("stability", f"must be >= 0 seconds, got {stability!r}")
    day = apply_events(instance, events, now)
    old = Plan.of(plan)
    if slack < 0 or not math.isfinite(slack):
        raise ModelError("slack", f"must be >= 0 seconds, got {slack!r}")
    rest = residual(day, old, stability=stability, horizon=horizon, slack=slack)
    solve_args = {"seed": seed, "max_iterations": max_iterations, "options": options,
                  "callbacks": callbacks}  # fmt: skip
    result = _plan_rest(rest, solver, time_limit, started, checked, objective, solve_args)
    timeline, paths = merge(day, old, rest, result)
    if checked:
        check_day(day, timeline, paths)
    figures = kpis(timeline)
    changed = 0
    if result is not None and result.kpis:
        changed = int(result.kpis.get("reassigned_moves", 0))
    figures["reassigned_moves"] = changed
    kept = len(rest.frozen)
    message = (
        f"re-planned at {now:g} s: {kept} moves kept, "
        f"{0 if rest.instance is None else rest.instance.n_moves} planned again "
        f"({len(rest.new_moves)} new), {changed} of {len(rest.work_orders)} work orders of "
        f"the next {horizon:g} s moved to another crane"
    )
    if day.later:
        message += f"; {day.later} events after {now:g} s not yet applied"
    notes = "; ".join(day.notes)
    if notes:
        message += f"; {notes}"
    if result is None:
        from yardopt.objectives import Cost

        result = Result(solver=solver, problem=instance.name, routes=(), cost=Cost(()),
                        status="optimal", message="nothing left to plan")  # fmt: skip
    return replace(
        result.in_seconds(),
        schedule=timeline,
        trajectories=paths,
        kpis=figures,
        message=f"{message}; {result.message}" if result.message else message,
        runtime=time.perf_counter() - started,
    )


def check_day(day: DayState, timeline: pd.DataFrame, paths: pd.DataFrame | None) -> None:
    """Validate a whole day against the day as it stands, outages included.

    Raises
    ------
    SolverError
        Naming the first broken rule (a bug, not a user error).
    """
    from yardopt.timing.validate import schedule_problems

    problems = schedule_problems(day.instance, timeline, trajectories=paths, outages=day.outages)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise SolverError(f"the re-planned day is invalid: {problems[0]}{more}")


def _plan_rest(
    rest: Residual,
    solver: str,
    time_limit: float | None,
    started: float,
    checked: bool,
    objective: str | None,
    solve_args: Mapping[str, Any],
) -> Result | None:
    import yardopt
    from yardopt.sources import YardSource

    if rest.instance is None:
        return None
    # the whole day is validated after the merge (check_day), the residual alone not
    source = YardSource(rest.instance, checked=False)
    # the price of moved work orders only where there are work orders to keep
    chosen = objective or (DEFAULT_OBJECTIVE if rest.instance.work_orders else "terminal")
    if solver == "static":
        return _static(source, rest, chosen)
    limit = None
    if time_limit is not None:
        share = 1.0 if checked else 0.2  # merging alone, without the validation
        reserve = share * MERGE_SECONDS_PER_MOVE * (rest.instance.n_moves + len(rest.frozen))
        limit = max(0.01, time_limit - reserve - (time.perf_counter() - started))
    solver_cls = yardopt.available_solvers().get(solver)
    warm = rest.warm_start if solver_cls is None or solver_cls.capabilities.warm_start else None
    args = dict(solve_args)
    if solver_cls is not None and _takes(solver_cls, "warm_order", "keep_warm_start"):
        # search from the plan being worked, with its dispatch order (who yields): a
        # start built afresh may win on lateness and lose truck waiting that a search
        # of a second cannot win back (measured: a crane down for 30 min on a day of
        # 2,003 moves, 500 open: truck waiting 388,596 s from the best start, 134,186 s
        # from the old plan, both with no train late; benchmarks/replan.py)
        args["options"] = {"warm_order": rest.order, "keep_warm_start": True,
                           **(args.get("options") or {})}  # fmt: skip
    return yardopt.solve(source, solver, time_limit=limit, objective=chosen, warm_start=warm,
                         **args)  # fmt: skip


def _takes(solver_cls: Any, *names: str) -> bool:
    """Whether a solver's constructor takes these options."""
    import inspect

    parameters = inspect.signature(solver_cls.__init__).parameters
    return all(name in parameters for name in names)


def _static(source: Any, rest: Residual, objective: str) -> Result:
    """The old plan's order, re-timed from ``now`` (the crane waits where it waits)."""
    from yardopt.objectives import objective as resolve

    problem = source.problem(resolve(objective))
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    routes = tuple(tuple(index[m] for m in route) for route in rest.warm_start)
    order: tuple[int, ...] | None = tuple(index[m] for m in rest.order)
    try:
        cost = problem.objective_value(routes, order)
    except ScheduleError:
        order = None
        cost = problem.objective_value(routes)
    result = Result(
        solver="static",
        problem=problem.name,
        routes=routes,
        cost=cost,
        status="feasible",
        message="the old plan's order, re-timed",
        unit=problem.unit,
        move_ids=problem.move_ids,
        crane_ids=problem.crane_ids,
        order=order if problem.rails is not None else None,
    )
    return source.attach(problem, result)


__all__ = ["Plan", "Residual", "check_day", "merge", "read_plan", "replan", "residual"]
