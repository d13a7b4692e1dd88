"""What both CP-SAT models share: running the solver interruptibly, progress, and
optimising an objective's levels one after the other (lexicographically)."""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ortools.sat.python import cp_model

from yardopt.errors import UnsupportedProblem
from yardopt.objectives import Cost, Objective
from yardopt.solver import SolveContext
from yardopt.stop import Deadline
from yardopt.timing.problem import NO_DUE, Problem

#: Seconds ``exact`` runs when no time limit is given.
DEFAULT_TIME_LIMIT = 60.0

Expr = Any  # a CP-SAT linear expression


def waiting_and_lateness(
    model: cp_model.CpModel, problem: Problem, starts: Sequence[Expr], ends: Sequence[Expr],
    horizon: int,
) -> dict[str, Expr]:  # fmt: skip
    """Truck waiting and lateness over per-node start (pick) and end expressions, as far
    as the objective uses them."""
    out: dict[str, Expr] = {}
    uses = problem.objective.uses
    nodes = range(1, problem.n_nodes)
    if "truck_waiting" in uses:
        waiting = []
        for j in nodes:
            role, arrival = int(problem.truck_moves[j]), int(problem.truck_arrival[j])
            if role == 1:
                waiting.append(starts[j] - arrival)
            elif role == 2:
                waiting.append(ends[j] - arrival)
        out["truck_waiting"] = sum(waiting)
    if "lateness" in uses:
        late = []
        for j in nodes:
            if problem.due[j] < NO_DUE:
                over = model.NewIntVar(0, horizon, f"late{j}")
                model.Add(over >= ends[j] - int(problem.due[j]))
                late.append(over)
        out["lateness"] = sum(late)
    return out


def integer_level(
    level: Sequence[tuple[str, float]], components: dict[str, Expr]
) -> tuple[Expr, int]:
    """A level's expression with integer coefficients and the scale that made them so
    (CP-SAT needs integers: fractional weights are scaled by 100)."""
    scale = 1 if all(float(w).is_integer() for _, w in level) else 100
    expr = sum(round(scale * w) * components[c] for c, w in level)
    return expr, scale


class _Progress(cp_model.CpSolverSolutionCallback):  # type: ignore[misc]
    """Reports each solution's levels to the context (``exact``: only where the model's
    value is the plan's, not a relaxation of it); stops on its criterion."""

    def __init__(
        self, context: SolveContext, levels: Sequence[tuple[Expr, int]], exact: bool
    ) -> None:
        super().__init__()
        self.context = context
        self.levels = levels
        self.exact = exact
        self.count = 0

    def on_solution_callback(self) -> None:
        # runs in CP-SAT's thread: never raise here (it would abort the process)
        try:
            self.count += 1
            if self.exact:
                values = [self.Value(expr) / scale for expr, scale in self.levels]
                names = self.context.problem.objective.level_names
                self.context.offer(Cost(values, names), self.count)
            if self.context.stop(self.context.best, self.context.iterations + self.count):
                self.StopSearch()
        except Exception:  # pragma: no cover - a callback must not take CP-SAT down
            self.StopSearch()


@dataclass
class LevelOutcome:
    """What the sequence of solves found."""

    solution: Any = None  # what ``extract`` returned for the last solution found
    proven: list[bool] = field(default_factory=list)
    bounds: list[float | None] = field(default_factory=list)
    statuses: list[str] = field(default_factory=list)
    solutions: int = 0
    interrupted: bool = False
    infeasible: bool = False

    def check(self, candidates: Sequence[Any]) -> None:
        """Raise when the model is infeasible or there is no plan to return."""
        if self.infeasible:
            raise UnsupportedProblem("exact: the model is infeasible")
        if not candidates:
            raise UnsupportedProblem(
                f"exact: no solution within the time limit ({', '.join(self.statuses)})"
            )

    def status_text(self) -> str:
        """CP-SAT's status per level solved (``not run`` if none was)."""
        return "/".join(self.statuses) or "not run"

    def all_proven(self, levels: int) -> bool:
        """Whether each of the objective's ``levels`` levels was proven optimal."""
        return len(self.proven) == levels and all(self.proven)

    def bound(self, levels: int) -> tuple[float, ...] | None:
        """The model's bound per level: proven levels and the first unproven one; zero
        (no information) after it."""
        if not self.bounds or self.bounds[0] is None:
            return None
        values = [b if b is not None else 0.0 for b in self.bounds]
        return tuple(values + [0.0] * (levels - len(values)))

    def stop_reason(self, levels: int) -> str:
        """Why the solves ended: Ctrl-C, every level proven, or the time limit."""
        if self.interrupted:
            return "interrupted"
        return "completed" if self.all_proven(levels) else "time_limit"


def solve_levels(
    model: cp_model.CpModel,
    objective: Objective,
    components: dict[str, Expr],
    context: SolveContext,
    *,
    end: Deadline,
    workers: int,
    extract: Callable[[cp_model.CpSolver], Any],
    linearization: int | None = None,
    floor: float | None = None,
    relaxed: bool = False,
) -> LevelOutcome:
    """Minimise each level in turn, fixing it at its optimum before the next.

    A level that is not proven optimal in its time stops the sequence: its best value
    is kept as a constraint and later levels are not optimised (their bounds then come
    from yardopt's own). The solves end at ``end`` (on the context's clock); every
    level but the last gets at most half the time left.
    ``floor`` is a known lower bound on the first level (handed to CP-SAT). A
    ``relaxed`` model's values bound the plans' (they are realised afterwards), so they
    are not reported as plans' costs.
    """
    outcome = LevelOutcome()
    levels = [integer_level(level, components) for level in objective.levels]
    for i, (expr, scale) in enumerate(levels):
        left = end.time_left()
        if left <= 0.05 or context.interrupted:
            break
        last = i == len(levels) - 1
        if i == 0 and floor is not None:
            model.Add(expr >= round(floor * scale))
        model.Minimize(expr)
        solver = cp_model.CpSolver()
        solver.parameters.max_time_in_seconds = max(left if last else left / 2, 0.05)
        solver.parameters.num_workers = workers
        # Ctrl-C is ours (it sets context.interrupted, and run() stops the search):
        # CP-SAT's own SIGINT handler aborts the process when Python's fires meanwhile
        solver.parameters.catch_sigint_signal = False
        solver.parameters.random_seed = context.seed
        if linearization is not None:
            solver.parameters.linearization_level = linearization
        progress = _Progress(context, levels, exact=not relaxed)
        status, interrupted = run(solver, model, context, progress)
        outcome.solutions += progress.count
        context.iterations = outcome.solutions
        outcome.interrupted |= interrupted
        outcome.statuses.append(solver.StatusName(status))
        if status == cp_model.INFEASIBLE:
            outcome.infeasible = True
            break
        if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            outcome.bounds.append(None)
            outcome.proven.append(False)
            break
        outcome.solution = extract(solver)
        value = round(solver.ObjectiveValue())
        outcome.bounds.append(float(solver.BestObjectiveBound()) / scale)
        proven = status == cp_model.OPTIMAL
        outcome.proven.append(proven)
        # keep the level at what was reached, then hint the next solve with this plan
        model.Add(expr <= value)
        model.ClearHints()
        for var in _all_variables(model):
            model.AddHint(var, solver.Value(var))
        if not proven or context.stopped():
            break
    # Ctrl-C before a level's solve (during the hint, between levels) stops it too
    outcome.interrupted |= context.interrupted
    return outcome


def _all_variables(model: cp_model.CpModel) -> list[Any]:
    proto = model.Proto()
    return [model.GetIntVarFromProtoIndex(i) for i in range(len(proto.variables))]


def run(
    solver: cp_model.CpSolver, model: cp_model.CpModel, context: SolveContext, progress: Any
) -> tuple[int, bool]:
    """Solve in a thread, so Ctrl-C (which sets ``context.interrupted``) stops it from
    the main thread."""
    outcome: list[int] = []
    worker = threading.Thread(target=lambda: outcome.append(solver.Solve(model, progress)))
    worker.start()
    interrupted = False
    while worker.is_alive():
        try:
            worker.join(0.05)
        except KeyboardInterrupt:  # a second Ctrl-C, or no handler installed
            context.interrupted = True
        if context.interrupted and not interrupted:
            interrupted = True
            solver.StopSearch()
    return outcome[0], interrupted


def cores() -> int:
    return os.cpu_count() or 1
