"""Schedule files: the schedule CSV ``yardopt solve --out`` writes, the cranes'
trajectories beside it, and the plan they make together.

A schedule CSV has one row a move (the columns of
:data:`yardopt.timing.evaluate.SCHEDULE_COLUMNS`); with several cranes on the rails
their gantry paths (``crane, t, x, move``) go to ``<stem>.trajectories.csv`` beside it
(:func:`trajectory_path`). ``.json`` holds the whole result instead.

Both files end in a ``plan_id`` column (:data:`PLAN_ID`), the same value in every row of
the two, a digest of the plan: the trajectories are written first and the schedule
second, each atomically, so a run stopped between the two leaves files whose ids differ,
and reading them (:func:`read_pair`, :func:`read_plan`) refuses the pair in one line
naming both files. Files without the column (written by hand) are read as they are.

Text cells are written so no spreadsheet runs them (:mod:`yardopt.io.cells`: an
apostrophe before a text beginning with ``= + - @``, a tab or a carriage return), and
reading takes the apostrophe off again. Reading a file that is not a schedule raises a
:class:`~yardopt.errors.ModelError` naming the file (and the column); a cell that is not
what its column holds, a :class:`CellError` naming the row and the column too.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write, regular_file
from yardopt.io.cells import csv_text, restore, restored_names
from yardopt.result import Result
from yardopt.timing.evaluate import SCHEDULE_COLUMNS

#: The columns a plan needs (a schedule written by ``yardopt solve --out`` has them).
PLAN_COLUMNS = (
    "crane", "seq", "move", "start", "pick", "drop", "end",
    "pick_x", "pick_y", "pick_z", "drop_x", "drop_y", "drop_z",
)  # fmt: skip
#: The schedule's columns that hold text; the others of
#: :data:`~yardopt.timing.evaluate.SCHEDULE_COLUMNS` hold numbers, and every column
#: beside them (clock times, the moves' own fields) text.
TEXT_COLUMNS = ("crane", "move", "container", "kind", "origin", "destination", "truck", "train")
#: The schedule's columns that hold numbers (blank where there is none: no due time).
NUMBER_COLUMNS = tuple(c for c in SCHEDULE_COLUMNS if c not in TEXT_COLUMNS)
#: A trajectories file's columns: ``t`` and ``x`` numbers, ``crane`` and ``move`` text.
TRAJECTORY_COLUMNS = ("crane", "t", "x", "move")
#: The column both files of a plan end in: the same digest says they belong together.
PLAN_ID = "plan_id"


class CellError(ModelError):
    """A cell that is not what its column holds (text where a number belongs, a blank
    where a value is needed): ``field`` names the row (counting the rows after the
    header from 1) and the column. The file is readable; the plan in it is not."""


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


# ---------------------------------------------------------------- reading


def read_schedule(path: str | Path, columns: Sequence[str] = ()) -> pd.DataFrame:
    """A schedule CSV: the columns of :data:`NUMBER_COLUMNS` as numbers (blank cells
    NaN), ``move`` and ``crane`` as text, every other column as text, blank where the
    cell is (a move named ``NA`` stays ``NA``); without the :data:`PLAN_ID` column.

    Parameters
    ----------
    columns
        The columns it must have, each cell filled (:data:`PLAN_COLUMNS` for a plan to
        re-plan from); none for a schedule to check, whose validator names what it
        lacks.

    Raises
    ------
    ModelError
        If the file is missing or not a CSV file, or lacks one of ``columns``.
    CellError
        If a number column holds something else than a finite number, or a cell of
        ``columns`` is blank (naming the row and the column).
    """
    return _schedule_frame(path, columns)[0]


def read_trajectories(path: str | Path) -> pd.DataFrame:
    """A trajectories CSV (``crane, t, x, move``; ``move`` empty where the gantry does
    not pick or drop): ``t`` and ``x`` finite numbers, ``move`` and ``crane`` text;
    without the :data:`PLAN_ID` column. A file with its header only gives no rows.

    Raises
    ------
    ModelError
        If the file is missing or not a CSV file, or lacks a column of
        :data:`TRAJECTORY_COLUMNS`.
    CellError
        If a ``t`` or an ``x`` is not a finite number, or a ``crane`` is blank.
    """
    return _trajectory_frame(path)[0]


def read_pair(
    path: str | Path, columns: Sequence[str] = ()
) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """A schedule CSV (:func:`read_schedule`) and the trajectories beside it, if there
    is that file (:func:`read_trajectories`), found to be written together.

    Raises
    ------
    ModelError
        As the readers, and naming both files where their :data:`PLAN_ID` differ (a
        write stopped between the two files, or one of them copied from another plan).
    """
    schedule, ours = _schedule_frame(path, columns)
    beside = trajectory_path(path)
    if not beside.is_file():
        return schedule, None
    trajectories, theirs = _trajectory_frame(beside)
    if not _same_plan(ours, theirs):
        shown = [i if i is not None else "none" for i in (ours, theirs)]
        raise ModelError(
            "",
            f"{beside} beside it belongs to another plan ({PLAN_ID} {shown[0]} and "
            f"{shown[1]}: written apart, or a write was cut off between the two): write "
            "the plan again",
            str(path),
        )
    return schedule, trajectories


def read_plan(path: str | Path) -> Plan:
    """A schedule CSV written by ``yardopt solve --out`` (and its ``.trajectories.csv``),
    each cell of :data:`PLAN_COLUMNS` filled, the two files written together.

    Raises
    ------
    ModelError
        If a file is missing or not a CSV file, has its header only, the schedule lacks
        a column of :data:`PLAN_COLUMNS`, a cell is not what its column holds (naming
        the file, the row and the column), or the two files are not of one plan.
    """
    schedule, trajectories = read_pair(path, PLAN_COLUMNS)
    if schedule.empty:
        raise ModelError("", "no moves: the file has its header only", str(path))
    if trajectories is not None and trajectories.empty:
        raise ModelError("", "no rows: the file has its header only", str(trajectory_path(path)))
    return Plan(schedule, trajectories)


#: A :data:`PLAN_ID` column without rows: the id is unknown, not absent.
_MISSING = "(no rows)"


def _same_plan(ours: str | None, theirs: str | None) -> bool:
    """Whether two files' :data:`PLAN_ID` say one plan: the same id, or no id in
    either (files written by hand); a file with rows but no id beside one with an id
    is another plan's (an older yardopt's), and a file without rows says nothing."""
    if _MISSING in (ours, theirs):
        return True
    return ours == theirs


def _schedule_frame(path: str | Path, columns: Sequence[str]) -> tuple[pd.DataFrame, str | None]:
    frame = _read_cells(path)
    missing = [c for c in columns if c not in frame]
    if missing:
        raise ModelError(
            missing[0], "column missing (a schedule from yardopt solve --out)", str(path)
        )
    frame, plan_id = _split_id(frame, path)
    for index, name in enumerate(frame.columns):
        if name in NUMBER_COLUMNS:
            typed = _numbers(frame, index, path, filled=name in columns)
        else:
            typed = _texts(frame, index, path, filled=name in columns)
            if name not in ("move", "crane"):  # a blank is no value (no truck, no train)
                typed = typed.where(typed != "", np.nan)
        frame.isetitem(index, typed)
    return frame, plan_id


def _trajectory_frame(path: str | Path) -> tuple[pd.DataFrame, str | None]:
    frame = _read_cells(path)
    missing = [c for c in TRAJECTORY_COLUMNS if c not in frame]
    if missing:
        raise ModelError(missing[0], "column missing (trajectories from yardopt solve --out)",
                         str(path))  # fmt: skip
    frame, plan_id = _split_id(frame, path)
    for index, name in enumerate(frame.columns):
        if name in ("t", "x"):
            frame.isetitem(index, _numbers(frame, index, path, filled=True))
        else:
            frame.isetitem(index, _texts(frame, index, path, filled=name == "crane"))
    return frame, plan_id


def _read_cells(path: str | Path) -> pd.DataFrame:
    """Every cell of a CSV file as text, the header's names restored
    (:func:`~yardopt.io.cells.restore`); the cells are restored by their column's type."""
    path = regular_file(path)
    try:
        with warnings.catch_warnings():
            # more cells in a row than in the header: pandas would drop them with a warning
            warnings.simplefilter("error", pd.errors.ParserWarning)
            frame = pd.read_csv(
                path, dtype=str, keep_default_na=False, na_filter=False, index_col=False
            )
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    except pd.errors.ParserWarning:
        raise ModelError("", "not a readable CSV file: a row has more cells than the header",
                         str(path)) from None  # fmt: skip
    except ValueError as err:  # pandas' parser errors, an empty file, bytes not UTF-8
        raise ModelError("", f"not a readable CSV file: {err}".splitlines()[0], str(path)) from None
    frame.columns = restored_names(frame.columns)
    return frame.astype(object).fillna("")


def _split_id(frame: pd.DataFrame, path: str | Path) -> tuple[pd.DataFrame, str | None]:
    """The frame without its :data:`PLAN_ID` column, and the id (None: no column)."""
    if PLAN_ID not in frame.columns:
        return frame, None
    ids = sorted(set(frame[PLAN_ID]))
    if len(ids) > 1:
        raise ModelError(PLAN_ID, f"differs between rows ({ids[0]!r}, {ids[1]!r}): rows of two "
                         "plans in one file", str(path))  # fmt: skip
    return frame.drop(columns=[PLAN_ID]), ids[0] if ids else _MISSING


def _numbers(frame: pd.DataFrame, index: int, path: str | Path, *, filled: bool) -> pd.Series:
    """Column ``index`` as finite numbers (whole numbers as integers), blank as NaN."""
    text = frame.iloc[:, index].map(str.strip)
    blank = (text == "").to_numpy(bool)
    values = pd.to_numeric(text.where(~blank, None), errors="coerce")
    bad = ~blank & ~np.isfinite(values.to_numpy(float))
    if filled:
        bad |= blank
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        cell = frame.iloc[row, index]
        problem = "blank: a finite number is needed" if blank[row] else (
            f"{cell!r} is not a finite number")  # fmt: skip
        raise CellError(f"row {row + 1}, {frame.columns[index]}", problem, str(path))
    return values


def _texts(frame: pd.DataFrame, index: int, path: str | Path, *, filled: bool) -> pd.Series:
    """Column ``index`` as the texts written (:func:`~yardopt.io.cells.restore`)."""
    texts = frame.iloc[:, index].map(restore)
    if filled and (texts == "").any():
        row = int(np.flatnonzero((texts == "").to_numpy(bool))[0])
        raise CellError(f"row {row + 1}, {frame.columns[index]}", "blank: a value is needed",
                        str(path))  # fmt: skip
    return texts


# ---------------------------------------------------------------- writing


def write_schedule(path: str | Path, result: Result) -> None:
    """Write a result's plan by the file's suffix: ``.csv`` the schedule (with several
    cranes their trajectories beside it, :func:`trajectory_path`, written first; both
    with one :data:`PLAN_ID`), ``.json`` the whole result
    (:meth:`~yardopt.result.Result.to_dict`). Each file is written atomically. A
    schedule without trajectories removes an earlier plan's trajectories beside it.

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
        write_pair(path, result.schedule, result.trajectories)
    else:
        raise ModelError("", f"unknown file type {suffix or '(none)'!r} (.csv or .json)", str(path))


def write_pair(path: str | Path, schedule: pd.DataFrame, trajectories: pd.DataFrame | None) -> None:
    """A schedule CSV and its trajectories beside it (none: an earlier plan's are
    removed), each atomically, the trajectories first, both ending in one
    :data:`PLAN_ID`: a reader (:func:`read_pair`) sees a whole plan or refuses it."""
    path = Path(path)
    plan_id = _digest(schedule, trajectories)
    beside = trajectory_path(path)
    if trajectories is not None:
        atomic_write(beside, csv_text(_with_id(trajectories, plan_id)))
    atomic_write(path, csv_text(_with_id(schedule, plan_id)))
    if trajectories is None and (beside.is_symlink() or beside.is_file()):
        beside.unlink()  # an earlier plan's, which this one would be read with


def _digest(schedule: pd.DataFrame, trajectories: pd.DataFrame | None) -> str:
    """The plan's :data:`PLAN_ID`: its content's digest, so the same plan written twice
    gives the same files (and another plan, another id)."""
    digest = hashlib.sha256()
    for frame in (schedule, trajectories):
        if frame is not None:
            digest.update("\x1f".join(map(str, frame.columns)).encode("utf-8", "replace"))
            hashed = pd.util.hash_pandas_object(frame.astype(str), index=False)
            digest.update(hashed.to_numpy().tobytes())
    return digest.hexdigest()[:16]


def _with_id(frame: pd.DataFrame, plan_id: str) -> pd.DataFrame:
    """``frame`` ending in the :data:`PLAN_ID` column; a column of its own of that name
    (a move's field) is renamed ``meta_plan_id``, as the evaluator renames a field
    whose name is taken."""
    out = frame
    if PLAN_ID in frame.columns:
        name = f"meta_{PLAN_ID}"
        while name in frame.columns:
            name = f"meta_{name}"
        out = frame.rename(columns={PLAN_ID: name})
    return out.assign(**{PLAN_ID: plan_id})


__all__ = [
    "NUMBER_COLUMNS",
    "PLAN_COLUMNS",
    "PLAN_ID",
    "TEXT_COLUMNS",
    "TRAJECTORY_COLUMNS",
    "CellError",
    "Plan",
    "read_pair",
    "read_plan",
    "read_schedule",
    "read_trajectories",
    "trajectory_path",
    "write_pair",
    "write_schedule",
]
