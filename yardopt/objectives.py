"""What a plan is judged by, defined once: components, levels and the named objectives.

A plan has a few *components*, each a number of seconds (in a problem's integer
time unit inside the solvers):

``lateness``
    Total time past the due times (a train's departure: its loading moves are due).
``truck_waiting``
    Total truck waiting at the lane: a delivering truck from its arrival until the
    pick, a collecting truck until the drop (Guo et al.'s truck sojourn for GCSPET).
``empty_travel``
    Total empty crane travel (the crane's effort beyond the moves themselves).
``makespan``
    When the last move ends.
``tour``
    A closed tour's length (TSPLIB matrices only).
``reassigned``
    When re-planning: the price of the work orders given to another crane than the one
    whose driver already has them (``reassign_cost`` seconds each), counted with truck
    waiting by the ``replan`` objective.

An :class:`Objective` is a sequence of *levels* compared lexicographically, each level a
weighted sum of components. A terminal judges a day lexicographically (domain brief,
section 7): first no train late, then truck waiting, then crane effort, then the
makespan, which is the default here (``terminal``). A weighted sum is one level with
several components, e.g. ``lateness=1000,truck_waiting=1,empty_travel=0.1``.

Everything that scores a plan derives from this module: the evaluator (seconds), the
problem's integer costs, the solvers' compiled kernels (:meth:`Objective.matrix`) and
the command line's choices (:data:`OBJECTIVES`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from yardopt.errors import ModelError


@dataclass(frozen=True)
class Component:
    """One thing a plan is judged by, declared once: everything that scores, bounds,
    lists or shows components reads this table (:data:`COMPONENT_TABLE`).

    Parameters
    ----------
    name
        How objectives name it (``--objective lateness>truck_waiting``).
    help
        What it measures, for help texts and docs.
    kpi
        The KPI of the evaluator (:func:`yardopt.timing.evaluate.kpis`) that measures it
        in seconds, ``None`` where no yard plan has it (a TSPLIB tour).
    timed
        Whether its value depends on when moves happen, not only on their order.
    """

    name: str
    help: str
    kpi: str | None
    timed: bool


#: The components, in the order compiled kernels hold them (index = position here;
#: ``solvers/levels.py`` takes its indices from this order).
COMPONENT_TABLE: tuple[Component, ...] = (
    Component("lateness", "total time past due times (trains' departures)", "lateness", True),
    Component(
        "truck_waiting",
        "total truck waiting at the lane (GCSPET: truck sojourn)",
        "truck_wait_total",
        True,
    ),
    Component("empty_travel", "total empty crane travel time", "empty_travel", False),
    Component("makespan", "when the last move ends", "makespan", True),
    Component("tour", "closed tour length (TSPLIB)", None, False),
    Component(
        "reassigned",
        "work orders moved to another crane, priced in seconds (re-planning)",
        "reassigned",
        False,
    ),
)
#: Component names in kernel order.
COMPONENTS: tuple[str, ...] = tuple(c.name for c in COMPONENT_TABLE)
#: What each component measures, for help texts and docs.
COMPONENT_HELP: dict[str, str] = {c.name: c.help for c in COMPONENT_TABLE}
#: The KPI (:func:`yardopt.timing.evaluate.kpis`) that measures each component, in seconds.
KPI_OF: dict[str, str] = {c.name: c.kpi for c in COMPONENT_TABLE if c.kpi is not None}
#: Components whose value depends on when moves happen (not only on their order).
TIMED: frozenset[str] = frozenset(c.name for c in COMPONENT_TABLE if c.timed)

Level = tuple[tuple[str, float], ...]

#: A move's truck: none, one delivering the box (it waits until the pick), one
#: collecting it (it waits until the drop).
NO_TRUCK, DELIVERING, COLLECTING = 0, 1, 2


def truck_waits(
    role: np.ndarray, pick: np.ndarray, end: np.ndarray, arrival: np.ndarray
) -> np.ndarray:
    """Each move's truck waiting (``truck_waiting``): a delivering truck from its
    arrival until the pick, a collecting truck until the drop is done (the move's end),
    0 without a truck. Works on seconds and on a problem's integer units alike (the
    compiled kernels hold the same rule)."""
    return np.where(
        role == DELIVERING, pick - arrival, np.where(role == COLLECTING, end - arrival, 0)
    )


class Cost(tuple[float, ...]):
    """The value of a plan under an objective: one number per level, compared
    lexicographically (a plain tuple, with the level names in :attr:`names`)."""

    names: tuple[str, ...]

    def __new__(cls, values: Iterable[float], names: Sequence[str] = ()) -> Cost:
        self = super().__new__(cls, (float(v) for v in values))
        self.names = tuple(names) or tuple(f"level {i + 1}" for i in range(len(self)))
        return self

    def __repr__(self) -> str:
        parts = ", ".join(f"{n}={v:g}" for n, v in zip(self.names, self, strict=False))
        return f"Cost({parts})"

    def scaled(self, factor: float) -> Cost:
        """The same cost with every level multiplied by ``factor`` (e.g. to seconds),
        to 9 decimals: whole grid steps read as written (683.8, not 683.8000000000001)."""
        return Cost((round(v * factor, 9) for v in self), self.names)

    def __reduce__(self) -> tuple[Any, ...]:  # pickle (worker processes, Dask) keeps names
        return (Cost, (tuple(self), self.names))


@dataclass(frozen=True)
class Objective:
    """Levels compared lexicographically, each a weighted sum of components.

    Parameters
    ----------
    name
        How the objective is shown (a preset's name, or the text it was parsed from).
    levels
        Per level, ``(component, weight)`` pairs; weights are positive.
    """

    name: str
    levels: tuple[Level, ...]

    def __post_init__(self) -> None:
        if not self.levels:
            raise ModelError("objective", "needs at least one component")
        seen: set[str] = set()
        for level in self.levels:
            if not level:
                raise ModelError("objective", f"{self.name!r} has an empty level")
            for component, weight in level:
                if component not in COMPONENTS:
                    raise ModelError(
                        "objective",
                        f"unknown component {component!r} (one of {', '.join(COMPONENTS)})",
                    )
                if not (isinstance(weight, int | float) and math.isfinite(weight) and weight > 0):
                    raise ModelError(
                        "objective", f"weight of {component} must be a number > 0, got {weight!r}"
                    )
                if component in seen:
                    raise ModelError("objective", f"{component} appears twice in {self.name!r}")
                seen.add(component)
        if "tour" in seen and len(seen) > 1:
            raise ModelError("objective", "tour (a TSPLIB length) combines with nothing else")

    @property
    def uses(self) -> frozenset[str]:
        """The components the objective looks at."""
        return frozenset(c for level in self.levels for c, _ in level)

    @property
    def lexicographic(self) -> bool:
        return len(self.levels) > 1

    @property
    def timed(self) -> bool:
        """Whether the value depends on when moves happen (not only their order)."""
        return bool(self.uses & TIMED)

    @property
    def level_names(self) -> tuple[str, ...]:
        return tuple(_level_text(level) for level in self.levels)

    def only(self, *components: str) -> bool:
        """Whether the objective uses exactly these components (in one level, any weights)."""
        return not self.lexicographic and self.uses == frozenset(components)

    def matrix(self) -> np.ndarray:
        """``(levels, len(COMPONENTS))`` weights, for compiled kernels."""
        weights = np.zeros((len(self.levels), len(COMPONENTS)))
        for i, level in enumerate(self.levels):
            for component, weight in level:
                weights[i, COMPONENTS.index(component)] = weight
        return weights

    def evaluate(self, components: Mapping[str, float]) -> Cost:
        """The cost of a plan from its components (missing unused ones are fine)."""
        return Cost(
            (sum(w * float(components[c]) for c, w in level) for level in self.levels),
            self.level_names,
        )

    def __str__(self) -> str:
        return self.name


def _level_text(level: Level) -> str:
    if len(level) == 1 and level[0][1] == 1:
        return level[0][0]
    return "+".join(f"{w:g}*{c}" if w != 1 else c for c, w in level)


def _single(component: str) -> Objective:
    return Objective(component, (((component, 1.0),),))


#: The named objectives (``--objective NAME``); ``makespan_waiting`` takes its weight
#: from ``waiting_weight`` (see :func:`objective`).
OBJECTIVES: dict[str, Objective] = {
    "terminal": Objective(
        "terminal",
        (
            (("lateness", 1.0),),
            (("truck_waiting", 1.0),),
            (("empty_travel", 1.0),),
            (("makespan", 1.0),),
        ),
    ),
    "replan": Objective(
        "replan",
        (
            (("lateness", 1.0),),
            (("truck_waiting", 1.0), ("reassigned", 1.0)),
            (("empty_travel", 1.0),),
            (("makespan", 1.0),),
        ),
    ),
    "makespan": _single("makespan"),
    "makespan_waiting": Objective(
        "makespan_waiting", ((("makespan", 1.0), ("truck_waiting", 1.0)),)
    ),
    "truck_waiting": _single("truck_waiting"),
    "lateness": _single("lateness"),
    "empty_travel": _single("empty_travel"),
    "tour": _single("tour"),
}
#: What each named objective means, for ``--help`` and the docs.
OBJECTIVE_HELP: dict[str, str] = {
    "terminal": "no train late, then truck waiting, then empty travel, then the makespan "
    "(lexicographic; the default for yard instances)",
    "replan": "terminal, with each work order moved to another crane priced as truck "
    "waiting (the default of yardopt replan)",
    "makespan": "when the last move ends",
    "makespan_waiting": "makespan + waiting_weight x truck waiting (Guo et al. 2018; the "
    "default for GCSPET files)",
    "truck_waiting": "total truck waiting",
    "lateness": "total time past due times",
    "empty_travel": "total empty crane travel",
    "tour": "closed tour length (TSPLIB files)",
}

_TERM = re.compile(
    r"^\s*(?:(?P<w1>[0-9.eE+-]+)\s*\*\s*)?(?P<name>[a-z_]+)\s*(?:=\s*(?P<w2>\S+))?\s*$"
)


def parse_objective(text: str) -> Objective:
    """An objective from its text: a name from :data:`OBJECTIVES`, or levels.

    Levels are separated by ``>`` (most important first) and compared
    lexicographically; inside a level, components are separated by ``,`` or ``+``,
    each optionally weighted as ``component=w`` or ``w*component``::

        terminal
        lateness>truck_waiting>empty_travel
        lateness=1000,truck_waiting=1,empty_travel=0.1
        lateness > makespan + 0.5*truck_waiting
    """
    if not isinstance(text, str) or not text.strip():
        raise ModelError("objective", f"must be a non-empty text, got {text!r}")
    name = text.strip()
    if name in OBJECTIVES:
        return OBJECTIVES[name]
    levels = []
    for raw_level in name.split(">"):
        level = []
        for raw in re.split(r"[,+]", raw_level):
            match = _TERM.match(raw)
            if match is None or (match["w1"] and match["w2"]):
                raise ModelError(
                    "objective",
                    f"cannot read {raw.strip()!r} in {name!r} (write component, component=w "
                    f"or w*component; components: {', '.join(COMPONENTS)})",
                )
            weight_text = match["w1"] or match["w2"] or "1"
            try:
                weight = float(weight_text)
            except ValueError:
                raise ModelError(
                    "objective", f"weight {weight_text!r} of {match['name']} is not a number"
                ) from None
            level.append((match["name"], weight))
        levels.append(tuple(level))
    return Objective(name, tuple(levels))


def objective(
    spec: str | Objective | None, *, default: str = "terminal", waiting_weight: float = 1.0
) -> Objective:
    """Resolve what a caller asked for: ``None`` gives ``default``; a name or a text is
    parsed (:func:`parse_objective`); ``makespan_waiting`` uses ``waiting_weight``."""
    if isinstance(spec, Objective):
        return spec
    chosen = parse_objective(default if spec is None else spec)
    if chosen.name == "makespan_waiting" and waiting_weight != 1.0:
        if not (math.isfinite(waiting_weight) and waiting_weight > 0):
            raise ModelError("waiting_weight", f"must be a number > 0, got {waiting_weight!r}")
        chosen = Objective(
            f"makespan_waiting(w={waiting_weight:g})",
            ((("makespan", 1.0), ("truck_waiting", float(waiting_weight))),),
        )
    return chosen


def gap_text(gap: float) -> str:
    """A relative gap as shown to users: ``12.34 %``, or ``unbounded`` over a zero
    bound."""
    return "unbounded" if math.isinf(gap) else f"{100 * gap:.2f} %"


def level_bounds(objective: Objective, component_bounds: Mapping[str, float]) -> Cost:
    """A lower bound per level from lower bounds per component.

    A weighted sum of component bounds bounds the sum; bounds level by level are a
    valid lexicographic bound (a plan below it would be below it on some level).
    """
    return objective.evaluate({c: component_bounds.get(c, 0.0) for c in objective.uses})


def lexicographic_gap(cost: Sequence[float], bound: Sequence[float]) -> float | None:
    """The relative gap on the first level whose bound is not met (0 when all are).

    ``inf`` when that level's bound is 0 or less and the cost is above it.
    """
    for value, low in zip(cost, bound, strict=True):
        if value > low + 1e-9 * max(1.0, abs(low)):
            return (value - low) / low if low > 0 else math.inf
    return 0.0


__all__ = [
    "COMPONENTS",
    "COMPONENT_TABLE",
    "OBJECTIVES",
    "Component",
    "Cost",
    "Objective",
    "gap_text",
    "level_bounds",
    "lexicographic_gap",
    "objective",
    "parse_objective",
    "truck_waits",
]
