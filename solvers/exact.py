"""The exact solver: CP-SAT (the only module importing ``ortools.sat``).

``exact``
    A circuit over the move graph (node 0 is the crane's fixed start; the
    return arc is free, so the circuit is the open path), minimising the arc
    costs; with release times, pick-time variables chained along the chosen
    arcs make the makespan exact. Before solving, a short ant colony run gives
    a hint and the subtour-elimination LP (Dantzig, Fulkerson & Johnson cuts)
    a bound; arcs whose reduced cost proves they lie in no tour better than
    the hint are dropped (reduced-cost fixing, Balas & Toth 1985), and the
    bound is handed to CP-SAT. A hint whose cost meets the bound is optimal.
    Multi-threaded on the available cores.
``exact`` with several cranes on the rails
    Assignment, sequence, timing and non-crossing in one CP-SAT model: per
    crane an optional circuit from its start over the moves it takes; start
    times chained along the chosen arcs; precedences; and for every pair of
    moves whose bodies would come too close on two cranes, a disjunction
    "one ends, and both cranes clear, before the other starts" with the
    travel-dependent clearance time of :mod:`yardopt.interference` (the
    formulation of Guo, Cheng, Wang & Boysen 2018, IJPR 56(16)). These are
    necessary conditions for non-crossing trajectories, so the model's
    optimum is a lower bound; its plan, dispatched in its start-time order
    and realised by the same dispatch the evaluator uses, is proven optimal
    when its realised cost meets that bound. A short ``fleet`` run gives
    the hint.

Held-Karp dynamic programming, the independent oracle, is in :mod:`solvers.held_karp`.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from collections.abc import Sequence
from typing import ClassVar

import numpy as np
from ortools.sat.python import cp_model

from solvers import Callback, StoppingCriterion, Tracker, finish
from yardopt.bounds import subtour_lp
from yardopt.errors import UnsupportedProblem
from yardopt.problem import NO_DUE, Problem
from yardopt.result import Result

#: Seconds ``exact`` runs when no time limit is given.
DEFAULT_TIME_LIMIT = 60.0


def _result(
    solver: str,
    problem: Problem,
    route: Sequence[int],
    status: str,
    reason: str,
    started: float,
    message: str,
    iterations: int,
    seed: int,
    bound: float | None,
    tracker: Tracker,
) -> Result:
    return finish(
        solver,
        problem,
        (tuple(route),),
        started,
        tracker,
        status=status,
        stop_reason=reason,
        message=message,
        iterations=iterations,
        seed=seed,
        bound=bound,
    )


class _Progress(cp_model.CpSolverSolutionCallback):
    def __init__(self, tracker: Tracker) -> None:
        super().__init__()
        self.tracker = tracker
        self.count = 0

    def on_solution_callback(self) -> None:
        self.count += 1
        self.tracker.offer(float(self.ObjectiveValue()), self.count)


class CpSatExact:
    """The ``exact`` solver (CP-SAT circuit model); see the module docstring.

    Parameters
    ----------
    prune
        Drop arcs by assignment reduced costs against the hint's cost.
    hint_seconds
        Time for the ``aco`` run that provides the hint (0: no hint, unless a
        warm start is given).
    workers
        CP-SAT search workers (default: the machine's cores).
    lp_seconds
        Time for the subtour LP whose reduced costs prune arcs (at most a sixth of
        the budget).
    linearization
        CP-SAT's ``linearization_level`` (1, its default; 2 adds the circuit's cuts to
        the LP, which measured slower here on 2 workers).
    """

    name: ClassVar[str] = "exact"
    description: ClassVar[str] = "CP-SAT circuit model: proven optimum or bound"
    supports: ClassVar[frozenset[str]] = frozenset(
        {
            "release_times",
            "warm_start",
            "optimality_proof",
            "multi_crane",
            "interference",
            "precedence",
        }
    )
    objectives: ClassVar[tuple[str, ...]] = (
        "tour",
        "makespan",
        "empty_travel",
        "makespan_waiting",
        "truck_waiting",
        "lateness",
    )
    stochastic: ClassVar[bool] = False

    def __init__(
        self,
        prune: bool = True,
        hint_seconds: float = 1.0,
        workers: int | None = None,
        linearization: int = 1,
        lp_seconds: float = 10.0,
    ) -> None:
        self.linearization = linearization
        self.lp_seconds = lp_seconds
        self.prune = prune
        self.hint_seconds = hint_seconds
        self.workers = workers or os.cpu_count() or 1

    def _hint(
        self, problem: Problem, warm_start: Sequence[Sequence[int]] | None, seed: int, budget: float
    ) -> tuple[int, ...] | None:
        if warm_start is not None:
            return tuple(int(v) for v in warm_start[0])
        if self.hint_seconds <= 0 or budget <= 0:
            return None
        from solvers.aco import AntColony
        from solvers.stop import MaxRuntime, NoImprovement

        AntColony.prepare()
        # the colony usually has its best tour within a few dozen iterations: stop there
        stop = MaxRuntime(min(self.hint_seconds, budget)) | NoImprovement(30)
        stop.start()
        found = AntColony().solve(problem, stop=stop, seed=seed)
        return found.routes[0]

    def solve(
        self,
        problem: Problem,
        *,
        stop: StoppingCriterion,
        seed: int = 0,
        warm_start: Sequence[Sequence[int]] | None = None,
        callbacks: Sequence[Callback] = (),
    ) -> Result:
        started = time.perf_counter()
        if problem.n_cranes > 1 or problem.interference:
            return self._solve_fleet(problem, stop, seed, warm_start, callbacks, started)
        if problem.objective in ("truck_waiting", "lateness"):
            raise UnsupportedProblem(
                f"exact: {problem.objective} needs rails (GCSPET or several cranes)"
            )
        left = stop.time_left()
        budget = DEFAULT_TIME_LIMIT if left is None else max(left, 0.0)
        n = problem.n_nodes
        timed = problem.has_release_times or problem.objective == "makespan_waiting"
        cost = np.asarray(
            problem.travel[0] if problem.objective == "empty_travel" else problem.cost(0),
            dtype=np.int64,
        ).copy()
        if not problem.closed:
            cost[:, 0] = 0
        hint = self._hint(problem, warm_start, seed, budget / 4)
        keep = ~np.eye(n, dtype=bool)
        message = []
        lp_bound = None
        if self.prune and hint is not None and not timed:
            tour = np.array([0, *hint])
            upper = int(cost[tour, np.roll(tour, -1)].sum())
            lp_time = min(self.lp_seconds, budget / 6)
            value, reduced, cuts = subtour_lp(cost, time_limit=lp_time, stop_at=upper)
            lp_bound = int(np.ceil(value - 1e-6))  # costs are integers
            if lp_bound >= upper:
                return self._proved_by_lp(problem, hint, upper, cuts, started, seed, callbacks)
            keep &= value + reduced <= upper + 1e-6
            keep[tour, np.roll(tour, -1)] = True
            message.append(
                f"subtour LP bound {lp_bound} ({cuts} cuts); {int(keep.sum())} of "
                f"{n * (n - 1)} arcs kept by reduced costs"
            )
        model = cp_model.CpModel()
        arcs = {}
        for i, j in zip(*np.nonzero(keep), strict=True):
            arcs[int(i), int(j)] = model.NewBoolVar(f"x{i}_{j}")
        model.AddCircuit([(i, j, lit) for (i, j), lit in arcs.items()])
        if timed:
            objective, scale = self._timing(model, problem, arcs)
        else:
            objective, scale = sum(int(cost[i, j]) * lit for (i, j), lit in arcs.items()), 1
        if lp_bound is not None:  # the LP's bound, handed to CP-SAT's search
            # (adding the cuts themselves measured slower: CP-SAT's own LP gets heavy)
            model.Add(objective >= lp_bound)
        model.Minimize(objective)
        if hint is not None:
            successor = dict(zip([0, *hint], [*hint, 0], strict=True))
            for (i, j), lit in arcs.items():
                model.AddHint(lit, successor[i] == j)
        solver = cp_model.CpSolver()
        remaining = budget - (time.perf_counter() - started)
        solver.parameters.max_time_in_seconds = max(remaining, 0.05)
        solver.parameters.num_workers = self.workers
        solver.parameters.linearization_level = self.linearization
        solver.parameters.random_seed = seed
        tracker = Tracker(self.name, callbacks)
        progress = _Progress(tracker)
        status, interrupted = self._run(solver, model, progress)
        name = solver.StatusName(status)
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            successor = {i: j for (i, j), lit in arcs.items() if solver.BooleanValue(lit)}
            route, node = [], successor[0]
            while node != 0:
                route.append(node)
                node = successor[node]
            state = "optimal" if status == cp_model.OPTIMAL else "feasible"
        elif status == cp_model.INFEASIBLE:
            raise UnsupportedProblem("exact: the model is infeasible")
        elif hint is not None:
            route, state = list(hint), "feasible"
        else:
            raise UnsupportedProblem(f"exact: no solution within the time limit ({name})")
        bound = float(solver.BestObjectiveBound()) / scale if status != cp_model.UNKNOWN else None
        reason = (
            "interrupted"
            if interrupted
            else ("completed" if status == cp_model.OPTIMAL else "time_limit")
        )
        message.append(f"CP-SAT {name}, {self.workers} workers")
        result = _result(
            self.name,
            problem,
            route,
            state,
            reason,
            started,
            "; ".join(message),
            progress.count,
            seed,
            bound,
            tracker,
        )
        if hint is not None:  # never worse than the hint
            hinted = problem.objective_value((tuple(hint),))
            if hinted < result.cost:
                result = _result(
                    self.name,
                    problem,
                    hint,
                    "feasible",
                    reason,
                    started,
                    "; ".join(message),
                    progress.count,
                    seed,
                    bound,
                    tracker,
                )
        return result

    def _proved_by_lp(
        self,
        problem: Problem,
        hint: Sequence[int],
        upper: int,
        cuts: int,
        started: float,
        seed: int,
        callbacks: Sequence[Callback],
    ) -> Result:
        tracker = Tracker(self.name, callbacks)
        tracker.offer(float(upper), 0)
        return _result(
            self.name,
            problem,
            hint,
            "optimal",
            "completed",
            started,
            f"the hint's cost {upper} equals the subtour LP bound ({cuts} cuts)",
            0,
            seed,
            float(upper),
            tracker,
        )

    @staticmethod
    def _timing(
        model: cp_model.CpModel, problem: Problem, arcs: dict[tuple[int, int], cp_model.IntVar]
    ) -> tuple[cp_model.LinearExprT, int]:
        travel, service, release = problem.travel[0], problem.service[0], problem.release
        horizon = int(release.max() + service.sum() + travel.max(axis=0).sum() + 1)
        pick = [model.NewIntVar(0, 0, "t0")] + [
            model.NewIntVar(int(release[j]), horizon, f"t{j}") for j in range(1, problem.n_nodes)
        ]
        for (i, j), lit in arcs.items():
            if j == 0:
                continue
            # arriving from i, the pick can start no earlier than i's end plus the trip
            ready = int(service[i]) + int(travel[i, j])
            model.Add(pick[j] >= pick[i] + ready).OnlyEnforceIf(lit)
        makespan = model.NewIntVar(0, horizon, "makespan")
        for j in range(1, problem.n_nodes):
            model.Add(makespan >= pick[j] + int(service[j]))
        # redundant but strong: waiting is never negative, so the makespan is at least the
        # chosen arcs' cost; the LP relaxation then knows the assignment bound
        cost = problem.cost(0)
        model.Add(makespan >= sum(int(cost[i, j]) * lit for (i, j), lit in arcs.items()))
        if problem.objective != "makespan_waiting":
            return makespan, 1
        waiting = []
        for j in range(1, problem.n_nodes):
            role = int(problem.truck_moves[j])
            if role == 1:
                waiting.append(pick[j] - int(release[j]))
            elif role == 2:
                waiting.append(pick[j] + int(service[j]) - int(release[j]))
        weight = problem.waiting_weight
        # CP-SAT needs integer coefficients: a fractional weight scales the objective
        scale = 1 if float(weight).is_integer() else 100
        return scale * makespan + round(scale * weight) * sum(waiting), scale

    # ------------------------------------------------------------ several cranes
    def _solve_fleet(
        self,
        problem: Problem,
        stop: StoppingCriterion,
        seed: int,
        warm_start: Sequence[Sequence[int]] | None,
        callbacks: Sequence[Callback],
        started: float,
    ) -> Result:
        from solvers.fleet import Fleet
        from solvers.stop import MaxRuntime, NoImprovement
        from yardopt.interference import _clearance, _ticks

        if problem.rails is None:
            raise UnsupportedProblem("exact: several cranes need rails to be timed on")
        left = stop.time_left()
        budget = DEFAULT_TIME_LIMIT if left is None else max(left, 0.0)
        hint = warm_start
        if hint is None and self.hint_seconds > 0:
            Fleet.prepare()
            quick = MaxRuntime(min(self.hint_seconds, budget / 4)) | NoImprovement(50)
            quick.start()
            hint = Fleet().solve(problem, stop=quick, seed=seed).routes
        rails = problem.rails
        k, n = problem.n_cranes, problem.n_nodes
        travel, service, release = problem.travel, problem.service, problem.release
        pick, drop = problem.pick_x, problem.drop_x
        lo, hi = np.minimum(pick, drop), np.maximum(pick, drop)
        eligible = problem.eligible

        def clearance(u: int, i: int, w: int, j: int) -> int:
            d = _clearance(u, w, drop[i], lo[i], hi[i], pick[j], lo[j], hi[j], rails.safety)
            return -1 if d < 0 else int(_ticks(d, rails.speed))

        pairs = []
        worst = 0
        for i in range(1, n):
            for j in range(i + 1, n):
                for u in range(k):
                    for w in range(k):
                        if u == w or not (eligible[u, i] and eligible[w, j]):
                            continue
                        first, second = clearance(u, i, w, j), clearance(w, j, u, i)
                        if first >= 0:
                            pairs.append((i, j, u, w, first, second))
                            worst = max(worst, first, second)
        longest = service.max(axis=0)[1:] + travel.max(axis=(0, 1))[1:]
        horizon = int(release.max() + longest.sum() + worst * (n - 1) + 1)
        if hint is not None and problem.objective in ("makespan", "makespan_waiting"):
            # waiting is never negative: no better plan ends later than the hint's objective
            horizon = min(horizon, int(np.ceil(problem.objective_value(hint))))
        model = cp_model.CpModel()
        begin = [model.NewIntVar(0, 0, "s0")] + [
            model.NewIntVar(int(release[j]), horizon, f"s{j}") for j in range(1, n)
        ]
        finish_at = [model.NewIntVar(0, 0, "e0")] + [
            model.NewIntVar(0, horizon, f"e{j}") for j in range(1, n)
        ]
        takes = {}
        arcs: dict[tuple[int, int, int], cp_model.IntVar] = {}
        makespan = model.NewIntVar(0, horizon, "makespan")
        for c in range(k):
            nodes = [j for j in range(1, n) if eligible[c, j]]
            idle = model.NewBoolVar(f"idle{c}")
            circuit = [(0, 0, idle)]
            for j in nodes:
                takes[c, j] = model.NewBoolVar(f"a{c}_{j}")
                circuit.append((j, j, takes[c, j].Not()))
                model.AddImplication(takes[c, j], idle.Not())
                model.Add(finish_at[j] == begin[j] + int(service[c, j])).OnlyEnforceIf(takes[c, j])
                # the crane's start may still be in the way of the others' moves
                for u in range(k):
                    if u != c:
                        x0 = rails.start_x[u]
                        d = _clearance(u, c, x0, x0, x0, pick[j], lo[j], hi[j], rails.safety)
                        if d >= 0:
                            ticks = int(_ticks(d, rails.speed))
                            model.Add(begin[j] >= ticks).OnlyEnforceIf(takes[c, j])
            model.AddBoolOr([idle, *[takes[c, j] for j in nodes]])
            for i in [0, *nodes]:
                for j in [0, *nodes]:
                    if i == j:
                        continue
                    lit = model.NewBoolVar(f"x{c}_{i}_{j}")
                    arcs[c, i, j] = lit
                    circuit.append((i, j, lit))
                    if j:
                        gap = int(travel[c, i, j])
                        model.Add(begin[j] >= finish_at[i] + gap).OnlyEnforceIf(lit)
            model.AddCircuit(circuit)
            # redundant: a crane's chosen arcs and services fit before the makespan
            model.Add(
                makespan
                >= sum(
                    (int(travel[c, i, j]) + int(service[c, j])) * lit
                    for (cc, i, j), lit in arcs.items()
                    if cc == c and j
                )
            )
        for j in range(1, n):
            model.AddExactlyOne([takes[c, j] for c in range(k) if (c, j) in takes])
            model.Add(makespan >= finish_at[j])
        for first, second in problem.precedence.tolist():
            model.Add(begin[second] >= finish_at[first])
        order_of: dict[tuple[int, int], cp_model.IntVar] = {}
        for i, j, u, w, first, second in pairs:
            if (i, j) not in order_of:
                order_of[i, j] = model.NewBoolVar(f"b{i}_{j}")
            before = order_of[i, j]
            both = [takes[u, i], takes[w, j]]
            model.Add(begin[j] >= finish_at[i] + first).OnlyEnforceIf([before, *both])
            model.Add(begin[i] >= finish_at[j] + second).OnlyEnforceIf([before.Not(), *both])
        self._fleet_redundant(model, problem, begin, finish_at, takes, pairs)
        objective, scale = self._fleet_objective(model, problem, begin, finish_at, makespan, arcs)
        model.Minimize(objective)
        if hint is not None:
            self._fleet_hint(model, problem, hint, takes, arcs, begin)
        solver = cp_model.CpSolver()
        remaining = budget - (time.perf_counter() - started)
        solver.parameters.max_time_in_seconds = max(remaining, 0.05)
        solver.parameters.num_workers = self.workers
        solver.parameters.random_seed = seed
        tracker = Tracker(self.name, callbacks)
        progress = _Progress(tracker)
        status, interrupted = self._run(solver, model, progress)
        name = solver.StatusName(status)
        reason = "interrupted" if interrupted else (
            "completed" if status == cp_model.OPTIMAL else "time_limit"
        )  # fmt: skip
        bound = (
            float(solver.BestObjectiveBound()) / scale
            if status in (cp_model.OPTIMAL, cp_model.FEASIBLE)
            else None
        )
        message = [f"CP-SAT {name}, {len(pairs)} crane-pair conflicts, {self.workers} workers"]
        candidates = []
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            routes = []
            for c in range(k):
                successor = {i: j for (cc, i, j), lit in arcs.items()
                             if cc == c and solver.BooleanValue(lit)}  # fmt: skip
                route, node = [], successor.get(0, 0)
                while node != 0:
                    route.append(node)
                    node = successor[node]
                routes.append(tuple(route))
            times = [(solver.Value(begin[j]), solver.Value(finish_at[j]), j) for j in range(1, n)]
            order = tuple(j for _, _, j in sorted(times))
            candidates.append((tuple(routes), order))
        elif status == cp_model.INFEASIBLE:
            raise UnsupportedProblem("exact: the model is infeasible")
        if hint is not None:
            candidates.append((tuple(tuple(r) for r in hint), None))
        if not candidates:
            raise UnsupportedProblem(f"exact: no solution within the time limit ({name})")
        scored = [(problem.objective_value(r, o), i) for i, (r, o) in enumerate(candidates)]
        value, pick_i = min(scored)
        routes, order = candidates[pick_i]
        proven = status == cp_model.OPTIMAL and bound is not None and value <= bound + 1e-9
        if status == cp_model.OPTIMAL and not proven:
            message.append(f"the model's optimum {bound:g} needs {value:g} once realised")
        return finish(
            self.name,
            problem,
            routes,
            started,
            tracker,
            status="optimal" if proven else "feasible",
            stop_reason=reason,
            message="; ".join(message),
            iterations=progress.count,
            seed=seed,
            bound=bound,
            order=order,
        )

    @staticmethod
    def _fleet_redundant(model, problem, begin, finish_at, takes, pairs) -> None:
        """Implied constraints that make the search and its bound stronger: each crane
        does one move at a time; at most K moves at once; and moves that conflict on
        every pair of cranes form cliques that never overlap (edge finding on them)."""
        import networkx as nx

        n, k = problem.n_nodes, problem.n_cranes
        service = problem.service
        eligible = problem.eligible
        intervals = []
        for j in range(1, n):
            able = [c for c in range(k) if (c, j) in takes]
            lo, hi = int(min(service[c, j] for c in able)), int(max(service[c, j] for c in able))
            size = model.NewIntVar(lo, hi, f"p{j}")
            intervals.append(model.NewIntervalVar(begin[j], size, finish_at[j], f"iv{j}"))
        for c in range(k):
            own = [
                model.NewOptionalIntervalVar(
                    begin[j], int(service[c, j]), finish_at[j], takes[c, j], f"iv{c}_{j}"
                )
                for j in range(1, n)
                if (c, j) in takes
            ]
            model.AddNoOverlap(own)
        model.AddCumulative(intervals, [1] * len(intervals), k)
        conflicting: dict[tuple[int, int], int] = {}
        for i, j, _, _, _, _ in pairs:
            conflicting[i, j] = conflicting.get((i, j), 0) + 1
        graph = nx.Graph()
        for (i, j), count in conflicting.items():
            both = sum(
                1 for u in range(k) for w in range(k)
                if u != w and eligible[u, i] and eligible[w, j]
            )  # fmt: skip
            if count == both:  # on any two cranes these two moves conflict
                graph.add_edge(i, j)
        for added, clique in enumerate(nx.find_cliques(graph)):
            if added >= 500:
                break
            if len(clique) > 1:
                model.AddNoOverlap([intervals[j - 1] for j in clique])

    @staticmethod
    def _fleet_objective(model, problem, begin, finish_at, makespan, arcs):
        """The problem's objective over the fleet model's variables (and its scale)."""
        if problem.objective == "empty_travel":
            travel = problem.travel
            return sum(int(travel[c, i, j]) * lit for (c, i, j), lit in arcs.items() if j), 1
        release, due = problem.release, problem.due
        waiting, late = [], []
        for j in range(1, problem.n_nodes):
            role = int(problem.truck_moves[j])
            if role == 1:
                waiting.append(begin[j] - int(release[j]))
            elif role == 2:
                waiting.append(finish_at[j] - int(release[j]))
            if problem.objective == "lateness" and due[j] < NO_DUE:
                over = model.NewIntVar(0, NO_DUE, f"late{j}")
                model.Add(over >= finish_at[j] - int(due[j]))
                late.append(over)
        if problem.objective == "truck_waiting":
            return sum(waiting), 1
        if problem.objective == "lateness":
            return sum(late), 1
        if problem.objective == "makespan_waiting":
            weight = problem.waiting_weight
            scale = 1 if float(weight).is_integer() else 100
            return scale * makespan + round(scale * weight) * sum(waiting), scale
        return makespan, 1

    @staticmethod
    def _fleet_hint(model, problem, hint, takes, arcs, begin) -> None:
        timing = problem.interference_timing(hint, realise=False)
        for c, route in enumerate(hint):
            chain = [0, *route, 0]
            nxt = dict(itertools.pairwise(chain))
            for (cc, i, j), lit in arcs.items():
                if cc == c:
                    model.AddHint(lit, nxt.get(i) == j and (i in nxt))
            for (cc, j), lit in takes.items():
                if cc == c:
                    model.AddHint(lit, j in route)
        for j in range(1, problem.n_nodes):
            model.AddHint(begin[j], int(timing.start[j]))

    @staticmethod
    def _run(
        solver: cp_model.CpSolver, model: cp_model.CpModel, progress: _Progress
    ) -> tuple[int, bool]:
        """Solve in a thread, so Ctrl-C in the main thread can stop the search."""
        outcome: list[int] = []
        worker = threading.Thread(target=lambda: outcome.append(solver.Solve(model, progress)))
        worker.start()
        interrupted = False
        while worker.is_alive():
            try:
                worker.join(0.1)
            except KeyboardInterrupt:
                interrupted = True
                solver.StopSearch()
        return outcome[0], interrupted
