"""The top-level call: ``yardopt.solve(instance, solver="nearest", ...)``."""

from __future__ import annotations

import inspect
import logging
import math
import time
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from yardopt import kernel_cache, registry
from yardopt.errors import InvalidArgument, ScheduleError, UnsupportedProblem
from yardopt.motion.kernels import prepare as prepare_travel
from yardopt.motion.paths import prepare as prepare_paths
from yardopt.objectives import Cost, Objective, level_bounds
from yardopt.result import Result
from yardopt.solver import Callback, SolveContext, Solver, check_supported
from yardopt.sources import Source, as_source
from yardopt.stop import StoppingCriterion, make_stop
from yardopt.timing.bounds import DEFAULT_BOUND_SECONDS, component_bounds
from yardopt.timing.interference import prepare as prepare_timing
from yardopt.timing.problem import NO_DUE, Problem, Routes

log = logging.getLogger("yardopt")

#: Share of the time limit the lower bounds may take.
BOUND_SHARE = 0.1
#: Seconds kept back from the search for the independent evaluation of a yard plan on
#: rails, per grid point and crane of the time it spans (the trajectories are realised
#: on the 0.1 s grid), and for the validator, per move. Fitted with a fifth or more to
#: spare, 2 cores: evaluation alone 0.13-0.17 us a point (500 open moves of the 804- and
#: 2,003-move days of benchmarks/day.py), 0.34 / 0.51 / 1.61 s for the whole 804 / 2,003
#: / 5,000-move days (2.6 / 3.5 / 10.4 M points) and 9.0 s for the 20,000-move week on 6
#: cranes of benchmarks/scale.py (50 M points); the validator 0.046-0.069 ms a move on
#: the same days since it checks a crane's rows on whole columns (0.25 ms before).
CHECK_SECONDS_PER_POINT = 2e-7
CHECK_SECONDS_PER_MOVE = 1e-4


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


#: The solvers (and ``"timing"``) whose kernels this process has loaded: a kernel once
#: loaded stays, so each is prepared once a process (its warm-up solves took 8-20 ms of
#: every call after the first, outside the limit but not outside the user's wait).
_LOADED: set[str] = set()


def prepare(solver: str) -> None:
    """Load or compile what a solver needs, and the timing of cranes on shared rails,
    once, outside any time limit; the first time after installing a version this
    compiles and says so (logger ``yardopt``, level WARNING)."""
    solver_cls = registry.get(solver)
    for family, run in (("timing", _prepare_timing), (solver_cls.kernels, solver_cls.prepare)):
        key = family if family is not None else f"solver {solver}"
        if key in _LOADED:
            continue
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
        _LOADED.add(key)


def _prepare_timing() -> None:
    """The kernels every yard solve runs, whichever the solver: the travel matrices
    (:mod:`yardopt.motion.kernels`, serial and on every core, and the clearance path's
    in :mod:`yardopt.motion.paths`) and the timing of cranes on shared rails."""
    prepare_travel()
    prepare_paths()
    prepare_timing()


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
    warm_order: Sequence[int | str] | None = None,
    callbacks: Sequence[Callback] = (),
    options: Mapping[str, Any] | None = None,
    stop: StoppingCriterion | None = None,
    started: float | None = None,
    reserve: float = 0.0,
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
    warm_order
        The warm start's dispatch order (move ids or nodes, every move once): who goes
        first where cranes meet. Only for a solver that declares it
        (``capabilities.warm_order``); an order that is not every move once is left
        out (the routes alone then time the plan).
    options
        Keyword arguments for the solver's constructor (its parameters).
    stop
        A stopping criterion of the caller's (started by this call), instead of the
        three limits.
    started
        The ``time.perf_counter()`` at which the time limit started, when the caller
        did work inside it first (the command line reads the file inside its limit).
    reserve
        Seconds of the time limit the caller keeps for its own work after the solve
        (a re-plan merges and validates the whole day): the search stops that much
        earlier, on the same clock.

    Returns
    -------
    Result
        With ``schedule`` and ``kpis`` from the independent evaluator for yard
        instances; the schedule has passed the validator.
    """
    source = as_source(instance)
    _check_arguments(seed, callbacks, reserve)
    criterion = stop if stop is not None else make_stop(time_limit, max_iterations, no_improvement)
    # the clock starts at the call (or the caller's start), less the compiling
    started = time.perf_counter() if started is None else started
    name = solver if solver != "auto" else ""
    if name:
        started += _prepare_timed(name)
    criterion.start(started)  # building the matrices counts against the limit
    problem = source.problem(objective, waiting_weight)  # the objective resolved there
    if not name:
        name = choose_solver(problem)
        started += _prepare_timed(name)
        criterion.start(started)
    solver_cls = registry.get(name)
    check_supported(solver_cls, problem)
    start, order = _warm_inputs(solver_cls, problem, warm_start, warm_order)
    engine = _construct(solver_cls, options)
    context = SolveContext(
        problem=problem,
        solver=name,
        stop=criterion,
        seed=seed,
        warm_start=start,
        callbacks=tuple(callbacks),
        warm_order=order,
        started=started,
        reserve=reserve,
    )
    with context.catching_interrupts():
        result = _solve_checked(source, engine, context)
    # the user's units from here on (the 0.1 s grid stays the solvers')
    return replace(result.in_seconds(), runtime=time.perf_counter() - started)


def _prepare_timed(name: str) -> float:
    """Prepare a solver (:func:`prepare`); the seconds it took, which the time limit
    does not count."""
    began = time.perf_counter()
    prepare(name)
    return time.perf_counter() - began


def _solve_checked(source: Source, engine: Solver, context: SolveContext) -> Result:
    """The solver's result with the lower bounds, re-checked by its source: the bounds
    and the independent check are inside the one clock (a share kept for each)."""
    problem = context.problem
    left = context.time_left()
    forecast = 0.0
    if source.kind == "yard":
        forecast = check_seconds(problem, getattr(source, "checked", True))
    if left is not None and forecast > 0:
        # all of it, where that leaves the search no time: the limit holds (a share
        # of a quarter, before, let a 1 s re-plan of 500 moves end 0.1-0.3 s late)
        context.reserve += min(left, CHECK_PACE.reserve(forecast))
    values, methods = _bounds(problem, left)
    context.bound = level_bounds(problem.objective, values)  # shown with the progress
    log.info(
        "solving %s (%d moves, %d crane(s)) with %s",
        problem.name,
        problem.n_moves,
        problem.n_cranes,
        context.solver,
    )
    result = engine.solve(context)
    result = _with_bounds(problem, result, values, methods)
    began = time.perf_counter()
    checked = source.attach(problem, result)
    CHECK_PACE.took(forecast, time.perf_counter() - began)
    return checked


class CheckPace:
    """How long this process's checks take against :func:`check_seconds`' forecast
    (and a re-plan's merges against theirs, ``yardopt.day.replanning.replan.MERGE_PACE``),
    so that the share kept for them follows the machine: the median ratio of the last
    :data:`KEPT` checks (one slow check, such as the first of a process loading its
    kernels, moves it little; a machine loaded for a while moves it). A process that
    re-plans all day (``simulate``, ``serve``) keeps back what its checks really take:
    on the 804-move day after a breakdown, 500 moves open, a check forecast at 0.40 s
    took 0.26 s; five 1 s re-plans in one process ended at 0.82-0.85 s with 40,000-44,000
    steps of search on the forecast alone, at 0.84-1.01 s with 22,000-62,000 steps on
    the pace."""

    #: Checks remembered; the ratio's bounds; the spare kept on top of it.
    KEPT, LOWEST, HIGHEST, SPARE = 5, 0.25, 4.0, 1.1
    #: Forecasts shorter than this (seconds) are not measured: their noise is the clock's.
    SHORTEST = 0.02

    def __init__(self) -> None:
        self.ratios: deque[float] = deque(maxlen=self.KEPT)

    @property
    def ratio(self) -> float:
        """What checks take against their forecast (1 before any is measured)."""
        return float(np.median(self.ratios)) if self.ratios else 1.0

    def reserve(self, forecast: float) -> float:
        """The seconds to keep for a check forecast at ``forecast`` seconds."""
        return forecast * self.ratio * self.SPARE

    def took(self, forecast: float, seconds: float) -> None:
        """A check forecast at ``forecast`` seconds took ``seconds``."""
        if forecast >= self.SHORTEST:
            self.ratios.append(min(max(seconds / forecast, self.LOWEST), self.HIGHEST))


#: The pace of this process's checks (:class:`CheckPace`).
CHECK_PACE = CheckPace()


def check_seconds(problem: Problem, validated: bool = True) -> float:
    """The seconds a yard plan's evaluation (and with ``validated`` its validation)
    is forecast to take: the grid points of the time the plan spans on every crane on
    rails (from the first crane free to the last release or due time, at least the
    work shared out), and the moves.

    Examples
    --------
    >>> import yardopt
    >>> from yardopt.sources import YardSource
    >>> day = yardopt.generate.day(2, 10, 20, 2, 4.0, seed=0)
    >>> 0 < check_seconds(YardSource(day).problem(None)) < 1
    True
    """
    moves = CHECK_SECONDS_PER_MOVE * problem.n_moves if validated else 0.0
    if problem.rails is None or problem.n_moves == 0:
        return moves
    first = int(np.min(problem.ready)) if np.size(problem.ready) else 0
    due = problem.due[1:]
    last = max(int(problem.release[1:].max()), int(due[due < NO_DUE].max(initial=0)))
    shared = int(problem.service[:, 1:].min(axis=0).sum()) // problem.n_cranes
    points = max(last - first, shared) * problem.n_cranes
    return CHECK_SECONDS_PER_POINT * points + moves


def _check_arguments(seed: Any, callbacks: Any, reserve: Any) -> None:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidArgument(f"seed must be a whole number >= 0, got {seed!r}")
    if not all(callable(c) for c in callbacks):
        raise InvalidArgument("callbacks must be callables taking a Progress")
    number = isinstance(reserve, int | float) and not isinstance(reserve, bool)
    if not (number and math.isfinite(reserve) and reserve >= 0):
        raise InvalidArgument(f"reserve must be seconds >= 0, got {reserve!r}")


def _warm_inputs(
    solver_cls: type[Solver],
    problem: Problem,
    warm_start: Sequence[Sequence[int | str]] | None,
    warm_order: Sequence[int | str] | None,
) -> tuple[Routes | None, tuple[int, ...] | None]:
    """The warm start and its dispatch order as nodes, once the solver's capabilities
    say it takes them (and, for a solver that needs one, that a warm start is given)."""
    if warm_order is not None and warm_start is None:
        raise InvalidArgument("warm_order is a warm start's dispatch order: give warm_start")
    reason = solver_cls.capabilities.call_reason(
        solver_cls.name, warm_start=warm_start is not None, warm_order=warm_order is not None
    )
    if reason:
        raise UnsupportedProblem(reason)
    return warm_start_nodes(problem, warm_start), warm_order_nodes(problem, warm_order)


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


def warm_order_nodes(
    problem: Problem, warm_order: Sequence[int | str] | None
) -> tuple[int, ...] | None:
    """A dispatch order (move ids or 1-based nodes) as nodes; ``None`` without one or
    if it is not every move once (the routes alone then time the plan)."""
    if warm_order is None:
        return None
    nodes = _nodes(problem, warm_order, "warm order")
    if sorted(nodes) != list(range(1, problem.n_nodes)):
        log.warning("the warm order is not every move once: left out")
        return None
    return tuple(nodes)


def _nodes(problem: Problem, moves: Sequence[int | str], what: str) -> list[int]:
    """Move ids or 1-based nodes as nodes (an unknown move id is refused)."""
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    nodes = []
    for m in moves:
        if isinstance(m, str):
            if m not in index:
                raise UnsupportedProblem(f"{what} names unknown move {m!r}")
            nodes.append(index[m])
        elif isinstance(m, int | np.integer) and not isinstance(m, bool):
            nodes.append(int(m))
        else:
            raise InvalidArgument(f"{what}: {m!r} is neither a move id nor a node number")
    return nodes


def warm_start_nodes(
    problem: Problem, warm_start: Sequence[Sequence[int | str]] | None
) -> Routes | None:
    """A warm start (move ids or 1-based nodes per crane) as checked problem routes."""
    if warm_start is None:
        return None
    routes = [_nodes(problem, route, "warm start") for route in warm_start]
    try:
        return problem.check_routes(routes)
    except ScheduleError as err:
        raise UnsupportedProblem(f"warm start is not a valid plan: {err}") from None
