"""Independent schedule checker.

It shares no code with any solver nor with :mod:`yardopt.evaluate`'s timing
loop: it reads a schedule table (a DataFrame, or the CSV ``yardopt solve
--out`` wrote) and re-derives from the instance alone that every move is done
once by a crane that can reach it, at the places the instance names, in a
feasible order, never before its release, and no faster than the travel-time
model allows. Waiting is allowed; time travel is not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from yardopt.errors import ScheduleError, UnsupportedProblem
from yardopt.model import Instance
from yardopt.motion import model_for
from yardopt.motion.travel import TravelTimeModel

REQUIRED = (
    "crane",
    "seq",
    "move",
    "start",
    "arrive",
    "pick",
    "drop",
    "end",
    "pick_x",
    "pick_y",
    "pick_z",
    "drop_x",
    "drop_y",
    "drop_z",
)
#: Tolerance (s, m) for comparing times and positions.
TOLERANCE = 1e-6


def schedule_problems(
    instance: Instance,
    schedule: pd.DataFrame,
    *,
    models: Sequence[TravelTimeModel] | None = None,
    tolerance: float = TOLERANCE,
) -> list[str]:
    """Every constraint the schedule breaks, as one line each (empty if valid)."""
    missing = [c for c in REQUIRED if c not in schedule.columns]
    if missing:
        return [f"schedule lacks column(s) {', '.join(missing)}"]
    problems: list[str] = []
    ids = [str(m) for m in schedule["move"]]
    known = {m.id for m in instance.moves}
    counts = pd.Series(ids).value_counts()
    problems += [f"move {m} appears {c} times" for m, c in counts.items() if c > 1]
    problems += [f"unknown move {m}" for m in sorted(set(ids) - known)]
    problems += [f"move {m} is missing" for m in sorted(known - set(ids))]
    cranes = {c.id: k for k, c in enumerate(instance.cranes)}
    used = sorted(set(map(str, schedule["crane"])))
    problems += [f"unknown crane {c}" for c in used if c not in cranes]
    if len([c for c in used if c in cranes]) > 1:
        raise UnsupportedProblem(
            "checking several cranes on shared rails (non-crossing) is not implemented yet"
        )
    if problems:
        return problems
    models = list(models) if models is not None else [model_for(c) for c in instance.cranes]
    for crane_id, rows in schedule.groupby(schedule["crane"].astype(str), sort=False):
        problems += _check_crane(
            instance, cranes[crane_id], rows, models[cranes[crane_id]], tolerance
        )
    return problems


def _check_crane(
    instance: Instance, k: int, rows: pd.DataFrame, model: TravelTimeModel, tol: float
) -> list[str]:
    crane = instance.cranes[k]
    rows = rows.sort_values("seq")
    problems: list[str] = []
    if list(rows["seq"]) != list(range(len(rows))):
        problems.append(f"crane {crane.id}: seq is not 0..{len(rows) - 1}")
    position = tuple(float(v) for v in crane.start)
    free_at = 0.0
    for row in rows.itertuples(index=False):
        move = instance.moves[instance.move_index(str(row.move))]
        tag = f"crane {crane.id} move {move.id}"
        i = instance.move_index(move.id)
        if not instance.crane_can_serve(crane, i):
            problems.append(f"{tag}: the crane cannot reach or lift this move")
        pick = tuple(float(v) for v in instance.terminal.locate(move.origin))
        drop = tuple(float(v) for v in instance.terminal.locate(move.destination))
        for label, claimed, actual in (
            ("pick", (row.pick_x, row.pick_y, row.pick_z), pick),
            ("drop", (row.drop_x, row.drop_y, row.drop_z), drop),
        ):
            if max(abs(a - b) for a, b in zip(claimed, actual, strict=True)) > 1e-3:
                problems.append(f"{tag}: {label} position {claimed} is not {label} place {actual}")
        times = [row.start, row.arrive, row.pick, row.drop, row.end]
        if not all(math.isfinite(float(t)) for t in times):
            problems.append(f"{tag}: times must be finite")
            continue
        if row.start < free_at - tol:
            problems.append(
                f"{tag}: starts at {row.start:.3f} s, before the crane is free at {free_at:.3f} s"
            )
        need_empty = float(model.duration(crane, np.array(position), np.array(pick), loaded=False))
        if row.arrive - row.start < need_empty - tol:
            problems.append(
                f"{tag}: empty travel takes {row.arrive - row.start:.3f} s, the "
                f"crane needs {need_empty:.3f} s"
            )
        if row.pick < row.arrive - tol:
            problems.append(
                f"{tag}: picks at {row.pick:.3f} s before arriving at {row.arrive:.3f} s"
            )
        if move.release is not None and row.pick < move.release - tol:
            problems.append(
                f"{tag}: picks at {row.pick:.3f} s, before its release at {move.release:.3f} s"
            )
        need_loaded = float(model.duration(crane, np.array(pick), np.array(drop), loaded=True))
        if row.drop - row.pick < crane.lock_time + need_loaded - tol:
            problems.append(
                f"{tag}: lock and loaded travel take {row.drop - row.pick:.3f} s, "
                f"the crane needs {crane.lock_time + need_loaded:.3f} s"
            )
        if row.end - row.drop < crane.unlock_time - tol:
            problems.append(
                f"{tag}: unlock takes {row.end - row.drop:.3f} s, the crane "
                f"needs {crane.unlock_time:.3f} s"
            )
        position, free_at = drop, float(row.end)
    return problems


def check_schedule(instance: Instance, schedule: pd.DataFrame, **options: object) -> None:
    """Raise :class:`ScheduleError` naming the first broken constraint, if any."""
    problems = schedule_problems(instance, schedule, **options)  # type: ignore[arg-type]
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ScheduleError(problems[0] + more)
