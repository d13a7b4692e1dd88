"""The top-level call: ``yardopt.solve(instance, solver="nearest", ...)``."""

from __future__ import annotations

import importlib
import logging
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import pandas as pd

from yardopt.errors import UnsupportedProblem, YardoptError
from yardopt.evaluate import double_cycles, evaluate, single_cycle_routes, train_side
from yardopt.interference import Timing
from yardopt.io.gcspet import GcspetInstance
from yardopt.model import Instance
from yardopt.motion import KinematicModel
from yardopt.problem import Problem, build_problem
from yardopt.result import Result
from yardopt.validate import schedule_problems

log = logging.getLogger("yardopt")
#: Motion models that do not control swing.
PLAIN_MOTION = ("kinematic", "trapezoid")


def _solvers() -> Any:
    # yardopt reaches the solvers only through the registry, so the domain
    # package never depends on a solver module (or on OR-Tools) at import time
    return importlib.import_module("solvers")


def available_solvers() -> dict[str, Any]:
    """Installed solvers by name (the registry ``solvers.SOLVERS``)."""
    return dict(_solvers().SOLVERS)


def solve(
    instance: Instance | Problem | GcspetInstance,
    solver: str = "nearest",
    *,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    no_improvement: int | None = None,
    seed: int = 0,
    objective: str | None = None,
    waiting_weight: float = 1.0,
    warm_start: Sequence[Sequence[int | str]] | None = None,
    callbacks: Sequence[Any] = (),
    options: Mapping[str, Any] | None = None,
) -> Result:
    """Solve an instance (or a bare :class:`Problem`) with a registered solver.

    Parameters
    ----------
    instance
        A yard instance, a GCSPET instance (:func:`yardopt.io.gcspet.read_gcspet`),
        or a problem such as a TSPLIB matrix.
    solver
        A name from ``solvers.SOLVERS`` (``yardopt solvers`` lists them), or ``auto``:
        ``aco`` for one crane, ``fleet`` for several.
    time_limit, max_iterations, no_improvement
        Stopping criteria; the search ends when any is met.
    seed
        Seed for stochastic solvers (each builds its own generator).
    objective, waiting_weight
        One of :data:`yardopt.problem.OBJECTIVES`; by default ``makespan``, and for a
        GCSPET instance Guo et al.'s ``makespan_waiting`` (makespan + truck sojourn).
    warm_start
        A move order per crane (move ids or 1-based nodes) to start from.
    options
        Keyword arguments for the solver's constructor (its parameters).

    Returns
    -------
    Result
        With ``schedule`` and ``kpis`` from the independent evaluator for yard
        instances; the schedule has passed the validator.
    """
    registry = _solvers()
    if solver == "auto":  # the ant colony for one crane, the fleet search for several
        several = isinstance(instance, GcspetInstance) or (
            len(instance.cranes) > 1 if isinstance(instance, Instance) else instance.interference
        )
        solver = "fleet" if several else "aco"
    if solver not in registry.SOLVERS:
        raise UnsupportedProblem(
            f"unknown solver {solver!r} (installed: {', '.join(sorted(registry.SOLVERS))})"
        )
    solver_cls = registry.SOLVERS[solver]
    prepare = getattr(solver_cls, "prepare", None)
    if prepare is not None:  # compiling kernels is not search time
        prepare()
    # the clock starts here: building the matrices counts against the time limit
    stop = registry.stop.make_stop(time_limit, max_iterations, no_improvement)
    stop.start()
    if isinstance(instance, GcspetInstance):
        problem = instance.problem(objective or "makespan_waiting", waiting_weight)
    elif isinstance(instance, Problem):
        problem = instance
    else:
        objective = objective or "makespan"
        problem = build_problem(instance, objective=objective, waiting_weight=waiting_weight)
    reason = registry.unsupported_reason(solver_cls, problem)
    if reason:
        raise UnsupportedProblem(reason)
    start = _warm_start_nodes(problem, warm_start)
    from yardopt.bounds import lower_bound

    # inside the clock: the time limit is the call's wall time, bound included
    bound = lower_bound(problem)
    log.info(
        "solving %s (%d moves, %d crane(s)) with %s",
        problem.name,
        problem.n_moves,
        problem.n_cranes,
        solver,
    )
    result = solver_cls(**dict(options or {})).solve(
        problem, stop=stop, seed=seed, warm_start=start, callbacks=callbacks
    )
    problem.check_routes(result.routes)
    result = _with_bound(problem, result, bound)
    if isinstance(instance, Problem):
        return result
    if isinstance(instance, GcspetInstance):
        return attach_gcspet(instance, problem, result)
    return attach_schedule(
        instance, result, objective=problem.objective, waiting_weight=waiting_weight
    )


def gcspet_timing(
    instance: GcspetInstance, problem: Problem, result: Result
) -> tuple[pd.DataFrame, Timing]:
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


def attach_gcspet(instance: GcspetInstance, problem: Problem, result: Result) -> Result:
    """Time a GCSPET result, check it with the independent validator, attach KPIs."""
    from yardopt.io.gcspet import trajectories_of
    from yardopt.validate import gcspet_problems

    table, timing = gcspet_timing(instance, problem, result)
    paths = trajectories_of(instance, timing.trajectories)
    problems = gcspet_problems(instance, paths)
    if problems:
        raise YardoptError(f"{result.solver} produced an invalid schedule: {problems[0]}")
    sojourn = table["sojourn"].dropna()
    figures = {
        "makespan": float(table["end"].max()),
        "moves": float(len(table)),
        "truck_sojourn_total": float(sojourn.sum()),
        "truck_sojourn_mean": float(sojourn.mean()) if len(sojourn) else 0.0,
        "interference_wait": float(table["interference_wait"].sum()),
        "objective": float(result.cost),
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
        objective=float(result.cost),
        objective_name=problem.objective,
    )


def _with_bound(problem: Problem, result: Result, bound: float) -> Result:
    """The best of the assignment bound and the solver's own, capped at the cost."""
    bounds = [bound]
    if result.bound is not None:
        bounds.append(result.bound)
    best = max(bounds)
    if best > result.cost + 1e-6:  # a bound above a feasible cost is a bug: say so
        log.warning(
            "%s: lower bound %g exceeds the cost %g of %s's solution",
            problem.name,
            best,
            result.cost,
            result.solver,
        )
    return replace(result, bound=min(best, float(result.cost)))


def attach_schedule(
    instance: Instance, result: Result, *, objective: str = "makespan", waiting_weight: float = 1.0
) -> Result:
    """Re-cost a result with the evaluator, check it with the validator, attach both."""
    routes = [[n - 1 for n in route] for route in result.routes]
    order = None if result.order is None else [n - 1 for n in result.order]
    schedule = evaluate(
        instance, routes, objective=objective, waiting_weight=waiting_weight, order=order
    )
    problems = schedule_problems(instance, schedule.timeline, trajectories=schedule.trajectories)
    if problems:
        raise YardoptError(f"{result.solver} produced an invalid schedule: {problems[0]}")
    figures = dict(schedule.kpis)
    sides = {train_side(instance, i) for i in range(instance.n_moves)}
    if {-1, 1} <= sides:  # unloading and loading mix: how much pairing them saves
        figures["double_cycles"] = float(double_cycles(instance, routes))
        single = evaluate(instance, single_cycle_routes(instance, routes), trajectories=False)
        figures["double_cycle_saving"] = single.kpis["makespan"] - figures["makespan"]
    if any(c.motion not in PLAIN_MOTION for c in instance.cranes):
        # the same order timed without swing control: what the control costs
        plain = evaluate(
            instance,
            routes,
            models=[KinematicModel()] * len(instance.cranes),
            order=order,
            trajectories=False,
        )
        figures["swing_overhead"] = figures["makespan"] - plain.kpis["makespan"]
    return replace(
        result,
        schedule=schedule.timeline,
        trajectories=schedule.trajectories,
        kpis=figures,
        objective=schedule.kpis["objective"],
        objective_name=objective,
    )


def _warm_start_nodes(
    problem: Problem, warm_start: Sequence[Sequence[int | str]] | None
) -> tuple[tuple[int, ...], ...] | None:
    if warm_start is None:
        return None
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    routes = []
    for route in warm_start:
        nodes = []
        for m in route:
            if isinstance(m, str):
                if m not in index:
                    raise UnsupportedProblem(f"warm start names unknown move {m!r}")
                nodes.append(index[m])
            else:
                nodes.append(int(m))
        routes.append(nodes)
    try:
        return problem.check_routes(routes)
    except ValueError as err:
        raise UnsupportedProblem(f"warm start is not a valid order: {err}") from None
