"""The kinematic travel-time model: trapezoid/triangle profiles, no swing."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from yardopt.motion.kernels import travel_matrix, travel_units_into
from yardopt.motion.travel import SAME_SPOT, check_units_out

if TYPE_CHECKING:
    from yardopt.model import Crane


def axis_time(distance: ArrayLike, speed: float, acceleration: float) -> np.ndarray:
    """Fastest rest-to-rest time over ``distance`` with a speed and acceleration cap.

    The trapezoid profile when the axis reaches top speed (``d >= v^2 / a``):
    ``d / v + v / a``; otherwise the triangle ``2 sqrt(d / a)`` (domain brief,
    section 3). Vectorised; the sign of ``distance`` is ignored.
    """
    d = np.abs(np.asarray(distance, dtype=float))
    full = speed * speed / acceleration
    return np.where(d >= full, d / speed + speed / acceleration, 2.0 * np.sqrt(d / acceleration))


def hoist_legs(
    crane: Crane, frm: np.ndarray, to: np.ndarray, speed: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seconds to lift at ``frm``, to lower at ``to`` and to hoist straight between them."""
    a = crane.hoist.acceleration
    lift = axis_time(crane.travel_height - frm[..., 2], speed, a)
    lower = axis_time(crane.travel_height - to[..., 2], speed, a)
    direct = axis_time(to[..., 2] - frm[..., 2], speed, a)
    return lift, lower, direct


class KinematicModel:
    """Lift, then gantry and trolley together, then lower; each axis a trapezoid.

    This is how terminal simulators time a move (domain brief, section 3); it
    ignores payload swing, which :class:`yardopt.motion.swing.SwingLimitedModel`
    adds.
    """

    name = "kinematic"

    def duration(self, crane: Crane, frm: ArrayLike, to: ArrayLike, *, loaded: bool) -> np.ndarray:
        frm = np.asarray(frm, dtype=float)
        to = np.asarray(to, dtype=float)
        dx = to[..., 0] - frm[..., 0]
        dy = to[..., 1] - frm[..., 1]
        xy = np.maximum(
            axis_time(dx, crane.gantry.speed, crane.gantry.acceleration),
            axis_time(dy, crane.trolley.speed, crane.trolley.acceleration),
        )
        speed = crane.hoist.speed_loaded if loaded else crane.hoist.speed_empty
        lift, lower, direct = hoist_legs(crane, frm, to, speed)
        same = (np.abs(dx) < SAME_SPOT) & (np.abs(dy) < SAME_SPOT)
        return np.where(same, direct, lift + xy + lower)

    def matrix(
        self,
        crane: Crane,
        frm: np.ndarray,
        to: np.ndarray,
        *,
        loaded: bool,
        unit: float = 0.0,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """``(m, n)`` :meth:`duration` from each of ``frm`` to each of ``to``, compiled (in
        whole ``unit``s, ``int32``, when ``unit`` is given). With ``out`` (an ``(m, n)``
        ``int32`` array, ``unit`` given) the rows are built on every core into it, and
        it is returned: the same numbers as without."""
        axes = np.array(
            [crane.gantry.speed, crane.gantry.acceleration, crane.trolley.speed,
             crane.trolley.acceleration]
        )  # fmt: skip
        speed = crane.hoist.speed_loaded if loaded else crane.hoist.speed_empty
        arguments = (
            np.ascontiguousarray(frm, dtype=float), np.ascontiguousarray(to, dtype=float),
            axes, np.zeros((0, 3)), float(crane.travel_height), float(speed),
            float(crane.hoist.acceleration), SAME_SPOT, float(unit),
        )  # fmt: skip
        if out is not None:
            check_units_out(out, len(frm), len(to), unit)
            travel_units_into(*arguments, out)
            return out
        seconds, units = travel_matrix(*arguments)
        return units if unit else seconds
