"""What the API answers: a stored plan as JSON, each crane's work orders, the
trajectories of a time window, the late trains. Numbers stay numbers (seconds of the
day); each time has its clock-time twin for people."""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from yardopt.model import Instance, clock
from yardopt.service.store import StoredPlan


def clock_text(start: dt.datetime | None, seconds: float) -> str:
    """A time of the day for people: the date-time from the day's start (ISO), else
    ``HH:MM:SS`` from 0."""
    if seconds is None or (isinstance(seconds, float) and math.isnan(seconds)):
        return ""
    if start is None:
        return clock.text(float(seconds))
    return clock.at(start, float(seconds)).isoformat(timespec="seconds")


def _number(value: Any) -> float | None:
    if value is None or pd.isna(value):
        return None
    return float(value)


def _text(value: Any) -> str | None:
    if value is None or (not isinstance(value, str) and pd.isna(value)) or value == "":
        return None
    return str(value)


def late_trains(plan: StoredPlan, start: dt.datetime | None) -> list[dict[str, Any]]:
    """The trains whose last box ends after their departure (a move's ``due``), latest
    first."""
    rows = plan.schedule
    with_train = rows[rows["train"].notna() & (rows["train"].astype(str) != "")]
    out = []
    for train, mine in with_train.groupby(with_train["train"].astype(str), sort=False):
        dues = mine["due"].dropna()
        if dues.empty:
            continue
        finish, due = float(mine["end"].max()), float(dues.min())
        if finish > due + 1e-6:
            out.append({"train": train, "due": due, "due_clock": clock_text(start, due),
                        "finish": finish, "finish_clock": clock_text(start, finish),
                        "late_s": finish - due})  # fmt: skip
    return sorted(out, key=lambda r: -r["late_s"])


def status(row: Any, now: float, done: Mapping[str, tuple[str, float]]) -> str:
    """``done`` (reported, or ended by ``now`` in the plan), ``under_way`` (picked by
    ``now``) or ``planned``."""
    if row.move in done:
        return "done"
    if row.pick < now - 1e-9:
        return "under_way" if row.end > now else "done"
    return "planned"


def plan_json(
    plan: StoredPlan, instance: Instance, done: Mapping[str, tuple[str, float]]
) -> dict[str, Any]:
    """A committed plan as ``GET /api/plan`` answers it (docs/service.md)."""
    start = instance.start
    rows = plan.schedule.sort_values(["crane", "seq"])
    moves = []
    for row in rows.itertuples(index=False):
        moves.append({
            "move": str(row.move), "crane": str(row.crane), "seq": int(row.seq),
            "container": str(row.container), "from": str(row.origin),
            "to": str(row.destination),
            "pick": float(row.pick), "pick_clock": clock_text(start, row.pick),
            "end": float(row.end), "end_clock": clock_text(start, row.end),
            "release": _number(row.release), "due": _number(row.due),
            "truck": _text(row.truck), "train": _text(row.train),
            "late_s": float(row.lateness) if pd.notna(row.lateness) else 0.0,
            "truck_wait_s": _number(row.truck_wait),
            "status": status(row, plan.now, done), "reported_done": str(row.move) in done,
        })  # fmt: skip
    return {
        "version": plan.version,
        "now": plan.now,
        "now_clock": clock_text(start, plan.now),
        "made_at": dt.datetime.fromtimestamp(plan.made_at, dt.UTC).isoformat(timespec="seconds"),
        "solver": plan.solver,
        "message": plan.message,
        "runtime": plan.runtime,
        "kpis": dict(plan.kpis),
        "cranes": [c.id for c in instance.cranes],
        "late_trains": late_trains(plan, start),
        "moves": moves,
    }


def work_orders_json(
    plan: StoredPlan,
    instance: Instance,
    crane: str,
    done: Mapping[str, tuple[str, float]],
    now: float,
    count: int,
) -> list[dict[str, Any]]:
    """Crane ``crane``'s next ``count`` jobs: those not reported done and not finished
    by ``now`` in the plan, in its order (the report's work orders, as numbers and
    clock times)."""
    start = instance.start
    tracks = {t.id: t.track for t in instance.terminal.trains}
    rows = plan.schedule[plan.schedule["crane"].astype(str) == crane].sort_values("seq")
    out: list[dict[str, Any]] = []
    for row in rows.itertuples(index=False):
        move_id = str(row.move)
        if move_id in done or float(row.end) <= now:
            continue
        train = _text(row.train)
        out.append({
            "#": int(row.seq) + 1, "move": move_id, "container": str(row.container),
            "from": str(row.origin), "to": str(row.destination),
            "start": float(row.pick), "start_clock": clock_text(start, row.pick),
            "end": float(row.end), "end_clock": clock_text(start, row.end),
            "truck": _text(row.truck), "track": tracks.get(train) if train else None,
            "truck_wait_s": _number(row.truck_wait),
            "late_s": float(row.lateness) if pd.notna(row.lateness) else 0.0,
            "status": "under_way" if float(row.pick) < now else "planned",
        })  # fmt: skip
        if len(out) >= count:
            break
    return out


def trajectories_json(plan: StoredPlan, since: float, until: float) -> dict[str, Any]:
    """Each crane's gantry position over ``[since, until]`` (the points inside, and the
    one before and after so that lines reach the window's edges)."""
    cranes: dict[str, dict[str, list[float]]] = {}
    paths = plan.trajectories
    if paths is None or paths.empty:
        return {"version": plan.version, "cranes": _one_crane_path(plan, since, until)}
    for crane, rows in paths.groupby(paths["crane"].astype(str), sort=False):
        t = rows["t"].to_numpy(float)
        x = rows["x"].to_numpy(float)
        order = np.argsort(t, kind="stable")
        t, x = t[order], x[order]
        lo = max(int(np.searchsorted(t, since, "left")) - 1, 0)
        hi = min(int(np.searchsorted(t, until, "right")) + 1, len(t))
        cranes[crane] = {"t": t[lo:hi].tolist(), "x": x[lo:hi].tolist()}
    return {"version": plan.version, "cranes": cranes}


def _one_crane_path(plan: StoredPlan, since: float, until: float) -> dict[str, Any]:
    """A lone crane's path from its schedule (one crane has no trajectories table):
    from where it starts to the pick, then to the drop, standing there until the move
    ends and the next begins, move after move."""
    out: dict[str, dict[str, list[float]]] = {}
    rows = plan.schedule
    for crane, mine in rows.groupby(rows["crane"].astype(str), sort=False):
        mine = mine.sort_values("seq")
        mine = mine[(mine["end"] >= since) & (mine["start"] <= until)]
        t: list[float] = []
        x: list[float] = []
        for r in mine.itertuples(index=False):
            t += [float(r.start), float(r.arrive), float(r.pick), float(r.drop), float(r.end)]
            x += [float(r.from_x), float(r.pick_x), float(r.pick_x), float(r.drop_x),
                  float(r.drop_x)]  # fmt: skip
        out[crane] = {"t": t, "x": x}
    return out


__all__ = ["clock_text", "late_trains", "plan_json", "status", "trajectories_json",
           "work_orders_json"]  # fmt: skip
