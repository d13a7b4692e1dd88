"""The field checks every model class runs when it is built, and the limits they hold.

Each check returns the value it passed (as a float where it is a number) or raises a
:class:`~yardopt.errors.ModelError` naming the field, so a constructor reads as a list
of what each field must be.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from yardopt.errors import ModelError

#: The largest terminal (m): the longest rail terminals are 1 to 2 km; beyond 10 km a
#: length is a typing error (and travel times would overflow the integer matrices).
MAX_EXTENT = 10_000.0
#: What a crane's drives can be (m/s, m/s^2): RMG gantries run at up to about 4.5 m/s
#: and accelerate at 0.1 to 1 m/s^2 (domain brief, section 2); beyond these bounds an
#: input is a typing error, and a tiny acceleration makes motion tables without end.
MAX_SPEED = 20.0
MIN_SPEED = 0.01
MIN_ACCELERATION = 0.01
MAX_ACCELERATION = 20.0
#: Longest lock or unlock (s): a spreader takes seconds; an hour is a typing error.
MAX_HANDLING = 3600.0
#: Latest time a plan may hold (s from its start, about 30 years): far beyond what any
#: terminal plans, and sums of such times on the solvers' 0.1 s integer grid stay far
#: inside 64 bits (a release of 1e300 s overflowed them).
MAX_TIME = 1.0e9


def finite(value: float, field_name: str) -> float:
    """``value`` as a float: a number (not a bool), neither infinite nor NaN."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(field_name, f"must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ModelError(field_name, f"must be finite, got {value!r}")
    return float(value)


def positive(value: float, field_name: str) -> float:
    """``value`` as a float, finite and above 0."""
    value = finite(value, field_name)
    if value <= 0:
        raise ModelError(field_name, f"must be > 0, got {value:g}")
    return value


def non_negative(value: float, field_name: str) -> float:
    """``value`` as a float, finite and at least 0."""
    value = finite(value, field_name)
    if value < 0:
        raise ModelError(field_name, f"must be >= 0, got {value:g}")
    return value


def count(value: int, field_name: str) -> int:
    """``value``, a whole number (an ``int``, not a bool) of at least 1."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ModelError(field_name, f"must be a whole number >= 1, got {value!r}")
    return value


def identifier(value: str, field_name: str) -> str:
    """``value``, a non-empty text without spaces (an id)."""
    if not isinstance(value, str) or not value.strip():
        raise ModelError(field_name, f"must be a non-empty text, got {value!r}")
    if value.split() != [value]:  # a space anywhere (str.split splits on every kind)
        raise ModelError(field_name, f"must not contain spaces, got {value!r}")
    return value


def unique(ids: Iterable[str], field_name: str) -> None:
    """No id given twice; the error names the second one's position."""
    seen: set[str] = set()
    for index, ident in enumerate(ids):
        if ident in seen:
            raise ModelError(f"{field_name}[{index}].id", f"id {ident!r} is used twice")
        seen.add(ident)


def within(
    value: float, name: str, low: float, high: float, unit: str, what: str = "a crane can do"
) -> None:
    """``low <= value <= high``; the error says the value is outside what ``what``."""
    if not low <= value <= high:
        raise ModelError(name, f"{value:g} {unit} is outside what {what} [{low:g}, {high:g}]")


def plan_time(value: float, name: str) -> None:
    """A time (s from the plan's start) no further than :data:`MAX_TIME` either way."""
    if abs(value) > MAX_TIME:
        raise ModelError(
            name, f"{value:g} s is more than {MAX_TIME:,.0f} s (about 30 years) from the start"
        )
