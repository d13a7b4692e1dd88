"""Solvers behind one small protocol, found by name in :data:`SOLVERS`.

A solver sees only a :class:`yardopt.problem.Problem` (integer matrices,
release and due times) and returns a :class:`yardopt.result.Result`; it never
sees the terminal or the physics. Each solver states what it supports, so
callers can skip it with a reason rather than fail.
"""

from __future__ import annotations

import importlib
import importlib.util
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import ClassVar, Protocol

from solvers.stop import AnyOf, MaxIterations, MaxRuntime, NoImprovement, StoppingCriterion
from yardopt.problem import Problem
from yardopt.result import Result

#: Capabilities a solver may declare in ``supports``.
CAPABILITIES = (
    "release_times",
    "multi_crane",
    "interference",
    "precedence",
    "warm_start",
    "optimality_proof",
)
#: Objectives a solver handles unless it says otherwise (``objectives``).
DEFAULT_OBJECTIVES = ("tour", "makespan", "empty_travel", "makespan_waiting")


@dataclass(frozen=True)
class Progress:
    """What a callback hears on each improvement."""

    solver: str
    time: float
    iteration: int
    best: float


Callback = Callable[[Progress], None]


class Solver(Protocol):
    """The solver protocol: a name, capabilities, and ``solve``.

    ``stop`` comes started: the caller's clock includes everything ``solve`` does.
    A solver may also define a classmethod ``prepare()`` (load or compile what it
    needs), which :func:`yardopt.solve` calls before the clock starts.
    """

    name: ClassVar[str]
    description: ClassVar[str]
    supports: ClassVar[frozenset[str]]
    stochastic: ClassVar[bool]

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result: ...


def unsupported_reason(solver: type[Solver] | Solver, problem: Problem) -> str | None:
    """Why ``solver`` cannot take ``problem``, or ``None`` if it can."""
    if problem.n_cranes > 1 and "multi_crane" not in solver.supports:
        return f"{solver.name} solves one crane only; this problem has {problem.n_cranes}"
    if problem.has_release_times and "release_times" not in solver.supports:
        return f"{solver.name} does not handle release times"
    if problem.interference and problem.n_cranes > 1 and "interference" not in solver.supports:
        return f"{solver.name} does not time cranes sharing the rails"
    if problem.precedence.size and "precedence" not in solver.supports:
        return f"{solver.name} does not handle precedences between moves"
    objectives = getattr(solver, "objectives", DEFAULT_OBJECTIVES)
    if problem.objective not in objectives:
        return f"{solver.name} does not optimise {problem.objective}"
    return None


class Tracker:
    """Keeps the best cost, history and callbacks of a search in one place."""

    def __init__(self, name: str, callbacks: Sequence[Callback] = ()) -> None:
        self.name = name
        self.callbacks = tuple(callbacks)
        self.started = time.perf_counter()
        self.best = float("inf")
        self.history: list[tuple[float, int, float]] = []

    def elapsed(self) -> float:
        return time.perf_counter() - self.started

    def offer(self, cost: float, iteration: int) -> bool:
        """Record ``cost`` if it improves the best; return whether it did."""
        if cost >= self.best:
            return False
        self.best = cost
        now = self.elapsed()
        self.history.append((now, iteration, float(cost)))
        for callback in self.callbacks:
            callback(Progress(self.name, now, iteration, float(cost)))
        return True


def finish(
    solver: str,
    problem: Problem,
    routes: Sequence[Sequence[int]],
    started: float,
    tracker: Tracker,
    **fields: object,
) -> Result:
    """The common :class:`Result` of a search: routes re-costed on the problem.

    ``fields`` are the remaining :class:`Result` attributes (status, stop_reason,
    message, iterations, seed, bound); the cost comes from
    :meth:`Problem.objective_value`, never from the solver's own bookkeeping.
    """
    checked = tuple(tuple(int(v) for v in route) for route in routes)
    fields.setdefault("status", "feasible")
    order = fields.pop("order", None)
    if order is not None:
        order = tuple(int(v) for v in order)  # type: ignore[union-attr]
    return Result(
        solver=solver,
        problem=problem.name,
        routes=checked,
        cost=problem.objective_value(checked, order),
        order=order,
        runtime=time.perf_counter() - started,
        history=tuple(tracker.history),
        unit=problem.unit,
        move_ids=problem.move_ids,
        crane_ids=problem.crane_ids,
        objective_name=problem.objective,
        **fields,
    )  # type: ignore[arg-type]


def _registry() -> dict[str, type[Solver]]:
    from solvers.baselines import FCFS, NearestNeighbour

    found: dict[str, type[Solver]] = {"fcfs": FCFS, "nearest": NearestNeighbour}
    for name, module, cls in (
        ("aco", "solvers.aco", "AntColony"),
        ("fleet", "solvers.fleet", "Fleet"),
        ("ortools", "solvers.ortools_routing", "OrToolsRouting"),
        ("exact", "solvers.exact", "CpSatExact"),
        ("held_karp", "solvers.held_karp", "HeldKarp"),
    ):
        try:
            found[name] = getattr(importlib.import_module(module), cls)
        except ImportError as err:  # a missing optional package: say so, do not fail
            _MISSING[name] = str(err)
    # peers register only when their package is installed (yardopt[peers])
    from solvers.peers import Lkh, PyVrp

    for peer, package in ((Lkh, "elkai"), (PyVrp, "pyvrp")):
        if importlib.util.find_spec(package) is not None:
            found[peer.name] = peer
        else:
            _MISSING[peer.name] = f"pip install {package}"
    return found


#: Solvers that could not be loaded, with the reason.
_MISSING: dict[str, str] = {}


#: Installed solvers by name.
SOLVERS: dict[str, type[Solver]] = _registry()

__all__ = [
    "CAPABILITIES",
    "SOLVERS",
    "AnyOf",
    "Callback",
    "MaxIterations",
    "MaxRuntime",
    "NoImprovement",
    "Progress",
    "Solver",
    "StoppingCriterion",
    "Tracker",
    "finish",
    "unsupported_reason",
]
