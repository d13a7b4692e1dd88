"""Compiled matrix builders of the travel-time models (numba): the same formulas as the
vectorised models, one pass over every origin and destination without temporaries, so
the empty-travel matrix of 10,000 moves (10^8 pairs) takes seconds, not minutes.
:func:`travel_units_into` builds the rows on every core, into the problem's own matrix."""

from __future__ import annotations

import numpy as np
from numba import njit, prange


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
def round_into(row, unit, out):
    """``row`` (seconds) into ``out`` in whole ``unit``s, rounded up as
    :func:`yardopt.timing.problem.to_units` rounds durations."""
    for j in range(row.shape[0]):
        # clamped, never wrapped: the problem refuses what is out of range
        out[j] = min(np.ceil(row[j] / unit - 1e-9), 2147483647.0)


@njit(cache=True)
def _row(frm, i, to, lower, axes, tables, travel_height, hoist_speed, hoist_acc, same_spot, out):
    """Seconds from ``frm[i]`` to every point of ``to``, into ``out``."""
    tabled = tables.shape[0] == 2
    lift = axis_time(travel_height - frm[i, 2], hoist_speed, hoist_acc)
    for j in range(to.shape[0]):
        dx = abs(to[j, 0] - frm[i, 0])
        dy = abs(to[j, 1] - frm[i, 1])
        if dx < same_spot and dy < same_spot:
            out[j] = axis_time(to[j, 2] - frm[i, 2], hoist_speed, hoist_acc)
            continue
        if tabled:
            gx = table_time(dx, tables[0, 0], tables[0, 1], tables[0, 2:], same_spot)
            ty = table_time(dy, tables[1, 0], tables[1, 1], tables[1, 2:], same_spot)
        else:
            gx = axis_time(dx, axes[0], axes[1])
            ty = axis_time(dy, axes[2], axes[3])
        out[j] = lift + max(gx, ty) + lower[j]


@njit(cache=True)
def _lowers(to, travel_height, hoist_speed, hoist_acc):
    lower = np.empty(to.shape[0])
    for j in range(to.shape[0]):
        lower[j] = axis_time(travel_height - to[j, 2], hoist_speed, hoist_acc)
    return lower


@njit(cache=True)
def travel_matrix(frm, to, axes, tables, travel_height, hoist_speed, hoist_acc, same_spot, unit):
    """``(m, n)`` travel from each of ``frm`` to each of ``to``: lift, gantry and trolley
    together, lower (a straight hoist where both ends share a spot). In seconds when
    ``unit`` is 0, else in whole ``unit``s, rounded up as :func:`yardopt.timing.problem.to_units`
    rounds durations (an ``int32`` array: no float copy).

    ``axes`` is ``(4,)``: gantry speed and acceleration, trolley speed and acceleration,
    used where ``tables`` is empty; else ``tables`` holds the gantry and trolley duration
    tables as ``(root0, step)`` in ``tables[0]`` / ``tables[1]`` rows and durations from
    column 2 on.
    """
    m, n = frm.shape[0], to.shape[0]
    lower = _lowers(to, travel_height, hoist_speed, hoist_acc)
    row = np.empty(n)
    seconds = np.empty((m, n) if unit == 0.0 else (0, 0))
    units = np.empty((0, 0) if unit == 0.0 else (m, n), np.int32)
    for i in range(m):
        _row(frm, i, to, lower, axes, tables, travel_height, hoist_speed, hoist_acc,
             same_spot, row)  # fmt: skip
        if unit == 0.0:
            seconds[i] = row
        else:
            round_into(row, unit, units[i])
    return seconds, units


@njit(cache=True, parallel=True)
def travel_units_into(
    frm, to, axes, tables, travel_height, hoist_speed, hoist_acc, same_spot, unit, out
):
    """:func:`travel_matrix` in whole ``unit``s (``unit > 0``), its rows shared out over
    every core and written into ``out`` (``(m, n)`` ``int32``, a view of the problem's
    matrix: no block to copy). Each entry is the same arithmetic on the same numbers as
    the serial kernel's, so the matrix is the same to the bit."""
    m, n = frm.shape[0], to.shape[0]
    lower = _lowers(to, travel_height, hoist_speed, hoist_acc)
    for i in prange(m):
        row = np.empty(n)
        _row(frm, i, to, lower, axes, tables, travel_height, hoist_speed, hoist_acc,
             same_spot, row)  # fmt: skip
        round_into(row, unit, out[i])


def prepare() -> None:
    """Compile (or load from the cache) the matrix kernels on a tiny matrix, for both
    kinds of tables (kinematic axes, swing-control duration tables), and for points
    that are read-only (an instance's own arrays are: numba compiles those apart, and
    loading them inside a re-plan's first second took 0.06 s of it)."""
    writable = np.array([[0.0, 0.0, 1.0], [5.0, 2.0, 3.0]])
    frozen = writable.copy()
    frozen.flags.writeable = False
    axes = np.array([1.0, 0.5, 1.0, 0.5])
    for tables in (np.zeros((0, 3)), np.array([[0.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]])):
        for points in (writable, frozen):
            for unit in (0.0, 0.1):
                travel_matrix(points, points, axes, tables, 10.0, 1.0, 0.5, 1e-3, unit)
            out = np.zeros((3, 3), np.int32)
            travel_units_into(points, points, axes, tables, 10.0, 1.0, 0.5, 1e-3, 0.1, out[1:, 1:])
