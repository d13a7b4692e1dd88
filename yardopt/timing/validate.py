"""Independent schedule checker.

It shares no code with any solver nor with :mod:`yardopt.timing.evaluate`'s timing
loop or :mod:`yardopt.timing.interference`: it reads a schedule table (a DataFrame,
or the CSV ``yardopt solve --out`` wrote) and re-derives from the instance
alone that every move is done once by a crane that can reach it, at the places
the instance names, in a feasible order, never before its release, and no
faster than the travel-time model allows. Waiting is allowed; time travel is not.

With several cranes on the rails it also reads their gantry trajectories
(:func:`trajectory_problems`): piecewise linear between breakpoints, the whole
pick-to-drop range occupied while a move is in progress. It checks the
safety distance between neighbours over every interval between breakpoints
(not only at events), the speed of every free stretch, each crane's part of
the rails, and that each move is at its positions at its times.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from yardopt.errors import ScheduleError, UnsupportedProblem
from yardopt.model import Instance
from yardopt.motion import models_for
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
    trajectories: pd.DataFrame | None = None,
    outages: Sequence[tuple[str, float, float]] = (),
    tolerance: float = TOLERANCE,
) -> list[str]:
    """Every constraint the schedule breaks, as one line each (empty if valid).

    ``trajectories`` (columns crane, t, x, move; ``move`` empty when none) are
    needed when the instance has several cranes. ``outages`` are ``(crane, from,
    until)`` periods out of service: the crane finishes a move it has picked, then
    starts none and stands still until ``until``.
    """
    missing = [c for c in REQUIRED if c not in schedule.columns]
    if missing:
        return [f"schedule lacks column(s) {', '.join(missing)}"]
    problems: list[str] = []
    ids = [str(m) for m in schedule["move"].to_numpy(object)]
    known = {m.id for m in instance.moves}
    counts = pd.Series(ids).value_counts()
    problems += [f"move {m} appears {c} times" for m, c in counts.items() if c > 1]
    problems += [f"unknown move {m}" for m in sorted(set(ids) - known)]
    problems += [f"move {m} is missing" for m in sorted(known - set(ids))]
    cranes = {c.id: k for k, c in enumerate(instance.cranes)}
    used = sorted(set(map(str, schedule["crane"].to_numpy(object))))
    problems += [f"unknown crane {c}" for c in used if c not in cranes]
    if trajectories is not None and "crane" in trajectories:
        moving = sorted(set(map(str, trajectories["crane"].to_numpy(object))))
        problems += [f"trajectories: unknown crane {c}" for c in moving if c not in cranes]
    problems += _number_problems(schedule)
    problems += _text_problems(instance, schedule)
    if problems:
        return problems
    if len(instance.cranes) > 1:
        if trajectories is None:
            raise UnsupportedProblem(
                "several cranes share the rails: checking needs their trajectories"
            )
        problems += _rail_problems(instance, schedule, trajectories, tolerance)
    problems += _precedence_problems(instance, schedule, tolerance)
    problems += _hold_problems(instance, trajectories, tolerance)
    problems += _outage_problems(schedule, trajectories, outages, tolerance)
    models = list(models) if models is not None else models_for(instance)
    for crane_id, rows in schedule.groupby(schedule["crane"].astype(str), sort=False):
        problems += _check_crane(
            instance, cranes[crane_id], rows, models[cranes[crane_id]], tolerance, trajectories
        )
    return problems


#: Columns that must hold finite numbers.
NUMERIC = tuple(c for c in REQUIRED if c not in ("crane", "move"))
#: Text columns that, when the schedule has them, must say what the instance says.
TEXTS = ("container", "origin", "destination")


def _number_problems(schedule: pd.DataFrame) -> list[str]:
    """A time or a position that is not a finite number (an empty cell, ``abc``)."""
    problems = []
    for column in NUMERIC:
        values = pd.to_numeric(schedule[column], errors="coerce").to_numpy(float)
        bad = np.flatnonzero(~np.isfinite(values))
        if len(bad):
            row = int(bad[0])
            problems.append(
                f"move {schedule['move'].iloc[row]}: {column} {schedule[column].iloc[row]!r} "
                "is not a finite number"
            )
    return problems


def _text_problems(instance: Instance, schedule: pd.DataFrame) -> list[str]:
    """The container and the places as the instance names them (a schedule edited by
    hand must not pass as the instance's)."""
    problems = []
    moves = {m.id: m for m in instance.moves}
    for column in (c for c in TEXTS if c in schedule):
        for move_id, text in zip(
            schedule["move"].astype(str).to_numpy(object),
            schedule[column].to_numpy(object),
            strict=True,
        ):
            move = moves.get(move_id)
            if move is None:
                continue
            want = {"container": move.container, "origin": move.origin.label,
                    "destination": move.destination.label}[column]  # fmt: skip
            if str(text) != want:
                problems.append(f"move {move_id}: {column} {text!r} is not {want!r}")
                break
    return problems


def _precedence_problems(instance: Instance, schedule: pd.DataFrame, tol: float) -> list[str]:
    """A place emptied by one move and filled by another: the first ends before the
    second picks (re-derived here from the places, not taken from the instance)."""
    picks: dict[str, str] = {}
    drops: dict[str, str] = {}
    for m in instance.moves:
        if m.origin.kind != "lane":
            picks[m.origin.label] = m.id
        if m.destination.kind != "lane":
            drops[m.destination.label] = m.id
    # each move once by now (schedule_problems said so first): a lookup, not a search
    moves = schedule["move"].astype(str).to_numpy(object)
    end = dict(zip(moves, schedule["end"].to_numpy(), strict=True))
    pick = dict(zip(moves, schedule["pick"].to_numpy(), strict=True))
    problems = []
    for place, first in picks.items():
        second = drops.get(place)
        if second is None:
            continue
        ends, starts = float(end[first]), float(pick[second])
        if starts < ends - tol:
            problems.append(
                f"move {second} starts at {starts:.3f} s, before move {first}, which empties "
                f"{place} for it, ends at {ends:.3f} s"
            )
    return problems


def _gantry_at(trajectories: pd.DataFrame, crane: str, times: np.ndarray) -> np.ndarray:
    rows = trajectories[trajectories["crane"].astype(str) == crane]
    t, x = rows["t"].to_numpy(float), rows["x"].to_numpy(float)
    return np.interp(times, t, x)


def _still(
    trajectories: pd.DataFrame, crane: str, since: float, until: float, x: float
) -> float | None:
    """Where a crane's gantry leaves ``x`` in ``[since, until]`` (None if it never does)."""
    rows = trajectories[trajectories["crane"].astype(str) == crane]
    t = rows["t"].to_numpy(float)
    inside = t[(t > since) & (t < until)]
    checks = np.concatenate([[since, until], inside])
    away = np.abs(_gantry_at(trajectories, crane, checks) - x)
    return None if not (away > 1e-6).any() else float(checks[int(np.argmax(away))])


def _hold_problems(instance: Instance, trajectories: pd.DataFrame | None, tol: float) -> list[str]:
    """A crane busy when the plan begins keeps to its hold: inside its range until it is
    free, standing still where it parks (:class:`yardopt.model.Hold`)."""
    if trajectories is None:
        return []
    problems = []
    for crane in instance.cranes:
        hold = crane.hold
        if hold is None or not hold.busy:
            continue
        rows = trajectories[trajectories["crane"].astype(str) == crane.id]
        t = rows["t"].to_numpy(float)
        inside = np.concatenate([[hold.since, hold.until], t[(t > hold.since) & (t < hold.until)]])
        x = _gantry_at(trajectories, crane.id, inside)
        if (x < hold.low - tol).any() or (x > hold.high + tol).any():
            problems.append(
                f"crane {crane.id}: leaves [{hold.low:g}, {hold.high:g}] before it is free at "
                f"{hold.until:g} s"
            )
        moved = _still(trajectories, crane.id, hold.arrives, hold.until, hold.park)
        if moved is not None:
            problems.append(
                f"crane {crane.id}: moves at {moved:g} s, while it stands at x={hold.park:g} "
                f"until {hold.until:g} s"
            )
    return problems


def _outage_problems(
    schedule: pd.DataFrame,
    trajectories: pd.DataFrame | None,
    outages: Sequence[tuple[str, float, float]],
    tol: float,
) -> list[str]:
    problems = []
    for crane, since, until in outages:
        rows = schedule[schedule["crane"].astype(str) == str(crane)]
        stops = since
        for row in rows.itertuples(index=False):
            if row.end <= since + tol or row.start >= until - tol:
                continue
            if row.pick < since - tol:  # picked before the outage: it is finished
                stops = max(stops, float(row.end))
                continue
            if trajectories is not None and row.pick >= until - tol:
                # on its way to a pick after the outage: it may have stood still all
                # through it (waiting at the pick for a truck, say); the path says
                continue
            problems.append(
                f"crane {crane} move {row.move}: works from {row.start:g} s to {row.end:g} s, "
                f"while it is out of service from {since:g} to {until:g} s"
            )
        if trajectories is not None and stops < until:
            x = float(_gantry_at(trajectories, str(crane), np.array([stops]))[0])
            moved = _still(trajectories, str(crane), stops, until, x)
            if moved is not None:
                problems.append(
                    f"crane {crane}: moves at {moved:g} s, while it is out of service from "
                    f"{since:g} to {until:g} s"
                )
    return problems


def _origin(row: Any) -> tuple[float, float, float] | None:
    """Where the row says its empty travel leaves from (``from_*``), if it says."""
    values = [getattr(row, f"from_{axis}", None) for axis in "xyz"]
    if any(v is None or not math.isfinite(float(v)) for v in values):
        return None
    return (float(values[0]), float(values[1]), float(values[2]))  # type: ignore[arg-type]


def _reached(
    crane: Any,
    model: TravelTimeModel,
    position: tuple[float, ...],
    free_at: float,
    origin: tuple[float, float, float],
    row: Any,
    trajectories: pd.DataFrame | None,
    tag: str,
    tol: float,
) -> list[str]:
    """Whether the crane can be at ``origin`` when the row starts, coming from
    ``position`` free at ``free_at``: along its trajectory (several cranes; the
    trajectory's speed is checked with the rails) and with the trolley and hoist in
    time; alone, by a rest-to-rest move."""
    if trajectories is not None:
        x_then = float(_gantry_at(trajectories, crane.id, np.array([float(row.start)]))[0])
        if abs(x_then - origin[0]) > 1e-3:
            return [f"{tag}: leaves from x={origin[0]:g} at {row.start:g} s, but its "
                    f"trajectory has it at x={x_then:g}"]  # fmt: skip
        position = (origin[0], *position[1:])
    need = float(model.duration(crane, np.array(position), np.array(origin), loaded=False))
    if row.start - free_at < need - tol:
        here, there = (tuple(round(v, 3) for v in p) for p in (position, origin))
        return [f"{tag}: cannot get from {here} to {there} between {free_at:g} and {row.start:g} s"]
    return []


def _check_crane(
    instance: Instance,
    k: int,
    rows: pd.DataFrame,
    model: TravelTimeModel,
    tol: float,
    trajectories: pd.DataFrame | None = None,
) -> list[str]:
    """Every rule one crane's rows break: checked on whole columns first, and row by
    row (:func:`_check_crane_rows`, which names each broken rule) only where a rule
    is broken. The row loop took 0.16 s of each 1 s re-plan of the 804-move day."""
    rows = rows.sort_values("seq")
    if _crane_rows_hold(instance, k, rows, model, tol, trajectories):
        return []
    return _check_crane_rows(instance, k, rows, model, tol, trajectories)


#: The columns of a move's times, in the order the crane goes through them.
TIMES = ("start", "arrive", "pick", "drop", "end")


def _crane_rows_hold(
    instance: Instance,
    k: int,
    rows: pd.DataFrame,
    model: TravelTimeModel,
    tol: float,
    trajectories: pd.DataFrame | None,
) -> bool:
    """Whether one crane's rows (sorted by ``seq``) keep every rule
    :func:`_check_crane_rows` checks, the same comparisons on whole columns; a row
    that leaves from elsewhere than its last drop (``from_*`` more than 1 mm away) is
    checked alone, as there."""
    crane = instance.cranes[k]
    n = len(rows)
    if n == 0:
        return True
    if not np.array_equal(rows["seq"].to_numpy(), np.arange(n)):
        return False
    index = np.array(
        [instance.move_index(str(m)) for m in rows["move"].to_numpy(object)], dtype=np.int64
    )
    picks, drops = instance.picks[index], instance.drops[index]
    claimed = (rows[["pick_x", "pick_y", "pick_z"]].to_numpy(float),
               rows[["drop_x", "drop_y", "drop_z"]].to_numpy(float))  # fmt: skip
    times = rows[list(TIMES)].to_numpy(float)
    if not (
        instance.can_serve(crane)[index].all()
        and np.abs(claimed[0] - picks).max() <= 1e-3
        and np.abs(claimed[1] - drops).max() <= 1e-3
        and np.isfinite(times).all()
    ):
        return False
    start, arrive, pick, drop, end = times.T
    free_at = np.concatenate([[crane.ready], end[:-1]])
    if (start < free_at - tol).any():
        return False
    positions = np.vstack([np.asarray(crane.start, float)[None, :], drops[:-1]])
    origins = _origins(rows)
    if origins is None:
        return False
    # a row that leaves from elsewhere than its last drop (a re-plan caught it on its way)
    near = (np.abs(origins - positions) <= 1e-3).all(axis=1)
    elsewhere = np.isfinite(origins).all(axis=1) & ~near
    for j in np.flatnonzero(elsewhere):
        row = next(rows.iloc[[j]].itertuples(index=False))
        origin = (float(origins[j, 0]), float(origins[j, 1]), float(origins[j, 2]))
        position = tuple(float(v) for v in positions[j])
        if _reached(crane, model, position, float(free_at[j]), origin, row, trajectories,
                    "", tol):  # fmt: skip
            return False
        positions[j] = origin
    empty = np.atleast_1d(model.duration(crane, positions, picks, loaded=False))
    loaded = np.atleast_1d(model.duration(crane, picks, drops, loaded=True))
    release = np.array([instance.window(int(i))[0] for i in index], dtype=float)
    return not (
        (arrive - start < empty - tol).any()
        or (pick < arrive - tol).any()
        or (pick < release - tol).any()
        or (drop - pick < crane.lock_time + loaded - tol).any()
        or (end - drop < crane.unlock_time - tol).any()
    )


def _origins(rows: pd.DataFrame) -> np.ndarray | None:
    """Each row's ``from_*`` (NaN where it says none, as :func:`_origin` reads it);
    ``None`` where a cell is not a number (the row loop names it)."""
    columns = [f"from_{axis}" for axis in "xyz"]
    if not all(c in rows.columns for c in columns):
        return np.full((len(rows), 3), np.nan)
    frame = rows[columns]
    values = frame.apply(pd.to_numeric, errors="coerce").to_numpy(float)
    if (np.isnan(values) & frame.notna().to_numpy()).any():
        return None
    return values


def _check_crane_rows(
    instance: Instance, k: int, rows: pd.DataFrame, model: TravelTimeModel, tol: float,
    trajectories: pd.DataFrame | None,
) -> list[str]:  # fmt: skip
    """Every rule one crane's rows (sorted by ``seq``) break, row by row, one line
    each (the arguments :func:`_check_crane`'s)."""
    crane = instance.cranes[k]
    problems: list[str] = []
    if list(rows["seq"]) != list(range(len(rows))):
        problems.append(f"crane {crane.id}: seq is not 0..{len(rows) - 1}")
    position = tuple(float(v) for v in crane.start)
    free_at = crane.ready  # still busy when the plan begins (re-planning)
    able = instance.can_serve(crane)  # crane_can_serve of every move at once
    places = instance.picks.tolist(), instance.drops.tolist()  # Terminal.locate of each
    # first the places and the chain of positions, then every travel time at once
    legs: list[tuple[Any, str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]] = []
    for row in rows.itertuples(index=False):
        i = instance.move_index(str(row.move))
        move = instance.moves[i]
        tag = f"crane {crane.id} move {move.id}"
        if not able[i]:
            problems.append(f"{tag}: the crane cannot reach or lift this move")
        pick, drop = tuple(places[0][i]), tuple(places[1][i])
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
        origin = _origin(row)
        if (
            origin is not None
            and max(abs(a - b) for a, b in zip(origin, position, strict=True)) > 1e-3
        ):
            # it left from elsewhere than its last drop (a re-plan caught it on its way)
            problems += _reached(
                crane, model, position, free_at, origin, row, trajectories, tag, tol
            )
            position = origin
        legs.append((row, tag, position, pick, drop))
        position, free_at = drop, float(row.end)
    if not legs:
        return problems
    starts = np.array([leg[2] for leg in legs])
    picks = np.array([leg[3] for leg in legs])
    drops = np.array([leg[4] for leg in legs])
    empty = np.atleast_1d(model.duration(crane, starts, picks, loaded=False))
    loaded = np.atleast_1d(model.duration(crane, picks, drops, loaded=True))
    for (row, tag, _, _, _), need_empty, need_loaded in zip(legs, empty, loaded, strict=True):
        if row.arrive - row.start < need_empty - tol:
            problems.append(
                f"{tag}: empty travel takes {row.arrive - row.start:.3f} s, the "
                f"crane needs {need_empty:.3f} s"
            )
        if row.pick < row.arrive - tol:
            problems.append(
                f"{tag}: picks at {row.pick:.3f} s before arriving at {row.arrive:.3f} s"
            )
        release = instance.window(instance.move_index(str(row.move)))[0]
        if row.pick < release - tol:
            problems.append(
                f"{tag}: picks at {row.pick:.3f} s, before its release at {release:.3f} s"
            )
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
    return problems


def _rail_problems(
    instance: Instance, schedule: pd.DataFrame, trajectories: pd.DataFrame, tol: float
) -> list[str]:
    """The yard schedule's trajectories against the instance's rails."""
    moves = []
    picks, drops = instance.picks[:, 0].tolist(), instance.drops[:, 0].tolist()
    for i, m in enumerate(instance.moves):  # the places as Terminal.locate gives them
        moves.append((m.id, picks[i], drops[i], float(instance.window(i)[0])))
    jobs = pd.DataFrame(moves, columns=["job", "pick_x", "drop_x", "release"])
    planned = schedule.set_index(schedule["move"].astype(str)).reindex(jobs["job"])
    jobs["start"] = planned["pick"].to_numpy(float)
    jobs["end"] = planned["end"].to_numpy(float)
    jobs["crane"] = planned["crane"].astype(str).to_numpy()
    paths = {}
    for c in instance.cranes:
        rows = trajectories[trajectories["crane"].astype(str) == c.id]
        paths[c.id] = (
            rows["t"].to_numpy(float),
            rows["x"].to_numpy(float),
            rows["move"].fillna("").astype(str).to_numpy(),
        )
    return trajectory_problems(
        jobs,
        paths,
        starts=[c.rail_x for c in instance.cranes],
        safety=instance.terminal.safety_distance or 0.0,
        speeds=[c.gantry.speed for c in instance.cranes],
        ranges=[(c.reach.x_min, c.reach.x_max) for c in instance.cranes],
        tolerance=tol,
    )


def trajectory_problems(
    jobs: pd.DataFrame,
    paths: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    *,
    starts: Sequence[float],
    safety: float,
    speeds: Sequence[float],
    ranges: Sequence[tuple[float, float]],
    precedence: Sequence[tuple[str, str]] = (),
    durations: dict[str, float] | None = None,
    exact_durations: bool = False,
    tolerance: float = TOLERANCE,
) -> list[str]:
    """Every way crane trajectories on shared rails break the rules.

    Parameters
    ----------
    jobs
        One row per job: ``job`` (id), ``pick_x``, ``drop_x``, ``release`` and,
        when the schedule has them elsewhere, the claimed ``start``/``end``/``crane``.
    paths
        Per crane, in rail order: breakpoint times, positions and the job in
        progress (``""`` or ``"-1"`` for none). A job is two consecutive points.
    durations
        Least (or, with ``exact_durations``, exact) time each job takes.
    """
    problems: list[str] = []
    tol = tolerance
    ids = [str(j) for j in jobs["job"].to_numpy(object)]
    info = {str(r.job): r for r in jobs.itertuples(index=False)}
    order = list(paths)
    seen: dict[str, tuple[str, float, float]] = {}
    for k, crane in enumerate(order):
        t, x, node = paths[crane]
        node = np.array([str(v) for v in node], dtype=object)
        tag = f"crane {crane}"
        if t.size == 0:
            problems.append(f"{tag}: empty trajectory")
            continue
        if abs(t[0]) > tol or abs(x[0] - starts[k]) > tol:
            problems.append(f"{tag}: must start at x={starts[k]:g} at t=0")
        if (np.diff(t) < -tol).any():
            problems.append(f"{tag}: times go backwards")
            continue
        lo, hi = ranges[k]
        if x.min() < lo - tol or x.max() > hi + tol:
            problems.append(f"{tag}: leaves its part of the rails [{lo:g}, {hi:g}]")
        busy = (node[:-1] == node[1:]) & ~np.isin(node[:-1], ("", "-1", "nan"))
        for p in np.flatnonzero(busy):
            job = str(node[p])
            if job in seen:
                problems.append(f"job {job} is done twice")
                continue
            seen[job] = (crane, float(t[p]), float(t[p + 1]))
            if job not in info:
                problems.append(f"{tag}: unknown job {job}")
                continue
            row = info[job]
            if abs(x[p] - row.pick_x) > tol or abs(x[p + 1] - row.drop_x) > tol:
                problems.append(
                    f"{tag} job {job}: runs from x={x[p]:g} to {x[p + 1]:g}, "
                    f"not {row.pick_x:g} to {row.drop_x:g}"
                )
            if t[p] < row.release - tol:
                problems.append(
                    f"{tag} job {job}: starts at {t[p]:g}, before its release {row.release:g}"
                )
            if durations is not None:
                took, need = t[p + 1] - t[p], durations[job]
                if took < need - tol or (exact_durations and took > need + tol):
                    problems.append(f"{tag} job {job}: takes {took:g}, needs {need:g}")
            for name, value in (("start", t[p]), ("end", t[p + 1]), ("crane", crane)):
                claimed = getattr(row, name, None)
                if claimed is None or (isinstance(claimed, float) and math.isnan(claimed)):
                    continue
                if name == "crane":
                    same = claimed == value
                else:
                    same = abs(float(claimed) - float(value)) <= tol
                if not same:
                    problems.append(
                        f"{tag} job {job}: the schedule says {name} {claimed}, "
                        f"the trajectory {value}"
                    )
        free = ~busy
        dt = np.diff(t)
        dx = np.abs(np.diff(x))
        fast = free & (dx > speeds[k] * dt + tol)
        for p in np.flatnonzero(fast):
            problems.append(
                f"{tag}: moves {dx[p]:g} in {dt[p]:g} between t={t[p]:g} and {t[p + 1]:g}, "
                f"faster than {speeds[k]:g} per time unit"
            )
    problems += [f"job {j} is never done" for j in ids if j not in seen]
    for first, second in precedence:
        if first in seen and second in seen and seen[second][1] < seen[first][2] - tol:
            problems.append(f"job {second} starts before job {first} ends (precedence)")
    if any(paths[crane][0].size == 0 for crane in order):
        return problems  # said above; crossings need every crane's path
    problems += _crossing_problems(paths, order, safety, tol)
    return problems


def _crossing_problems(
    paths: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    order: list[str],
    safety: float,
    tol: float,
) -> list[str]:
    """Neighbours closer than the safety distance on any interval between breakpoints."""
    every = np.unique(np.concatenate([np.asarray(paths[c][0], float) for c in order]))
    if every.size < 2:
        every = np.array([every[0] if every.size else 0.0, (every[0] if every.size else 0.0) + 1])
    a, b = every[:-1], every[1:]
    mids = (a + b) / 2
    bodies = []
    for crane in order:
        t, x, node = paths[crane]
        t, x = np.asarray(t, float), np.asarray(x, float)
        node = np.array([str(v) for v in node], dtype=object)
        p = np.clip(np.searchsorted(t, mids, side="right") - 1, 0, max(t.size - 2, 0))
        q = np.minimum(p + 1, t.size - 1)
        after = mids > t[-1]
        span = np.where(t[q] > t[p], t[q] - t[p], 1.0)

        def at(
            tau: np.ndarray,
            p: np.ndarray = p,
            q: np.ndarray = q,
            span: np.ndarray = span,
            t: np.ndarray = t,
            x: np.ndarray = x,
            after: np.ndarray = after,
        ) -> np.ndarray:
            value = x[p] + (x[q] - x[p]) * np.clip((tau - t[p]) / span, 0.0, 1.0)
            return np.where(after, x[-1], value)

        busy = (node[p] == node[q]) & ~np.isin(node[p], ("", "-1", "nan")) & (p != q) & ~after
        lo_body, hi_body = np.minimum(x[p], x[q]), np.maximum(x[p], x[q])
        ends = []
        for tau in (a, b):
            pos = at(tau)
            ends.append((np.where(busy, lo_body, pos), np.where(busy, hi_body, pos)))
        bodies.append(ends)
    problems = []
    for k in range(len(order) - 1):
        for side in range(2):
            gap = bodies[k + 1][side][0] - bodies[k][side][1]
            bad = np.flatnonzero(gap < safety - tol)
            if bad.size:
                i = int(bad[0])
                when = (a if side == 0 else b)[i]
                problems.append(
                    f"cranes {order[k]} and {order[k + 1]} are {gap[i]:g} apart at t={when:g} "
                    f"(safety distance {safety:g}) in [{a[i]:g}, {b[i]:g}]"
                )
                break
    return problems


def check_schedule(instance: Instance, schedule: pd.DataFrame, **options: object) -> None:
    """Raise :class:`ScheduleError` naming the first broken constraint, if any."""
    problems = schedule_problems(instance, schedule, **options)  # type: ignore[arg-type]
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ScheduleError(problems[0] + more)


def gcspet_problems(
    instance: Any,
    trajectories: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]],
    *,
    tolerance: float = TOLERANCE,
) -> list[str]:
    """Every rule a GCSPET schedule breaks (GCSPET.jl's conventions).

    ``instance`` is a :class:`yardopt.io.gcspet.GcspetInstance`, ``trajectories``
    maps crane id (in rail order) to its ``(x, t, j)`` lines. Jobs take exactly
    their processing time at their position, no earlier than their arrival; at
    one position truck jobs go before train jobs and unloading before loading;
    cranes take at least ``speed`` time units a bay, keep ``safety`` free bays
    between them and, with ``rails`` ``bounded``, stay in GCSPET.jl's zones.
    """
    ids = [str(int(v)) for v in instance.ids]
    jobs = pd.DataFrame(
        {
            "job": ids,
            "pick_x": instance.positions.astype(float),
            "drop_x": instance.positions.astype(float),
            "release": instance.arrival.astype(float),
        }
    )
    durations = dict(zip(ids, instance.processing.astype(float), strict=True))
    # the order at one position, derived here again rather than taken from the reader
    key = {
        ids[c]: (0 if instance.truck[c] else 1, 1 if instance.loading[c] else 0)
        for c in range(len(ids))
    }
    where = dict(zip(ids, instance.positions.tolist(), strict=True))
    precedence = [
        (a, b) for a in ids for b in ids if a != b and where[a] == where[b] and key[a] < key[b]
    ]
    paths = {
        str(crane): (np.asarray(t, float), np.asarray(x, float), np.asarray(j).astype(str))
        for crane, (x, t, j) in trajectories.items()
    }
    k = len(paths)
    if k != instance.n_cranes:
        return [f"the schedule has {k} cranes, the instance {instance.n_cranes}"]
    if instance.rails == "bounded":
        # GCSPET.jl's zone of crane c (1-based) of K: [(c-1)(s+1)+1, n-(K-c)(s+1)]
        n = max(instance.n_jobs, int(np.max(instance.positions)),
                int(np.max(instance.crane_starts)))  # fmt: skip
        s = instance.safety
        ranges = [((c - 1) * (s + 1) + 1.0, n - (k - c) * (s + 1.0)) for c in range(1, k + 1)]
    else:  # the rails run on past the end bays: only the other cranes bound a crane
        ranges = [(-np.inf, np.inf)] * k
    return trajectory_problems(
        jobs,
        paths,
        starts=[float(v) for v in instance.crane_starts],
        safety=float(instance.safety + 1),
        speeds=[1.0 / float(instance.speed)] * k,
        ranges=ranges,
        precedence=precedence,
        durations=durations,
        exact_durations=True,
        tolerance=tolerance,
    )
