"""The one result type every solver returns: numbers only (:mod:`yardopt.tables` puts
them in tables, :mod:`yardopt.formatting` writes them)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import pandas as pd

import yardopt.formatting as formatting
from yardopt.objectives import Cost, lexicographic_gap

#: Solution status: ``optimal`` (proven), ``feasible`` (found, not proven),
#: ``infeasible`` (proven none exists), ``no_solution`` (none found in the time given).
Status = Literal["optimal", "feasible", "infeasible", "no_solution"]
#: Why the search ended.
StopReason = Literal["completed", "time_limit", "iterations", "no_improvement", "interrupted"]


@dataclass(frozen=True)
class Result:
    """What a solver found, and (after :func:`yardopt.solve`) what it costs.

    Attributes
    ----------
    routes
        One tuple per crane of 1-based problem nodes (node ``i`` is move ``i - 1``).
    cost
        The plan's value under the objective, one number per level (compared
        lexicographically), in seconds for yard problems (the file's own units for
        GCSPET and TSPLIB files: :attr:`time_unit` says which).
    bound
        A lower bound per level (same units), if any: no plan is lexicographically
        below it.
    history
        ``(seconds, iteration, best cost)`` at each improvement; seconds count from the
        call to :func:`yardopt.solve`; costs as :attr:`cost`.
    unit
        The grid the solver worked on, in seconds (0.1 for yard problems): costs are
        whole multiples of it. A solver's own result (before :func:`yardopt.solve`
        returns it) counts in these integer units; :meth:`in_seconds` converts.
    time_unit
        ``"s"`` where costs are seconds; ``""`` for a file's own units.
    objective, kpis, schedule
        Filled by :func:`yardopt.solve` from the independent evaluator (seconds);
        ``None`` for bare-matrix problems such as TSPLIB files.
    components, component_bounds, bound_methods
        Each plan component the objective uses (seconds), its lower bound, and which
        bound gave it.
    order
        With several cranes on the rails: the order the moves were dispatched in
        (1-based nodes), which with ``routes`` fixes the timing.
    trajectories
        With several cranes: each crane's gantry path (crane, t, x, move).
    trains
        Yard instances with trains: per train its departure, its planned finish, how
        late it leaves, and why (see :func:`yardopt.tables.train_table`).
    """

    solver: str
    problem: str
    routes: tuple[tuple[int, ...], ...]
    cost: Cost
    status: Status
    stop_reason: StopReason = "completed"
    message: str = ""
    runtime: float = 0.0
    iterations: int = 0
    seed: int | None = None
    history: tuple[tuple[float, int, Cost], ...] = ()
    bound: Cost | None = None
    unit: float = 1.0
    move_ids: tuple[str, ...] = ()
    crane_ids: tuple[str, ...] = ()
    objective: Cost | None = None
    objective_name: str = "tour"
    kpis: Mapping[str, float] | None = None
    schedule: pd.DataFrame | None = field(default=None, compare=False, repr=False)
    order: tuple[int, ...] | None = None
    trajectories: pd.DataFrame | None = field(default=None, compare=False, repr=False)
    components: Mapping[str, float] = field(default_factory=dict)
    component_bounds: Mapping[str, float] = field(default_factory=dict)
    bound_methods: Mapping[str, str] = field(default_factory=dict)
    time_to_best: float | None = None
    trains: pd.DataFrame | None = field(default=None, compare=False, repr=False)
    time_unit: str = ""
    scaled: bool = field(default=False, repr=False)

    def in_seconds(self) -> Result:
        """The result with costs, bounds and history in the user's units (seconds for
        yard problems) instead of the solver's integer grid; idempotent."""
        if self.scaled:
            return self
        u = self.unit
        return replace(
            self,
            cost=self.cost.scaled(u),
            bound=None if self.bound is None else self.bound.scaled(u),
            history=tuple((t, i, c.scaled(u)) for t, i, c in self.history),
            time_unit="s" if u != 1.0 else self.time_unit,
            scaled=True,
        )

    @property
    def sequences(self) -> dict[str, list[str]]:
        """Move ids in order, per crane id."""
        names = self.crane_ids or tuple(str(k) for k in range(len(self.routes)))
        ids = self.move_ids
        return {
            crane: [ids[n - 1] if ids else str(n) for n in route]
            for crane, route in zip(names, self.routes, strict=True)
        }

    @property
    def levels(self) -> tuple[str, ...]:
        """The objective's level names, most important first."""
        return self.cost.names

    @property
    def gap(self) -> float | None:
        """Relative gap to the bound on the first level whose bound is not met (0 when
        every level meets its bound, ``inf`` where that bound is 0); ``None`` without a
        bound."""
        if self.bound is None:
            return None
        return lexicographic_gap(self.cost, self.bound)

    def component_gap(self, component: str) -> float | None:
        """``(value - bound) / bound`` of one component (``inf`` over a zero bound)."""
        value, low = self.components.get(component), self.component_bounds.get(component)
        if value is None or low is None:
            return None
        if value <= low + 1e-9 * max(1.0, abs(low)):
            return 0.0
        return (value - low) / low if low > 0 else math.inf

    @property
    def convergence(self) -> pd.DataFrame:
        """The history as a DataFrame: time, iteration, best (the first level) and one
        column per level."""
        rows = []
        for t, iteration, cost in self.history:
            row: dict[str, Any] = {"time": t, "iteration": iteration, "best": cost[0]}
            row.update(zip(cost.names, cost, strict=False))
            rows.append(row)
        columns = ["time", "iteration", "best", *self.cost.names]
        return pd.DataFrame(rows, columns=list(dict.fromkeys(columns)))

    def summary(self) -> str:
        """A readable block: solver, status, objective per level with bounds, late
        trains, KPIs (written by :func:`yardopt.formatting.summary`)."""
        return formatting.summary(self)

    def late_trains(self) -> list[str]:
        """One line per train that leaves late: by how much, and why (see
        :attr:`trains`)."""
        return formatting.late_train_lines(self.trains)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping (the schedule as a list of row mappings)."""
        out: dict[str, Any] = {
            "solver": self.solver,
            "problem": self.problem,
            "status": self.status,
            "stop_reason": self.stop_reason,
            "message": self.message,
            "objective_name": self.objective_name,
            "levels": list(self.cost.names),
            "objective": None if self.objective is None else list(self.objective),
            "cost": list(self.cost),
            "unit": self.time_unit,
            "grid": self.unit,
            "bound": None if self.bound is None else list(self.bound),
            "gap": _json_number(self.gap),
            "components": dict(self.components),
            "component_bounds": dict(self.component_bounds),
            "bound_methods": dict(self.bound_methods),
            "runtime": self.runtime,
            "time_to_best": self.time_to_best,
            "iterations": self.iterations,
            "seed": self.seed,
            "sequences": self.sequences,
            "kpis": dict(self.kpis) if self.kpis else None,
            "history": [[t, i, list(c)] for t, i, c in self.history],
        }
        for name in ("schedule", "trajectories", "trains"):
            frame = getattr(self, name)
            if frame is not None:
                out[name] = frame.astype(object).where(frame.notna(), None).to_dict("records")
        return out


def _json_number(value: float | None) -> float | str | None:
    if value is not None and math.isinf(value):
        return "inf"
    return value
