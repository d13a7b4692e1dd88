"""Places: where a move picks or drops its box, named the way a planner names it."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

from yardopt.errors import ModelError
from yardopt.model.checks import count, finite, identifier

PlaceKind = Literal["flatcar", "lane", "block", "point"]

#: The name each place kind has in a move's kind (``truck->flatcar`` ...).
PLACE_ROLE = {"flatcar": "flatcar", "lane": "truck", "block": "yard", "point": "point"}

_PLACE_KEYS: dict[str, tuple[str, ...]] = {
    "flatcar": ("slot",),
    "lane": ("x",),
    "block": ("bay", "row", "tier"),
    "point": ("x", "y", "z"),
}


@dataclass(frozen=True)
class Place:
    """A pick or drop point, named the way a planner names it.

    Text forms (also accepted in CSV task lists)::

        flatcar W07 slot A
        lane L1 x 132.5
        block B1 bay 3 row 2 tier 1
        point x 10 y 5 z 4.1
    """

    kind: PlaceKind
    ref: str | None = None
    slot: str | None = None
    x: float | None = None
    y: float | None = None
    z: float | None = None
    bay: int | None = None
    row: int | None = None
    tier: int | None = None

    def __post_init__(self) -> None:
        if self.kind not in _PLACE_KEYS:
            raise ModelError(
                "", f"unknown place kind {self.kind!r} (one of {', '.join(_PLACE_KEYS)})"
            )
        if self.kind == "point":
            if self.ref is not None:
                raise ModelError("", "a point takes no id, only x, y and z")
        else:
            identifier(self.ref, self.kind)  # type: ignore[arg-type]
        for key in _PLACE_KEYS[self.kind]:
            value = getattr(self, key)
            if value is None:
                raise ModelError(key, f"a {self.kind} place needs {key!r}")
            if key in ("bay", "row", "tier"):
                count(value, key)
            elif key == "slot":
                identifier(value, key)
            else:
                finite(value, key)
        for key in ("slot", "x", "y", "z", "bay", "row", "tier"):
            if key not in _PLACE_KEYS[self.kind] and getattr(self, key) is not None:
                raise ModelError(key, f"a {self.kind} place takes no {key!r}")

    @property
    def role(self) -> str:
        """``truck``, ``flatcar``, ``yard`` or ``point``: the move-kind word."""
        return PLACE_ROLE[self.kind]

    @cached_property
    def label(self) -> str:
        """The text form (worked out once: the evaluator and the validator write and
        compare every move's places)."""
        head = [self.kind] if self.ref is None else [self.kind, self.ref]
        for key in _PLACE_KEYS[self.kind]:
            value = getattr(self, key)
            head += [key, f"{value:g}" if isinstance(value, float) else str(value)]
        return " ".join(head)

    def __str__(self) -> str:
        return self.label

    @classmethod
    def parse(cls, text: str) -> Place:
        """Read the text form, e.g. ``"flatcar W07 slot A"``."""
        if not isinstance(text, str):
            raise ModelError("", f"a place must be a text like 'flatcar W07 slot A', got {text!r}")
        words = text.split()
        if not words:
            raise ModelError("", "a place must not be empty")
        kind, words = words[0].lower(), words[1:]
        if kind not in _PLACE_KEYS:
            raise ModelError(
                "", f"unknown place kind {kind!r} in {text!r} (one of {', '.join(_PLACE_KEYS)})"
            )
        ref = None
        if kind != "point":
            if not words:
                raise ModelError("", f"{text!r} needs a {kind} id")
            ref, words = words[0], words[1:]
        if len(words) % 2:
            raise ModelError("", f"{text!r}: expected 'key value' pairs after the id")
        values: dict[str, object] = {}
        for key, raw in zip(words[::2], words[1::2], strict=True):
            key = key.lower()
            if key not in _PLACE_KEYS[kind]:
                raise ModelError(
                    "",
                    f"{text!r}: a {kind} place takes {', '.join(_PLACE_KEYS[kind])}, not {key!r}",
                )
            values[key] = _parse_place_value(key, raw, text)
        return cls(kind=kind, ref=ref, **values)  # type: ignore[arg-type]

    @classmethod
    def from_mapping(cls, data: dict[str, object]) -> Place:
        """Read the mapping form, e.g. ``{flatcar: W07, slot: A}`` or ``{x:, y:, z:}``."""
        kinds = [k for k in ("flatcar", "lane", "block") if k in data]
        if len(kinds) > 1:
            raise ModelError("", f"a place names one of flatcar, lane, block; got {kinds}")
        kind = kinds[0] if kinds else "point"
        allowed = {kind, *_PLACE_KEYS[kind]} if kinds else set(_PLACE_KEYS["point"])
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise ModelError(
                unknown[0],
                f"unknown field for a {kind} place (allowed: {', '.join(sorted(allowed))})",
            )
        ref = data.get(kind) if kinds else None
        if ref is not None and not isinstance(ref, str):
            ref = str(ref)
        values = {k: data[k] for k in _PLACE_KEYS[kind] if k in data}
        if "slot" in values and not isinstance(values["slot"], str):
            values["slot"] = str(values["slot"])
        return cls(kind=kind, ref=ref, **values)  # type: ignore[arg-type]


def _parse_place_value(key: str, raw: str, text: str) -> object:
    if key == "slot":
        return raw
    try:
        return int(raw) if key in ("bay", "row", "tier") else float(raw)
    except ValueError:
        raise ModelError(key, f"{text!r}: {key} must be a number, got {raw!r}") from None
