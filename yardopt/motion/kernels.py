"""Compiled matrix builders of the travel-time models (numba): the same formulas as the
vectorised models, one pass over every origin and destination without temporaries, so
the empty-travel matrix of 10,000 moves (10^8 pairs) takes seconds, not minutes."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def axis_time(distance, speed, acceleration):
    """:func:`yardopt.motion.kinematic.axis_time` for one distance."""
    d = abs(distance)
    if d >= speed * speed / acceleration:
        return d / speed + speed / acceleration
    return 2.0 * np.sqrt(d / acceleration)


@njit(cache=True)
def table_time(distance, root0, step, durations, same_spot):
    """:class:`yardopt.motion.swing.DurationTable` for one distance."""
    d = abs(distance)
    if d < same_spot:
        return 0.0
    position = (np.sqrt(d) - root0) / step
    last = durations.shape[0] - 1.0
    position = min(max(position, 0.0), last)
    cell = min(int(position), durations.shape[0] - 2)
    share = position - cell
    low = durations[cell]
    return low + share * (durations[cell + 1] - low)


@njit(cache=True)
def travel_matrix(frm, to, axes, tables, travel_height, hoist_speed, hoist_acc, same_spot):
    """``(m, n)`` seconds from each of ``frm`` to each of ``to``: lift, gantry and trolley
    together, lower (a straight hoist where both ends share a spot).

    ``axes`` is ``(4,)``: gantry speed and acceleration, trolley speed and acceleration,
    used where ``tables`` is empty; else ``tables`` holds the gantry and trolley duration
    tables as ``(root0, step)`` in ``tables[0]`` / ``tables[1]`` rows and durations from
    column 2 on.
    """
    m, n = frm.shape[0], to.shape[0]
    out = np.empty((m, n))
    lower = np.empty(n)
    for j in range(n):
        lower[j] = axis_time(travel_height - to[j, 2], hoist_speed, hoist_acc)
    tabled = tables.shape[0] == 2
    for i in range(m):
        lift = axis_time(travel_height - frm[i, 2], hoist_speed, hoist_acc)
        for j in range(n):
            dx = abs(to[j, 0] - frm[i, 0])
            dy = abs(to[j, 1] - frm[i, 1])
            if dx < same_spot and dy < same_spot:
                out[i, j] = axis_time(to[j, 2] - frm[i, 2], hoist_speed, hoist_acc)
                continue
            if tabled:
                gx = table_time(dx, tables[0, 0], tables[0, 1], tables[0, 2:], same_spot)
                ty = table_time(dy, tables[1, 0], tables[1, 1], tables[1, 2:], same_spot)
            else:
                gx = axis_time(dx, axes[0], axes[1])
                ty = axis_time(dy, axes[2], axes[3])
            out[i, j] = lift + max(gx, ty) + lower[j]
    return out
