"""Rest-to-rest axis move profiles, plain and swing-aware.

Every profile here has piecewise-constant acceleration, so it is exactly
replayable (:class:`Profile`) and its small-angle swing is known in closed
form; the non-linear check is :func:`yardopt.motion.pendulum.simulate`.

With the trolley's acceleration ``a(t)`` imposed, the payload obeys
``theta'' + (g/l) theta = -a(t)/l`` for small angles, period
``T = 2 pi sqrt(l/g)``. A constant-acceleration phase from rest swings the
load between 0 and ``-2 atan(a/g)`` about the equilibrium ``-atan(a/g)``
(domain brief, section 4). Each family below is the fastest profile meeting
its constraint for any distance; the constraint that makes it so is stated in
its design function.

Families
--------
``trapezoid``
    Time-optimal under ``|v| <= v_max``, ``|a| <= a_max``; ignores swing.
``swing_limited``
    The trapezoid with ``a <= g tan(theta_max / 4)``: the accelerating phase
    leaves a residual of up to ``2 theta_e`` that the decelerating phase can add
    to its own ``2 theta_e`` (``theta_e = atan(a/g)``), so the peak is at most
    ``4 theta_e`` whatever the distance ("bound the sum", domain brief). It
    promises the peak, not the residual.
``period_matched``
    Acceleration and deceleration phases lasting whole pendulum periods, so
    each leaves no swing (Omar & Nayfeh, J. Vib. Control 10(2) 2004: move
    "within one oscillation cycle"); ``a <= g tan(theta_max / 2)`` holds the
    peak of each phase, ``2 theta_e``, at ``theta_max``. The number of periods
    is chosen per distance.
``zv`` / ``zvd``
    A trapezoid convolved with a zero-vibration (impulses 1/2, 1/2 at 0, T/2)
    or zero-vibration-derivative shaper (1/4, 1/2, 1/4 at 0, T/2, T): no
    residual swing, at the cost of T/2 or T (Singhose et al.; Forest, Frakes &
    Singhose). A shaped step never overshoots its equilibrium, so the peak is
    ``theta_e`` when the ramp and the cruise each last at least the shaper's
    length, and ``2 theta_e`` otherwise; the faster of the two designs wins.

Designs aim at :data:`SWING_MARGIN` of each limit so that the non-linear
peak, a little above the linear one, stays under it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

#: Standard gravity (m/s^2).
G = 9.80665
#: Designs aim at this share of each swing limit (room for non-linear effects).
SWING_MARGIN = 0.98
#: Input shapers as (amplitudes, delays in periods) (Singhose).
SHAPERS = {"zv": ((0.5, 0.5), (0.0, 0.5)), "zvd": ((0.25, 0.5, 0.25), (0.0, 0.5, 1.0))}


def pendulum_period(cable_length: ArrayLike, g: float = G) -> np.ndarray:
    """Small-angle period ``2 pi sqrt(l / g)`` (s)."""
    return 2.0 * np.pi * np.sqrt(np.asarray(cable_length, dtype=float) / g)


def max_swing_free_speed(
    cable_length: float,
    swing_limit_deg: float,
    *,
    periods: int = 1,
    peak_limited: bool = False,
    g: float = G,
) -> float:
    """Top speed reachable in whole periods of acceleration without residual swing.

    Accelerating at ``a = g tan(theta_max)`` for ``periods`` whole periods
    leaves no swing and reaches ``v = periods * 2 pi tan(theta_max) sqrt(g l)``.
    For ``theta_max = 0.5 deg`` and ``l`` about 100 m this is 1.716 m/s, the
    figure in Jafari & Kudryavtsev (Vestnik MGSU 2021). That this is how the
    figure arises is our reading of the seed abstract, not a derivation copied
    from the paper. Note that this rule lets the swing reach ``2 theta_max``
    during the acceleration; ``peak_limited=True`` accelerates at
    ``g tan(theta_max / 2)`` instead, holding the peak at ``theta_max``
    (twice the periods give the same speed).
    """
    if periods < 1:
        raise ValueError("periods must be >= 1")
    theta = np.radians(swing_limit_deg) / (2.0 if peak_limited else 1.0)
    return float(g * np.tan(theta) * periods * pendulum_period(cable_length, g))


# --------------------------------------------------------------------------- profiles


@dataclass(frozen=True, eq=False)
class Profile:
    """Rest-to-rest motion with acceleration ``accelerations[k]`` on ``[times[k], times[k+1])``.

    Position starts at 0; ``position``, ``velocity`` and ``acceleration``
    accept arrays of times and hold the final state after ``duration``.
    """

    times: np.ndarray
    accelerations: np.ndarray
    family: str = "custom"

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float)
        acc = np.asarray(self.accelerations, dtype=float)
        if times.ndim != 1 or acc.shape != (len(times) - 1,) or times[0] != 0.0:
            raise ValueError("times must start at 0 and have one more entry than accelerations")
        if (np.diff(times) < 0).any():
            raise ValueError("times must not decrease")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "accelerations", acc)

    @cached_property
    def _knots(self) -> tuple[np.ndarray, np.ndarray]:
        dt = np.diff(self.times)
        v = np.concatenate([[0.0], np.cumsum(self.accelerations * dt)])
        x = np.concatenate([[0.0], np.cumsum(v[:-1] * dt + 0.5 * self.accelerations * dt**2)])
        return x, v

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @property
    def distance(self) -> float:
        return float(self._knots[0][-1])

    @property
    def final_velocity(self) -> float:
        return float(self._knots[1][-1])

    @property
    def peak_speed(self) -> float:
        return float(np.abs(self._knots[1]).max())

    @property
    def peak_acceleration(self) -> float:
        return float(np.abs(self.accelerations).max()) if self.accelerations.size else 0.0

    def _locate(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        clipped = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        k = np.clip(
            np.searchsorted(self.times, clipped, side="right") - 1, 0, len(self.accelerations) - 1
        )
        return clipped, np.asarray(k), clipped - self.times[k]

    def acceleration(self, t: ArrayLike) -> np.ndarray:
        raw = np.asarray(t, dtype=float)
        if not self.accelerations.size:
            return np.zeros_like(raw)
        _, k, _ = self._locate(raw)
        inside = (raw >= 0) & (raw < self.duration)
        return np.where(inside, self.accelerations[k], 0.0)

    def velocity(self, t: ArrayLike) -> np.ndarray:
        if not self.accelerations.size:
            return np.zeros_like(np.asarray(t, dtype=float))
        _, k, dt = self._locate(t)
        return self._knots[1][k] + self.accelerations[k] * dt

    def position(self, t: ArrayLike) -> np.ndarray:
        if not self.accelerations.size:
            return np.zeros_like(np.asarray(t, dtype=float))
        _, k, dt = self._locate(t)
        x, v = self._knots
        return x[k] + v[k] * dt + 0.5 * self.accelerations[k] * dt**2

    def sample(self, dt: float = 0.05) -> pd.DataFrame:
        """The profile on a time grid: columns t, x, v, a (SI units)."""
        t = np.append(np.arange(0.0, self.duration, dt), self.duration)
        return pd.DataFrame(
            {"t": t, "x": self.position(t), "v": self.velocity(t), "a": self.acceleration(t)}
        )

    def shaped(self, amplitudes: ArrayLike, delays: ArrayLike, family: str = "shaped") -> Profile:
        """The profile convolved with an impulse sequence (an input shaper)."""
        amps = np.asarray(amplitudes, dtype=float)
        delays = np.asarray(delays, dtype=float)
        knots = np.unique(np.concatenate([self.times + d for d in delays]))
        mids = 0.5 * (knots[:-1] + knots[1:])
        acc = sum(a * self.acceleration(mids - d) for a, d in zip(amps, delays, strict=True))
        return Profile(knots, np.asarray(acc), family)


def trapezoid_profile(ramp: float, cruise: float, acceleration: float, family: str) -> Profile:
    """Accelerate for ``ramp`` s, cruise ``cruise`` s, decelerate for ``ramp`` s."""
    times = np.array([0.0, ramp, ramp + cruise, 2 * ramp + cruise])
    acc = np.array([acceleration, 0.0, -acceleration])
    keep = np.diff(times) > 0
    return Profile(np.concatenate([[0.0], times[1:][keep]]), acc[keep], family)


# --------------------------------------------------------------------------- designs


@dataclass(frozen=True, eq=False)
class Design:
    """Vectorised profile parameters: a trapezoid (``acceleration``, ``ramp``,
    ``cruise``) and the shaper applied to it (``delay`` s added)."""

    family: str
    acceleration: np.ndarray
    ramp: np.ndarray
    cruise: np.ndarray
    delay: np.ndarray

    @property
    def duration(self) -> np.ndarray:
        return 2.0 * self.ramp + self.cruise + self.delay

    def profile(self, index: int | tuple[int, ...] = ()) -> Profile:
        """The replayable profile of one element."""
        ramp, cruise = float(self.ramp[index]), float(self.cruise[index])
        base = trapezoid_profile(ramp, cruise, float(self.acceleration[index]), self.family)
        if self.family in SHAPERS and ramp > 0:
            amps, periods = SHAPERS[self.family]
            period = float(self.delay[index]) / periods[-1]
            return base.shaped(amps, np.asarray(periods) * period, self.family)
        return base


def _trapezoid(
    d: np.ndarray, v: float, a: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    peak = np.minimum(v, np.sqrt(d * a))
    ramp = peak / a
    with np.errstate(divide="ignore", invalid="ignore"):
        cruise = np.where(peak > 0, d / np.where(peak > 0, peak, 1.0) - ramp, 0.0)
    return np.broadcast_to(np.asarray(a, float), d.shape).copy(), ramp, np.maximum(cruise, 0.0)


def design(
    family: str,
    distance: ArrayLike,
    speed: float,
    acceleration: float,
    cable_length: float,
    swing_limit: float,
    *,
    g: float = G,
) -> Design:
    """The fastest profile of ``family`` for each distance.

    Parameters
    ----------
    family
        One of :data:`FAMILIES`.
    distance
        Axis travel (m), any shape; the sign is ignored.
    speed, acceleration
        The drive's limits ``v_max`` (m/s) and ``a_max`` (m/s^2).
    cable_length
        Pendulum length (m): sheaves to the payload's centre of mass.
    swing_limit
        Peak swing allowed during the move (radians).
    """
    chosen = PROFILE_FAMILIES.get(family)
    if chosen is None:
        raise ValueError(f"unknown profile family {family!r} (one of {', '.join(FAMILIES)})")
    d = np.abs(np.asarray(distance, dtype=float))
    return chosen.design(d, speed, acceleration, float(pendulum_period(cable_length, g)),
                         swing_limit * SWING_MARGIN, g)  # fmt: skip


def _plain(d: np.ndarray, v: float, a: float, period: float, theta: float, g: float) -> Design:
    return Design("trapezoid", *_trapezoid(d, v, a), np.zeros_like(d))


def _swing_limited(
    d: np.ndarray, v: float, a: float, period: float, theta: float, g: float
) -> Design:
    return Design(
        "swing_limited", *_trapezoid(d, v, min(a, g * np.tan(theta / 4.0))), np.zeros_like(d)
    )


def _period_family(
    d: np.ndarray, v: float, a: float, period: float, theta: float, g: float
) -> Design:
    return _period_matched(d, v, min(a, g * np.tan(theta / 2.0)), period)


def _period_matched(d: np.ndarray, v_max: float, a_lim: float, period: float) -> Design:
    # with k periods of ramp, the peak speed is capped by v_max, by a_lim * k T and by the
    # distance (no negative cruise); past the k where a_lim k T >= v_max, more periods only cost
    k_max = max(1, int(np.ceil(v_max / (a_lim * period)))) + 1
    ramps = np.arange(1, k_max + 1, dtype=float).reshape((-1,) + (1,) * d.ndim) * period
    peak = np.minimum(np.minimum(v_max, a_lim * ramps), d / ramps)
    with np.errstate(divide="ignore", invalid="ignore"):
        durations = np.where(peak > 0, ramps + d / np.where(peak > 0, peak, 1.0), np.inf)
    best = np.argmin(durations, axis=0)
    ramp = np.take_along_axis(np.broadcast_to(ramps, durations.shape), best[None], 0)[0]
    peak = np.take_along_axis(peak, best[None], 0)[0]
    moving = d > 0
    ramp = np.where(moving, ramp, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        acc = np.where(moving, peak / np.where(moving, ramp, 1.0), 0.0)
        cruise = np.where(moving, d / np.where(moving, peak, 1.0) - ramp, 0.0)
    return Design("period_matched", acc, ramp, np.maximum(cruise, 0.0), np.zeros_like(d))


def _shaped(
    family: str, d: np.ndarray, v_max: float, a_max: float, theta: float, period: float, g: float
) -> Design:
    _, periods = SHAPERS[family]
    length = periods[-1] * period  # the shaper's duration, T/2 (ZV) or T (ZVD)
    # design A: any timing; the peak may reach 2 theta_e, so a <= g tan(theta / 2)
    a_small = min(a_max, g * np.tan(theta / 2.0))
    acc_a, ramp_a, cruise_a = _trapezoid(d, v_max, a_small)
    dur_a = 2 * ramp_a + cruise_a + length
    # design B: ramp and cruise each >= the shaper's length, so the peak is theta_e and
    # a <= g tan(theta). Duration t + L + max(d / v_max, d / (a t), t + L) over t >= L is
    # piecewise convex: its minimum lies at a kink or at sqrt(d / a).
    a_big = min(a_max, g * np.tan(theta))
    c1, c2 = d / v_max, d / a_big
    with np.errstate(divide="ignore", invalid="ignore"):
        candidates = np.stack(
            [
                np.full_like(d, length),
                np.sqrt(c2),
                np.where(c1 > 0, c2 / np.where(c1 > 0, c1, 1.0), length),
                0.5 * (-length + np.sqrt(length**2 + 4.0 * c2)),
                c1 - length,
            ]
        )
    ramps = np.maximum(candidates, length)
    peaks = np.minimum(np.minimum(v_max, a_big * ramps), d / (ramps + length))
    with np.errstate(divide="ignore", invalid="ignore"):
        durs = np.where(peaks > 0, ramps + d / np.where(peaks > 0, peaks, 1.0) + length, np.inf)
    best = np.argmin(durs, axis=0)[None]
    ramp_b = np.take_along_axis(ramps, best, 0)[0]
    peak_b = np.take_along_axis(peaks, best, 0)[0]
    dur_b = np.take_along_axis(durs, best, 0)[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        acc_b = np.where(peak_b > 0, peak_b / ramp_b, 0.0)
        cruise_b = np.where(peak_b > 0, d / np.where(peak_b > 0, peak_b, 1.0) - ramp_b, 0.0)
    use_b = dur_b < dur_a
    moving = d > 0
    return Design(
        family,
        np.where(use_b, acc_b, acc_a),
        np.where(use_b, ramp_b, ramp_a),
        np.maximum(np.where(use_b, cruise_b, cruise_a), 0.0),
        np.where(moving, length, 0.0),
    )


@dataclass(frozen=True)
class ProfileFamily:
    """A family of rest-to-rest profiles: how to design its fastest member, and what it
    promises (peak swing within the limit; no residual swing). Adding a family is one
    design function and one entry in :data:`PROFILE_FAMILIES`."""

    name: str
    design: Callable[[np.ndarray, float, float, float, float, float], Design]
    promises_peak: bool
    promises_residual: bool
    description: str


def _zv(d: np.ndarray, v: float, a: float, period: float, theta: float, g: float) -> Design:
    return _shaped("zv", d, v, a, theta, period, g)


def _zvd(d: np.ndarray, v: float, a: float, period: float, theta: float, g: float) -> Design:
    return _shaped("zvd", d, v, a, theta, period, g)


#: The profile families, plain first (see the module docstring).
PROFILE_FAMILIES: dict[str, ProfileFamily] = {
    f.name: f
    for f in (
        ProfileFamily("trapezoid", _plain, False, False, "time-optimal, swing ignored"),
        ProfileFamily(
            "swing_limited", _swing_limited, True, False, "acceleration capped so the peak holds"
        ),
        ProfileFamily(
            "period_matched", _period_family, True, True, "ramps of whole pendulum periods"
        ),
        ProfileFamily("zv", _zv, True, True, "zero-vibration input shaper (adds T/2)"),
        ProfileFamily("zvd", _zvd, True, True, "zero-vibration-derivative shaper (adds T)"),
    )
}
#: Family names, plain first.
FAMILIES = tuple(PROFILE_FAMILIES)
#: What each family promises: (peak swing <= limit, no residual swing).
PROMISES = {f.name: (f.promises_peak, f.promises_residual) for f in PROFILE_FAMILIES.values()}


def fastest_profile(
    family: str,
    distance: float,
    speed: float,
    acceleration: float,
    cable_length: float,
    swing_limit: float,
    *,
    g: float = G,
) -> Profile:
    """The replayable fastest profile of one family for one distance (see :func:`design`)."""
    plan = design(family, np.array([distance]), speed, acceleration, cable_length, swing_limit, g=g)
    return plan.profile(0)
