"""Schedule files: the schedule CSV ``yardopt solve --out`` writes, the cranes'
trajectories beside it, and the plan they make together.

A schedule CSV has one row a move (the columns of
:data:`yardopt.timing.evaluate.SCHEDULE_COLUMNS`); with several cranes on the rails
their gantry paths (``crane, t, x, move``) go to ``<stem>.trajectories.csv`` beside it
(:func:`trajectory_path`). ``.json`` holds the whole result instead. Reading a file that
is not one raises a :class:`~yardopt.errors.ModelError` naming the file (and the column).
"""

from __future__ import annotations

import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write, regular_file
from yardopt.result import Result

#: The columns a plan needs (a schedule written by ``yardopt solve --out`` has them).
PLAN_COLUMNS = (
    "crane", "seq", "move", "start", "pick", "drop", "end",
    "pick_x", "pick_y", "pick_z", "drop_x", "drop_y", "drop_z",
)  # fmt: skip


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


def trajectory_path(schedule: str | Path) -> Path:
    """Where a schedule CSV's trajectories are: ``plan.csv`` -> ``plan.trajectories.csv``."""
    path = Path(schedule)
    return path.with_name(path.stem + ".trajectories.csv")


def read_schedule(path: str | Path, columns: Sequence[str] = ()) -> pd.DataFrame:
    """A schedule CSV, ``move`` and ``crane`` as text, a cell empty only where it is
    blank (a move named ``NA`` stays ``NA``).

    Parameters
    ----------
    columns
        The columns it must have (:data:`PLAN_COLUMNS` for a plan to re-plan from);
        none for a schedule to check, whose validator names what it lacks.

    Raises
    ------
    ModelError
        If the file is missing or not a CSV file, or lacks one of ``columns``.
    """
    schedule = _read_csv(path, na_values=[""])
    missing = [c for c in columns if c not in schedule]
    if missing:
        raise ModelError(
            missing[0], "column missing (a schedule from yardopt solve --out)", str(path)
        )
    for column in ("move", "crane"):
        if column in schedule:
            schedule[column] = schedule[column].astype(str)
    return schedule


def read_trajectories(path: str | Path) -> pd.DataFrame:
    """A trajectories CSV (``crane, t, x, move``; ``move`` empty where the gantry does
    not pick or drop), ``move`` and ``crane`` as text.

    Raises
    ------
    ModelError
        If the file is missing or not a CSV file.
    """
    trajectories = _read_csv(path, na_values=[])
    if "move" in trajectories:
        trajectories["move"] = trajectories["move"].astype(str).replace("nan", "")
    if "crane" in trajectories:
        trajectories["crane"] = trajectories["crane"].astype(str)
    return trajectories


def read_plan(path: str | Path) -> Plan:
    """A schedule CSV written by ``yardopt solve --out`` (and its ``.trajectories.csv``).

    Raises
    ------
    ModelError
        If a file is missing or not a CSV file, or the schedule lacks a column of
        :data:`PLAN_COLUMNS` (naming the file and the column).
    """
    schedule = read_schedule(path, PLAN_COLUMNS)
    beside = trajectory_path(path)
    trajectories = read_trajectories(beside) if beside.is_file() else None
    return Plan(schedule, trajectories)


def write_schedule(path: str | Path, result: Result) -> None:
    """Write a result's plan by the file's suffix: ``.csv`` the schedule (with several
    cranes their trajectories beside it, :func:`trajectory_path`), ``.json`` the whole
    result (:meth:`~yardopt.result.Result.to_dict`). Each file is written atomically.

    Raises
    ------
    ModelError
        If the result has no schedule, or the suffix is neither ``.csv`` nor ``.json``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if result.schedule is None:
        raise ModelError("", "this problem has no schedule to write", str(path))
    if suffix == ".json":
        atomic_write(path, json.dumps(result.to_dict(), indent=1, default=str))
    elif suffix == ".csv":
        atomic_write(path, _csv_text(result.schedule))
        if result.trajectories is not None:  # several cranes: their gantry paths beside it
            atomic_write(trajectory_path(path), _csv_text(result.trajectories))
    else:
        raise ModelError("", f"unknown file type {suffix or '(none)'!r} (.csv or .json)", str(path))


def _csv_text(frame: pd.DataFrame) -> str:
    buffer = io.StringIO()
    frame.to_csv(buffer, index=False)
    return buffer.getvalue()


def _read_csv(path: str | Path, *, na_values: list[str]) -> pd.DataFrame:
    path = regular_file(path)
    try:
        return pd.read_csv(path, keep_default_na=False, na_values=na_values)
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ModelError("", f"not a readable CSV file: {err}".splitlines()[0], str(path)) from None


__all__ = [
    "PLAN_COLUMNS",
    "Plan",
    "read_plan",
    "read_schedule",
    "read_trajectories",
    "trajectory_path",
    "write_schedule",
]
