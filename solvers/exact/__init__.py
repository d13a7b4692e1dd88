"""The exact solver: CP-SAT (the only package importing ``ortools.sat``).

One crane: :mod:`solvers.exact.circuit` (a circuit over the moves, with subtour-LP
pruning for additive objectives). Several cranes, or moves that wait for others:
:mod:`solvers.exact.fleet` (assignment, sequence, timing and non-crossing in one
model). Objectives of several levels are optimised level by level
(:func:`solvers.exact.common.solve_levels`). An iteration is a solution found.

Held-Karp dynamic programming, the independent oracle, is in :mod:`solvers.held_karp`.
"""

from __future__ import annotations

from typing import ClassVar

from solvers.aco import AntColony
from solvers.exact.circuit import solve_circuit
from solvers.exact.common import DEFAULT_TIME_LIMIT, cores
from solvers.exact.fleet import solve_fleet_model
from solvers.fleet import Fleet
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import Problem

#: The largest problems each model is built for (beyond, building it alone takes longer
#: than a time limit a user would set, and more memory than a machine has).
FLEET_MODEL_MOVES = 60
CIRCUIT_MOVES = 500


class CpSatExact(SolverBase):
    """The ``exact`` solver (CP-SAT); see the package docstring.

    Parameters
    ----------
    prune
        Drop arcs by assignment reduced costs against the hint's cost.
    hint_seconds
        Time for the ``aco`` (one crane) or ``fleet`` run that provides the hint (0: no
        hint, unless a warm start is given).
    workers
        CP-SAT search workers (default: the machine's cores).
    lp_seconds
        Time for the subtour LP whose reduced costs prune arcs (at most a sixth of
        the budget).
    linearization
        CP-SAT's ``linearization_level`` for the one-crane model (1, its default; 2 adds
        the circuit's cuts to the LP, which measured slower here on 2 workers).
    twins
        Visit twin nodes (the same costs to and from every other node) in index order
        in the one-crane model of an additive objective: a symmetry every optimum
        survives (:mod:`solvers.exact.twins`).
    """

    name: ClassVar[str] = "exact"
    description: ClassVar[str] = "CP-SAT circuit and fleet models: proven optimum or bound"
    capabilities: ClassVar[Capabilities] = Capabilities(
        several_cranes=True,
        release_times=True,
        precedence=True,
        lexicographic=True,
        warm_start=True,
        optimality_proof=True,
    )
    kernels: ClassVar[str | None] = "exact"
    stochastic: ClassVar[bool] = False

    def __init__(
        self,
        prune: bool = True,
        hint_seconds: float = 1.0,
        workers: int | None = None,
        linearization: int = 1,
        lp_seconds: float = 10.0,
        twins: bool = True,
    ) -> None:
        self.twins = twins
        self.linearization = linearization
        self.lp_seconds = lp_seconds
        self.prune = prune
        self.hint_seconds = hint_seconds
        self.workers = workers or cores()

    @classmethod
    def supports(cls, problem: Problem) -> str | None:
        reason = cls.capabilities.reason(cls.name, problem)
        if reason is None and problem.interference and "tour" in problem.objective.uses:
            reason = "exact: a closed tour has no rails"
        if reason is None and problem.interference and problem.n_moves > FLEET_MODEL_MOVES:
            reason = (
                f"exact: the model of cranes on rails is built for up to {FLEET_MODEL_MOVES} "
                f"moves (its conflicts grow with moves^2 x cranes^2), this problem has "
                f"{problem.n_moves}: use fleet"
            )
        if reason is None and problem.n_moves > CIRCUIT_MOVES:
            reason = (
                f"exact: the circuit model is built for up to {CIRCUIT_MOVES} moves, this "
                f"problem has {problem.n_moves}: use aco"
            )
        return reason

    @classmethod
    def prepare(cls) -> None:
        """The hints come from ``aco`` and ``fleet``: compile their kernels now."""
        AntColony.prepare()
        Fleet.prepare()

    def solve(self, context: SolveContext) -> Result:
        # hint and model share the context's time: its deadline, or a default one
        end = context.deadline(DEFAULT_TIME_LIMIT)
        if context.problem.interference:
            return solve_fleet_model(
                context, end=end, hint_seconds=self.hint_seconds, workers=self.workers
            )
        return solve_circuit(
            context,
            end=end,
            prune=self.prune,
            hint_seconds=self.hint_seconds,
            workers=self.workers,
            linearization=self.linearization,
            lp_seconds=self.lp_seconds,
            twins=self.twins,
        )
