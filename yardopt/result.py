"""The one result type every solver returns."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import pandas as pd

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
        The solver's objective in the problem's integer units.
    bound
        Best known lower bound on ``cost`` (integer units), if any.
    history
        ``(seconds, iteration, best cost)`` at each improvement.
    objective, kpis, schedule
        Filled by :func:`yardopt.solve` from the independent evaluator
        (seconds); ``None`` for bare-matrix problems such as TSPLIB files.
    order
        With several cranes on the rails: the order the moves were dispatched in
        (1-based nodes), which with ``routes`` fixes the timing.
    trajectories
        With several cranes: each crane's gantry path (crane, t, x, move).
    """

    solver: str
    problem: str
    routes: tuple[tuple[int, ...], ...]
    cost: float
    status: Status
    stop_reason: StopReason = "completed"
    message: str = ""
    runtime: float = 0.0
    iterations: int = 0
    seed: int | None = None
    history: tuple[tuple[float, int, float], ...] = ()
    bound: float | None = None
    unit: float = 1.0
    move_ids: tuple[str, ...] = ()
    crane_ids: tuple[str, ...] = ()
    objective: float | None = None
    objective_name: str = "tour"
    kpis: Mapping[str, float] | None = None
    schedule: pd.DataFrame | None = field(default=None, compare=False, repr=False)
    order: tuple[int, ...] | None = None
    trajectories: pd.DataFrame | None = field(default=None, compare=False, repr=False)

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
    def gap(self) -> float | None:
        """Relative gap ``(cost - bound) / bound`` when a bound is known."""
        if self.bound is None or self.bound <= 0:
            return None
        return max(0.0, (self.cost - self.bound) / self.bound)

    @property
    def convergence(self) -> pd.DataFrame:
        """The history as a DataFrame with columns time, iteration, best."""
        return pd.DataFrame(list(self.history), columns=["time", "iteration", "best"])

    def summary(self) -> str:
        """A readable block: solver, status, objective, KPIs."""
        lines = [
            f"{self.problem}: solver {self.solver}, status {self.status} "
            f"({self.stop_reason}), {self.runtime:.2f} s, {self.iterations} iterations"
            + (f", seed {self.seed}" if self.seed is not None else "")
        ]
        if self.message:
            lines.append(f"  {self.message}")
        seconds = self.unit != 1.0  # yard problems count 0.1 s; GCSPET its own time units
        if self.objective is not None:
            unit = " s" if seconds else " time units"
            lines.append(f"  objective ({self.objective_name}): {self.objective:.1f}{unit}")
        else:
            lines.append(f"  cost: {self.cost:g}")
        if self.bound is not None:
            gap = self.gap
            lines.append(
                f"  lower bound: {self.bound * self.unit:g}"
                + (f", gap {100 * gap:.2f} %" if gap is not None else "")
            )
        if self.kpis:
            from yardopt.evaluate import KPI_UNITS

            for key, value in self.kpis.items():
                if key == "objective":
                    continue
                unit = KPI_UNITS.get(key, "") if seconds else ""
                lines.append(f"  {key:<20} {value:>12.1f} {unit}".rstrip())
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping (the schedule as a list of row mappings)."""
        out: dict[str, Any] = {
            "solver": self.solver,
            "problem": self.problem,
            "status": self.status,
            "stop_reason": self.stop_reason,
            "message": self.message,
            "objective_name": self.objective_name,
            "objective": self.objective,
            "cost": self.cost,
            "unit": self.unit,
            "bound": self.bound,
            "gap": self.gap,
            "runtime": self.runtime,
            "iterations": self.iterations,
            "seed": self.seed,
            "sequences": self.sequences,
            "kpis": dict(self.kpis) if self.kpis else None,
            "history": [list(h) for h in self.history],
        }
        for name in ("schedule", "trajectories"):
            frame = getattr(self, name)
            if frame is not None:
                out[name] = frame.astype(object).where(frame.notna(), None).to_dict("records")
        return out
