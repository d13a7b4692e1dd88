"""Moves: one container to take from one place to another, with its time window."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from yardopt.errors import ModelError
from yardopt.model.checks import identifier, non_negative, plan_time, positive
from yardopt.model.place import Place

#: Container sizes (feet) a move may carry.
CONTAINER_SIZES = (20, 40, 45)


@dataclass(frozen=True)
class Move:
    """One container to take from ``origin`` to ``destination``.

    ``release`` is the earliest time the crane may pick the box (the truck's
    arrival); ``due`` the time by which it must be dropped (the train's
    cut-off). Both in seconds from the start of the plan. A move to or from a
    train's wagon also waits for the train's arrival and is due at its departure
    (:meth:`Instance.window`). ``cranes`` names the cranes allowed to do it (empty:
    any that can reach and lift it). ``not_before`` is an earliest pick for any other
    reason (when re-planning: a box it waits for is still on a crane's spreader); it
    does not change when the truck's waiting begins. ``metadata`` holds the planner's
    own fields (a terminal operating system's columns, as text), which come back as
    columns of the schedule.
    """

    id: str
    container: str
    origin: Place
    destination: Place
    size_ft: int = 40
    weight: float = 20.0
    release: float | None = None
    due: float | None = None
    truck: str | None = None
    cranes: tuple[str, ...] = ()
    not_before: float | None = None
    metadata: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        identifier(self.id, "id")
        identifier(self.container, "container")
        # a mapping is accepted and kept as pairs: a move stays hashable
        items = self.metadata.items() if isinstance(self.metadata, Mapping) else self.metadata
        object.__setattr__(self, "metadata", tuple((str(k), str(v)) for k, v in items))
        if len({k for k, _ in self.metadata}) != len(self.metadata):
            raise ModelError("metadata", "a field is given twice")
        if self.not_before is not None:
            non_negative(self.not_before, "not_before")
        object.__setattr__(self, "cranes", tuple(self.cranes))
        for crane in self.cranes:
            identifier(crane, "cranes")
        if self.size_ft not in CONTAINER_SIZES:
            raise ModelError("size_ft", f"must be one of {CONTAINER_SIZES}, got {self.size_ft!r}")
        positive(self.weight, "weight")
        if self.release is not None:
            non_negative(self.release, "release")
        if self.due is not None:
            positive(self.due, "due")
        for name in ("release", "due", "not_before"):
            if getattr(self, name) is not None:
                plan_time(getattr(self, name), name)
        if self.release is not None and self.due is not None and self.release > self.due:
            raise ModelError("due", f"due {self.due:g} s is before release {self.release:g} s")
        if self.origin == self.destination:
            raise ModelError("destination", f"same as the origin ({self.origin})")
        if self.truck is not None:
            identifier(self.truck, "truck")

    @property
    def kind(self) -> str:
        """E.g. ``truck->flatcar`` (direct transshipment) or ``yard->flatcar``."""
        return f"{self.origin.role}->{self.destination.role}"

    @property
    def truck_role(self) -> int:
        """1 if a truck delivers the box (it waits until the pick), 2 if one collects it
        (it waits until the drop), 0 if no truck is involved (the codes of
        :data:`yardopt.objectives.DELIVERING` and ``COLLECTING``)."""
        if self.origin.kind == "lane":
            return 1
        return 2 if self.destination.kind == "lane" else 0
