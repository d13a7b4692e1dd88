"""The trolley-payload pendulum, integrated in its non-linear form.

Trolley of mass ``M`` at ``x``, point payload ``m`` on a rigid massless cable
of length ``l(t)``, swing angle ``theta`` (positive when the payload is ahead
of the trolley in +x). Lagrange's equations give (domain brief, section 4;
Jafari & Kudryavtsev, Vestnik MGSU 2021, for the 2D model with hoisting)::

    (M + m) x'' + m (l'' sin(theta) + 2 l' theta' cos(theta)
                     + l theta'' cos(theta) - l theta'^2 sin(theta)) = F
    l theta'' + 2 l' theta' + x'' cos(theta) + g sin(theta) = 0

:func:`simulate` imposes the trolley's motion (a :class:`Profile`) and
integrates the second equation; :func:`simulate_force` integrates both under
a drive force. The gantry direction is the same model in the other plane.
Integration is :func:`scipy.integrate.solve_ivp` (DOP853), restarted at every
kink of the acceleration so no step straddles a discontinuity.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from yardopt.motion.profiles import G, Profile, pendulum_period

#: Cable length as a function of time: ``t -> (l, l', l'')``.
CableFunction = Callable[[float], tuple[float, float, float]]


@dataclass(frozen=True)
class Hoisting:
    """A cable paid out (``direction=+1``) or reeled in (``-1``) along a hoist profile."""

    start_length: float
    profile: Profile
    direction: int = -1

    def __call__(self, t: float) -> tuple[float, float, float]:
        s = self.direction
        return (
            self.start_length + s * float(self.profile.position(t)),
            s * float(self.profile.velocity(t)),
            s * float(self.profile.acceleration(t)),
        )

    @property
    def knots(self) -> np.ndarray:
        return self.profile.times


def _cable(cable_length: float | CableFunction) -> tuple[CableFunction, np.ndarray]:
    if callable(cable_length):
        knots = getattr(cable_length, "knots", np.zeros(0))
        return cable_length, np.asarray(knots, dtype=float)
    length = float(cable_length)
    if not length > 0:
        raise ValueError(f"cable length must be > 0, got {cable_length!r}")
    return (lambda t: (length, 0.0, 0.0)), np.zeros(0)


def _segments(t_end: float, *knot_sets: np.ndarray) -> np.ndarray:
    knots = np.concatenate([[0.0, t_end], *[k[(k > 0) & (k < t_end)] for k in knot_sets]])
    return np.unique(knots)


def simulate(
    profile: Profile,
    cable_length: float | CableFunction,
    *,
    g: float = G,
    theta0: float = 0.0,
    omega0: float = 0.0,
    settle: float | None = None,
    samples_per_period: int = 400,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> pd.DataFrame:
    """Replay a trolley profile and integrate the non-linear swing.

    Parameters
    ----------
    profile
        The trolley's (or gantry's) prescribed motion.
    cable_length
        Metres, or a function ``t -> (l, l', l'')`` such as :class:`Hoisting`.
    settle
        Seconds simulated after the profile ends (default one period) to show
        the residual swing.

    Returns
    -------
    pandas.DataFrame
        Columns ``t, x, v, a, theta, omega, cable_length`` (SI units, radians),
        with ``attrs["peak"]`` (largest ``|theta|`` while moving) and
        ``attrs["residual"]`` (swing amplitude left when the profile ends, from
        the pendulum's energy).
    """
    cable, cable_knots = _cable(cable_length)
    l_end = cable(profile.duration)[0]
    period = float(pendulum_period(min(l_end, cable(0.0)[0]), g))
    settle = period if settle is None else settle
    t_end = profile.duration + settle

    def rhs(t: float, y: np.ndarray, acc: float) -> list[float]:
        theta, omega = y
        length, rate, _ = cable(t)
        return [omega, -(acc * math.cos(theta) + g * math.sin(theta) + 2 * rate * omega) / length]

    knots = _segments(t_end, profile.times, cable_knots, np.array([profile.duration]))
    dt = period / samples_per_period
    times, states = [], []
    state = np.array([theta0, omega0], dtype=float)
    for start, stop in pairwise(knots):
        # the segments split at every knot of the profile, so its acceleration is one
        # number on each (looked up once: the lookup per right-hand side was 60 % of
        # the integration's time), the one inside the segment also at its ends
        acc = float(profile.acceleration(0.5 * (start + stop)))
        grid = np.arange(start, stop, dt)
        grid = np.append(grid[grid < stop], stop)
        sol = solve_ivp(
            rhs,
            (start, stop),
            state,
            method="DOP853",
            t_eval=grid,
            rtol=rtol,
            atol=atol,
            args=(acc,),
        )
        if not sol.success:  # pragma: no cover - DOP853 on this smooth system
            raise RuntimeError(f"pendulum integration failed: {sol.message}")
        times.append(sol.t[:-1] if stop < t_end else sol.t)
        states.append(sol.y[:, :-1] if stop < t_end else sol.y)
        state = sol.y[:, -1]
    t = np.concatenate(times)
    y = np.concatenate(states, axis=1)
    lengths = np.array([cable(ti)[0] for ti in t])
    frame = pd.DataFrame(
        {
            "t": t,
            "x": profile.position(t),
            "v": profile.velocity(t),
            "a": profile.acceleration(t),
            "theta": y[0],
            "omega": y[1],
            "cable_length": lengths,
        }
    )
    moving = t <= profile.duration + 1e-12
    frame.attrs["peak"] = float(np.abs(y[0][moving]).max())
    at_end = int(np.flatnonzero(moving)[-1])
    frame.attrs["residual"] = swing_amplitude(y[0][at_end], y[1][at_end], lengths[at_end], g)
    return frame


def swing_amplitude(theta: float, omega: float, cable_length: float, g: float = G) -> float:
    """Amplitude (rad) of a free swing through ``theta`` at rate ``omega``, from its energy."""
    cos_amp = np.cos(theta) - cable_length * omega**2 / (2 * g)
    return float(np.arccos(np.clip(cos_amp, -1.0, 1.0)))


def simulate_force(
    force: Callable[[float], float],
    *,
    trolley_mass: float,
    payload_mass: float,
    cable_length: float | CableFunction,
    t_end: float,
    g: float = G,
    knots: np.ndarray | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    samples: int = 2000,
) -> pd.DataFrame:
    """Integrate the trolley and the swing under a drive force ``F(t)`` (N, masses in kg).

    Returns columns ``t, x, v, theta, omega``.
    """
    cable, cable_knots = _cable(cable_length)
    big, small = float(trolley_mass), float(payload_mass)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        _, v, theta, omega = y
        length, rate, accel = cable(t)
        c, s = np.cos(theta), np.sin(theta)
        # the two Lagrange equations are linear in (x'', theta'')
        mass = np.array([[big + small, small * length * c], [c, length]])
        rhs_ = np.array(
            [
                force(t) - small * (accel * s + 2 * rate * omega * c - length * omega**2 * s),
                -2 * rate * omega - g * s,
            ]
        )
        xdd, thdd = np.linalg.solve(mass, rhs_)
        return [v, xdd, omega, thdd]

    extra = np.zeros(0) if knots is None else np.asarray(knots, dtype=float)
    bounds = _segments(t_end, cable_knots, extra)
    grid_all = np.linspace(0.0, t_end, samples)
    state = np.zeros(4)
    ts, ys = [], []
    for start, stop in pairwise(bounds):
        grid = grid_all[(grid_all >= start) & (grid_all < stop)]
        grid = np.append(grid, stop)
        sol = solve_ivp(
            rhs, (start, stop), state, method="DOP853", t_eval=grid, rtol=rtol, atol=atol
        )
        ts.append(sol.t[:-1])
        ys.append(sol.y[:, :-1])
        state = sol.y[:, -1]
    ts.append(np.array([t_end]))
    ys.append(state[:, None])
    t = np.concatenate(ts)
    y = np.concatenate(ys, axis=1)
    return pd.DataFrame({"t": t, "x": y[0], "v": y[1], "theta": y[2], "omega": y[3]})
