"""The residual day: the plan split at ``now`` into what stays and what is planned again.

:func:`residual` checks the plan against the day as it stands (its moves, delays and
outages), finds where every crane stands at ``now`` and what it is still busy with (a
:class:`~yardopt.model.Hold`), and builds the rest of the day as an ordinary
:class:`~yardopt.model.Instance` of the open moves, with the old plan's order over them
as the warm start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from yardopt.day.events import DayState
from yardopt.day.replanning.plan_check import picked_after_release
from yardopt.errors import ModelError
from yardopt.io.schedule import Plan
from yardopt.model import Crane, Hold, Instance, Move
from yardopt.timing.problem import TIME_UNIT, instance_rails, to_units

#: A crane's empty travel under way: began, arrives, pick position, travel booked earlier.
Leg = tuple[float, float, tuple[float, float, float], float]
#: Where a crane stands at ``now``: its residual start (where its next empty travel
#: leaves from), its hold, the time from which the new plan's path replaces the old one
#: and the empty travel done toward a pick it has not reached.
Standing = tuple[tuple[float, float, float], Hold, float, float]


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
    delayed
        Per crane whose last kept move runs late by a delay this re-plan applies, when
        the old plan had that move end (the old plan's path after it did not happen).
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
    delayed: Mapping[str, float] = field(default_factory=dict)


def residual(
    day: DayState,
    plan: Plan,
    *,
    stability: float = 300.0,
    horizon: float = 3600.0,
    slack: float = 0.0,
) -> Residual:
    """Split ``plan`` at ``day.now`` into what stays and what is planned again.

    Parameters
    ----------
    stability
        Seconds of truck waiting a work order of the horizon is worth keeping on its
        crane (the residual's ``reassign_cost``; 0: no work orders kept).
    horizon
        Seconds after ``now`` whose picks are work orders.
    slack
        Seconds each open move with a due time is planned to end early.

    Raises
    ------
    ModelError
        If the plan does not fit the day (an unknown move, a cancelled move already
        picked, a delay reported after the crane has gone on).
    """
    inst, now = day.instance, day.now
    stops = stopped_by_outages(day, plan)
    schedule, started, delayed = _plan_against_day(day, plan, stops)
    _check_outages(day, started)
    frozen_ids = set(started["move"].to_numpy(object))
    cranes, cut, positions, lead = _cranes_at_now(day, plan, started, frozen_ids, stops, delayed)
    open_moves = _open_moves(inst, started, frozen_ids, now, slack)
    old = schedule[~schedule["move"].isin(frozen_ids)]
    old = old[old["move"].isin({m.id for m in open_moves})]
    soon = old[(old["pick"] >= now - 1e-9) & (old["pick"] <= now + horizon)]
    work_orders = tuple(
        zip(soon["move"].to_numpy(object), soon["crane"].to_numpy(object), strict=True)
    )
    if not open_moves:
        return Residual(None, started, (), (), cut, positions, (), (), lead, delayed)
    rest = replace(
        inst,
        cranes=tuple(cranes),
        moves=tuple(open_moves),
        work_orders=work_orders if stability > 0 else (),
        reassign_cost=float(stability),
    )
    warm, order, new_moves = _warm_start(rest, old, positions)
    return Residual(rest, started, warm, order, cut, positions, new_moves, work_orders, lead,
                    delayed)  # fmt: skip


# ---------------------------------------------------------------- the plan against the day


def _plan_against_day(
    day: DayState, plan: Plan, stops: Mapping[str, float]
) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, float]]:
    """The plan's rows of the day's moves and of those picked before ``now``, and the
    picked ones with the reported delays applied, each checked against the day."""
    inst, now = day.instance, day.now
    schedule = plan.schedule.copy()
    schedule["move"] = schedule["move"].astype(str)
    schedule["crane"] = schedule["crane"].astype(str)
    unknown = sorted(set(schedule["crane"].to_numpy(object)) - {c.id for c in inst.cranes})
    if unknown:
        raise ModelError("plan", f"crane {unknown[0]} is not in the day")
    moves = {m.id for m in inst.moves}
    started = _not_since(schedule[schedule["pick"] < now - 1e-9], stops)
    for move_id in started["move"].to_numpy(object):
        if move_id not in moves:
            why = "cancelled" if move_id in day.cancelled else "not in the day"
            raise ModelError("plan", f"move {move_id} was picked before {now:g} s but is {why}")
    schedule = schedule[schedule["move"].isin(moves) | schedule["move"].isin(started["move"])]
    started, delayed = _delayed(started, day.delays, day.delay_sources)
    frozen_ids = set(started["move"].to_numpy(object))
    for move_id in day.delays:
        if move_id not in frozen_ids:
            raise ModelError("events", f"move {move_id} is reported delayed but has not started",
                             day.delay_sources.get(move_id))  # fmt: skip
    picked_after_release(day, started)
    return schedule, started, delayed


def stopped_by_outages(day: DayState, plan: Plan) -> dict[str, float]:
    """Per crane, when an outage the old plan did not know stopped it: the earliest
    outage begun before ``now`` in which the old plan still has the crane pick or travel
    (an outage is often learnt, or re-planned, seconds or minutes after it began). An
    outage the old plan already keeps to is not in it."""
    now, schedule, paths = day.now, plan.schedule, plan.trajectories
    out: dict[str, float] = {}
    for k, a, b in day.outages:
        if a >= now - 1e-9:
            continue
        rows = schedule[schedule["crane"].astype(str) == k]
        pick, end = rows["pick"].to_numpy(float), rows["end"].to_numpy(float)
        until = min(b, now)
        under_way = end[(pick < a - 1e-9) & (end > a)]
        stop = max(a, float(under_way.max())) if len(under_way) else a
        works = bool(((pick >= a - 1e-9) & (pick < until - 1e-9)).any())
        if paths is not None and stop < until:
            mine = paths[paths["crane"].astype(str) == k]
            t, x = mine["t"].to_numpy(float), mine["x"].to_numpy(float)
            inside = np.concatenate([[stop, until], t[(t > stop) & (t < until)]])
            if len(t):
                works = works or bool(np.ptp(np.interp(inside, t, x)) > 1e-6)
        elif paths is None:  # one crane, no path: any way to a pick through the outage
            # (the validator, without a path either, cannot tell standing from travel)
            start = rows["start"].to_numpy(float)
            works = works or bool(((start < until - 1e-9) & (pick > stop + 1e-9)).any())
        if works:
            out[k] = min(out.get(k, math.inf), a)
    return out


def _not_since(started: pd.DataFrame, stopped: Mapping[str, float]) -> pd.DataFrame:
    """The rows picked before ``now`` that were picked at all: a crane an outage
    stopped at ``a`` (:func:`stopped_by_outages`) picked nothing from then on, whatever
    the old plan said, so its rows picked since are open again."""
    keep = np.ones(len(started), dtype=bool)
    crane = started["crane"].astype(str).to_numpy()
    pick = started["pick"].to_numpy(float)
    for k, a in stopped.items():
        keep &= ~((crane == k) & (pick >= a - 1e-9))
    return started[keep].copy()


def _delayed(
    started: pd.DataFrame, delays: Mapping[str, float], sources: Mapping[str, str]
) -> tuple[pd.DataFrame, dict[str, float]]:
    """The started rows with the reported delays applied: each move ends (and drops)
    later by its delay less what the plan already holds of it (column ``delay``); an
    error names the delay's event (``sources``). Also, per crane whose move this
    lengthens (its last: a crane gone on is refused), when the move ended before."""
    delayed: dict[str, float] = {}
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
                sources.get(move_id),
            )
        delayed[str(crane)] = float(out.at[i, "end"])
        for column in ("drop", "end"):  # a stuck twistlock: handling, not travel
            out.at[i, column] = float(out.at[i, column]) + extra
        out.at[i, "delay"] = float(total)
    return out, delayed


def _check_outages(day: DayState, started: pd.DataFrame) -> None:
    """An outage must have begun by ``now`` (re-plan when it begins); what the old plan
    had the crane pick since it began is open again (:func:`_not_since`)."""
    now = day.now
    for k, a, _ in day.outages:
        if a > now:
            raise ModelError(
                "events",
                f"crane {k} is out of service from {a:g} s, after {now:g} s: re-plan when it "
                "begins (yardopt replan --now)",
            )


# ---------------------------------------------------------------- the cranes at now


def _cranes_at_now(
    day: DayState,
    plan: Plan,
    started: pd.DataFrame,
    frozen_ids: set[str],
    stops: Mapping[str, float],
    delayed: Mapping[str, float],
) -> tuple[list[Crane], dict[str, float], dict[str, float], dict[str, float]]:
    """Every crane as the residual has it (starting where it stands, holding what it is
    busy with), and per crane the cut, its gantry position and its lead travel (see
    :class:`Residual`)."""
    inst, now = day.instance, day.now
    by_crane = {c: rows.sort_values("seq") for c, rows in started.groupby("crane")}
    unstarted = plan.schedule[~plan.schedule["move"].astype(str).isin(frozen_ids)]
    cranes, cut, positions, lead = [], {}, {}, {}
    for crane in inst.cranes:
        rows = by_crane.get(crane.id)
        last = rows.iloc[-1] if rows is not None and len(rows) else None
        out_until = max(
            (b for k, a, b in day.outages if k == crane.id and a <= now < b), default=now
        )
        stopped = stops.get(crane.id, now)
        if last is not None:  # a move picked before the outage is finished first
            stopped = max(stopped, float(last["end"]))
        if crane.id in delayed and last is not None:  # its move runs late: reported now
            start, hold, cut[crane.id], lead[crane.id] = _held_late(
                crane, now, last, delayed[crane.id], out_until, plan.trajectories
            )
        elif stopped < now - 1e-9:  # stopped by an outage the old plan did not know
            start, hold, cut[crane.id], lead[crane.id] = _stopped(
                crane, now, stopped, last, unstarted, out_until, plan.trajectories
            )
        else:
            leg = _leg_at(unstarted, crane.id, now)
            start, hold, cut[crane.id], lead[crane.id] = _crane_at(
                crane, now, last, leg, out_until, plan.trajectories
            )
        positions[crane.id] = hold.x
        cranes.append(replace(crane, start=start, hold=_on_grid(hold)))
    return cranes, cut, positions, lead


def _crane_at(
    crane: Crane,
    now: float,
    last: pd.Series | None,
    leg: Leg | None,
    out_until: float,
    trajectories: pd.DataFrame | None,
) -> Standing:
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


def _held_late(
    crane: Crane,
    now: float,
    last: pd.Series,
    old_end: float,
    out_until: float,
    trajectories: pd.DataFrame | None,
) -> Standing:
    """A crane whose last move runs late (a stuck twistlock, reported by this
    re-plan): it is where the old plan had it by the old end at the latest (at the
    drop, lowering), and stays there until the move's new end; if that has passed,
    it stands at the drop since, free now. What the old plan had it do after the old
    end did not happen."""
    start = (float(last["drop_x"]), float(last["drop_y"]), float(last["drop_z"]))
    end = float(last["end"])
    if end <= now + 1e-9:
        return start, _stands(now, start[0], out_until), now, 0.0
    x_now = _gantry_at(trajectories, crane.id, min(now, old_end), last, start[0])
    low = min(float(last["pick_x"]), start[0], x_now)
    high = max(float(last["pick_x"]), start[0], x_now)
    return start, Hold(now, max(end, out_until), x_now, start[0], end, low, high), end, 0.0


def _stopped(
    crane: Crane,
    now: float,
    stopped: float,
    last: pd.Series | None,
    unstarted: pd.DataFrame,
    out_until: float,
    trajectories: pd.DataFrame | None,
) -> Standing:
    """A crane out of service since ``stopped`` (before ``now``): it stands where the old
    plan had it then, not where the old plan went on to take it, so the cut (from which
    the new plan's path replaces the old) is ``stopped``. The travel it did toward a
    pick before it stopped is booked on its next move."""
    start = crane.start if last is None else (
        float(last["drop_x"]), float(last["drop_y"]), float(last["drop_z"])
    )  # fmt: skip
    leg = _leg_at(unstarted, crane.id, stopped)
    travelled, fallback = 0.0, start[0]
    if leg is not None:
        began, arrives, target, booked = leg
        share = min(max((stopped - began) / max(arrives - began, 1e-9), 0.0), 1.0)
        fallback = start[0] + (target[0] - start[0]) * share
        travelled = min(stopped, arrives) - began + booked
    x = _gantry_at(trajectories, crane.id, stopped, None, fallback)
    return (x, start[1], start[2]), _stands(now, x, out_until), stopped, travelled


def _stands(now: float, x: float, out_until: float) -> Hold:
    """A crane standing at ``x``: free at ``now``, or out of service until ``out_until``."""
    return Hold(now, out_until, x, x, now, x, x) if out_until > now else Hold.free(now, x)


def _on_grid(hold: Hold) -> Hold:
    """The hold with its ends rounded up to the solvers' time unit, as they see it (a
    crane is never free earlier than it is)."""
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


# ---------------------------------------------------------------- the open moves


def _open_moves(
    instance: Instance, started: pd.DataFrame, frozen_ids: set[str], now: float, slack: float
) -> list[Move]:
    """The moves not picked before ``now``: one waiting for a box still on a spreader
    (a slot emptied by a move under way) not before that move ends; each due ``slack``
    seconds early."""
    ends = dict(zip(started["move"].to_numpy(object), started["end"].to_numpy(float), strict=True))
    waits: dict[str, float] = {}
    for first, second in instance.precedences:
        before, after = instance.moves[first].id, instance.moves[second].id
        if before in ends and after not in frozen_ids and ends[before] > now:
            waits[after] = max(waits.get(after, 0.0), ends[before])
    open_moves = [
        replace(m, not_before=max(waits[m.id], m.not_before or 0.0)) if m.id in waits else m
        for m in instance.moves
        if m.id not in frozen_ids
    ]
    if slack > 0:
        open_moves = [_early(instance, m, slack) for m in open_moves]
    return open_moves


def _early(instance: Instance, move: Move, slack: float) -> Move:
    """The move due ``slack`` seconds before its due time or its train's departure (but
    not before it can start): the plan keeps that much time in hand for what the day
    may still bring; the whole day is judged on the real times."""
    release, due = instance.window(instance.move_index(move.id))
    if due is None:
        return move
    release = max(release, move.not_before or 0.0)
    return replace(move, due=max(due - slack, release))


# ---------------------------------------------------------------- the warm start


def _warm_start(
    rest: Instance, old: pd.DataFrame, positions: Mapping[str, float]
) -> tuple[tuple[tuple[str, ...], ...], tuple[str, ...], tuple[str, ...]]:
    """The old plan over the open moves (``old``: its rows of them): per crane its
    order, the dispatch order, and the new moves (each appended on the nearest crane
    that may do it)."""
    warm = {
        c.id: old[old["crane"] == c.id].sort_values("seq")["move"].tolist() for c in rest.cranes
    }
    order = old.sort_values(["pick", "crane"])["move"].tolist()
    planned = set(old["move"].to_numpy(object))
    new_moves = tuple(m.id for m in rest.moves if m.id not in planned)
    for move_id in new_moves:
        crane_id = _crane_for(rest, rest.move_index(move_id), positions)
        warm[crane_id].append(move_id)
        order.append(move_id)
    return tuple(tuple(warm[c.id]) for c in rest.cranes), tuple(order), new_moves


def _crane_for(instance: Instance, i: int, positions: Mapping[str, float]) -> str:
    """The crane a new move goes to in the warm start: the nearest that may do it."""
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


__all__ = ["Leg", "Residual", "residual"]
