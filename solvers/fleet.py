"""Several cranes on one pair of rails: zones, greedy sequences, late acceptance.

The ``fleet`` solver decides which crane takes which move and in what order,
and times the plan interference-free (:mod:`yardopt.interference`).

1. Zones. The rails are cut into one contiguous zone per crane with equal
   work (service plus cheapest travel), in rail order, so neighbours rarely
   meet: the zone partition terminals use for yard cranes (Ng 2005, EJOR 164)
   and the classic start for quay crane scheduling (Bierwirth & Meisel 2009).
   Moves at one position stay together, so their precedences stay on one crane.
2. Sequences. Each crane orders its zone greedily (the move it can start
   soonest next, release times counted), repaired to respect precedences;
   the terminal's arrival order is the other start, and the better one is kept.
3. Late-acceptance hill climbing (Burke & Bykov 2017, EJOR 258) over the whole
   plan: relocate a move to any crane and position (this is what moves zone
   borders), swap two moves, or reverse a short stretch; every candidate is
   timed by the same dispatch that the evaluator realises. Late acceptance has
   one parameter, the history length, and is robust to it.

Zones alone are interference-free only when cranes never need each other's
space; the search, timing every plan with the non-crossing dispatch, decides
when crossing a border pays for the waiting it causes.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np

from solvers.fleet_kernels import late_acceptance, plan_levels
from solvers.levels import INFEASIBLE
from yardopt.errors import UnsupportedProblem
from yardopt.objectives import Cost
from yardopt.problem import Problem
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase
from yardopt.stop import MaxIterations

Routes = tuple[tuple[int, ...], ...]


def zones(problem: Problem) -> list[list[int]]:
    """Moves per crane: contiguous stretches of the rails with equal work.

    Moves are sorted by the middle of their pick-to-drop range; cuts fall only
    between different positions, and a move goes to its zone's crane if that
    crane can serve it, else to the nearest crane that can.
    """
    k = problem.n_cranes
    nodes = np.arange(1, problem.n_nodes)
    if problem.pick_x.size:
        centre = (problem.pick_x[1:] + problem.drop_x[1:]) / 2
    else:
        centre = nodes.astype(float)
    from yardopt.bounds import _cheapest_in

    work = problem.service.min(axis=0)[1:] + _cheapest_in(problem)[1:]
    order = nodes[np.argsort(centre, kind="stable")]
    share = work[order - 1].cumsum() / max(work.sum(), 1e-9)
    zone = np.minimum((share * k - 1e-9).astype(int), k - 1)
    # a position is never split: every move there joins the first one's zone
    pos = centre[order - 1]
    for i in range(1, order.size):
        if pos[i] == pos[i - 1]:
            zone[i] = zone[i - 1]
    out: list[list[int]] = [[] for _ in range(k)]
    for node, z in zip(order, zone, strict=True):
        able = np.flatnonzero(problem.eligible[:, node])
        crane = int(z) if problem.eligible[z, node] else int(able[np.argmin(np.abs(able - z))])
        out[crane].append(int(node))
    return out


def respect_precedence(route: Sequence[int], pairs: np.ndarray) -> list[int]:
    """``route`` reordered as little as needed so its own precedences hold (a stable
    topological sort keyed by position)."""
    rank = {node: i for i, node in enumerate(route)}
    preds: dict[int, set[int]] = {node: set() for node in route}
    succs: dict[int, list[int]] = {node: [] for node in route}
    for a, b in pairs.tolist():
        if a in rank and b in rank:
            preds[b].add(a)
            succs[a].append(b)
    ready = [(rank[v], v) for v in route if not preds[v]]
    heapq.heapify(ready)
    out = []
    while ready:
        _, v = heapq.heappop(ready)
        out.append(v)
        for w in succs[v]:
            preds[w].discard(v)
            if not preds[w]:
                heapq.heappush(ready, (rank[w], w))
    if len(out) != len(route):
        raise UnsupportedProblem("the precedences between moves contain a cycle")
    return out


def greedy_order(problem: Problem, crane: int, nodes: Sequence[int]) -> list[int]:
    """The crane's moves, next always the one it can start soonest (release counted)."""
    service, release = problem.service[crane], problem.release
    todo = list(nodes)
    current, clock, out = 0, 0, []
    while todo:
        cand = np.asarray(todo)
        hop = problem.travel_row(crane, current)[cand].astype(np.int64)
        pick = np.maximum(clock + hop, release[cand])
        best = int(cand[np.lexsort((cand, hop, pick))[0]])
        clock = int(max(clock + problem.travel_row(crane, current)[best], release[best]))
        clock += int(service[best])
        out.append(best)
        todo.remove(best)
        current = best
    return out


def arrival_order(problem: Problem, nodes: Sequence[int]) -> list[int]:
    """The moves by release time, ties by position along the rails, then file order."""
    chosen = np.asarray(nodes, np.int64)
    if chosen.size == 0:
        return []
    x = problem.pick_x[chosen] if problem.pick_x.size else chosen.astype(float)
    return [int(v) for v in chosen[np.lexsort((chosen, x, problem.release[chosen]))]]


class _Plan:
    """The arrays the kernels need for one problem."""

    def __init__(self, problem: Problem) -> None:
        if problem.rails is None:
            raise UnsupportedProblem("fleet needs a problem with rails (several cranes)")
        rails = problem.rails
        self.problem = problem
        self.ptr, self.idx = problem.predecessors
        self.weights = problem.objective.matrix()
        self.args = (
            problem.matrices,
            problem.matrix_of,
            problem.start_travel,
            problem.service,
            problem.release,
            problem.due,
            problem.truck_moves.astype(np.int64),
            problem.truck_arrival,
            self.ptr,
            self.idx,
            np.asarray(problem.pick_x, float),
            np.asarray(problem.drop_x, float),
            np.asarray(rails.start_x, float),
            float(rails.safety),
            float(rails.speed),
            self.weights,
            problem.timed,
        )
        self.width = problem.n_moves + 1

    def pack(self, routes: Sequence[Sequence[int]]) -> tuple[np.ndarray, np.ndarray]:
        packed = np.zeros((self.problem.n_cranes, self.width), np.int64)
        lengths = np.zeros(self.problem.n_cranes, np.int64)
        for k, route in enumerate(routes):
            packed[k, : len(route)] = route
            lengths[k] = len(route)
        return packed, lengths

    def levels(self, routes: Sequence[Sequence[int]]) -> np.ndarray:
        packed, lengths = self.pack(routes)
        scratch = np.zeros_like(packed), np.zeros_like(packed)
        out = np.empty(self.weights.shape[0])
        plan_levels(packed, lengths, *self.args, *scratch, out)
        return out

    def cost(self, routes: Sequence[Sequence[int]]) -> Cost:
        return Cost(self.levels(routes), self.problem.objective.level_names)


def _unpack(routes: np.ndarray, lengths: np.ndarray) -> Routes:
    return tuple(tuple(int(v) for v in routes[k, : lengths[k]]) for k in range(routes.shape[0]))


class Fleet(SolverBase):
    """The ``fleet`` solver; see the module docstring.

    An iteration is one late-acceptance step.

    Parameters
    ----------
    history
        Late acceptance's history length (default: ``max(50, 5 n)``).
    chunk
        Steps per compiled call; the clock and Ctrl-C are looked at between calls.
    restart_after
        Steps without a new best before the search restarts from the best plan with
        a kick (default ``max(20000, 1000 n)``; 0: never): iterated local search
        (Lourenco, Martin & Stuetzle 2003) around late acceptance.
    kick
        Share of the moves the kick relocates at random (at least two).
    """

    name: ClassVar[str] = "fleet"
    description: ClassVar[str] = (
        "several cranes: zones, greedy orders, late acceptance, interference-aware timing"
    )
    capabilities: ClassVar[Capabilities] = Capabilities(
        several_cranes=True,
        release_times=True,
        precedence=True,
        components=frozenset({"makespan", "truck_waiting", "lateness", "empty_travel"}),
        lexicographic=True,
        closed_tours=False,
        warm_start=True,
    )
    stochastic: ClassVar[bool] = True

    @classmethod
    def supports(cls, problem: Problem) -> str | None:
        reason = cls.capabilities.reason(cls.name, problem)
        if reason is None and problem.rails is None:
            reason = "fleet times plans on rails: several cranes, or moves that wait for others"
        return reason

    def __init__(
        self,
        history: int | None = None,
        chunk: int = 2000,
        restart_after: int | None = None,
        kick: float = 0.1,
    ) -> None:
        if history is not None and history < 1:
            raise UnsupportedProblem("fleet: history must be >= 1")
        if chunk < 1:
            raise UnsupportedProblem("fleet: chunk must be >= 1")
        if restart_after is not None and restart_after < 0:
            raise UnsupportedProblem("fleet: restart_after must be >= 0")
        if not 0 <= kick <= 1:
            raise UnsupportedProblem("fleet: kick must lie in [0, 1]")
        self.history = history
        self.chunk = chunk
        self.restart_after = restart_after
        self.kick = kick

    @classmethod
    def prepare(cls) -> None:
        """Compile the kernels on a tiny problem (cached on disk by numba)."""
        from yardopt.io.gcspet import GcspetInstance
        from yardopt.solver import SolveContext as Context

        for objective in ("makespan_waiting", "terminal"):
            tiny = GcspetInstance(
                "warm-up", np.array([1, 4]), np.arange(3), np.array([1, 3, 5]),
                np.array([True, False, False]), np.array([3, 4, 5]),
                np.array([False, True, False]), np.array([2, 0, 0]),
            ).problem(objective)  # fmt: skip
            stop = MaxIterations(10)
            stop.start()
            cls(chunk=10).solve(Context(tiny, cls.name, stop))

    def initial(self, problem: Problem) -> Routes:
        """The better of zones + greedy orders and zones + arrival order."""
        plan = _Plan(problem)
        split = zones(problem)
        best, best_cost = None, None
        builds: tuple[Callable[[int, list[int]], list[int]], ...] = (
            lambda k, nodes: greedy_order(problem, k, nodes),
            lambda k, nodes: arrival_order(problem, nodes),
        )
        for build in builds:
            routes = tuple(
                tuple(respect_precedence(build(k, nodes), problem.precedence))
                for k, nodes in enumerate(split)
            )
            cost = plan.cost(routes)
            if cost[0] < INFEASIBLE and (best_cost is None or cost < best_cost):
                best, best_cost = routes, cost
        if best is None:
            raise UnsupportedProblem("fleet: no starting plan respects the precedences")
        return best

    def _kick(self, problem: Problem, routes: Routes, rng: np.random.Generator) -> Routes:
        """The plan with a few moves relocated at random (each crane's order then
        repaired to respect its precedences)."""
        plan = [list(r) for r in routes]
        count = max(2, round(self.kick * problem.n_moves))
        for _ in range(count):
            sizes = np.array([len(r) for r in plan])
            flat = int(rng.integers(sizes.sum()))
            crane = int(np.searchsorted(np.cumsum(sizes), flat, side="right"))
            node = plan[crane].pop(flat - int(sizes[:crane].sum()))
            able = np.flatnonzero(problem.eligible[:, node])
            target = int(rng.choice(able))
            plan[target].insert(int(rng.integers(len(plan[target]) + 1)), node)
        return tuple(tuple(respect_precedence(r, problem.precedence)) for r in plan)

    def solve(self, context: SolveContext) -> Result:
        problem = context.problem
        rng = context.rng()
        plan = _Plan(problem)
        start = self.initial(problem)
        if context.warm_start is not None and plan.cost(context.warm_start) < plan.cost(start):
            start = tuple(tuple(r) for r in context.warm_start)
        routes, lengths = plan.pack(start)
        current = plan.levels(start)
        best = current.copy()
        best_routes, best_lengths = routes.copy(), lengths.copy()
        context.offer(Cost(best, problem.objective.level_names), 0)
        size = self.history or max(50, 5 * problem.n_moves)
        history = np.tile(current, (size, 1))
        cursor, steps = 0, 0
        patience = (
            self.restart_after
            if self.restart_after is not None
            else max(20_000, 1000 * problem.n_moves)
        )
        last_best, restarts = 0, 0
        while problem.n_moves > 1 and not context.stopped(steps):
            left = context.iterations_left()
            chunk = self.chunk if left is None else max(1, min(self.chunk, left))
            uniforms = rng.random((chunk, 4))
            cursor, found = late_acceptance(
                routes, lengths, history, cursor, uniforms, problem.eligible, *plan.args,
                current, best, best_routes, best_lengths,
            )  # fmt: skip
            steps += chunk
            if found:
                context.offer(Cost(best, problem.objective.level_names), steps)
                last_best = steps
            elif patience and steps - last_best >= patience:
                kicked = self._kick(problem, _unpack(best_routes, best_lengths), rng)
                routes, lengths = plan.pack(kicked)
                current = plan.levels(kicked)
                history[:] = current
                last_best, restarts = steps, restarts + 1
        return context.result(
            _unpack(best_routes, best_lengths),
            message=f"late acceptance, history {size}, {steps} steps, {restarts} restarts",
            iterations=steps,
        )
