"""The re-plan itself: the day as it stands, its residual planned by a solver on the
call's one clock, the whole day merged and validated."""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from os import PathLike
from typing import Any

import pandas as pd

from yardopt.api import CheckPace, available_solvers, solve
from yardopt.day.events import DayState, Event, apply_events, as_events, shown
from yardopt.day.replanning.merge import merge
from yardopt.day.replanning.plan_check import check_plan
from yardopt.day.replanning.residual import Residual, residual
from yardopt.errors import InvalidArgument, SolverError
from yardopt.io.schedule import Plan
from yardopt.model import MAX_TIME, Instance
from yardopt.objectives import Cost
from yardopt.result import Result
from yardopt.sources import YardSource
from yardopt.timing.evaluate import kpis
from yardopt.timing.validate import schedule_problems

#: Seconds kept back from the solver for merging and validating the whole day, per
#: second the day took to get ready for the solver (its events applied, the plan read
#: against it, the residual built: the same rows, walked as often), before this
#: process has measured any: 1.0-1.2 times on 2 cores, 500 moves open (0.16-0.25 s
#: ready, 0.19-0.22 s merged and validated on the 2,003-move day; 0.09-0.16 and
#: 0.10-0.15 s on the 804-move day), kept with a tenth to spare. A measurement, not a
#: constant a move: on a loaded machine both take longer. Then :data:`MERGE_PACE`
#: follows what this process's merges really took (1.5 before the validator checked
#: whole columns kept 0.17 s of a 1 s re-plan back that the merge never used: the
#: search got 0-8,000 steps).
MERGE_PER_READY = 1.1
#: The pace of this process's merges and whole-day validations against
#: :data:`MERGE_PER_READY` times the ready time (a process that re-plans all day,
#: ``simulate`` and ``serve``, keeps back what they really take).
MERGE_PACE = CheckPace()
#: The objective of a re-plan unless the caller names another.
DEFAULT_OBJECTIVE = "replan"

log = logging.getLogger("yardopt")


def replan(
    instance: Instance,
    plan: Any,
    events: Sequence[Event | Mapping[str, Any]] | str | PathLike[str] = (),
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
    trusted: bool = False,
) -> Result:
    """Plan the rest of the day at ``now`` (see :mod:`yardopt.day.replanning`).

    Parameters
    ----------
    instance
        The day as it was planned (its moves, trains and trucks' appointments).
    plan
        The plan being worked: a :class:`~yardopt.result.Result`, a schedule
        DataFrame (one crane), a ``(schedule, trajectories)`` pair or a :class:`Plan`.
    events
        What has changed (:mod:`yardopt.day.events`): an events file (a path or its
        name), or a sequence of :class:`~yardopt.day.events.Event` or of mappings of an
        event's fields; those dated after ``now`` are not known yet and are left out.
    now
        The time of the re-plan (s, the day's clock, 0 to
        :data:`~yardopt.model.MAX_TIME`).
    solver
        A solver that declares re-planning (``fleet``, ``nearest``, ``fcfs``,
        ``ortools``), or ``static``: the old plan's order kept, re-timed.
    time_limit
        Wall seconds for the whole call, the merge and validation included: the
        solver runs on this one clock, started with the call (or at ``started``), with
        a share of it kept back for merging and validating the whole day.
    max_iterations
        The solver's iteration limit (with ``time_limit=None``: a reproducible plan).
    objective
        The residual's objective by name (default ``replan`` where there are work
        orders to keep, else ``terminal``).
    stability
        Seconds of truck waiting each work order of the next ``horizon`` seconds is
        worth keeping on its crane (0: no price for moving them).
    slack
        Plan every open move with a due time (a train's departure) to end this many
        seconds early, so the plan keeps time in hand for breakdowns and delays still
        to come; lateness in the result is against the real times.
    options
        The solver's options (:func:`yardopt.api.solve`).
    started
        The ``time.perf_counter()`` at which the time limit started, when the caller
        did work inside it first (the command line reads the files inside its limit).
    checked
        Validate the whole day (and the new plan); off only for a caller that validates
        what it builds from the result (:func:`yardopt.day.simulation.simulate` checks the
        realised day).
    trusted
        The plan is one yardopt made and validated (``yardopt serve``'s): not validated
        again before the search, as a :class:`~yardopt.result.Result` is not.

    Returns
    -------
    Result
        The new plan of the open moves (``routes``, ``cost``: the residual's), with
        ``schedule``, ``trajectories`` and ``kpis`` of the whole day, validated; the
        message says what was kept and what changed (the events' notes counted, the
        first few quoted: :func:`~yardopt.day.events.apply_events` gives them all, and
        they are logged at INFO, ``yardopt -v``).

    Raises
    ------
    InvalidArgument
        An argument of the wrong type or out of range, naming it (before any work).
    ModelError
        An event, or the plan, that does not fit the day, naming its file and row.
    """
    started = time.perf_counter() if started is None else started
    _check_arguments(
        now=now, time_limit=time_limit, max_iterations=max_iterations, seed=seed,
        stability=stability, horizon=horizon, slack=slack,
    )  # fmt: skip
    given, readying = as_events(events, instance.start), time.perf_counter()  # read once
    day = apply_events(instance, given, now)
    old = Plan.of(plan)
    # a plan yardopt made (a Result, or trusted) was validated when made; one from a file
    # is validated first, to name its fault before a search (0.36 s of a 1 s re-plan on
    # the 2,003-move day); the kept moves are validated with the whole merged day below
    fresh = checked and not (trusted or isinstance(plan, Result))
    day, old = check_plan(day, old, given, validate=fresh)
    rest = residual(day, old, stability=stability, horizon=horizon, slack=slack)
    clock = (time_limit, started, time.perf_counter() - readying)
    solve_args = {"seed": seed, "max_iterations": max_iterations, "options": options,
                  "callbacks": callbacks}  # fmt: skip
    result = _solve_rest(rest, solver, clock, checked, objective, solve_args)
    timeline, paths = _merged(day, old, rest, result, checked, clock[2])
    figures = kpis(timeline)
    changed = int(result.kpis.get("reassigned_moves", 0)) if result and result.kpis else 0
    figures["reassigned_moves"] = changed
    message = _message(day, rest, changed, horizon)
    if result is None:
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


def _merged(
    day: DayState, old: Plan, rest: Residual, result: Result | None, checked: bool, ready: float
) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The whole day again (:func:`merge`), validated where ``checked`` (the time both
    took measured against the ready time's forecast, :data:`MERGE_PACE`)."""
    began = time.perf_counter()
    timeline, paths = merge(day, old, rest, result)
    if checked:
        check_day(day, timeline, paths)
        MERGE_PACE.took(MERGE_PER_READY * ready, time.perf_counter() - began)
    return timeline, paths


def check_day(day: DayState, timeline: pd.DataFrame, paths: pd.DataFrame | None) -> None:
    """Validate a whole day against the day as it stands, outages included.

    Raises
    ------
    SolverError
        Naming the first broken rule (a bug, not a user error).
    """
    problems = schedule_problems(day.instance, timeline, trajectories=paths, outages=day.outages)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise SolverError(f"the re-planned day is invalid: {problems[0]}{more}")


def _solve_rest(
    rest: Residual,
    solver: str,
    clock: tuple[float | None, float, float],
    checked: bool,
    objective: str | None,
    solve_args: Mapping[str, Any],
) -> Result | None:
    """The residual planned by ``solver`` on the call's clock (``clock``: the time
    limit, when it started, and the seconds the day took to get ready, which forecast
    the merge's and the validation's), warm-started from the old plan (with its
    dispatch order where the solver takes one); ``None`` with nothing left to plan."""
    time_limit, started, ready = clock
    if rest.instance is None:
        return None
    # the whole day is validated after the merge (check_day), the residual alone not
    source = YardSource(rest.instance, checked=False)
    # the price of moved work orders only where there are work orders to keep
    chosen = objective or (DEFAULT_OBJECTIVE if rest.instance.work_orders else "terminal")
    share = 1.0 if checked else 0.2  # merging alone, without the validation
    reserve = share * MERGE_PACE.reserve(MERGE_PER_READY * ready)
    declared = available_solvers().get(solver)
    takes = None if declared is None else declared.capabilities
    # an unknown solver is left to yardopt.solve, which names the installed ones
    warm = rest.warm_start if takes is None or takes.warm_start else None
    order = rest.order if takes is not None and takes.warm_order else None
    return solve(
        source,
        solver,
        time_limit=time_limit,
        started=started,
        reserve=reserve,
        objective=chosen,
        warm_start=warm,
        warm_order=order,
        **solve_args,
    )


#: Notes of the events quoted in a re-plan's message; the rest are counted (100,000
#: events' notes made one 5.8 MB line).
NOTES_SHOWN = 3


def _check_arguments(**values: Any) -> None:
    """Every argument of :func:`replan` that is a number checked before any work, as
    :func:`yardopt.api.solve` checks its own (a call with nothing left to plan never
    reaches the solve); each error names the argument."""
    for name in ("max_iterations", "seed"):
        value = values[name]
        if value is None and name == "max_iterations":
            continue
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise InvalidArgument(f"{name} must be a whole number >= 0, got {shown(value)}")
    for name, low, high in (
        ("time_limit", ">= 0", math.inf), ("now", ">= 0", MAX_TIME),
        ("stability", ">= 0", MAX_TIME), ("horizon", "> 0", MAX_TIME),
        ("slack", ">= 0", MAX_TIME),
    ):  # fmt: skip
        value = values[name]
        if value is None and name == "time_limit":
            continue
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not (
            number and math.isfinite(value) and value <= high
            and (value > 0 if low == "> 0" else value >= 0)
        ):  # fmt: skip
            most = f" and at most {high:,.0f}" if high < math.inf else ""
            raise InvalidArgument(
                f"{name} must be a finite number of seconds {low}{most}, got {shown(value)}"
            )


def _message(day: DayState, rest: Residual, changed: int, horizon: float) -> str:
    """What the re-plan kept and what it changed, and what the events said: the first
    :data:`NOTES_SHOWN` notes, the rest counted (each is logged at INFO)."""
    now = day.now
    planned = 0 if rest.instance is None else rest.instance.n_moves
    message = (
        f"re-planned at {now:g} s: {len(rest.frozen)} moves kept, {planned} planned again "
        f"({len(rest.new_moves)} new), {changed} of {len(rest.work_orders)} work orders of "
        f"the next {horizon:g} s moved to another crane"
    )
    if day.later:
        message += f"; {day.later} events after {now:g} s not yet applied"
    for note in day.notes:  # all of them for yardopt -v, none lost
        log.info("%s", note)
    if day.notes:
        message += "; " + "; ".join(day.notes[:NOTES_SHOWN])
        more = len(day.notes) - NOTES_SHOWN
        if more > 0:
            message += f" (and {more:,} more notes; yardopt -v lists them)"
    return message


__all__ = ["DEFAULT_OBJECTIVE", "MERGE_PACE", "MERGE_PER_READY", "check_day", "replan"]
