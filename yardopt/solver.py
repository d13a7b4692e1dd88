"""The solver seam: the protocol every solver implements, what it declares it supports,
and the one context a solve runs in.

A solver sees a :class:`SolveContext` (the problem, the one clock, the seed, the warm
start, the best-so-far) and returns a :class:`~yardopt.result.Result` built by
:meth:`SolveContext.result`. It never sees the terminal or the physics. Adding a solver
is one module and one entry point (``docs/dev.md``).
"""

from __future__ import annotations

import contextlib
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

import numpy as np

from yardopt.errors import ScheduleError, SolverError, UnsupportedProblem
from yardopt.objectives import COMPONENTS, Cost
from yardopt.result import Result, Status
from yardopt.stop import Deadline, StoppingCriterion
from yardopt.timing.problem import Problem, Routes


@dataclass(frozen=True)
class Progress:
    """What a callback hears on each improvement: the best plan's cost and the lower
    bound (when known), level by level, in seconds for yard problems (``time_unit``
    ``"s"``; a file's own units for TSPLIB and GCSPET: ``""``); ``time_limit`` is the
    call's, for showing what is left."""

    solver: str
    time: float
    iteration: int
    best: Cost
    time_unit: str = "s"
    bound: Cost | None = None
    time_limit: float | None = None


Callback = Callable[[Progress], None]


@dataclass(frozen=True)
class Capabilities:
    """What a solver can take; :meth:`reason` answers for a given problem.

    Parameters
    ----------
    several_cranes
        Plans with more than one crane on the rails (timed without interference).
    release_times
        Moves released after time 0 (trucks, trains arriving).
    precedence
        Moves that must wait for others (a slot emptied before it is refilled).
    components
        Plan components the solver optimises (:data:`yardopt.objectives.COMPONENTS`).
    lexicographic
        Objectives of several levels (compared lexicographically).
    open_paths, closed_tours
        Yard plans (a crane's open path from its start) and TSPLIB tours.
    warm_start
        Starts from a given plan and never returns a worse one.
    warm_order
        Takes the warm start's dispatch order beside its routes (who goes first where
        cranes meet, which the routes alone do not say): ``yardopt.solve(...,
        warm_order=...)``, ``context.warm_order``.
    needs_warm_start
        Plans nothing of its own: runs only from a given plan (``static`` re-times it),
        so a call without a warm start is refused before it runs.
    optimality_proof
        Can prove a plan optimal.
    held_cranes
        Cranes still busy, or out of service, when the plan begins (re-planning).
    max_moves
        The largest problem it takes, if limited.
    """

    several_cranes: bool = False
    release_times: bool = False
    precedence: bool = False
    # a solver optimises the price of moved work orders only where it says so
    components: frozenset[str] = frozenset(COMPONENTS) - {"reassigned"}
    lexicographic: bool = False
    open_paths: bool = True
    closed_tours: bool = True
    warm_start: bool = False
    warm_order: bool = False
    needs_warm_start: bool = False
    optimality_proof: bool = False
    held_cranes: bool = False
    max_moves: int | None = None

    def reason(self, name: str, problem: Problem) -> str | None:
        """Why ``name`` cannot take ``problem``, or ``None`` if it can."""
        if problem.n_cranes > 1 and not self.several_cranes:
            return f"{name} plans one crane only; this problem has {problem.n_cranes}"
        if problem.precedence.size and not self.precedence:
            return f"{name} does not handle moves that wait for others (precedences)"
        if problem.timed and problem.has_release_times and not self.release_times:
            return f"{name} does not handle release times (truck or train arrivals)"
        if problem.held and not self.held_cranes:
            return f"{name} does not plan cranes still busy when the plan begins (re-planning)"
        if problem.closed and not self.closed_tours:
            return f"{name} plans open crane paths, not closed tours"
        if not problem.closed and not self.open_paths:
            return f"{name} solves closed tours only"
        missing = sorted(problem.objective.uses - self.components)
        if missing:
            return f"{name} does not optimise {', '.join(missing)}"
        if problem.objective.lexicographic and not self.lexicographic:
            return f"{name} does not optimise lexicographic objectives ({problem.objective})"
        if self.max_moves is not None and problem.n_moves > self.max_moves:
            return (
                f"{name} takes at most {self.max_moves} moves, this problem has {problem.n_moves}"
            )
        return None

    def call_reason(self, name: str, *, warm_start: bool, warm_order: bool) -> str | None:
        """Why ``name`` cannot take a call with (or without) a warm start and a dispatch
        order, or ``None`` if it can: what the call gives, not the problem."""
        if warm_start and not self.warm_start:
            return f"{name} does not start from a given plan (warm_start)"
        if not warm_start and self.needs_warm_start:
            return f"{name} re-times a given plan: it needs one (warm_start)"
        if warm_order and not self.warm_order:
            return f"{name} does not take a dispatch order (warm_order)"
        return None

    def words(self) -> list[str]:
        """The capabilities as short words (``yardopt solvers``)."""
        flags = (
            ("several cranes", self.several_cranes),
            ("release times", self.release_times),
            ("precedences", self.precedence),
            ("lexicographic", self.lexicographic),
            ("warm start", self.warm_start),
            ("dispatch order", self.warm_order),
            ("needs a warm start", self.needs_warm_start),
            ("optimality proof", self.optimality_proof),
            ("re-planning", self.held_cranes),
        )
        out = [word for word, on in flags if on]
        if self.max_moves is not None:
            out.append(f"<= {self.max_moves} moves")
        return out


class Solver(Protocol):
    """The solver protocol.

    ``name``, ``description`` and ``capabilities`` describe it; :meth:`supports` answers
    for one problem (the capabilities' reason, plus anything the solver knows more);
    :meth:`prepare` loads or compiles what it needs once, before any clock starts;
    :meth:`solve` runs in a context and returns ``context.result(...)``.
    """

    name: ClassVar[str]
    description: ClassVar[str]
    capabilities: ClassVar[Capabilities]
    stochastic: ClassVar[bool]
    kernels: ClassVar[str | None]

    @classmethod
    def supports(cls, problem: Problem) -> str | None: ...

    @classmethod
    def prepare(cls) -> None: ...

    def solve(self, context: SolveContext) -> Result: ...


class SolverBase:
    """Defaults for the protocol's class methods (solvers may override either)."""

    name: ClassVar[str] = "solver"
    capabilities: ClassVar[Capabilities] = Capabilities()
    #: The family of compiled kernels ``prepare`` compiles, if any
    #: (:mod:`yardopt.kernel_cache`).
    kernels: ClassVar[str | None] = None

    @classmethod
    def supports(cls, problem: Problem) -> str | None:
        return cls.capabilities.reason(cls.name, problem)

    @classmethod
    def prepare(cls) -> None:
        return None


@dataclass
class SolveContext:
    """One solve: the problem, the one clock and criterion, the seed, the warm start,
    and the best plan so far. Built by :func:`yardopt.solve`; solvers take it.

    Attributes
    ----------
    stop
        Started when :func:`yardopt.solve` was called, so ``time_left`` counts the
        matrices, the bounds and the evaluation as well as the search. Its time limit,
        read once when the context is built, is a deadline on :attr:`clock`.
    clock
        The one clock of the solve (``time.perf_counter``): elapsed time, time left and
        every share of it (:meth:`share`) read it, so a part of the search (a hint, a
        model) never starts a limit of its own.
    started
        The clock's reading when the call began (default: when the context is built).
    reserve
        Seconds kept back from the search for evaluating and validating the result,
        and the caller's own share of the clock (``yardopt.solve(..., reserve=...)``:
        a re-plan's merging and validating of the whole day).
    interrupted
        Set on Ctrl-C (SIGINT): every solver stops at its next check and returns its
        best so far; a second Ctrl-C raises ``KeyboardInterrupt``.
    """

    problem: Problem
    solver: str
    stop: StoppingCriterion
    seed: int = 0
    warm_start: Routes | None = None
    callbacks: Sequence[Callback] = ()
    #: the warm start's dispatch order (every move once, 1-based nodes), given only to
    #: a solver that declares ``warm_order``
    warm_order: tuple[int, ...] | None = None
    started: float = math.nan
    reserve: float = 0.0
    interrupted: bool = False
    best: Cost | None = None
    history: list[tuple[float, int, Cost]] = field(default_factory=list)
    iterations: int = 0
    #: the lower bound per level (integer units), once :func:`yardopt.solve` has it
    bound: Cost | None = None
    _reason: str = "completed"
    clock: Callable[[], float] = time.perf_counter
    #: when the time limit ends on :attr:`clock` (``None``: no time limit)
    _deadline: float | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        now = self.clock()
        if math.isnan(self.started):
            self.started = now
        left = self.stop.time_left()
        self._deadline = None if left is None else now + left

    # ------------------------------------------------------------- the clock
    def elapsed(self) -> float:
        """Seconds since the call (the same zero for every solver)."""
        return self.clock() - self.started

    def time_left(self) -> float | None:
        """Search seconds left (the reserve excluded), ``None`` without a time limit;
        0 once interrupted."""
        if self.interrupted:
            return 0.0
        return None if self._deadline is None else self._deadline - self.reserve - self.clock()

    def seconds_left(self, default: float, at_least: float = 0.0) -> float:
        """Search seconds left, ``default`` without a time limit, and never less than
        ``at_least``: the limit to hand a library that keeps its own clock."""
        left = self.time_left()
        return default if left is None else max(left, at_least)

    def time_up(self) -> bool:
        """Whether the search time is over (or Ctrl-C was pressed), iterations aside."""
        left = self.time_left()
        return (left is not None and left <= 0) or self.interrupted

    def deadline(self, default: float) -> Deadline:
        """When the search must end (the reserve kept back), as a criterion on this
        context's clock; without a time limit, ``default`` seconds from now."""
        left = self.time_left()
        return Deadline(self.clock() + (default if left is None else left), self.clock)

    def share(self, fraction: float, at_most: float, of: Deadline | None = None) -> Deadline:
        """A part of the time left from now on, for a part of the search (a hint, a
        relaxation), as a criterion on this context's clock: ``fraction`` of what is
        left until ``of`` (by default of the search's time left; all of ``at_most``
        without a time limit), and at most ``at_most`` seconds."""
        now = self.clock()
        left = self.time_left() if of is None else of.at - now
        seconds = at_most if left is None else min(at_most, fraction * left)
        return Deadline(now + seconds, self.clock)

    def sub(self, solver: str, stop: StoppingCriterion) -> SolveContext:
        """A context for ``solver`` run inside this one (a hint): the same problem,
        seed and clock, stopped by ``stop`` (a :meth:`share`, say)."""
        inner = SolveContext(self.problem, solver, stop, seed=self.seed, clock=self.clock)
        inner.interrupted = self.interrupted
        return inner

    def iterations_left(self) -> int | None:
        return self.stop.iterations_left(self.iterations)

    def rng(self) -> np.random.Generator:
        """A generator of the run's own, from its seed."""
        return np.random.default_rng(self.seed)

    def stopped(self, iterations: int | None = None) -> bool:
        """Whether to stop now, having done ``iterations`` iterations in all (given
        once per iteration or chunk of them)."""
        if iterations is not None:
            self.iterations = iterations
        stop = self.stop(self.best, self.iterations)
        if self.interrupted:
            self._reason = "interrupted"
            return True
        left = self.time_left()
        if left is not None and left <= 0:
            self._reason = "time_limit"
            return True
        if stop:
            self._reason = getattr(self.stop, "reason", "completed")
            return True
        return False

    @property
    def stop_reason(self) -> str:
        return "interrupted" if self.interrupted else self._reason

    # ------------------------------------------------------------- progress
    def offer(self, cost: Sequence[float], iteration: int | None = None) -> bool:
        """Record ``cost`` (the solver's own value of its new plan) if it improves the
        best so far; tell the callbacks. Returns whether it did."""
        value = cost if isinstance(cost, Cost) else Cost(cost, self.problem.objective.level_names)
        if self.best is not None and not value < self.best:
            return False
        self.best = value
        now = self.elapsed()
        step = self.iterations if iteration is None else iteration
        self.history.append((now, step, value))
        if self.callbacks:
            self.tell(now, step)
        return True

    def tell(self, now: float | None = None, step: int | None = None) -> None:
        """Tell the callbacks where the search stands (in the user's units)."""
        if self.best is None:
            return
        unit = self.problem.unit
        deadline = self._deadline
        progress = Progress(
            self.solver,
            self.elapsed() if now is None else now,
            self.iterations if step is None else step,
            self.best.scaled(unit),
            "s" if unit != 1.0 else "",
            None if self.bound is None else self.bound.scaled(unit),
            None if deadline is None else deadline - self.started,
        )
        for callback in self.callbacks:
            callback(progress)

    # ------------------------------------------------------------- the result
    def result(
        self,
        routes: Sequence[Sequence[int]],
        *,
        status: Status = "feasible",
        message: str = "",
        bound: Sequence[float] | None = None,
        order: Sequence[int] | None = None,
        iterations: int | None = None,
        stop_reason: str | None = None,
    ) -> Result:
        """The run's result: ``routes`` re-costed on the problem (never the solver's own
        bookkeeping), and never worse than the warm start."""
        problem = self.problem
        try:
            checked = problem.check_routes(routes)
            cost = problem.objective_value(checked, order)
        except ScheduleError as err:
            raise SolverError(f"{self.solver} returned an invalid plan: {err}") from None
        fixed_order = None if order is None else tuple(int(v) for v in order)
        if self.warm_start is not None:
            start, start_order = self._warm_cost()
            if start < cost:
                checked, cost, fixed_order, status = self.warm_start, start, start_order, "feasible"
                message = (message + "; " if message else "") + "kept the warm start"
                self.offer(cost)
        if not self.history:
            self.offer(cost)
        names = problem.objective.level_names
        bound_cost = None if bound is None else Cost(bound, names)
        return Result(
            solver=self.solver,
            problem=problem.name,
            routes=checked,
            cost=cost,
            status=status,
            stop_reason=stop_reason or self.stop_reason,  # type: ignore[arg-type]
            message=message,
            runtime=self.elapsed(),
            iterations=self.iterations if iterations is None else iterations,
            seed=self.seed,
            history=tuple(self.history),
            bound=bound_cost,
            unit=problem.unit,
            move_ids=problem.move_ids,
            crane_ids=problem.crane_ids,
            objective_name=problem.objective.name,
            order=fixed_order,
            time_to_best=self._time_to(cost),
        )

    def _warm_cost(self) -> tuple[Cost, tuple[int, ...] | None]:
        """The warm start's cost, timed in its dispatch order where one was given and
        the routes keep to it (else as the routes alone time it), and that order."""
        assert self.warm_start is not None
        order = self.warm_order
        if order is not None:
            try:
                return self.problem.objective_value(self.warm_start, order), order
            except ScheduleError:
                pass  # an order the routes cannot keep (a deadlock): the routes alone
        return self.problem.objective_value(self.warm_start), None

    def _time_to(self, cost: Cost) -> float | None:
        for t, _, value in self.history:
            if value == cost:
                return t
        return None

    # ------------------------------------------------------------- Ctrl-C
    @contextlib.contextmanager
    def catching_interrupts(self) -> Iterator[None]:
        """While inside, Ctrl-C sets :attr:`interrupted` instead of raising (main thread
        only); a second Ctrl-C raises ``KeyboardInterrupt`` as usual."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        previous = signal.getsignal(signal.SIGINT)

        def handler(signum: int, frame: Any) -> None:
            if self.interrupted:
                raise KeyboardInterrupt
            self.interrupted = True

        signal.signal(signal.SIGINT, handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


def check_supported(solver: type[Solver], problem: Problem) -> None:
    """Raise :class:`UnsupportedProblem` with the solver's reason, if it has one."""
    reason = solver.supports(problem)
    if reason:
        raise UnsupportedProblem(reason)


__all__ = [
    "Callback",
    "Capabilities",
    "Progress",
    "SolveContext",
    "Solver",
    "SolverBase",
    "check_supported",
]
