"""Ant colony optimisation: Ant Colony System and MAX-MIN Ant System with ATSP local search.

Two variants of one implementation:

``acs``
    Ant Colony System (Dorigo & Gambardella, IEEE Trans. Evol. Comput. 1(1)
    1997): pseudo-random proportional rule (exploit with probability ``q0``),
    local pheromone update ``tau = (1 - xi) tau + xi tau0`` on every arc taken,
    global update by the best-so-far ant, ``tau0 = 1 / (n L_nn)``. Published
    defaults: 10 ants, beta 2, q0 0.9, rho 0.1, xi 0.1.
``mmas``
    MAX-MIN Ant System (Stuetzle & Hoos, Future Gener. Comput. Syst. 16 2000):
    random proportional rule, evaporation ``rho``, deposit by the iteration-best
    ant (the best-so-far every fifth iteration), trails bounded to
    ``[tau_min, tau_max]`` with ``p_best`` = 0.05, re-initialised to ``tau_max``
    after ``restart_after`` iterations without improvement.

Each ant's tour is improved by orientation-preserving 3-opt (segment moves, no
reversal: 2-opt is wrong on an asymmetric matrix) with neighbour lists of
``candidates`` (100: long lists cost little under the gain criterion and break
the ties of matrices with many equal arcs, such as rbg323) and don't-look bits.
When the objective depends on time (release times with the makespan, truck
waiting, lateness), the heuristic knows the clock, and or-opt within a window of
positions, each trial re-timed and compared on the objective's levels
(lexicographically), repairs what the additive 3-opt cannot see.
An iteration is one round of the colony.
Change parameters with ``yardopt.solve(..., solver="aco", options={...})``.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from solvers.aco_kernels import construct, or3opt, timed_oropt, tour_cost, tour_levels, warm_up
from solvers.dispatch import greedy_route
from solvers.levels import read_only
from yardopt.errors import UnsupportedProblem
from yardopt.objectives import Cost
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.timing.problem import Problem


@dataclass(frozen=True)
class ACOParameters:
    """Parameters of :class:`AntColony`; ``None`` means the variant's published default."""

    variant: str = "acs"
    ants: int = 10
    beta: float = 2.0
    q0: float | None = None
    rho: float | None = None
    xi: float = 0.1
    candidates: int = 100
    window: int = 25
    local_search: bool = True
    p_best: float = 0.05
    restart_after: int | None = None
    ls_passes: int = 50
    timed_passes: int = 20

    def __post_init__(self) -> None:
        if self.variant not in ("acs", "mmas"):
            raise UnsupportedProblem(f"aco: variant must be 'acs' or 'mmas', got {self.variant!r}")
        if self.ants < 1 or self.candidates < 1 or self.window < 1:
            raise UnsupportedProblem("aco: ants and candidates must be >= 1")
        for name in ("q0", "rho", "xi", "p_best"):
            value = getattr(self, name)
            if value is not None and not 0 <= value <= 1:
                raise UnsupportedProblem(f"aco: {name} must lie in [0, 1], got {value!r}")

    @property
    def exploit(self) -> float:
        return self.q0 if self.q0 is not None else (0.9 if self.variant == "acs" else 0.0)

    @property
    def evaporation(self) -> float:
        return self.rho if self.rho is not None else (0.1 if self.variant == "acs" else 0.2)

    @property
    def restart(self) -> int | None:
        if self.restart_after is not None:
            return self.restart_after or None
        return None if self.variant == "acs" else 250


#: Or-opt trials per compiled call (the clock is looked at between calls).
TRIALS_PER_CALL = 20_000
#: Rows (or columns) ranked at once when building neighbour lists (bounds memory).
BLOCK = 256


def _nearest(block: np.ndarray, k: int, offset: int) -> np.ndarray:
    """Per row of ``block`` (rows ``offset..`` of a square matrix) the ``k`` cheapest
    columns, cheapest first, ties to the lower index; the diagonal left out."""
    rows = block.astype(np.int64)
    rows[np.arange(rows.shape[0]), offset + np.arange(rows.shape[0])] = np.iinfo(np.int64).max
    part = np.argpartition(rows, k - 1, axis=1)[:, :k] if k < rows.shape[1] else np.tile(
        np.arange(rows.shape[1]), (rows.shape[0], 1)
    )  # fmt: skip
    keys = np.take_along_axis(rows, part, axis=1)
    order = np.lexsort((part, keys), axis=1)
    return np.take_along_axis(part, order, axis=1)


def _neighbours(cost: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` cheapest successors of each node and the ``k`` cheapest predecessors,
    ranked a block of rows at a time (no ``n x n`` temporary)."""
    n = cost.shape[0]
    k = min(k, n - 1)
    out = np.empty((n, k), np.int64)
    into = np.empty((n, k), np.int64)
    for lo in range(0, n, BLOCK):
        hi = min(n, lo + BLOCK)
        out[lo:hi] = _nearest(cost[lo:hi], k, lo)
        into[lo:hi] = _nearest(cost[:, lo:hi].T, k, lo)
    return out, into


def _arc_costs(problem: Problem) -> tuple[np.ndarray, bool]:
    """The additive arc costs the colony and 3-opt work on, and whether the objective
    needs the clock (then every tour is re-timed on its levels)."""
    objective = problem.objective
    if objective.only("empty_travel"):
        cost = problem.travel_matrix(0, np.int32)
        if not problem.closed:
            cost[:, 0] = 0
        return cost, False
    cost = problem.cost(0)
    additive = objective.only("tour") or (
        objective.only("makespan") and not problem.has_release_times
    )
    return cost, not additive


def _timed_candidates(
    travel: np.ndarray, service: np.ndarray, release: np.ndarray, k: int
) -> np.ndarray:
    """Who is near counting the wait for the truck: ranked on
    ``max(travel, release) + service``, a block of rows at a time."""
    n = travel.shape[0]
    k = min(k, n - 1)
    out = np.empty((n, k), np.int64)
    for lo in range(0, n, BLOCK):
        hi = min(n, lo + BLOCK)
        block = np.maximum(travel[lo:hi].astype(np.int64), release[None, :]) + service[None, :]
        out[lo:hi] = _nearest(block, k, lo)
    return out


class _Tours:
    """One problem as the colony sees it: the arrays its kernels take (read-only), and
    what it does with a tour: build one, value it on the objective's levels, improve it.
    """

    def __init__(self, problem: Problem, p: ACOParameters, context: SolveContext) -> None:
        self.problem, self.p, self.context = problem, p, context
        cost, self.timed = _arc_costs(problem)
        self.n = cost.shape[0]
        self.travel = read_only(problem.travel_matrix(0, np.int32) if self.timed else cost)
        self.cost = read_only(cost)
        self.service = read_only(problem.service[0])
        self.release = read_only(problem.release)
        self.due = read_only(problem.due)
        self.arrival = read_only(problem.truck_arrival)
        self.truck = read_only(problem.truck_moves.astype(np.int64))
        self.weights = read_only(problem.objective.matrix())
        cand_out, cand_in = _neighbours(cost, p.candidates)
        # a timed problem's neighbours: who is near, counting the wait for the truck
        cand_timed = _timed_candidates(
            self.travel, self.service, self.release, min(p.candidates, 20)
        )
        self.cand = read_only(cand_timed if self.timed else cand_out)
        self.cand_out, self.cand_in = read_only(cand_out), read_only(cand_in)
        # the static heuristic on candidate arcs only (an n x n array at 10,000 moves
        # would be 800 MB)
        arcs = np.take_along_axis(cost, self.cand, axis=1).astype(np.float64)
        self.eta = read_only((1.0 / (arcs + 1.0)) ** p.beta)
        self.levels = np.empty(self.weights.shape[0])

    def value(self, tour: np.ndarray) -> Cost:
        """The tour's cost, level by level."""
        names = self.problem.objective.level_names
        if self.timed:
            tour_levels(
                self.travel, self.service, self.release, self.due, self.truck, self.arrival,
                tour, self.weights, self.levels,
            )  # fmt: skip
            return Cost(self.levels, names)
        return Cost((float(tour_cost(self.cost, tour)),), names)

    def construct(self, tau: np.ndarray, tau0: float, uniforms: np.ndarray) -> np.ndarray:
        """One ant's tour on the trails ``tau`` (ACS updates them locally as it goes)."""
        p = self.p
        return construct(
            tau, self.cand, self.eta, self.travel, self.service, self.release, p.beta,
            self.timed, p.exploit, p.xi, tau0, p.variant == "acs", uniforms,
        )  # fmt: skip

    def improve(self, tour: np.ndarray) -> np.ndarray:
        """The tour after local search: 3-opt, and where the objective needs the clock,
        or-opt re-timed on its levels."""
        p = self.p
        if not p.local_search or self.n < 4:
            return tour
        if not self.timed:
            or3opt(self.cost, tour, self.cand_out, self.cand_in, p.ls_passes)
            return tour
        # the additive 3-opt is exact while the crane never waits for a truck, and
        # fast: keep what it finds only if the re-timed objective agrees
        trial = tour.copy()
        or3opt(self.cost, trial, self.cand_out, self.cand_in, p.ls_passes)
        if self.value(trial) < self.value(tour):
            tour = trial
        self._timed_oropt(tour)
        return tour

    def _timed_oropt(self, tour: np.ndarray) -> None:
        """Or-opt passes on the re-timed objective while they improve, a budget of
        trials per compiled call so that the clock is looked at between calls (on a
        crane that never waits a trial costs the whole tour: 10,000 moves a pass would
        take minutes)."""
        p = self.p
        passes, first, improved = 0, 1, False
        while passes < p.timed_passes:
            first, better = timed_oropt(
                self.travel, self.service, self.release, self.due, self.truck, self.arrival,
                self.weights, tour, p.window, 3, first, TRIALS_PER_CALL, self.levels,
            )  # fmt: skip
            improved |= better
            if self.context.time_up():
                break
            if first >= self.n:  # a pass ended: go on while it improved
                if not improved:
                    break
                passes, first, improved = passes + 1, 1, False


def _length(cost: Cost) -> float:
    """What a pheromone deposit needs: the first level that is not zero."""
    return next((v for v in cost if v > 0), 1.0)


class AntColony(SolverBase):
    """The ``aco`` solver; see the module docstring for the two variants."""

    name: ClassVar[str] = "aco"
    description: ClassVar[str] = "ant colony (ACS / MAX-MIN) with orientation-preserving 3-opt"
    capabilities: ClassVar[Capabilities] = Capabilities(
        release_times=True,
        components=frozenset({"tour", "makespan", "empty_travel", "truck_waiting", "lateness"}),
        lexicographic=True,
        warm_start=True,
    )
    kernels: ClassVar[str | None] = "aco"
    stochastic: ClassVar[bool] = True

    def __init__(self, **parameters: object) -> None:
        known = {f.name for f in fields(ACOParameters)}
        unknown = sorted(set(parameters) - known)
        if unknown:
            raise UnsupportedProblem(
                f"aco: unknown option {unknown[0]!r} (known: {', '.join(sorted(known))})"
            )
        self.parameters = ACOParameters(**parameters)  # type: ignore[arg-type]

    @classmethod
    def prepare(cls) -> None:
        """Compile the kernels (seconds, once per installation; cached after)."""
        warm_up()

    def solve(self, context: SolveContext) -> Result:
        p = self.parameters
        rng = context.rng()
        tours = _Tours(context.problem, p, context)
        greedy = np.array([0, *greedy_route(context.problem)], dtype=np.int64)
        l_nn = max(_length(tours.value(greedy)), 1.0)
        rho = p.evaporation
        tau0 = 1.0 / (tours.n * l_nn) if p.variant == "acs" else 1.0 / (rho * l_nn)
        tau = np.full((tours.n, tours.n), tau0, dtype=np.float32)
        best_tour, best = self._first_best(context, tours, greedy)
        iteration, stale = 0, 0
        while not context.stopped(iteration):
            iteration_best, iteration_tour = self._round(context, tours, tau, tau0, rng, best_tour)
            iteration += 1
            if iteration_best < best:
                best, best_tour, stale = iteration_best, iteration_tour.copy(), 0
                context.offer(best, iteration)
            else:
                stale += 1
            if p.variant == "acs":
                self._acs_update(tau, best_tour, _length(best), rho)
            else:
                use_best = iteration % 5 == 0
                self._mmas_update(
                    tau,
                    best_tour if use_best else iteration_tour,
                    _length(best if use_best else iteration_best),
                    _length(best),
                    rho,
                    p.p_best,
                )
            if p.restart is not None and stale >= p.restart:
                tau.fill(1.0 / (rho * max(_length(best), 1.0)) if p.variant == "mmas" else tau0)
                stale = 0
        return context.result(
            (tuple(int(v) for v in best_tour[1:]),),
            message=f"{p.variant}, {p.ants} ants",
            iterations=iteration,
        )

    @staticmethod
    def _first_best(
        context: SolveContext, tours: _Tours, greedy: np.ndarray
    ) -> tuple[np.ndarray, Cost]:
        """The elitist start: the planner's order, else the greedy tour (locally
        optimised), is the first best-so-far, so the colony never returns worse."""
        best_tour = greedy
        if context.warm_start is not None:
            best_tour = np.array([0, *context.warm_start[0]], dtype=np.int64)
        best = tours.value(best_tour)
        context.offer(best, 0)
        if context.warm_start is None and not context.stopped(0):
            # the greedy tour, locally optimised, is a strong first best-so-far: on large
            # timed instances few ants finish in the time given
            polished = tours.improve(greedy.copy())
            if tours.value(polished) < best:
                best_tour, best = polished, tours.value(polished)
                context.offer(best, 0)
        return best_tour, best

    def _round(
        self,
        context: SolveContext,
        tours: _Tours,
        tau: np.ndarray,
        tau0: float,
        rng: np.random.Generator,
        best_tour: np.ndarray,
    ) -> tuple[Cost, np.ndarray]:
        """One round of the colony: each ant builds a tour and improves it (until the
        time is up); the round's best tour and its cost."""
        p = self.parameters
        iteration_best: Cost | None = None
        iteration_tour = best_tour
        uniforms = rng.random((p.ants, 2 * tours.n))
        for ant in range(p.ants):
            tour = tours.improve(tours.construct(tau, tau0, uniforms[ant]))
            cost_now = tours.value(tour)
            if iteration_best is None or cost_now < iteration_best:
                iteration_best, iteration_tour = cost_now, tour
            if context.time_up():
                break
        assert iteration_best is not None
        return iteration_best, iteration_tour

    # -------------------------------------------------------------- pheromone
    @staticmethod
    def _acs_update(tau: np.ndarray, tour: np.ndarray, length: float, rho: float) -> None:
        src, dst = tour, np.roll(tour, -1)
        tau[src, dst] = (1.0 - rho) * tau[src, dst] + rho / max(length, 1.0)

    @staticmethod
    def _mmas_update(
        tau: np.ndarray, tour: np.ndarray, length: float, best: float, rho: float, p_best: float
    ) -> None:
        n = tau.shape[0]
        tau *= 1.0 - rho
        tau[tour, np.roll(tour, -1)] += 1.0 / max(length, 1.0)
        tau_max = 1.0 / (rho * max(best, 1.0))
        root = p_best ** (1.0 / n)
        tau_min = tau_max * (1.0 - root) / ((n / 2.0 - 1.0) * root) if n > 2 else tau_max / 10
        np.clip(tau, min(tau_min, tau_max), tau_max, out=tau)


# the options are ACOParameters' fields: say so to whoever inspects the constructor
# (yardopt.solve checks an option's type against its annotation before building it)
AntColony.__signature__ = inspect.Signature(  # type: ignore[attr-defined]
    [
        inspect.Parameter(
            f.name, inspect.Parameter.KEYWORD_ONLY, default=f.default, annotation=f.type
        )
        for f in fields(ACOParameters)
    ]
)
