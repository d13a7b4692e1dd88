"""The top-level call: ``yardopt.solve(instance, solver="nearest", ...)``."""

from __future__ import annotations

import inspect
import logging
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from yardopt import registry
from yardopt.errors import InvalidArgument, UnsupportedProblem
from yardopt.objectives import Cost, Objective, level_bounds
from yardopt.result import Result
from yardopt.solver import Callback, SolveContext, Solver, check_supported
from yardopt.sources import as_source
from yardopt.stop import StoppingCriterion, make_stop
from yardopt.timing.problem import Problem, Routes

log = logging.getLogger("yardopt")

#: Share of the time limit the lower bounds may take.
BOUND_SHARE = 0.1
#: Seconds per move kept back from the search for the independent evaluation and the
#: validator of a yard plan (measured: about 1 s per 1,000 moves with six cranes).
CHECK_SECONDS_PER_MOVE = 1e-3


def available_solvers() -> dict[str, type[Solver]]:
    """Installed solvers by name (the registry, :mod:`yardopt.registry`)."""
    return registry.solvers()


def choose_solver(problem: Problem) -> str:
    """``auto``: the ant colony for one crane's tour-like objectives (no clock in them),
    the fleet search for the rest: on the shipped mixed train (one crane, trucks and a
    deadline) it waited trucks half as long as the colony in the same 10 s."""
    aco = registry.solvers().get("aco")
    untimed = not (problem.timed and problem.has_release_times)
    if aco is not None and untimed and aco.supports(problem) is None:
        return "aco"
    return "fleet"


def prepare(solver: str) -> None:
    """Load or compile what a solver needs, and the timing of cranes on shared rails,
    once, outside any time limit; the first time after installing a version this
    compiles and says so (logger ``yardopt``, level WARNING)."""
    from yardopt import kernel_cache
    from yardopt.timing.interference import prepare as prepare_timing

    solver_cls = registry.get(solver)
    for family, run in (("timing", prepare_timing), (solver_cls.kernels, solver_cls.prepare)):
        if family is not None and kernel_cache.needs_compiling(family):
            log.warning(
                "compiling %s kernels, once, about %d s",
                family,
                kernel_cache.COMPILE_SECONDS.get(family, 20),
            )
            run()
            kernel_cache.mark_compiled(family)
        else:
            run()


def solve(
    instance: Any,
    solver: str = "nearest",
    *,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    no_improvement: int | None = None,
    seed: int = 0,
    objective: str | Objective | None = None,
    waiting_weight: float = 1.0,
    warm_start: Sequence[Sequence[int | str]] | None = None,
    callbacks: Sequence[Callback] = (),
    options: Mapping[str, Any] | None = None,
    stop: StoppingCriterion | None = None,
    started: float | None = None,
) -> Result:
    """Solve an instance (or a bare :class:`Problem`) with a registered solver.

    Parameters
    ----------
    instance
        A yard instance, a GCSPET or TSPLIB instance, a :class:`Problem`, or any
        :class:`~yardopt.sources.Source` (:func:`yardopt.read_source` reads any file).
    solver
        A name from the registry (``yardopt solvers`` lists them), or ``auto``:
        ``aco`` for one crane, ``fleet`` for several.
    time_limit, max_iterations, no_improvement
        Stopping criteria; the search ends when any is met. The time limit is wall time
        from this call, the matrices, bounds and evaluation included (compiling a
        solver's kernels the first time after installing is not).
    seed
        Seed for stochastic solvers (each builds its own generator).
    objective, waiting_weight
        A name from :data:`yardopt.objectives.OBJECTIVES` or a text such as
        ``lateness>truck_waiting`` or ``lateness=1000,truck_waiting=1``; by default the
        source's (``terminal`` for yard instances, ``makespan_waiting`` for GCSPET).
    warm_start
        A move order per crane (move ids, or 1-based nodes) to start from.
    options
        Keyword arguments for the solver's constructor (its parameters).
    stop
        A stopping criterion of the caller's (started by this call), instead of the
        three limits.
    started
        The ``time.perf_counter()`` at which the time limit started, when the caller
        did work inside it first (the command line reads the file inside its limit).

    Returns
    -------
    Result
        With ``schedule`` and ``kpis`` from the independent evaluator for yard
        instances; the schedule has passed the validator.
    """
    source = as_source(instance)
    _check_arguments(seed, callbacks)
    name = solver if solver != "auto" else ""
    compiling = time.perf_counter()
    if name:
        solver_cls = registry.get(name)
        prepare(name)  # compiling kernels is outside the time limit
    # the clock starts here: building the matrices counts against the time limit
    criterion = stop if stop is not None else make_stop(time_limit, max_iterations, no_improvement)
    # a clock the caller started before compiling does not count the compiling
    started = time.perf_counter() if started is None else started + (
        time.perf_counter() - compiling
    )  # fmt: skip
    criterion.start(started)
    problem = source.problem(objective, waiting_weight)  # the objective resolved there
    if not name:
        name = choose_solver(problem)
        solver_cls = registry.get(name)
        compiling = time.perf_counter()
        prepare(name)
        started += time.perf_counter() - compiling  # compiling is not the solve's time
        criterion.start(started)
    check_supported(solver_cls, problem)
    if warm_start is not None and not solver_cls.capabilities.warm_start:
        raise UnsupportedProblem(f"{name} does not start from a given plan (warm_start)")
    start = warm_start_nodes(problem, warm_start)
    engine = _construct(solver_cls, options)
    context = SolveContext(
        problem=problem,
        solver=name,
        stop=criterion,
        seed=seed,
        warm_start=start,
        callbacks=tuple(callbacks),
        started=started,
    )
    with context.catching_interrupts():
        left = context.time_left()
        if left is not None and source.kind == "yard":
            context.reserve = min(0.25 * left, CHECK_SECONDS_PER_MOVE * problem.n_moves)
        values, methods = _bounds(problem, left)
        context.bound = level_bounds(problem.objective, values)  # shown with the progress
        log.info(
            "solving %s (%d moves, %d crane(s)) with %s",
            problem.name,
            problem.n_moves,
            problem.n_cranes,
            name,
        )
        result = engine.solve(context)
        result = _with_bounds(problem, result, values, methods)
        result = source.attach(problem, result)
    # the user's units from here on (the 0.1 s grid stays the solvers')
    return replace(result.in_seconds(), runtime=time.perf_counter() - started)


def _check_arguments(seed: Any, callbacks: Any) -> None:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidArgument(f"seed must be a whole number >= 0, got {seed!r}")
    if not all(callable(c) for c in callbacks):
        raise InvalidArgument("callbacks must be callables taking a Progress")


def _construct(solver_cls: type[Solver], options: Mapping[str, Any] | None) -> Solver:
    """The solver with the caller's options, each checked against its parameters."""
    options = dict(options or {})
    accepted = inspect.signature(solver_cls).parameters
    open_ended = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in accepted.values())
    unknown = sorted(set(options) - set(accepted))
    if unknown and not open_ended:
        names = ", ".join(sorted(accepted)) or "none"
        raise UnsupportedProblem(
            f"{solver_cls.name}: unknown option {unknown[0]!r} (its options: {names})"
        )
    for key, value in options.items():
        if key in accepted:
            _check_option(solver_cls.name, key, value, accepted[key].annotation)
    try:
        return solver_cls(**options)
    except (TypeError, ValueError) as err:
        raise UnsupportedProblem(f"{solver_cls.name}: {err}") from None


#: Option annotations checked before a solver is built, and what they accept.
_OPTION_TYPES: dict[str, tuple[type, ...]] = {
    "int": (int,),
    "float": (int, float),
    "bool": (bool,),
    "str": (str,),
    "None": (type(None),),
}


def _check_option(solver: str, key: str, value: Any, annotation: Any) -> None:
    """An option of a simple annotated type (``int``, ``float | None``, ...) must have
    it: ``ants="many"`` is named here, not as a comparison deep in the solver."""
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    parts = [part.strip() for part in str(text).split("|")]
    if not parts or not all(part in _OPTION_TYPES for part in parts):
        return  # a richer annotation: the solver checks it
    allowed = tuple(t for part in parts for t in _OPTION_TYPES[part])
    integral = isinstance(value, bool) and bool not in allowed
    if integral or not isinstance(value, allowed):
        raise InvalidArgument(f"{solver}: option {key} must be {' or '.join(parts)}, got {value!r}")


def _bounds(problem: Problem, left: float | None) -> tuple[dict[str, float], dict[str, str]]:
    from yardopt.timing.bounds import DEFAULT_BOUND_SECONDS, component_bounds

    # inside the clock: a bound never takes more than its share of the time limit
    budget = DEFAULT_BOUND_SECONDS if left is None else max(0.0, BOUND_SHARE * left)
    return component_bounds(problem, time_budget=budget)


def _with_bounds(
    problem: Problem, result: Result, values: Mapping[str, float], methods: Mapping[str, str]
) -> Result:
    """The result with its component bounds and the best level bound: the components'
    bounds, raised level by level by the solver's own where that is valid."""
    derived = level_bounds(problem.objective, values)
    combined = list(derived)
    if result.status == "optimal":  # proven by the solver: the plan is its own bound
        combined = list(result.cost)
    elif result.bound is not None:
        for i, (mine, theirs) in enumerate(zip(derived, result.bound, strict=True)):
            # a solver's bound on a later level holds only where the earlier levels are
            # proven (it bounds the level given the earlier ones at their optimum)
            if all(result.cost[j] <= combined[j] + 1e-9 for j in range(i)):
                combined[i] = max(mine, theirs)
    for i, (value, low) in enumerate(zip(result.cost, combined, strict=True)):
        if low > value + 1e-6 * max(1.0, abs(value)):  # a bound above a plan is a bug
            log.warning(
                "%s: lower bound %g exceeds the cost %g of %s's plan on %s",
                problem.name,
                low,
                value,
                result.solver,
                problem.objective.level_names[i],
            )
            combined[i] = value
    bound = Cost(combined, problem.objective.level_names)
    status = result.status
    if status == "feasible" and all(
        math.isclose(v, b, rel_tol=0, abs_tol=1e-9) for v, b in zip(result.cost, bound, strict=True)
    ):
        status = "optimal"  # the bound meets the plan on every level: proven
    unit = problem.unit
    return replace(
        result,
        bound=bound,
        status=status,
        component_bounds={c: v * unit for c, v in values.items()},
        bound_methods=dict(methods),
    )


def warm_start_nodes(
    problem: Problem, warm_start: Sequence[Sequence[int | str]] | None
) -> Routes | None:
    """A warm start (move ids or 1-based nodes per crane) as checked problem routes."""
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
            elif isinstance(m, int | np.integer) and not isinstance(m, bool):
                nodes.append(int(m))
            else:
                raise InvalidArgument(f"warm start: {m!r} is neither a move id nor a node number")
        routes.append(nodes)
    from yardopt.errors import ScheduleError

    try:
        return problem.check_routes(routes)
    except ScheduleError as err:
        raise UnsupportedProblem(f"warm start is not a valid plan: {err}") from None
