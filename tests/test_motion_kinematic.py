"""The kinematic travel-time model: trapezoid/triangle axes, L > XY > D moves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from yardopt.motion import KinematicModel, axis_time, empty_matrix

speeds = st.floats(0.1, 5.0)
accels = st.floats(0.05, 2.0)
distances = st.floats(0.0, 1000.0)


def test_axis_time_by_hand():
    # v = 2, a = 0.5: full speed after 8 m; 20 m take 20/2 + 2/0.5 = 14 s
    assert axis_time(20.0, 2.0, 0.5) == pytest.approx(14.0)
    # 2 m is a triangle: 2 sqrt(2 / 0.5) = 4 s
    assert axis_time(2.0, 2.0, 0.5) == pytest.approx(4.0)
    assert axis_time(-20.0, 2.0, 0.5) == pytest.approx(14.0)


@given(d=distances, v=speeds, a=accels)
def test_axis_time_bounds(d, v, a):
    t = float(axis_time(d, v, a))
    assert t >= d / v - 1e-9  # never faster than top speed all the way
    assert t >= 2 * math.sqrt(d / a) - 1e-9 or d >= v * v / a  # nor than the triangle
    assert t == pytest.approx(float(axis_time(d, v, a)))


@given(d1=distances, d2=distances, v=speeds, a=accels)
def test_axis_time_is_monotone(d1, d2, v, a):
    lo, hi = sorted((d1, d2))
    assert axis_time(lo, v, a) <= axis_time(hi, v, a) + 1e-12


@given(v=speeds, a=accels)
def test_axis_time_is_continuous_at_the_switch(v, a):
    full = v * v / a
    assert axis_time(full * (1 - 1e-9), v, a) == pytest.approx(axis_time(full, v, a), rel=1e-6)


def test_move_time_by_hand(ten_moves):
    crane = ten_moves.cranes[0]
    model = KinematicModel()
    # start (0, 12, 8) -> lane L1 x 20 (20, 20, 4): no lift, XY max(14, 10), lower 4 m = 6 s
    t = model.duration(crane, np.array([0.0, 12, 8]), np.array([20.0, 20, 4]), loaded=False)
    assert float(t) == pytest.approx(20.0)
    # same spot, different height: hoist straight, 1.5 m empty = 2 sqrt(1.5 / 0.5)
    t = model.duration(crane, np.array([5.0, 5, 2]), np.array([5.0, 5, 3.5]), loaded=False)
    assert float(t) == pytest.approx(2 * math.sqrt(3.0))


def test_matrix_matches_pairwise_calls(ten_moves):
    crane, model = ten_moves.cranes[0], KinematicModel()
    m = empty_matrix(model, crane, ten_moves.drops, ten_moves.picks)
    assert m.shape == (10, 10)
    for i in range(10):
        for j in range(10):
            one = model.duration(crane, ten_moves.drops[i], ten_moves.picks[j], loaded=False)
            assert m[i, j] == pytest.approx(float(one))
    assert not np.allclose(m, m.T)  # asymmetric: lift and lower heights differ
