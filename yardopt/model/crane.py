"""Cranes: their drives' limits, their reach, what they hold when a plan begins, and the
motion family their travel times come from."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from yardopt.errors import ModelError
from yardopt.model.checks import (
    MAX_ACCELERATION,
    MAX_EXTENT,
    MAX_HANDLING,
    MAX_SPEED,
    MIN_ACCELERATION,
    MIN_SPEED,
    finite,
    identifier,
    non_negative,
    plan_time,
    positive,
    within,
)

#: Motion families a crane may ask of the travel-time model, ``kinematic`` first and
#: then the profile families, plain first. The model only checks the name: the table of
#: :data:`yardopt.motion.MOTION_FAMILIES` (which the model must not import, since the
#: motion models take cranes) is keyed by these names in this order, and a test keeps
#: the two the same.
MOTION_PROFILES = ("kinematic", "trapezoid", "swing_limited", "period_matched", "zv", "zvd")
#: The spreader's paths a crane may follow (docs/motion.md): ``fixed_height`` lifts to the
#: travel height, travels, lowers; ``clearance`` lifts only as high as the obstacles on
#: the way demand and overlaps the hoist with the travel where the geometry allows.
PATHS = ("fixed_height", "clearance")
#: Largest clearance (m) over obstacles a crane may ask for: more is a unit mistake.
MAX_CLEARANCE = 5.0
#: The motion families the ``clearance`` path takes: those that promise both the peak
#: and no residual swing (a test keeps this the set of
#: :data:`yardopt.motion.MOTION_FAMILIES` that do). The path's room for swing is the
#: limit's; a family that swings freely, or lands swinging, would leave it.
CLEARANCE_MOTIONS = ("period_matched", "zv", "zvd")


@dataclass(frozen=True)
class AxisLimits:
    """Top speed (m/s) and acceleration (m/s^2) of one travel axis."""

    speed: float
    acceleration: float

    def __post_init__(self) -> None:
        positive(self.speed, "speed")
        positive(self.acceleration, "acceleration")
        within(self.speed, "speed", MIN_SPEED, MAX_SPEED, "m/s")
        within(self.acceleration, "acceleration", MIN_ACCELERATION, MAX_ACCELERATION, "m/s^2")


@dataclass(frozen=True)
class HoistLimits:
    """Hoist speeds with and without a box (m/s) and acceleration (m/s^2)."""

    speed_loaded: float
    speed_empty: float
    acceleration: float

    def __post_init__(self) -> None:
        positive(self.speed_loaded, "speed_loaded")
        positive(self.speed_empty, "speed_empty")
        positive(self.acceleration, "acceleration")
        for name in ("speed_loaded", "speed_empty"):
            within(getattr(self, name), name, MIN_SPEED, MAX_SPEED, "m/s")
        within(self.acceleration, "acceleration", MIN_ACCELERATION, MAX_ACCELERATION, "m/s^2")


@dataclass(frozen=True)
class Reach:
    """The box a crane's spreader can serve: ``x_min..x_max`` and ``y_min..y_max``."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def __post_init__(self) -> None:
        for name in ("x_min", "x_max", "y_min", "y_max"):
            finite(getattr(self, name), name)
            within(getattr(self, name), name, -MAX_EXTENT, MAX_EXTENT, "m", "a terminal has")
        if self.x_min >= self.x_max:
            raise ModelError("x", f"x range [{self.x_min:g}, {self.x_max:g}] is empty")
        if self.y_min >= self.y_max:
            raise ModelError("y", f"y range [{self.y_min:g}, {self.y_max:g}] is empty")

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max

    def covers(self, points: np.ndarray) -> np.ndarray:
        """:meth:`contains` of every ``(x, y, ...)`` row of ``points`` at once."""
        x, y = points[:, 0], points[:, 1]
        return (self.x_min <= x) & (x <= self.x_max) & (self.y_min <= y) & (y <= self.y_max)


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
            finite(getattr(self, name), f"hold.{name}")
        non_negative(self.since, "hold.since")
        plan_time(self.until, "hold.until")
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
    path
        The spreader's path (:data:`PATHS`): ``fixed_height`` by default (lift to
        ``travel_height``, travel, lower), or ``clearance`` (lift only as high as the
        obstacles on the way demand plus ``clearance``, hoist and travel overlapped;
        ``docs/motion.md``).
    clearance
        Least gap (m) the ``clearance`` path keeps between the hanging box (or the empty
        spreader) and every obstacle it passes over.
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
    path: str = "fixed_height"
    clearance: float = 0.5

    def __post_init__(self) -> None:
        identifier(self.id, "id")
        if len(self.start) != 3:
            raise ModelError("start", "needs x, y and z")
        for axis, value in zip("xyz", self.start, strict=True):
            finite(value, f"start.{axis}")
        positive(self.travel_height, "travel_height")
        non_negative(self.lock_time, "lock_time")
        non_negative(self.unlock_time, "unlock_time")
        for name in ("lock_time", "unlock_time"):
            within(getattr(self, name), name, 0.0, MAX_HANDLING, "s", "a spreader takes")
        limits = ["swing_limit_deg", "residual_swing_deg"]
        if self.empty_swing_limit_deg is not None:
            limits.append("empty_swing_limit_deg")
        positive(self.cable_length, "cable_length")
        non_negative(self.payload_offset, "payload_offset")
        for name in limits:
            value = positive(getattr(self, name), name)
            if value >= 45:
                raise ModelError(name, f"must be below 45 degrees, got {value:g}")
        if self.motion not in MOTION_PROFILES:
            raise ModelError(
                "motion",
                f"unknown profile family {self.motion!r} (one of {', '.join(MOTION_PROFILES)})",
            )
        if self.path not in PATHS:
            raise ModelError("path", f"unknown path {self.path!r} (one of {', '.join(PATHS)})")
        if self.path == "clearance" and self.motion not in CLEARANCE_MOTIONS:
            raise ModelError(
                "path",
                f"the clearance path needs a motion that holds the swing's peak and lands "
                f"still ({', '.join(CLEARANCE_MOTIONS)}), not {self.motion!r}",
            )
        non_negative(self.clearance, "clearance")
        within(self.clearance, "clearance", 0.0, MAX_CLEARANCE, "m", "a crane keeps")
        positive(self.capacity, "capacity")
        positive(self.trolley_mass, "trolley_mass")
        positive(self.spreader_mass, "spreader_mass")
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

    def swing_out(self, loaded: bool) -> float:
        """How far (m) the box (or the empty spreader) may swing out sideways at its
        limit, on the longest rope: the spreader at the ground."""
        rope = self.cable_length + self.travel_height + (self.payload_offset if loaded else 0.0)
        limit = self.swing_limit_deg
        if not loaded and self.empty_swing_limit_deg is not None:
            limit = self.empty_swing_limit_deg
        return rope * math.sin(math.radians(limit))

    @property
    def ready(self) -> float:
        """When the crane may begin its first empty travel (s)."""
        return self.hold.until if self.hold is not None else 0.0

    @property
    def rail_x(self) -> float:
        """Its gantry position when the plan begins."""
        return self.hold.x if self.hold is not None else float(self.start[0])
