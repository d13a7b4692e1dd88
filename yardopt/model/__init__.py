"""The immutable problem model: terminal layout, cranes and moves.

Every class is a frozen dataclass validated when it is built, so an
:class:`Instance` that exists is consistent: every place a move names exists,
lies within a crane's reach and is used by at most one drop. Coordinates are
SI: metres along the rails (``x``), across the span (``y``) and up (``z``);
times in seconds; masses in tonnes.

Code that assembles instances uses :class:`InstanceBuilder`; instance files
are read by :func:`yardopt.io.read_instance`.
"""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from yardopt.errors import ModelError
from yardopt.motion.families import MOTION_FAMILIES

PlaceKind = Literal["flatcar", "lane", "block", "point"]

#: Height of a standard ISO container (8 ft 6 in), used for spreader heights.
CONTAINER_HEIGHT = 2.591
#: Height of a flatcar's deck above the rails (m) when an instance does not say.
DECK_HEIGHT = 1.2
#: Height of a truck's chassis (m) when an instance does not say.
CHASSIS_HEIGHT = 1.5
#: Container sizes (feet) a move may carry.
CONTAINER_SIZES = (20, 40, 45)
#: The name each place kind has in a move's kind (``truck->flatcar`` ...).
PLACE_ROLE = {"flatcar": "flatcar", "lane": "truck", "block": "yard", "point": "point"}
#: Motion families a crane may ask of the travel-time model (see :mod:`yardopt.motion`).
MOTION_PROFILES = tuple(MOTION_FAMILIES)


def _finite(value: float, field_name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(field_name, f"must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ModelError(field_name, f"must be finite, got {value!r}")
    return float(value)


def _positive(value: float, field_name: str) -> float:
    value = _finite(value, field_name)
    if value <= 0:
        raise ModelError(field_name, f"must be > 0, got {value:g}")
    return value


def _non_negative(value: float, field_name: str) -> float:
    value = _finite(value, field_name)
    if value < 0:
        raise ModelError(field_name, f"must be >= 0, got {value:g}")
    return value


def _count(value: int, field_name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ModelError(field_name, f"must be a whole number >= 1, got {value!r}")
    return value


def _identifier(value: str, field_name: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ModelError(field_name, f"must be a non-empty text, got {value!r}")
    if any(ch.isspace() for ch in value):
        raise ModelError(field_name, f"must not contain spaces, got {value!r}")
    return value


def _unique(ids: Iterable[str], field_name: str) -> None:
    seen: set[str] = set()
    for index, ident in enumerate(ids):
        if ident in seen:
            raise ModelError(f"{field_name}[{index}].id", f"id {ident!r} is used twice")
        seen.add(ident)


# --------------------------------------------------------------------------- layout


@dataclass(frozen=True)
class Slot:
    """A container position on a flatcar, ``offset`` metres from its front end."""

    id: str
    offset: float

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        _non_negative(self.offset, "offset")


@dataclass(frozen=True)
class Flatcar:
    """A railway wagon standing on a track from ``x`` to ``x + length``.

    ``train`` names the :class:`Train` it belongs to, if the terminal lists trains:
    the wagon is there only between the train's arrival and departure.
    """

    id: str
    x: float
    length: float
    slots: tuple[Slot, ...]
    train: str | None = None

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        if self.train is not None:
            _identifier(self.train, "train")
        _non_negative(self.x, "x")
        _positive(self.length, "length")
        if not self.slots:
            raise ModelError("slots", "a flatcar needs at least one slot")
        _unique((s.id for s in self.slots), "slots")
        for i, slot in enumerate(self.slots):
            if slot.offset > self.length:
                raise ModelError(
                    f"slots[{i}].offset",
                    f"{slot.offset:g} m lies beyond the flatcar's length {self.length:g} m",
                )

    def slot(self, slot_id: str) -> Slot | None:
        return next((s for s in self.slots if s.id == slot_id), None)


@dataclass(frozen=True)
class Train:
    """A train standing on a track from ``arrival`` to ``departure`` (seconds).

    Its wagons are the flatcars that name it. A box can come off or go onto one of
    them only while the train is there, and the railway fixes the departure: every
    move to or from the train is due by then (domain brief, section 7).
    """

    id: str
    track: str
    arrival: float
    departure: float

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        _identifier(self.track, "track")
        _non_negative(self.arrival, "arrival")
        _positive(self.departure, "departure")
        _time(self.arrival, "arrival")
        _time(self.departure, "departure")
        if self.departure <= self.arrival:
            raise ModelError(
                "departure",
                f"{self.departure:g} s is not after the arrival {self.arrival:g} s",
            )


@dataclass(frozen=True)
class Track:
    """A loading track at ``y`` across the span; its flatcars' decks at ``deck_height``."""

    id: str
    y: float
    deck_height: float = DECK_HEIGHT
    flatcars: tuple[Flatcar, ...] = ()

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        _finite(self.y, "y")
        _non_negative(self.deck_height, "deck_height")
        _unique((f.id for f in self.flatcars), "flatcars")


@dataclass(frozen=True)
class Lane:
    """A truck lane at ``y``; truck chassis at ``chassis_height``."""

    id: str
    y: float
    chassis_height: float = CHASSIS_HEIGHT

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        _finite(self.y, "y")
        _non_negative(self.chassis_height, "chassis_height")


@dataclass(frozen=True)
class Block:
    """A yard block of ``bays`` x ``rows`` x ``tiers``; its corner at (``x``, ``y``).

    Bay ``b`` (1-based) is centred at ``x + (b - 0.5) * bay_pitch``, row ``r`` at
    ``y + (r - 0.5) * row_pitch``; the spreader engages a box in tier ``t`` at
    ``ground_height + t * tier_height``.
    """

    id: str
    x: float
    y: float
    bays: int
    rows: int
    tiers: int
    bay_pitch: float = 6.5
    row_pitch: float = 2.8
    tier_height: float = CONTAINER_HEIGHT
    ground_height: float = 0.0

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        _non_negative(self.x, "x")
        _finite(self.y, "y")
        for name in ("bays", "rows", "tiers"):
            _count(getattr(self, name), name)
        for name in ("bay_pitch", "row_pitch", "tier_height"):
            _positive(getattr(self, name), name)
        _non_negative(self.ground_height, "ground_height")


@dataclass(frozen=True)
class Terminal:
    """The rails (``0 <= x <= rails_length``), tracks, truck lanes and yard blocks.

    ``safety_distance`` is the least distance (m) between the gantry positions
    of two adjacent cranes on the rails: the portal's width plus the safety gap.
    It is required when several cranes share the rails.
    """

    rails_length: float
    tracks: tuple[Track, ...] = ()
    lanes: tuple[Lane, ...] = ()
    blocks: tuple[Block, ...] = ()
    container_height: float = CONTAINER_HEIGHT
    safety_distance: float | None = None
    trains: tuple[Train, ...] = ()

    def __post_init__(self) -> None:
        _positive(self.rails_length, "rails_length")
        _within(self.rails_length, "rails_length", 0.0, MAX_EXTENT, "m", "a terminal has")
        if self.safety_distance is not None:
            _finite(self.safety_distance, "safety_distance")
            if self.safety_distance < 0:
                raise ModelError("safety_distance", "must be >= 0")
        _positive(self.container_height, "container_height")
        _unique((t.id for t in self.tracks), "tracks")
        _unique((lane.id for lane in self.lanes), "lanes")
        _unique((b.id for b in self.blocks), "blocks")
        flatcar_ids = [
            (f.id, ti, fi) for ti, t in enumerate(self.tracks) for fi, f in enumerate(t.flatcars)
        ]
        seen: set[str] = set()
        for ident, ti, fi in flatcar_ids:
            if ident in seen:
                raise ModelError(
                    f"tracks[{ti}].flatcars[{fi}].id", f"flatcar id {ident!r} is used twice"
                )
            seen.add(ident)
        for ti, track in enumerate(self.tracks):
            for fi, car in enumerate(track.flatcars):
                if car.x + car.length > self.rails_length:
                    raise ModelError(
                        f"tracks[{ti}].flatcars[{fi}].x",
                        f"flatcar {car.id} ends at {car.x + car.length:g} m, "
                        f"beyond the rails ({self.rails_length:g} m)",
                    )
        self._check_trains()
        for bi, block in enumerate(self.blocks):
            end = block.x + block.bays * block.bay_pitch
            if end > self.rails_length:
                raise ModelError(
                    f"blocks[{bi}].bays",
                    f"block {block.id} ends at {end:g} m, "
                    f"beyond the rails ({self.rails_length:g} m)",
                )

    def _check_trains(self) -> None:
        _unique((t.id for t in self.trains), "trains")
        trains = {t.id: t for t in self.trains}
        track_ids = {t.id for t in self.tracks}
        for i, train in enumerate(self.trains):
            if train.track not in track_ids:
                raise ModelError(f"trains[{i}].track", f"no track {train.track!r} in the terminal")
        # wagons of two trains may share a stretch of track only at different times
        for ti, track in enumerate(self.tracks):
            spans: dict[str | None, tuple[float, float]] = {}
            for fi, car in enumerate(track.flatcars):
                if car.train is None:
                    continue
                if car.train not in trains:
                    raise ModelError(
                        f"tracks[{ti}].flatcars[{fi}].train", f"no train {car.train!r}"
                    )
                train = trains[car.train]
                if train.track != track.id:
                    raise ModelError(
                        f"tracks[{ti}].flatcars[{fi}].train",
                        f"train {train.id} stands on track {train.track}, not {track.id}",
                    )
                lo, hi = spans.get(car.train, (math.inf, -math.inf))
                spans[car.train] = (min(lo, car.x), max(hi, car.x + car.length))
            named = sorted(spans, key=lambda t: trains[t].arrival)  # type: ignore[index]
            for a_i, a in enumerate(named):
                for b in named[a_i + 1 :]:
                    first, second = trains[a], trains[b]  # type: ignore[index]
                    if second.arrival >= first.departure:
                        continue
                    (a_lo, a_hi), (b_lo, b_hi) = spans[a], spans[b]
                    if a_lo < b_hi - 1e-9 and b_lo < a_hi - 1e-9:
                        raise ModelError(
                            f"tracks[{ti}]",
                            f"trains {first.id} and {second.id} stand on the same stretch of "
                            f"track {track.id} at the same time",
                        )

    @cached_property
    def _flatcars(self) -> dict[str, tuple[Track, Flatcar]]:
        return {car.id: (track, car) for track in self.tracks for car in track.flatcars}

    @cached_property
    def _trains(self) -> dict[str, Train]:
        return {t.id: t for t in self.trains}

    def train_at(self, place: Place) -> Train | None:
        """The train whose wagon ``place`` is, if the wagon belongs to one."""
        if place.kind != "flatcar" or place.ref not in self._flatcars:
            return None
        car = self._flatcars[place.ref][1]
        return self._trains.get(car.train) if car.train is not None else None

    def track_at(self, place: Place) -> str | None:
        """The id of the track a flatcar ``place`` stands on, if it is one."""
        if place.kind != "flatcar" or place.ref not in self._flatcars:
            return None
        return self._flatcars[place.ref][0].id

    def locate(self, place: Place) -> tuple[float, float, float]:
        """The spreader's (x, y, z) when it engages a box at ``place``.

        Raises
        ------
        ModelError
            If the place names a flatcar, slot, lane or block that does not exist.
        """
        h = self.container_height
        if place.kind == "flatcar":
            if place.ref not in self._flatcars:
                raise ModelError("", f"no flatcar {place.ref!r} in the terminal")
            track, car = self._flatcars[place.ref]
            slot = car.slot(place.slot or "")
            if slot is None:
                names = ", ".join(s.id for s in car.slots)
                raise ModelError("", f"flatcar {car.id} has no slot {place.slot!r} ({names})")
            return car.x + slot.offset, track.y, track.deck_height + h
        if place.kind == "lane":
            lane = next((ln for ln in self.lanes if ln.id == place.ref), None)
            if lane is None:
                raise ModelError("", f"no truck lane {place.ref!r} in the terminal")
            assert place.x is not None
            if not 0 <= place.x <= self.rails_length:
                raise ModelError(
                    "", f"x = {place.x:g} m lies off the rails (0 to {self.rails_length:g} m)"
                )
            return place.x, lane.y, lane.chassis_height + h
        if place.kind == "block":
            block = next((b for b in self.blocks if b.id == place.ref), None)
            if block is None:
                raise ModelError("", f"no yard block {place.ref!r} in the terminal")
            for name, limit in (("bay", block.bays), ("row", block.rows), ("tier", block.tiers)):
                value = getattr(place, name)
                if not 1 <= value <= limit:
                    raise ModelError("", f"block {block.id} has {name}s 1 to {limit}, got {value}")
            assert place.bay is not None and place.row is not None and place.tier is not None
            return (
                block.x + (place.bay - 0.5) * block.bay_pitch,
                block.y + (place.row - 0.5) * block.row_pitch,
                block.ground_height + place.tier * block.tier_height,
            )
        assert place.x is not None and place.y is not None and place.z is not None
        return place.x, place.y, place.z


# --------------------------------------------------------------------------- places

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
            _identifier(self.ref, self.kind)  # type: ignore[arg-type]
        for key in _PLACE_KEYS[self.kind]:
            value = getattr(self, key)
            if value is None:
                raise ModelError(key, f"a {self.kind} place needs {key!r}")
            if key in ("bay", "row", "tier"):
                _count(value, key)
            elif key == "slot":
                _identifier(value, key)
            else:
                _finite(value, key)
        for key in ("slot", "x", "y", "z", "bay", "row", "tier"):
            if key not in _PLACE_KEYS[self.kind] and getattr(self, key) is not None:
                raise ModelError(key, f"a {self.kind} place takes no {key!r}")

    @property
    def role(self) -> str:
        """``truck``, ``flatcar``, ``yard`` or ``point``: the move-kind word."""
        return PLACE_ROLE[self.kind]

    @property
    def label(self) -> str:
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


# --------------------------------------------------------------------------- cranes


@dataclass(frozen=True)
class AxisLimits:
    """Top speed (m/s) and acceleration (m/s^2) of one travel axis."""

    speed: float
    acceleration: float

    def __post_init__(self) -> None:
        _positive(self.speed, "speed")
        _positive(self.acceleration, "acceleration")
        _within(self.speed, "speed", MIN_SPEED, MAX_SPEED, "m/s")
        _within(self.acceleration, "acceleration", MIN_ACCELERATION, MAX_ACCELERATION, "m/s^2")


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


def _within(
    value: float, name: str, low: float, high: float, unit: str, what: str = "a crane can do"
) -> None:
    if not low <= value <= high:
        raise ModelError(name, f"{value:g} {unit} is outside what {what} [{low:g}, {high:g}]")


def _time(value: float, name: str) -> None:
    if abs(value) > MAX_TIME:
        raise ModelError(
            name, f"{value:g} s is more than {MAX_TIME:,.0f} s (about 30 years) from the start"
        )


@dataclass(frozen=True)
class HoistLimits:
    """Hoist speeds with and without a box (m/s) and acceleration (m/s^2)."""

    speed_loaded: float
    speed_empty: float
    acceleration: float

    def __post_init__(self) -> None:
        _positive(self.speed_loaded, "speed_loaded")
        _positive(self.speed_empty, "speed_empty")
        _positive(self.acceleration, "acceleration")
        for name in ("speed_loaded", "speed_empty"):
            _within(getattr(self, name), name, MIN_SPEED, MAX_SPEED, "m/s")
        _within(self.acceleration, "acceleration", MIN_ACCELERATION, MAX_ACCELERATION, "m/s^2")


@dataclass(frozen=True)
class Reach:
    """The box a crane's spreader can serve: ``x_min..x_max`` and ``y_min..y_max``."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def __post_init__(self) -> None:
        for name in ("x_min", "x_max", "y_min", "y_max"):
            _finite(getattr(self, name), name)
            _within(getattr(self, name), name, -MAX_EXTENT, MAX_EXTENT, "m", "a terminal has")
        if self.x_min >= self.x_max:
            raise ModelError("x", f"x range [{self.x_min:g}, {self.x_max:g}] is empty")
        if self.y_min >= self.y_max:
            raise ModelError("y", f"y range [{self.y_min:g}, {self.y_max:g}] is empty")

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max


@dataclass(frozen=True)
class Hold:
    """What a crane is doing when a plan begins in the middle of the day (re-planning).

    From ``since`` to ``until`` the crane cannot start a new move: it finishes the move in
    progress (its gantry runs from ``x`` at ``since`` to ``park`` at ``arrives``) and may
    then stand out of service at ``park`` until ``until``. Meanwhile it may occupy the
    rails from ``low`` to ``high`` (the move's whole range), so the other cranes keep
    clear of that. A crane free at once has ``until == since``: it stands at ``x``, and
    its next empty travel is timed from its ``start`` (where it stands still).
    """

    since: float
    until: float
    x: float
    park: float
    arrives: float
    low: float
    high: float

    def __post_init__(self) -> None:
        for name in ("since", "until", "x", "park", "arrives", "low", "high"):
            _finite(getattr(self, name), f"hold.{name}")
        _non_negative(self.since, "hold.since")
        _time(self.until, "hold.until")
        if not self.since <= self.arrives <= self.until:
            raise ModelError(
                "hold",
                f"needs since <= arrives <= until, got {self.since:g}, {self.arrives:g}, "
                f"{self.until:g}",
            )
        if self.low > min(self.x, self.park) + 1e-9 or self.high < max(self.x, self.park) - 1e-9:
            raise ModelError(
                "hold", f"[low, high] = [{self.low:g}, {self.high:g}] must contain x and park"
            )

    @classmethod
    def free(cls, since: float, x: float) -> Hold:
        """A crane free from ``since``, its gantry at ``x``."""
        return cls(since, since, x, x, since, x, x)

    @property
    def busy(self) -> bool:
        return self.until > self.since


@dataclass(frozen=True)
class Crane:
    """One rail-mounted gantry crane.

    Parameters
    ----------
    start
        Spreader position (x, y, z) at time 0.
    travel_height
        Spreader height during gantry/trolley travel: it clears every stack,
        wagon and truck, so every place must lie below it.
    lock_time, unlock_time
        Seconds to lower the last centimetres and (un)lock the twistlocks.
    swing_limit_deg
        Largest payload swing angle allowed during travel with a box (degrees).
    empty_swing_limit_deg
        The same for the empty spreader (default: ``swing_limit_deg``).
    residual_swing_deg
        Largest swing allowed on arrival, so the spreader can land (degrees).
    motion
        Profile family the travel-time model uses (:data:`MOTION_PROFILES`):
        ``zv`` by default, the fastest family that promises both the peak swing
        and no residual swing on typical moves (see ``docs/motion.md``);
        ``kinematic`` ignores swing.
    cable_length
        Pendulum length with the spreader at the travel height: rope sheaves to
        the empty spreader's centre of mass (m).
    payload_offset
        How much lower the centre of mass hangs with a box on (m).
    capacity
        Safe working load (t); a move heavier than this is rejected.
    hold
        When the plan begins after the day has started: what the crane is still busy
        with (:class:`Hold`); ``None`` for a crane free at ``start`` from time 0.
    """

    id: str
    start: tuple[float, float, float]
    gantry: AxisLimits
    trolley: AxisLimits
    hoist: HoistLimits
    reach: Reach
    travel_height: float
    lock_time: float = 10.0
    unlock_time: float = 10.0
    swing_limit_deg: float = 2.0
    residual_swing_deg: float = 0.5
    motion: str = "zv"
    capacity: float = 41.0
    trolley_mass: float = 30.0
    spreader_mass: float = 10.0
    cable_length: float = 6.0
    payload_offset: float = 1.3
    empty_swing_limit_deg: float | None = None
    hold: Hold | None = None

    def __post_init__(self) -> None:
        _identifier(self.id, "id")
        if len(self.start) != 3:
            raise ModelError("start", "needs x, y and z")
        for axis, value in zip("xyz", self.start, strict=True):
            _finite(value, f"start.{axis}")
        _positive(self.travel_height, "travel_height")
        _non_negative(self.lock_time, "lock_time")
        _non_negative(self.unlock_time, "unlock_time")
        for name in ("lock_time", "unlock_time"):
            _within(getattr(self, name), name, 0.0, MAX_HANDLING, "s", "a spreader takes")
        limits = ["swing_limit_deg", "residual_swing_deg"]
        if self.empty_swing_limit_deg is not None:
            limits.append("empty_swing_limit_deg")
        _positive(self.cable_length, "cable_length")
        _non_negative(self.payload_offset, "payload_offset")
        for name in limits:
            value = _positive(getattr(self, name), name)
            if value >= 45:
                raise ModelError(name, f"must be below 45 degrees, got {value:g}")
        if self.motion not in MOTION_PROFILES:
            raise ModelError(
                "motion",
                f"unknown profile family {self.motion!r} (one of {', '.join(MOTION_PROFILES)})",
            )
        _positive(self.capacity, "capacity")
        _positive(self.trolley_mass, "trolley_mass")
        _positive(self.spreader_mass, "spreader_mass")
        x, y, z = self.start
        if not self.reach.contains(x, y):
            raise ModelError("start", f"({x:g}, {y:g}) lies outside the crane's reach")
        if z > self.travel_height:
            raise ModelError(
                "start.z", f"{z:g} m is above the travel height {self.travel_height:g} m"
            )
        if self.hold is not None:
            for name in ("x", "park", "low", "high"):
                value = getattr(self.hold, name)
                if not self.reach.x_min - 1e-9 <= value <= self.reach.x_max + 1e-9:
                    raise ModelError(f"hold.{name}", f"x {value:g} lies outside the crane's reach")

    @property
    def ready(self) -> float:
        """When the crane may begin its first empty travel (s)."""
        return self.hold.until if self.hold is not None else 0.0

    @property
    def rail_x(self) -> float:
        """Its gantry position when the plan begins."""
        return self.hold.x if self.hold is not None else float(self.start[0])


# --------------------------------------------------------------------------- moves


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
        _identifier(self.id, "id")
        _identifier(self.container, "container")
        # a mapping is accepted and kept as pairs: a move stays hashable
        items = self.metadata.items() if isinstance(self.metadata, Mapping) else self.metadata
        object.__setattr__(self, "metadata", tuple((str(k), str(v)) for k, v in items))
        if len({k for k, _ in self.metadata}) != len(self.metadata):
            raise ModelError("metadata", "a field is given twice")
        if self.not_before is not None:
            _non_negative(self.not_before, "not_before")
        object.__setattr__(self, "cranes", tuple(self.cranes))
        for crane in self.cranes:
            _identifier(crane, "cranes")
        if self.size_ft not in CONTAINER_SIZES:
            raise ModelError("size_ft", f"must be one of {CONTAINER_SIZES}, got {self.size_ft!r}")
        _positive(self.weight, "weight")
        if self.release is not None:
            _non_negative(self.release, "release")
        if self.due is not None:
            _positive(self.due, "due")
        for name in ("release", "due", "not_before"):
            if getattr(self, name) is not None:
                _time(getattr(self, name), name)
        if self.release is not None and self.due is not None and self.release > self.due:
            raise ModelError("due", f"due {self.due:g} s is before release {self.release:g} s")
        if self.origin == self.destination:
            raise ModelError("destination", f"same as the origin ({self.origin})")
        if self.truck is not None:
            _identifier(self.truck, "truck")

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


# --------------------------------------------------------------------------- instance


@dataclass(frozen=True)
class Instance:
    """A terminal, its cranes and the moves to do: everything a plan needs.

    Attributes ``picks``, ``drops`` (``(n, 3)``) and ``crane_starts``
    (``(k, 3)``) are the resolved coordinates, read-only numpy arrays.
    """

    name: str
    terminal: Terminal
    cranes: tuple[Crane, ...]
    moves: tuple[Move, ...]
    description: str = ""
    assumptions: tuple[str, ...] = ()
    best_known: float | None = None
    metadata: dict[str, object] = field(default_factory=dict, compare=False, hash=False)
    #: ``(move, crane)`` pairs: work orders already given to the cranes' drivers (when
    #: re-planning); a plan that gives such a move to another crane pays
    #: ``reassign_cost`` seconds (counted with truck waiting) for each.
    work_orders: tuple[tuple[str, str], ...] = ()
    reassign_cost: float = 0.0
    #: When the instance's time 0 is on the clock (``None``: times are seconds from 0
    #: only); see :mod:`yardopt.model.clock`.
    start: dt.datetime | None = None
    #: ``(first, second)`` move indices: ``second`` drops where ``first`` picks, so
    #: ``first`` ends before ``second`` starts (derived when built).
    precedences: tuple[tuple[int, int], ...] = field(default=(), init=False)

    def __post_init__(self) -> None:
        if not self.cranes:
            raise ModelError("cranes", "an instance needs at least one crane")
        if not self.moves:
            raise ModelError("moves", "an instance needs at least one move")
        if self.best_known is not None:
            _positive(self.best_known, "best_known")
        _unique((c.id for c in self.cranes), "cranes")
        _unique((m.id for m in self.moves), "moves")
        containers: dict[str, int] = {}
        for i, move in enumerate(self.moves):
            if move.container in containers:
                raise ModelError(
                    f"moves[{i}].container",
                    f"container {move.container} is "
                    f"already moved by {self.moves[containers[move.container]].id}",
                )
            containers[move.container] = i
        for i, crane in enumerate(self.cranes):
            if crane.reach.x_min < 0 or crane.reach.x_max > self.terminal.rails_length:
                raise ModelError(
                    f"cranes[{i}].reach.x",
                    f"extends beyond the rails (0 to {self.terminal.rails_length:g} m)",
                )
        if len(self.cranes) > 1:
            self._check_rail_order()
        _non_negative(self.reassign_cost, "reassign_cost")
        object.__setattr__(
            self, "work_orders", tuple((str(m), str(c)) for m, c in self.work_orders)
        )
        picks, drops = self._resolve()
        dropped: dict[Place, int] = {}
        for i, move in enumerate(self.moves):
            if move.destination.kind == "lane":
                continue  # a lane position serves a new truck each time
            if move.destination in dropped:
                other = self.moves[dropped[move.destination]].id
                raise ModelError(
                    f"moves[{i}].destination",
                    f"{move.destination} is already the drop of move {other}",
                )
            dropped[move.destination] = i
        picked: dict[Place, int] = {}
        for i, move in enumerate(self.moves):
            if move.origin.kind == "lane":
                continue
            if move.origin in picked:
                other = self.moves[picked[move.origin]].id
                raise ModelError(
                    f"moves[{i}].origin", f"{move.origin} is already the pick of move {other}"
                )
            picked[move.origin] = i
        # a place that is one move's pick and another's drop: the box there leaves first
        # (each container moves once, so the dropped box cannot be the one picked)
        pairs = tuple(sorted((picked[p], dropped[p]) for p in picked.keys() & dropped.keys()))
        object.__setattr__(self, "precedences", pairs)
        self._check_windows()
        crane_ids = {c.id for c in self.cranes}
        for i, move in enumerate(self.moves):
            unknown = [c for c in move.cranes if c not in crane_ids]
            if unknown:
                raise ModelError(f"moves[{i}].cranes", f"no crane {unknown[0]!r} in the instance")
            capable = [
                c
                for c in self.cranes
                if move.weight <= c.capacity and (not move.cranes or c.id in move.cranes)
            ]
            if not capable:
                raise ModelError(
                    f"moves[{i}].weight", f"{move.weight:g} t exceeds every crane's capacity"
                )
            for end, point in (("origin", picks[i]), ("destination", drops[i])):
                if not any(c.reach.contains(point[0], point[1]) for c in capable):
                    raise ModelError(
                        f"moves[{i}].{end}",
                        f"{getattr(move, end)} at "
                        f"({point[0]:g}, {point[1]:g}) is outside every crane's "
                        "reach",
                    )
                if not any(point[2] <= c.travel_height for c in capable):
                    raise ModelError(
                        f"moves[{i}].{end}",
                        f"{getattr(move, end)} at height "
                        f"{point[2]:g} m is above the cranes' travel height",
                    )
        move_ids, crane_ids = {m.id for m in self.moves}, {c.id for c in self.cranes}
        for i, (move_id, crane_id) in enumerate(self.work_orders):
            if move_id not in move_ids:
                raise ModelError(f"work_orders[{i}]", f"no move {move_id!r} in the instance")
            if crane_id not in crane_ids:
                raise ModelError(f"work_orders[{i}]", f"no crane {crane_id!r} in the instance")
        object.__setattr__(self, "assumptions", tuple(self.assumptions))

    def window(self, move_index: int) -> tuple[float, float | None]:
        """``(release, due)`` of a move in seconds: its own, narrowed by the train it
        unloads or loads (no earlier than the arrival, due by the departure)."""
        move = self.moves[move_index]
        release = max(move.release or 0.0, move.not_before or 0.0)
        due = move.due
        for place in (move.origin, move.destination):
            train = self.terminal.train_at(place)
            if train is not None:
                release = max(release, train.arrival)
                due = train.departure if due is None else min(due, train.departure)
        return release, due

    def truck_arrival(self, move_index: int) -> float:
        """When the move's truck waiting begins: its truck's arrival (the move's own
        release), else when the move may start at all (a train's box: the train's
        arrival)."""
        move = self.moves[move_index]
        return move.release if move.release is not None else self.window(move_index)[0]

    def window_of_trains(self, move_index: int) -> float:
        """When the trains a move unloads or loads have arrived (0 without one)."""
        move = self.moves[move_index]
        trains = [self.terminal.train_at(p) for p in (move.origin, move.destination)]
        return max((t.arrival for t in trains if t is not None), default=0.0)

    def train_of(self, move_index: int) -> str | None:
        """The id of the train a move unloads or loads, if any."""
        move = self.moves[move_index]
        for place in (move.destination, move.origin):
            train = self.terminal.train_at(place)
            if train is not None:
                return train.id
        return None

    def _check_windows(self) -> None:
        if not self.terminal.trains:
            return
        for i, move in enumerate(self.moves):
            release, due = self.window(i)
            if move.not_before is not None:
                # waiting for a box still on a spreader (re-planning) may make it late;
                # only its truck and its train must leave it time
                release = max(move.release or 0.0, self.window_of_trains(i))
            if due is not None and due < release:
                raise ModelError(
                    f"moves[{i}]",
                    f"move {move.id} can start at {release:g} s at the earliest (its train "
                    f"or truck) but is due at {due:g} s",
                )

    def _check_rail_order(self) -> None:
        gap = self.terminal.safety_distance
        if gap is None:
            raise ModelError(
                "terminal.safety_distance", "is required when several cranes share the rails"
            )
        for i in range(1, len(self.cranes)):
            left, right = self.cranes[i - 1], self.cranes[i]
            if right.rail_x - left.rail_x < gap - 1e-9:
                where = "hold.x" if right.hold is not None else "start"
                raise ModelError(
                    f"cranes[{i}].{where}",
                    f"x {right.rail_x:g} m is not {gap:g} m (the safety distance) right of "
                    f"crane {left.id} at {left.rail_x:g} m; list cranes in rail order",
                )

    def _resolve(self) -> tuple[np.ndarray, np.ndarray]:
        picks = np.empty((len(self.moves), 3))
        drops = np.empty((len(self.moves), 3))
        for i, move in enumerate(self.moves):
            for end, out in (("origin", picks), ("destination", drops)):
                try:
                    out[i] = self.terminal.locate(getattr(move, end))
                except ModelError as err:
                    raise err.within(f"moves[{i}].{end}") from None
        picks.setflags(write=False)
        drops.setflags(write=False)
        object.__setattr__(self, "_points", (picks, drops))
        return picks, drops

    @property
    def picks(self) -> np.ndarray:
        """``(n, 3)`` spreader coordinates where each move picks its box."""
        return self._points[0]  # type: ignore[attr-defined]

    @property
    def drops(self) -> np.ndarray:
        """``(n, 3)`` spreader coordinates where each move drops its box."""
        return self._points[1]  # type: ignore[attr-defined]

    @cached_property
    def crane_starts(self) -> np.ndarray:
        starts = np.array([c.start for c in self.cranes], dtype=float)
        starts.setflags(write=False)
        return starts

    @property
    def n_moves(self) -> int:
        return len(self.moves)

    def move_index(self, move_id: str) -> int:
        """Position of the move ``move_id`` in :attr:`moves`."""
        index = self._move_index.get(move_id)
        if index is None:
            raise KeyError(f"no move {move_id!r} in instance {self.name}")
        return index

    @cached_property
    def _move_index(self) -> dict[str, int]:
        return {m.id: i for i, m in enumerate(self.moves)}

    @property
    def has_release_times(self) -> bool:
        return any(self.window(i)[0] > 0 for i in range(self.n_moves))

    def crane_can_serve(self, crane: Crane, move_index: int) -> bool:
        """Whether ``crane`` can lift this move's box at both of its ends."""
        move = self.moves[move_index]
        if move.weight > crane.capacity or (move.cranes and crane.id not in move.cranes):
            return False
        return all(
            crane.reach.contains(p[0], p[1]) and p[2] <= crane.travel_height
            for p in (self.picks[move_index], self.drops[move_index])
        )


def default_reach(terminal: Terminal, start_y: float) -> Reach:
    """A crane's reach when none is given: the whole rails, and across the span every
    track, lane and block (and its own start) with a metre to spare."""
    ys = [t.y for t in terminal.tracks] + [lane.y for lane in terminal.lanes]
    ys += [b.y for b in terminal.blocks] + [b.y + b.rows * b.row_pitch for b in terminal.blocks]
    ys.append(start_y)
    return Reach(0.0, float(terminal.rails_length), min(ys) - 1.0, max(ys) + 1.0)


# --------------------------------------------------------------------------- builder


class InstanceBuilder:
    """Assemble an :class:`Instance` piece by piece (for generators and scripts).

    Parameters
    ----------
    name, rails_length
        The instance's name and the rails' length (m).
    description, container_height, safety_distance
        As :class:`Terminal` and :class:`Instance` take them.
    start, timezone
        When time 0 is on the clock (a date-time or ISO text) and its IANA zone: times
        given to :meth:`add_train` and :meth:`add_move` may then be clock times.

    Examples
    --------
    >>> b = InstanceBuilder("demo", rails_length=200)
    >>> b.add_track("T1", y=4.0, deck_height=1.2)
    >>> _ = b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3})
    >>> _ = b.add_lane("L1", y=20.0)
    >>> _ = b.add_crane("RMG1", start=(0, 10, 12))
    >>> _ = b.add_move("M1", "CONT0001", "lane L1 x 40", "flatcar W01 slot A")
    >>> b.build().n_moves
    1
    """

    def __init__(
        self,
        name: str,
        rails_length: float,
        *,
        description: str = "",
        container_height: float = CONTAINER_HEIGHT,
        safety_distance: float | None = None,
        start: dt.datetime | str | None = None,
        timezone: str | None = None,
    ) -> None:
        from yardopt.model import clock

        tz = clock.zone(timezone, "timezone") if timezone is not None else None
        self.start = clock.parse_start(start, "start", tz) if start is not None else None
        self.name = name
        self.rails_length = rails_length
        self.safety_distance = safety_distance
        self.description = description
        self.container_height = container_height
        self.assumptions: list[str] = []
        self._tracks: dict[str, tuple[float, float, list[Flatcar]]] = {}
        self._trains: list[Train] = []
        self._lanes: list[Lane] = []
        self._blocks: list[Block] = []
        self._cranes: list[Crane] = []
        self._moves: list[Move] = []

    def add_track(self, track_id: str, y: float, deck_height: float = DECK_HEIGHT) -> None:
        self._tracks[track_id] = (y, deck_height, [])

    def add_flatcar(
        self,
        track_id: str,
        flatcar_id: str,
        x: float,
        length: float,
        slots: dict[str, float],
        *,
        train: str | None = None,
    ) -> Flatcar:
        if track_id not in self._tracks:
            known = ", ".join(self._tracks) or "none yet"
            raise ModelError("track", f"no track {track_id!r} (add_track first; known: {known})")
        car = Flatcar(flatcar_id, x, length, tuple(Slot(k, v) for k, v in slots.items()), train)
        self._tracks[track_id][2].append(car)
        return car

    def add_train(
        self, train_id: str, track_id: str, arrival: float | str, departure: float | str
    ) -> Train:
        """A train on a track; its wagons are added with ``add_flatcar(..., train=id)``.
        Times are seconds, or clock times when the builder has a ``start``."""
        train = Train(train_id, track_id, self._seconds(arrival, "arrival"),
                      self._seconds(departure, "departure"))  # fmt: skip
        self._trains.append(train)
        return train

    def add_lane(self, lane_id: str, y: float, chassis_height: float = CHASSIS_HEIGHT) -> Lane:
        lane = Lane(lane_id, y, chassis_height)
        self._lanes.append(lane)
        return lane

    def add_block(self, block: Block) -> Block:
        self._blocks.append(block)
        return block

    def add_crane(
        self,
        crane_id: str,
        start: tuple[float, float, float],
        *,
        gantry: AxisLimits | None = None,
        trolley: AxisLimits | None = None,
        hoist: HoistLimits | None = None,
        reach: Reach | None = None,
        travel_height: float = 12.0,
        **options: object,
    ) -> Crane:
        """Add a crane; unstated limits are the Liebherr RMG's (domain brief, section 3)."""
        crane = Crane(
            id=crane_id,
            start=tuple(float(v) for v in start),  # type: ignore[arg-type]
            gantry=gantry or AxisLimits(1.92, 0.1),
            trolley=trolley or AxisLimits(1.67, 0.3),
            hoist=hoist or HoistLimits(0.5, 1.0, 0.2),
            reach=reach or default_reach(self._terminal(), start[1]),
            travel_height=travel_height,
            **options,  # type: ignore[arg-type]
        )
        self._cranes.append(crane)
        return crane

    def add_move(
        self,
        move_id: str,
        container: str,
        origin: Place | str,
        destination: Place | str,
        **options: object,
    ) -> Move:
        """A move; ``release``, ``due`` and ``not_before`` may be clock times (text or
        :class:`~datetime.datetime`) when the builder has a ``start``."""
        origin = Place.parse(origin) if isinstance(origin, str) else origin
        destination = Place.parse(destination) if isinstance(destination, str) else destination
        for key in ("release", "due", "not_before"):
            if options.get(key) is not None:
                options[key] = self._seconds(options[key], key)
        move = Move(move_id, container, origin, destination, **options)  # type: ignore[arg-type]
        self._moves.append(move)
        return move

    def _seconds(self, value: object, field_name: str) -> float:
        from yardopt.model import clock

        return clock.seconds(value, field_name, self.start)

    def locate(self, place: Place) -> tuple[float, float, float]:
        """Coordinates of a place in the layout built so far."""
        return self._terminal().locate(place)

    def _terminal(self) -> Terminal:
        return Terminal(
            rails_length=self.rails_length,
            tracks=tuple(
                Track(tid, y, h, tuple(cars)) for tid, (y, h, cars) in self._tracks.items()
            ),
            lanes=tuple(self._lanes),
            blocks=tuple(self._blocks),
            container_height=self.container_height,
            safety_distance=self.safety_distance,
            trains=tuple(self._trains),
        )

    def build(self) -> Instance:
        terminal = self._terminal()
        return Instance(
            self.name,
            terminal,
            tuple(self._cranes),
            tuple(self._moves),
            description=self.description,
            assumptions=tuple(self.assumptions),
            start=self.start,
        )
