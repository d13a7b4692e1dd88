"""A day as it really happens: deviations drawn, the day run under a planning policy.

:func:`simulate` draws what really happens on a planned day (trucks early or late or
not at all, trains early or late, cranes breaking down, moves taking longer) from
:class:`Deviations`, then runs the day under a policy and returns what was realised:

``static``
    the morning plan (``fleet``) dispatched as it stands: every crane keeps its order
    and waits where the plan waits; new facts only re-time it.
``replan``
    the same morning plan, planned again (``fleet``, warm-started) whenever the day
    changes (:func:`yardopt.day.replanning.replan`).
``fcfs`` / ``nearest``
    the dispatch rules terminals use today, applied again to what is left whenever the
    day changes.

The planner learns each fact ahead of time: a truck's real arrival ``truck_notice``
seconds before it arrives or before its appointment, whichever is first (gate
appointment systems and trucks' ETAs), a train's ``train_notice`` seconds before
(railway delay notices); a breakdown when it happens (it lasts its drawn repair time);
a stuck twistlock when the move begins. Notices are planned in at the next ``every``
seconds (a planner's cycle), breakdowns and delays at once. Every policy sees the same
draws for a seed (common random numbers), so the policies' figures compare run by run.
The realised day passes the validator against the day as it turned out (its outages).
"""

from __future__ import annotations

import contextlib
import json
import math
import re
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field, replace
from itertools import count, groupby
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yardopt.api import solve
from yardopt.day.events import Event, apply_events
from yardopt.day.replanning import Plan, check_day, replan
from yardopt.day.sweep import Interrupts, RunFile, Workers, sigint_deferred, tell
from yardopt.errors import ModelError
from yardopt.model import Instance
from yardopt.result import Result
from yardopt.tables import train_table
from yardopt.timing.evaluate import kpis
from yardopt.timing.problem import build_problem

#: The policies :func:`simulate` runs.
POLICIES = ("static", "replan", "fcfs", "nearest")
#: The solver each policy plans with.
POLICY_SOLVER = {"static": "fleet", "replan": "fleet", "fcfs": "fcfs", "nearest": "nearest"}


@dataclass(frozen=True)
class Deviations:
    """What differs from the plan, drawn per run.

    Parameters
    ----------
    truck
        ``(mean, sd)`` seconds added to each truck's appointment (normal).
    train
        ``(mean, sd)`` seconds added to each train's arrival and departure (normal; a
        train never arrives before the one ahead of it on its track has left).
    noshow
        Share of delivering trucks that do not come (their moves are cancelled).
    breakdown
        ``(per crane per day, mean repair s)``: breakdowns come as a Poisson process,
        repairs last an exponential time.
    delay
        ``(share of moves, mean extra s)``: moves that take longer (exponential extra).
    truck_notice, train_notice
        How long before it the planner learns a truck's or a train's real time (s).
    """

    truck: tuple[float, float] = (0.0, 600.0)
    train: tuple[float, float] = (0.0, 900.0)
    noshow: float = 0.0
    breakdown: tuple[float, float] = (0.0, 1800.0)
    delay: tuple[float, float] = (0.0, 120.0)
    truck_notice: float = 900.0
    train_notice: float = 3600.0

    def __post_init__(self) -> None:
        for name in ("truck", "train"):
            mean, sd = getattr(self, name)
            if not (math.isfinite(mean) and math.isfinite(sd) and sd >= 0):
                raise ModelError(
                    name, f"needs a finite mean and a standard deviation >= 0, got {(mean, sd)}"
                )
        if not 0 <= self.noshow <= 1:
            raise ModelError("noshow", f"must be a share in [0, 1], got {self.noshow:g}")
        rate, repair = self.breakdown
        if rate < 0 or repair <= 0 or not math.isfinite(rate * repair):
            raise ModelError(
                "breakdown", f"needs a rate >= 0 and a repair time > 0, got {self.breakdown}"
            )
        share, extra = self.delay
        if not 0 <= share <= 1 or extra <= 0 or not math.isfinite(extra):
            raise ModelError("delay", f"needs a share in [0, 1] and a mean > 0 s, got {self.delay}")
        for name in ("truck_notice", "train_notice"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ModelError(name, f"must be > 0 seconds, got {getattr(self, name)!r}")

    def __str__(self) -> str:
        return (
            f"truck=N({self.truck[0]:g},{self.truck[1]:g}),train=N({self.train[0]:g},"
            f"{self.train[1]:g}),noshow={self.noshow:g},breakdown={self.breakdown[0]:g}@"
            f"{self.breakdown[1]:g},delay={self.delay[0]:g}@{self.delay[1]:g}"
        )


_DEVIATION_KEYS = ("truck", "train", "noshow", "breakdown", "delay", "truck_notice", "train_notice")
_NORMAL = re.compile(r"^N\(\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\)$")
_AT = re.compile(r"^([-+0-9.eE]+)\s*@\s*([-+0-9.eE]+)$")


def parse_deviations(text: str) -> Deviations:
    """Deviations from their text, e.g. ``truck=N(0,600),train=N(0,900),noshow=0.02,
    breakdown=0.5@1800,delay=0.05@120`` (breakdowns per crane per day @ mean repair
    seconds; delays: share of moves @ mean extra seconds). Unnamed parts keep their
    defaults (:class:`Deviations`)."""
    values: dict[str, Any] = {}
    parts = [p.strip() for p in re.split(r",(?![^(]*\))", text or "") if p.strip()]
    for part in parts:
        key, _, raw = part.partition("=")
        key, raw = key.strip(), raw.strip()
        if key not in _DEVIATION_KEYS:
            raise ModelError("deviation", f"unknown {key!r} ({', '.join(_DEVIATION_KEYS)})")
        try:
            if key in ("truck", "train"):
                match = _NORMAL.match(raw)
                if match is None:
                    raise ValueError
                values[key] = (float(match[1]), float(match[2]))
            elif key in ("breakdown", "delay"):
                match = _AT.match(raw)
                if match is None:
                    raise ValueError
                values[key] = (float(match[1]), float(match[2]))
            else:
                values[key] = float(raw)
        except ValueError:
            form = {"truck": "N(mean,sd)", "train": "N(mean,sd)", "breakdown": "RATE@REPAIR_S",
                    "delay": "SHARE@EXTRA_S"}.get(key, "a number")  # fmt: skip
            raise ModelError("deviation", f"{part!r}: write {key}={form}") from None
    return Deviations(**values)


@dataclass(frozen=True)
class Draw:
    """What really happens on one run: the events as the planner learns them, and the
    extra seconds of the moves that take longer (learnt when each begins)."""

    events: tuple[Event, ...]
    delays: dict[str, float] = field(default_factory=dict)


def draw(instance: Instance, deviations: Deviations, seed: int) -> Draw:
    """Draw one run's deviations (the same ``seed`` gives the same day)."""
    rng = np.random.default_rng(seed)
    events: list[Event] = []
    events += _trucks(instance, deviations, rng)
    events += _trains(instance, deviations, rng)
    events += _breakdowns(instance, deviations, rng)
    share, extra = deviations.delay
    delays = {}
    for move in instance.moves:
        hit, amount = rng.random(), rng.exponential(extra)
        if hit < share:
            delays[move.id] = float(np.ceil(amount))
    events.sort(key=lambda e: e.time)
    return Draw(tuple(events), delays)


def _trucks(instance: Instance, dev: Deviations, rng: np.random.Generator) -> list[Event]:
    groups: dict[str, list[Any]] = {}
    for m in instance.moves:
        if m.release is None or "lane" not in (m.origin.kind, m.destination.kind):
            continue
        groups.setdefault(m.truck or f"move:{m.id}", []).append(m)
    events = []
    mean, sd = dev.truck
    for key in sorted(groups):
        moves = groups[key]
        appointment = min(float(m.release) for m in moves)
        actual = max(0.0, appointment + rng.normal(mean, sd))
        delivering = all(m.origin.kind == "lane" for m in moves)
        absent = rng.random() < dev.noshow
        learnt = max(0.0, min(appointment, actual) - dev.truck_notice)
        if absent and delivering:
            events += [Event(learnt, "cancel", move=m.id) for m in moves]
        elif key.startswith("move:"):
            events.append(Event(learnt, "truck_arrival", move=moves[0].id, at=actual))
        else:
            events.append(Event(learnt, "truck_arrival", truck=key, at=actual))
    return events


def _trains(instance: Instance, dev: Deviations, rng: np.random.Generator) -> list[Event]:
    events = []
    mean, sd = dev.train
    by_track: dict[str, list[Any]] = {}
    for t in instance.terminal.trains:
        by_track.setdefault(t.track, []).append(t)
    for track in sorted(by_track):
        free_from, told = 0.0, math.inf
        for t in sorted(by_track[track], key=lambda t: t.arrival):
            shift = rng.normal(mean, sd)
            arrival = max(0.0, t.arrival + shift, free_from)
            departure = arrival + (t.departure - t.arrival)
            learnt = max(0.0, min(t.arrival, arrival) - dev.train_notice)
            if arrival > t.arrival + shift + 1e-9:  # held back by the train ahead
                learnt = min(learnt, told)
            told = learnt
            free_from = departure
            arrive = Event(learnt, "train_arrival", train=t.id, at=arrival)
            leave = Event(learnt, "train_departure", train=t.id, at=departure)
            # in the order that keeps the arrival before the departure on the way
            events += [leave, arrive] if arrival > t.arrival else [arrive, leave]
    return events


def _breakdowns(instance: Instance, dev: Deviations, rng: np.random.Generator) -> list[Event]:
    rate, repair = dev.breakdown
    events: list[Event] = []
    if rate <= 0:
        return events
    horizon = _day_end(instance)
    for crane in instance.cranes:
        t = 0.0
        while True:
            t += rng.exponential(86_400.0 / rate)
            if t >= horizon:
                break
            until = t + max(60.0, float(np.ceil(rng.exponential(repair))))
            events.append(Event(float(np.ceil(t)), "crane_down", crane=crane.id, until=until))
            t = until
    return events


def _day_end(instance: Instance) -> float:
    times = [w for i in range(instance.n_moves) for w in instance.window(i) if w is not None]
    return max(times, default=0.0) + 7200.0


#: The realised figures of a run (:meth:`DayRun.row`): the evaluator's, then two of its own.
KPI_COLUMNS = (
    "due_violations", "late_trains", "lateness", "truck_wait_mean", "truck_wait_p95",
    "truck_wait_max", "empty_travel", "makespan", "utilisation", "dropped_moves",
)  # fmt: skip
#: The columns of a runs table (:meth:`DayRun.row`).
ROW_COLUMNS = ("policy", "seed", *KPI_COLUMNS, "events", "replans", "latency_median_s",
               "latency_p95_s", "latency_max_s")  # fmt: skip
#: The columns of a runs file (:func:`run_days`): a row, the run's trains (JSON: train,
#: departure, finish, late), the options it ran with (:func:`options_text`), and last a
#: column a row cut short lacks.
RUN_COLUMNS = (*ROW_COLUMNS, "trains", "options", "complete")


@dataclass(frozen=True)
class DayRun:
    """What one policy realised on one drawn day."""

    policy: str
    seed: int
    schedule: pd.DataFrame
    trajectories: pd.DataFrame | None
    kpis: dict[str, float]
    trains: pd.DataFrame
    latencies: tuple[float, ...]
    events: int
    notes: tuple[str, ...] = ()

    def row(self) -> dict[str, Any]:
        """One row of the runs table."""
        lat = np.asarray(self.latencies) if self.latencies else np.zeros(1)
        return {
            "policy": self.policy,
            "seed": self.seed,
            **self.kpis,
            "events": self.events,
            "replans": len(self.latencies),
            "latency_median_s": float(np.median(lat)),
            "latency_p95_s": float(np.quantile(lat, 0.95)),
            "latency_max_s": float(lat.max()),
        }


def simulate(
    instance: Instance,
    policy: str,
    deviations: Deviations | str = "",
    seed: int = 0,
    *,
    plan_time: float = 30.0,
    replan_time: float = 0.5,
    iterations: tuple[int, int] | None = None,
    every: float = 300.0,
    stability: float = 300.0,
    slack: float = 900.0,
    morning: Any = None,
    progress: Callable[[str], None] | None = None,
    interrupted: Callable[[], bool] | None = None,
) -> DayRun:
    """Run one drawn day under ``policy`` (see the module docstring).

    A Ctrl-C ends the run with ``KeyboardInterrupt``: a day planned on a search cut short
    is not the day asked for, so nothing of it is returned.

    Parameters
    ----------
    plan_time
        Seconds for the morning plan (``static``, ``replan``).
    replan_time
        Seconds for each re-plan (``replan``).
    iterations
        ``(morning, re-plan)`` iteration limits instead of the time limits: the run
        then does not depend on the machine's speed (same seed, same day).
    every
        The planner's cycle: notices are planned in at the next multiple of it (0: at
        once). Must be shorter than both notices.
    slack
        The re-plans' time in hand before each due time (``replan``; see
        :func:`yardopt.day.replanning.replan`): 900 s kept every train on time on the
        simulated days of 800 moves where none kept them all (benchmarks/README.md).
    morning
        A morning plan to start from (a :class:`~yardopt.result.Result`), so several
        policies share one; by default made here.
    interrupted
        Asked after each re-plan: True ends the run as a Ctrl-C does (a Ctrl-C that
        landed where the re-plan's solve caught it, :func:`run_days`).
    """
    if policy not in POLICIES:
        raise ModelError("policy", f"unknown policy {policy!r} (one of {', '.join(POLICIES)})")
    dev = parse_deviations(deviations) if isinstance(deviations, str) else deviations
    check_options(dev, every=every, stability=stability, slack=slack, plan_time=plan_time,
                  replan_time=replan_time, iterations=iterations)  # fmt: skip
    drawn = draw(instance, dev, seed)
    solver = POLICY_SOLVER[policy]
    known = [e for e in drawn.events if e.time <= 0]
    pending = [e for e in drawn.events if e.time > 0]
    start = apply_events(instance, known, 0.0).instance
    if morning is None or policy in ("fcfs", "nearest"):
        morning = _morning(start, solver, plan_time, iterations, seed)
    current = Plan.of(morning)
    revealed: set[str] = set()
    latencies: list[float] = []
    now = 0.0
    notes: list[str] = []
    while True:
        end_of_day = float(current.schedule["end"].max())
        urgent = [e.time for e in pending if e.kind == "crane_down"]
        notices = [e.time for e in pending if e.kind != "crane_down"]
        t_notice = min(notices, default=math.inf)
        if every > 0 and math.isfinite(t_notice):
            t_notice = math.ceil(t_notice / every - 1e-9) * every
        t_delay, delayed = _next_delay(current.schedule, drawn.delays, revealed, now)
        t_next = min(t_notice, min(urgent, default=math.inf), t_delay)
        if not math.isfinite(t_next) or t_next >= end_of_day:
            break
        arrived = [e for e in pending if e.time <= t_next]
        pending = [e for e in pending if e.time > t_next]
        arrived = [replace(e, time=t_next) for e in arrived]
        if delayed is not None and t_delay <= t_next:
            revealed.add(delayed)
            arrived.append(Event(t_next, "move_delay", move=delayed, extra=drawn.delays[delayed]))
        known += arrived
        began = time.perf_counter()
        rule = "static" if policy == "static" else solver
        result = replan(instance, current, known, t_next, solver=rule,
                        time_limit=None if iterations else replan_time,
                        max_iterations=iterations[1] if iterations else None,
                        seed=seed, stability=stability, checked=False,
                        slack=slack if policy == "replan" else 0.0)  # fmt: skip
        latencies.append(time.perf_counter() - began)
        if result.stop_reason == "interrupted" or (interrupted is not None and interrupted()):
            raise KeyboardInterrupt  # the search was cut short: not the day asked for
        current = Plan.of(result)
        now = t_next
        if progress is not None:
            progress(f"{policy} seed {seed}: {now:,.0f} s, {len(latencies)} re-plans, "
                     f"{len(pending)} events to come")  # fmt: skip
    day = apply_events(instance, known, math.inf)
    check_day(day, current.schedule, current.trajectories)
    notes += day.notes
    figures = _realised(day.instance, current.schedule, len(instance.moves) - day.instance.n_moves)
    return DayRun(
        policy=policy,
        seed=seed,
        schedule=current.schedule,
        trajectories=current.trajectories,
        kpis=figures,
        trains=_train_lateness(day.instance, current.schedule),
        latencies=tuple(latencies),
        events=len(drawn.events) + len(revealed),
        notes=tuple(notes),
    )


def _morning(
    start: Instance, solver: str, plan_time: float, iterations: tuple[int, int] | None, seed: int
) -> Result:
    """The plan made before the day begins, with what is known then (a Ctrl-C during
    its search raises ``KeyboardInterrupt``: a plan cut short is not the one asked for)."""
    if solver != "fleet":  # the dispatch rules take no time to speak of
        result = solve(start, solver, seed=seed)
    elif iterations:
        result = solve(start, solver, max_iterations=iterations[0], seed=seed)
    else:
        result = solve(start, solver, time_limit=plan_time, seed=seed)
    if result.stop_reason == "interrupted":
        raise KeyboardInterrupt
    return result


def check_options(
    deviations: Deviations,
    *,
    every: float,
    stability: float,
    slack: float,
    plan_time: float,
    replan_time: float,
    iterations: tuple[int, int] | None = None,
) -> None:
    """Refuse what no run could use, before the first run (each a :class:`ModelError`
    naming the option): a planner's cycle no shorter than a notice (it would plan the
    news in after it came true), a stability or slack that is no time (re-planning
    checks those only at the first re-plan, after the morning plan), limits that are
    not positive."""
    if not 0 <= every < min(deviations.truck_notice, deviations.train_notice):
        raise ModelError(
            "every",
            f"must be >= 0 s and shorter than the notices ({deviations.truck_notice:g} s, "
            f"{deviations.train_notice:g} s), got {every!r}",
        )
    for name, value in (("stability", stability), ("slack", slack)):
        if not (math.isfinite(value) and value >= 0):
            raise ModelError(name, f"must be >= 0 seconds, got {value!r}")
    for name, value in (("plan_time", plan_time), ("replan_time", replan_time)):
        if not (math.isfinite(value) and value > 0):
            raise ModelError(name, f"must be > 0 seconds, got {value!r}")
    if iterations is not None and (
        len(iterations) != 2 or not all(isinstance(i, int) and i >= 1 for i in iterations)
    ):
        raise ModelError("iterations", f"needs two whole numbers >= 1, got {iterations!r}")


def _next_delay(
    schedule: pd.DataFrame, delays: dict[str, float], revealed: set[str], now: float
) -> tuple[float, str | None]:
    """When the next drawn delay shows (a tick after its move is picked), and its move."""
    if not delays:
        return math.inf, None
    rows = schedule[schedule["move"].isin(delays.keys()) & ~schedule["move"].isin(revealed)]
    rows = rows[rows["pick"] >= now - 1e-9]
    if not len(rows):
        return math.inf, None
    first = rows.sort_values("pick").iloc[0]
    return float(first["pick"]) + 0.1, str(first["move"])


def _realised(instance: Instance, schedule: pd.DataFrame, dropped: int) -> dict[str, float]:
    figures = kpis(schedule)
    cranes = len(instance.cranes)
    span = float(schedule["end"].max() - min(0.0, float(schedule["start"].min())))
    work = figures["empty_travel"] + figures["loaded_travel"] + figures["handling"]
    out = {k: float(figures[k]) for k in KPI_COLUMNS[:-2]}
    out["utilisation"] = work / (cranes * span) if span > 0 else 0.0
    out["dropped_moves"] = float(dropped)
    return out


def _train_lateness(instance: Instance, schedule: pd.DataFrame) -> pd.DataFrame:
    """Each train of the realised day: due, finished, how late and why (the evaluator's
    train table, judged against the day as it turned out)."""
    return train_table(instance, build_problem(instance), schedule)


def simulate_runs(
    instance: Instance,
    policies: Sequence[str] = POLICIES,
    deviations: Deviations | str = "",
    runs: int = 30,
    seed: int = 0,
    *,
    plan_time: float = 30.0,
    replan_time: float = 0.5,
    iterations: tuple[int, int] | None = None,
    every: float = 300.0,
    stability: float = 300.0,
    slack: float = 900.0,
    progress: Callable[[str], None] | None = None,
    keep: list[DayRun] | None = None,
    workers: int = 1,
    cluster: str | Any | None = None,
) -> pd.DataFrame:
    """``runs`` drawn days (seeds ``seed``, ``seed + 1``, ...) under every policy: one
    row per run and policy (:data:`ROW_COLUMNS`). ``static`` and ``replan`` share each
    day's morning plan. ``keep`` collects every :class:`DayRun` (schedules, per-train
    lateness). A Ctrl-C raises ``KeyboardInterrupt``; :func:`run_days` keeps the runs
    done before it, in a file that a later call resumes from. ``workers`` (processes
    of this machine) and ``cluster`` (a Dask scheduler) run the days elsewhere, a task
    a day, as :func:`run_days` does."""

    def kept(run: DayRun, done: int, todo: int) -> None:
        if keep is not None:
            keep.append(run)
        if progress is not None:
            progress(f"run {run.seed - seed + 1}/{runs} {run.policy}: truck wait mean "
                     f"{run.kpis['truck_wait_mean']:,.1f} s, lateness "
                     f"{run.kpis['lateness']:,.0f} s")  # fmt: skip

    done = run_days(instance, policies, deviations, runs, seed, plan_time=plan_time,
                    replan_time=replan_time, iterations=iterations, every=every,
                    stability=stability, slack=slack, progress=progress,
                    on_run=kept, workers=workers, cluster=cluster)  # fmt: skip
    if done.interrupted:
        raise KeyboardInterrupt
    return done.table[list(ROW_COLUMNS)]


@dataclass(frozen=True)
class Runs:
    """What :func:`run_days` did: the runs asked for that are finished, in their order
    (seed, then policy; :data:`RUN_COLUMNS`), how many of them came from the file, and
    whether a Ctrl-C ended the sweep before every one was run."""

    table: pd.DataFrame
    asked: int
    resumed: int = 0
    other: int = 0
    interrupted: bool = False


def run_days(
    instance: Instance,
    policies: Sequence[str] = POLICIES,
    deviations: Deviations | str = "",
    runs: int = 30,
    seed: int = 0,
    *,
    plan_time: float = 30.0,
    replan_time: float = 0.5,
    iterations: tuple[int, int] | None = None,
    every: float = 300.0,
    stability: float = 300.0,
    slack: float = 900.0,
    out: str | Path | None = None,
    progress: Callable[[str], None] | None = None,
    on_start: Callable[[Sequence[tuple[str, int]]], None] | None = None,
    on_run: Callable[[DayRun, int, int], None] | None = None,
    workers: int = 1,
    cluster: str | Any | None = None,
) -> Runs:
    """:func:`simulate_runs`, each run written to ``out`` as it ends and resumed from it.

    Every option is checked before the first run. With ``out`` (a CSV file, made now if
    missing), each finished run is appended to it as one whole line, flushed to disk,
    so a sweep killed at any point leaves a file of the runs it finished; a later call
    with the same options (:func:`options_text`) runs only the (policy, seed) pairs
    the file lacks. Rows of other options stay in the file, outside the table
    (``Runs.other``). The first Ctrl-C ends the sweep at once: the run under way is
    dropped (a day planned on a search cut short is no measurement), the finished
    ones are returned with ``interrupted`` set. ``on_start(todo)`` is told the (policy,
    seed) pairs left to run before the first, ``on_run(run, done, todo)`` of each
    new run.

    With ``cluster`` (a Dask scheduler's address or a ``distributed.Client``) or
    ``workers`` > 1 (processes here) each drawn day is a task with all its policies
    (static and replan share its morning plan), its rows written as it ends; a task
    whose worker died is run again (:class:`~yardopt.day.sweep.Workers`). With
    ``iterations`` the rows are a local run's, but the latencies. A scheduler out of
    reach is refused before ``on_start``. A Ctrl-C cancels the days under way.
    """
    policies = list(policies)
    _check_sweep(policies, runs, seed)
    dev = _as_dev(deviations)
    limits: dict[str, Any] = {"plan_time": plan_time, "replan_time": replan_time,
                              "iterations": iterations, "every": every,
                              "stability": stability, "slack": slack}  # fmt: skip
    check_options(dev, **limits)
    options = options_text(instance, dev, **limits)
    # a cluster is connected to before anything is read, said or run: one out of reach
    # is one line, nothing written
    elsewhere = cluster is not None or workers > 1
    where = Workers(workers=workers, cluster=cluster) if elsewhere else None
    with where or contextlib.nullcontext():
        store = RunFile(Path(out), RUN_COLUMNS) if out is not None else None
        previous = store.read() if store is not None else pd.DataFrame(columns=list(RUN_COLUMNS))
        mine = previous[previous["options"] == options]
        rows = {(str(r["policy"]), int(r["seed"])): r for r in mine.to_dict("records")}
        asked = [(p, seed + r) for r in range(runs) for p in policies]
        resumed = sum(key in rows for key in asked)
        todo = [key for key in asked if key not in rows]
        done = count(1)

        def record(run: DayRun) -> None:
            row = {**run.row(), "trains": _trains_json(run.trains), "options": options,
                   "complete": True}  # fmt: skip
            with sigint_deferred():  # the row kept and written, or neither
                rows[(run.policy, run.seed)] = row
                if store is not None:
                    store.append(row)
            if on_run is not None:
                on_run(run, next(done), len(todo))

        if on_start is not None:
            on_start(todo)
        days = [(s, tuple(p for p, _ in pairs)) for s, pairs in groupby(todo, key=lambda k: k[1])]
        tasks = [_DayTask(instance, dev, s, day_policies, limits) for s, day_policies in days]
        # one day on this machine's processes is run here: no pool to start for it
        interrupted = _run_days(tasks, where if cluster is not None or len(tasks) > 1 else None,
                                record, progress)  # fmt: skip
    table = pd.DataFrame([rows[k] for k in asked if k in rows], columns=list(RUN_COLUMNS))
    return Runs(table=table, asked=len(asked), resumed=resumed,
                other=len(previous) - len(mine), interrupted=interrupted)  # fmt: skip


def _run_days(
    tasks: Sequence[_DayTask],
    where: Workers | None,
    record: Callable[[DayRun], None],
    progress: Callable[[str], None] | None,
) -> bool:
    """Every day's runs, each recorded as it ends: here, one after the other, or as
    tasks of ``where``; whether a Ctrl-C stopped them."""
    with Interrupts() as interrupts:
        try:
            if where is None:
                for t in tasks:
                    for run in _day_runs(t.instance, t.deviations, t.seed, t.policies, t.limits,
                                         progress=progress,
                                         interrupted=interrupts.pending):  # fmt: skip
                        record(run)
            else:
                with contextlib.closing(where.completed(_run_day, tasks, progress)) as ends:
                    for runs_of_a_day in ends:
                        for run in runs_of_a_day:
                            record(run)
        except KeyboardInterrupt:
            return True
    return False


@dataclass(frozen=True)
class _DayTask:
    """One drawn day's runs, as a task for another process (:func:`_run_day`)."""

    instance: Instance
    deviations: Deviations
    seed: int
    policies: tuple[str, ...]
    limits: dict[str, Any]


def _run_day(task: _DayTask) -> list[DayRun]:
    """A drawn day under each of its policies, on a worker; its progress goes back to
    the sweep (:func:`~yardopt.day.sweep.tell`)."""
    return list(_day_runs(task.instance, task.deviations, task.seed, task.policies,
                          task.limits, progress=tell, interrupted=None))  # fmt: skip


def _day_runs(
    instance: Instance,
    dev: Deviations,
    seed: int,
    policies: Sequence[str],
    limits: dict[str, Any],
    *,
    progress: Callable[[str], None] | None,
    interrupted: Callable[[], bool] | None,
) -> Iterator[DayRun]:
    """The drawn day of ``seed`` under each policy in turn, static and replan from one
    morning plan, made when the first of them comes."""
    shared: Result | None = None
    for policy in policies:
        if policy in ("static", "replan") and shared is None:
            known = [e for e in draw(instance, dev, seed).events if e.time <= 0]
            start = apply_events(instance, known, 0.0).instance
            shared = _morning(start, "fleet", limits["plan_time"], limits["iterations"], seed)
            if interrupted is not None and interrupted():
                raise KeyboardInterrupt
        yield simulate(instance, policy, dev, seed, morning=shared, progress=progress,
                       interrupted=interrupted, **limits)  # fmt: skip


def _check_sweep(policies: Sequence[str], runs: int, seed: int) -> None:
    unknown = [p for p in policies if p not in POLICIES]
    if unknown or not policies or len(set(policies)) < len(policies):
        shown = ", ".join(policies) or "(none)"
        raise ModelError("policy", f"needs each of {', '.join(POLICIES)} once at most, got "
                         f"{shown}")  # fmt: skip
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise ModelError("runs", f"must be a whole number >= 1, got {runs!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ModelError("seed", f"must be a whole number >= 0, got {seed!r}")


def options_text(
    instance: Instance,
    deviations: Deviations,
    *,
    plan_time: float,
    replan_time: float,
    iterations: tuple[int, int] | None,
    every: float,
    stability: float,
    slack: float,
) -> str:
    """What a run ran with besides its policy and seed, as the runs file keeps it: a run
    is resumed only under the same (numbers exact, as ``repr`` writes them)."""
    dev = ",".join(f"{k}={v!r}" for k, v in asdict(deviations).items())
    if iterations:  # the time limits then play no part
        limits = f"iterations={list(iterations)!r}"
    else:
        limits = f"plan_time={float(plan_time)!r},replan_time={float(replan_time)!r}"
    cycle = f"every={float(every)!r},stability={float(stability)!r},slack={float(slack)!r}"
    return f"instance={instance.name!r},moves={instance.n_moves};{dev};{limits},{cycle}"


def replans_ahead(instance: Instance, deviations: Deviations, seed: int, every: float) -> int:
    """About how many re-plans a drawn day brings (the day of ``seed``): one a planner's
    tick with news, a breakdown and a delayed move each; fewer where they fall after
    the day's last move."""
    drawn = draw(instance, deviations, seed)
    ticks = set()
    for e in drawn.events:
        if e.time <= 0:
            continue  # known in the morning
        if e.kind == "crane_down" or every <= 0:
            ticks.add(e.time)
        else:
            ticks.add(math.ceil(e.time / every - 1e-9) * every)
    return len(ticks) + len(drawn.delays)


def _trains_json(trains: pd.DataFrame) -> str:
    shown = trains.reindex(columns=["train", "departure", "finish", "late"])
    return json.dumps([
        {"train": str(t.train), "departure": float(t.departure), "finish": float(t.finish),
         "late": float(t.late)} for t in shown.itertuples()
    ])  # fmt: skip


def trains_of(table: pd.DataFrame) -> pd.DataFrame:
    """Every train of every run of a runs table of :func:`run_days` (its ``trains``
    column), as :func:`trains_table` gives them."""
    columns = ["policy", "seed", "train", "departure", "finish", "late"]
    rows = [
        {"policy": r["policy"], "seed": int(r["seed"]), **t}
        for r in table.to_dict("records")
        for t in json.loads(r["trains"])
    ]
    return pd.DataFrame(rows, columns=columns)


def _as_dev(deviations: Deviations | str) -> Deviations:
    return parse_deviations(deviations) if isinstance(deviations, str) else deviations


#: The realised figures the summary reports (mean and spread across runs).
SUMMARY = (
    "late_trains", "lateness", "truck_wait_mean", "truck_wait_p95", "empty_travel",
    "utilisation", "latency_median_s", "latency_p95_s", "latency_max_s",
)  # fmt: skip


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Per policy: the mean and standard deviation of each realised figure, and the
    latency's median, 95th percentile and maximum over every re-plan's run figures."""
    out = []
    for policy, rows in runs.groupby("policy", sort=False):
        row: dict[str, Any] = {"policy": policy, "runs": len(rows)}
        for key in (k for k in SUMMARY if not k.startswith("latency")):
            row[f"{key}_mean"] = float(rows[key].mean())
            row[f"{key}_sd"] = float(rows[key].std(ddof=1)) if len(rows) > 1 else 0.0
        row["replans_mean"] = float(rows["replans"].mean())
        row["latency_median_s"] = float(rows["latency_median_s"].median())
        row["latency_p95_s"] = float(rows["latency_p95_s"].quantile(0.95))
        row["latency_max_s"] = float(rows["latency_max_s"].max())
        out.append(row)
    return pd.DataFrame(out)


def trains_table(runs: Sequence[DayRun]) -> pd.DataFrame:
    """Every train of every run: when it was due to leave, when its last box was done,
    and how late (one row per policy, seed and train)."""
    frames = [run.trains.assign(policy=run.policy, seed=run.seed) for run in runs]
    columns = ["policy", "seed", "train", "departure", "finish", "late"]
    if not frames:
        return pd.DataFrame(columns=columns)
    return pd.concat(frames, ignore_index=True)[columns]
