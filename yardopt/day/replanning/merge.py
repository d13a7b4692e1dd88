"""The whole day again: the frozen rows and the new plan's, judged as the day now knows
them, and each crane's trajectory, the old one up to its cut and the new one after."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from yardopt.day.events import DayState
from yardopt.day.replanning.residual import Residual
from yardopt.io.schedule import Plan
from yardopt.model import Crane, Instance
from yardopt.objectives import truck_waits
from yardopt.result import Result
from yardopt.timing.evaluate import SCHEDULE_COLUMNS, planner_columns


def merge(
    day: DayState, plan: Plan, rest: Residual, result: Result | None
) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The whole day: the frozen rows, then the new plan's (and the trajectories)."""
    frames = [day_columns(day.instance, rest.frozen)]
    if result is not None and result.schedule is not None:
        new = result.schedule.copy()
        done = rest.frozen.groupby("crane").size() if len(rest.frozen) else pd.Series(dtype=int)
        new["seq"] = new["seq"] + new["crane"].map(lambda c: int(done.get(c, 0)))
        _book_lead(new, rest.lead)
        # due times and lateness as the day has them (a re-plan may plan to finish early)
        frames.append(day_columns(day.instance, new))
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


def day_columns(instance: Instance, rows: pd.DataFrame) -> pd.DataFrame:
    """Rows done under earlier knowledge, with release, due, truck waiting and lateness
    as the day now knows them."""
    out = rows.copy()
    if not len(out):
        return out
    index = {m.id: i for i, m in enumerate(instance.moves)}
    where = [index[str(m)] for m in out["move"].to_numpy(object)]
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
    """Each crane's trajectory: the old one up to its cut (a move under way to its end),
    the new plan's from there (or standing where it is, with nothing left to plan)."""
    assert plan.trajectories is not None
    new = result.trajectories if result is not None else None
    pieces = []
    for crane in day.instance.cranes:
        before = plan.trajectories[plan.trajectories["crane"].astype(str) == crane.id]
        mine = rest.frozen[rest.frozen["crane"] == crane.id]
        last = mine.sort_values("seq").iloc[-1] if len(mine) else None
        cut = rest.cut[crane.id]
        if last is not None and crane.id in rest.delayed:  # its move runs late
            pieces += _path_to_end(before, crane, last)
            if float(last["end"]) < day.now - 1e-9:  # ended late: standing at the drop
                pieces.append(_standing(crane, [day.now], float(last["drop_x"])))
        elif last is not None and float(last["end"]) > day.now + 1e-9:  # a move under way
            pieces += _path_to_end(before, crane, last)
        elif cut < day.now - 1e-9:  # out of service since the cut: standing since then
            pieces += _path_to_stop(before, crane, cut, day.now, rest.positions[crane.id])
        else:
            pieces += _path_to_now(before, crane, day.now, rest)
        if new is not None:
            # the new path from the cut (the hold's own path in between is the new plan's),
            # and never before now (a crane stopped before now stands until then)
            since = max(cut, day.now)
            after = new[new["crane"].astype(str) == crane.id]
            at_cut = (after["t"] - since).abs() <= 1e-9
            marks = after["move"].fillna("").astype(str) != ""  # a move picked at the cut
            pieces.append(after[(after["t"] > since + 1e-9) | (at_cut & marks)])
        else:  # nothing left to plan: the crane stays where it is
            x = rest.positions[crane.id]
            if last is not None and float(last["end"]) > day.now:  # where it puts the box
                x = float(last["drop_x"])
            pieces.append(_standing(crane, [cut], x))
    out = pd.concat([p for p in pieces if len(p)], ignore_index=True)
    out["move"] = out["move"].fillna("").astype(str).replace("nan", "")
    return out[["crane", "t", "x", "move"]]


def _path_to_end(before: pd.DataFrame, crane: Crane, last: pd.Series) -> list[pd.DataFrame]:
    """A crane in a move at ``now``: its old path up to the pick, then the drop."""
    head = before[before["t"] <= float(last["pick"]) + 1e-9]
    tail = pd.DataFrame(
        {"crane": [crane.id], "t": [float(last["end"])], "x": [float(last["drop_x"])],
         "move": [str(last["move"])]}
    )  # fmt: skip
    return [head, tail]


def _path_to_stop(
    before: pd.DataFrame, crane: Crane, stopped: float, now: float, x: float
) -> list[pd.DataFrame]:
    """A crane out of service since ``stopped``: its old path up to then, then standing
    at ``x`` until ``now`` (what the old plan had it do in between did not happen)."""
    head = before[before["t"] <= stopped + 1e-9]  # with the end of a move finished then
    times = [stopped, now] if not len(head) or head["t"].iloc[-1] < stopped - 1e-9 else [now]
    return [head, _standing(crane, times, x)]


def _path_to_now(
    before: pd.DataFrame, crane: Crane, now: float, rest: Residual
) -> list[pd.DataFrame]:
    """A crane free at ``now``: its old path up to and with ``now``. A move that ends at
    ``now`` keeps its end point; one the old plan picks at ``now`` is the new plan's (its
    pick point goes)."""
    done = set(rest.frozen["move"].astype(str).to_numpy(object)) if len(rest.frozen) else set()
    at_now = (before["t"] - now).abs() <= 1e-9
    marked = before["move"].fillna("").astype(str)
    keep = (before["t"] < now - 1e-9) | (at_now & ((marked == "") | marked.isin(done)))
    head = before[keep]
    if len(head) and float(head["t"].iloc[-1]) >= now - 1e-9:
        return [head]
    t, x = before["t"].to_numpy(float), before["x"].to_numpy(float)
    x_now = float(np.interp(now, t, x)) if len(t) else rest.positions[crane.id]
    return [head, _standing(crane, [now], x_now)]


def _standing(crane: Crane, times: list[float], x: float) -> pd.DataFrame:
    """Trajectory points of a crane standing at ``x`` at ``times`` (no move marked)."""
    n = len(times)
    return pd.DataFrame({"crane": [crane.id] * n, "t": times, "x": [x] * n, "move": [""] * n})


__all__ = ["day_columns", "merge"]
