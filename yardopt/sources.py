"""Instance sources: where a problem comes from, and how a result is checked against it.

Every kind of input (a yard instance, a GCSPET file, a TSPLIB file, a bare
:class:`~yardopt.timing.problem.Problem`) is a :class:`Source`: it gives the problem solvers
see and re-checks a result independently of the solver that made it (the evaluator
and the validator for yard plans, GCSPET's own rules, the file's matrix for TSPLIB).
:data:`READERS` maps file suffixes to readers, so the command line, the benchmark
runner and :func:`yardopt.solve` share one path; a new format is one reader here.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Protocol

import pandas as pd

from yardopt.errors import ModelError, SolverError
from yardopt.io.gcspet import GcspetInstance, read_gcspet, trajectories_of
from yardopt.io.instance_file import read_instance
from yardopt.io.tsplib import TsplibInstance, read_tsplib, tour_cost
from yardopt.model import Instance
from yardopt.motion import KinematicModel
from yardopt.motion.families import plain_motion
from yardopt.objectives import KPI_OF, Cost, Objective
from yardopt.result import Result
from yardopt.timing.evaluate import double_cycles, evaluate, single_cycle_routes, train_side
from yardopt.timing.problem import Problem, build_problem
from yardopt.timing.validate import gcspet_problems, schedule_problems


class Source(Protocol):
    """What :func:`yardopt.solve` needs of an input."""

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> str: ...

    @property
    def n_moves(self) -> int: ...

    @property
    def n_cranes(self) -> int: ...

    @property
    def instance(self) -> Any:
        """What the source was made from (the instance, or the problem)."""

    def problem(self, objective: str | Objective | None, waiting_weight: float = 1.0) -> Problem:
        """The problem solvers see, judged by ``objective`` as the caller gave it (a
        name, a text, an :class:`Objective`, or ``None`` for the source's default): the
        objective is resolved once, here, where the problem is built."""

    def attach(self, problem: Problem, result: Result) -> Result: ...


# --------------------------------------------------------------------- yard instances


@dataclass(frozen=True)
class YardSource:
    """A yard instance: built into matrices by the travel-time model, results timed by
    the evaluator and checked by the validator."""

    instance: Instance
    kind: str = "yard"
    #: Validate each plan and add the comparisons (single cycling, no swing control);
    #: off only where a caller validates the whole of what it builds from the plans
    #: (the day simulation validates the realised day).
    checked: bool = True

    @property
    def name(self) -> str:
        return str(self.instance.name)

    @property
    def n_moves(self) -> int:
        return int(self.instance.n_moves)

    @property
    def n_cranes(self) -> int:
        return len(self.instance.cranes)

    def problem(self, objective: str | Objective | None, waiting_weight: float = 1.0) -> Problem:
        return build_problem(self.instance, objective=objective, waiting_weight=waiting_weight)

    def attach(self, problem: Problem, result: Result) -> Result:
        attached = attach_schedule(
            self.instance, result, objective=problem.objective, checked=self.checked
        )
        if not self.instance.terminal.trains or attached.schedule is None:
            return attached
        return replace(attached, trains=train_table(self.instance, problem, attached.schedule))


def train_table(instance: Any, problem: Problem, schedule: pd.DataFrame) -> pd.DataFrame:
    """One row per train: when it may leave, when its last box is done in the plan, how
    late that is, and why: ``earliest_finish`` is when its last box could be done at
    the earliest in any plan (its releases, the cranes' reach, the slots' order), so a
    train late although it could finish in time is late for the plan's choices (crane
    capacity, conflicts), and one whose earliest finish is past its departure cannot
    leave on time in any plan."""
    from yardopt.timing.bounds import earliest_completion

    earliest = earliest_completion(problem) * problem.unit
    index = {m.id: i for i, m in enumerate(instance.moves)}
    rows = []
    for train in instance.terminal.trains:
        mine = schedule[schedule["train"] == train.id]
        if mine.empty:
            continue
        finish = float(mine["end"].max())
        could = max(float(earliest[index[m] + 1]) for m in mine["move"])
        late = max(0.0, finish - train.departure)
        if late <= 1e-9:
            why = ""
        elif could > train.departure + 1e-9:
            why = "cannot leave on time in any plan: its boxes cannot all be done by then"
        else:
            why = "could leave on time: this plan gives its boxes to the cranes too late"
        rows.append(
            {
                "train": train.id,
                "track": train.track,
                "arrival": train.arrival,
                "departure": train.departure,
                "moves": len(mine),
                "finish": finish,
                "earliest_finish": could,
                "late": late,
                "late_moves": int((mine["lateness"] > 1e-9).sum()),
                "why": why,
            }
        )
    return pd.DataFrame(rows)


def attach_schedule(
    instance: Any,
    result: Result,
    *,
    objective: Objective,
    checked: bool = True,
) -> Result:
    """Re-cost a result with the evaluator, check it with the validator, attach both
    (``checked=False``: the evaluator only, for callers that validate what they build).
    ``objective`` is the problem's (``problem.objective``): the one the plan was made for.

    Raises
    ------
    SolverError
        If the validator finds the plan breaks a rule (a bug, not a user error).
    """
    routes = [[n - 1 for n in route] for route in result.routes]
    order = None if result.order is None else [n - 1 for n in result.order]
    schedule = evaluate(instance, routes, order=order)
    if checked:
        problems = schedule_problems(
            instance, schedule.timeline, trajectories=schedule.trajectories
        )
        if problems:
            raise SolverError(f"{result.solver} produced an invalid schedule: {problems[0]}")
    figures = dict(schedule.kpis)
    sides = {train_side(instance, i) for i in range(instance.n_moves)}
    if checked and {-1, 1} <= sides and not instance.precedences:
        # unloading and loading mix: how much pairing them saves (single cycling is
        # only comparable where no move waits for another)
        figures["double_cycles"] = double_cycles(instance, routes)
        single = evaluate(instance, single_cycle_routes(instance, routes), trajectories=False)
        figures["double_cycle_saving"] = single.kpis["makespan"] - figures["makespan"]
    if checked and any(not plain_motion(c.motion) for c in instance.cranes):
        # the same order timed without swing control: what the control costs
        plain = evaluate(
            instance,
            routes,
            models=[KinematicModel()] * len(instance.cranes),
            order=order,
            trajectories=False,
        )
        figures["swing_overhead"] = figures["makespan"] - plain.kpis["makespan"]
    components = {c: float(figures[KPI_OF[c]]) for c in objective.uses}
    return replace(
        result,
        schedule=schedule.timeline,
        trajectories=schedule.trajectories,
        kpis=figures,
        objective=objective.evaluate(components),
        objective_name=objective.name,
        components=components,
    )


# --------------------------------------------------------------------- GCSPET


@dataclass(frozen=True)
class GcspetSource:
    """A GCSPET instance (Guo et al. 2018): results timed by the problem's own
    interference timing and checked against GCSPET's rules."""

    instance: GcspetInstance
    kind: str = "gcspet"

    @property
    def name(self) -> str:
        return str(self.instance.name)

    @property
    def n_moves(self) -> int:
        return int(self.instance.n_jobs)

    @property
    def n_cranes(self) -> int:
        return int(self.instance.n_cranes)

    def problem(self, objective: str | Objective | None, waiting_weight: float = 1.0) -> Problem:
        return self.instance.problem(objective, waiting_weight)

    def attach(self, problem: Problem, result: Result) -> Result:
        return attach_gcspet(self.instance, problem, result)


def gcspet_timing(instance: Any, problem: Problem, result: Result) -> tuple[pd.DataFrame, Any]:
    """One row per job of a GCSPET result, and the problem's interference timing."""
    timing = problem.interference_timing(result.routes, result.order)
    rows = []
    for k, route in enumerate(result.routes):
        for seq, node in enumerate(route):
            c = node - 1
            start, end = int(timing.start[node]), int(timing.end[node])
            rows.append(
                {
                    "crane": problem.crane_ids[k],
                    "seq": seq,
                    "job": str(instance.ids[c]),
                    "position": int(instance.positions[c]),
                    "kind": ("truck" if instance.truck[c] else "train")
                    + (" load" if instance.loading[c] else " unload"),
                    "arrival": int(instance.arrival[c]),
                    "start": start,
                    "end": end,
                    "interference_wait": int(timing.interference_wait[node]),
                    "sojourn": end - int(instance.arrival[c]) if instance.truck[c] else None,
                }
            )
    return pd.DataFrame(rows), timing


def attach_gcspet(instance: Any, problem: Problem, result: Result) -> Result:
    """Time a GCSPET result, check it with the independent validator, attach KPIs."""
    table, timing = gcspet_timing(instance, problem, result)
    paths = trajectories_of(instance, timing.trajectories)
    problems = gcspet_problems(instance, paths)
    if problems:
        raise SolverError(f"{result.solver} produced an invalid schedule: {problems[0]}")
    rails = {"bounded": "GCSPET.jl's crane zones", "open": "running on past the end bays"}
    said = f"rails {instance.rails} ({rails.get(instance.rails, '')})"
    result = replace(result, message=f"{result.message}; {said}" if result.message else said)
    sojourn = table["sojourn"].dropna()
    components = problem.timed_components(timing.start, timing.end)
    if "empty_travel" in problem.objective.uses:
        components["empty_travel"] = float(
            sum(problem.arc_travel(k, r).sum() for k, r in enumerate(result.routes))
        )
    components = {c: components[c] for c in problem.objective.uses}
    figures = {
        "makespan": float(table["end"].max()),
        "moves": float(len(table)),
        "truck_sojourn_total": float(sojourn.sum()),
        "truck_sojourn_mean": float(sojourn.mean()) if len(sojourn) else 0.0,
        "interference_wait": float(table["interference_wait"].sum()),
        "lateness": components.get("lateness", 0.0),
    }
    frames = [
        pd.DataFrame(
            {"crane": str(c), "t": t, "x": x, "move": [str(v) if v >= 0 else "" for v in j]}
        )
        for c, (x, t, j) in paths.items()
    ]
    return replace(
        result,
        schedule=table,
        trajectories=pd.concat(frames, ignore_index=True),
        kpis=figures,
        objective=problem.objective.evaluate(components),
        objective_name=problem.objective.name,
        components=components,
    )


# --------------------------------------------------------------------- TSPLIB


@dataclass(frozen=True)
class TsplibSource:
    """A TSPLIB file: the closed tour is re-costed from the file's own matrix."""

    instance: TsplibInstance
    kind: str = "tsplib"
    n_cranes: int = 1

    @property
    def name(self) -> str:
        return str(self.instance.name)

    @property
    def n_moves(self) -> int:
        return int(self.instance.dimension)

    def problem(self, objective: str | Objective | None, waiting_weight: float = 1.0) -> Problem:
        return self.instance.problem(objective)

    def attach(self, problem: Problem, result: Result) -> Result:
        tour = [0, *result.routes[0]]
        if sorted(tour) != list(range(self.instance.dimension)):
            raise SolverError(f"{result.solver} returned a tour that is not a permutation")
        cost = float(tour_cost(self.instance.matrix, tour))  # from the file, not the solver
        if cost != result.cost[0]:
            raise SolverError(
                f"{result.solver} reports cost {result.cost[0]:g}, the file's matrix {cost:g}"
            )
        return replace(result, components={"tour": cost}, objective=Cost((cost,), ("tour",)))


# --------------------------------------------------------------------- bare problems


@dataclass(frozen=True)
class ProblemSource:
    """A :class:`Problem` built by the caller: its result is the problem's own cost."""

    given: Problem
    kind: str = "problem"

    @property
    def name(self) -> str:
        return self.given.name

    @property
    def instance(self) -> Problem:
        return self.given

    @property
    def n_moves(self) -> int:
        return self.given.n_moves

    @property
    def n_cranes(self) -> int:
        return self.given.n_cranes

    def problem(self, objective: str | Objective | None, waiting_weight: float = 1.0) -> Problem:
        if objective is None:
            return self.given
        return self.given.with_objective(objective, waiting_weight)

    def attach(self, problem: Problem, result: Result) -> Result:
        components = problem.components(result.routes, result.order)
        return replace(result, components={c: components[c] for c in problem.objective.uses})


# --------------------------------------------------------------------- reading


def _read_yard(path: str | Path) -> Source:
    return YardSource(read_instance(path))


def _read_gcspet(path: str | Path) -> Source:
    return GcspetSource(read_gcspet(path))


def _read_tsplib(path: str | Path) -> Source:
    return TsplibSource(read_tsplib(path))


#: File suffix -> reader.
READERS: dict[str, Callable[[str | Path], Source]] = {
    ".yaml": _read_yard,
    ".yml": _read_yard,
    ".json": _read_yard,
    ".dat": _read_gcspet,
    ".sched": _read_gcspet,
    ".tsp": _read_tsplib,
    ".atsp": _read_tsplib,
}


def read_source(path: str | Path) -> Source:
    """Read any instance file yardopt knows, by its suffix."""
    suffix = Path(path).suffix.lower()
    reader = READERS.get(suffix)
    if reader is None:
        known = ", ".join(sorted(READERS))
        raise ModelError(
            "", f"unknown file type {suffix or '(none)'!r} (known: {known})", str(path)
        )
    return reader(path)


def as_source(thing: Any) -> Source:
    """A source for what a caller passed: a source, an instance, a problem, or the path
    of an instance file (read by its suffix)."""
    if isinstance(thing, str | Path):
        return read_source(thing)
    adapters: Mapping[type, Callable[[Any], Any]] = {
        Instance: YardSource,
        GcspetInstance: GcspetSource,
        TsplibInstance: TsplibSource,
        Problem: ProblemSource,
    }
    for kind, adapter in adapters.items():
        if isinstance(thing, kind):
            source: Source = adapter(thing)
            return source
    if all(hasattr(thing, a) for a in ("problem", "attach", "kind")):
        found: Source = thing
        return found
    raise ModelError(
        "instance",
        f"cannot solve a {type(thing).__name__}: pass an Instance, a GCSPET or TSPLIB "
        "instance, a Problem, or an instance file's path",
    )
