"""Profile families: exact distance, limits kept, monotone, never faster than the trapezoid."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from yardopt.motion.profiles import (
    FAMILIES,
    Profile,
    design,
    fastest_profile,
    max_swing_free_speed,
    pendulum_period,
    trapezoid_profile,
)

distances = st.floats(0.1, 800.0)
cables = st.floats(2.0, 100.0)
speeds = st.floats(0.5, 4.0)
accels = st.floats(0.05, 1.0)
limits = st.floats(0.2, 5.0).map(np.radians)


def test_seed_headline_speed():
    # 2 pi tan(0.5 deg) sqrt(g l): 1.716 m/s at l of about 100 m (our reading of the seed)
    assert round(max_swing_free_speed(99.9, 0.5), 3) == 1.716
    assert max_swing_free_speed(100.0, 0.5) == pytest.approx(1.716, abs=0.002)
    # holding the peak at theta_max takes twice the periods for the same speed
    assert max_swing_free_speed(100.0, 0.5, periods=2, peak_limited=True) == pytest.approx(
        max_swing_free_speed(100.0, 0.5), rel=1e-4
    )
    # a function of the cable and the limit, not a constant
    assert max_swing_free_speed(25.0, 0.5) == pytest.approx(1.716 / 2, rel=2e-3)


def test_period():
    assert float(pendulum_period(10.0)) == pytest.approx(6.345, abs=1e-3)


def test_trapezoid_profile_by_hand():
    p = trapezoid_profile(2.0, 3.0, 0.5, "t")
    assert p.duration == 7.0 and p.distance == pytest.approx(0.5 * 2 * 2 + 1.0 * 3)
    assert float(p.velocity(3.0)) == pytest.approx(1.0)
    assert float(p.position(100.0)) == pytest.approx(p.distance)
    assert float(p.acceleration(6.5)) == -0.5 and float(p.acceleration(7.5)) == 0.0


def test_shaping_keeps_the_distance_and_adds_the_delay():
    base = trapezoid_profile(4.0, 10.0, 0.3, "t")
    shaped = base.shaped([0.25, 0.5, 0.25], [0.0, 2.0, 4.0])
    assert shaped.distance == pytest.approx(base.distance)
    assert shaped.duration == pytest.approx(base.duration + 4.0)
    assert shaped.peak_acceleration <= base.peak_acceleration + 1e-12


def test_bad_profiles():
    with pytest.raises(ValueError):
        Profile(np.array([0.0, 1.0]), np.array([1.0, 2.0]))
    with pytest.raises(ValueError):
        design("teleport", 1.0, 1, 1, 1, 0.1)


@given(d=distances, v=speeds, a=accels, cable=cables, th=limits)
def test_every_family_reaches_exactly_d_and_stops_within_limits(d, v, a, cable, th):
    for family in FAMILIES:
        p = fastest_profile(family, d, v, a, cable, th)
        assert p.distance == pytest.approx(d, rel=1e-9, abs=1e-9)
        assert abs(p.final_velocity) < 1e-9
        assert p.peak_speed <= v * (1 + 1e-9)
        assert p.peak_acceleration <= a * (1 + 1e-9)
        assert np.diff(p.position(np.linspace(0, p.duration, 400))).min() >= -1e-9


@given(d1=distances, d2=distances, v=speeds, a=accels, cable=cables, th=limits)
def test_durations_are_monotone_in_distance(d1, d2, v, a, cable, th):
    lo, hi = sorted((d1, d2))
    for family in FAMILIES:
        times = design(family, np.array([lo, hi]), v, a, cable, th).duration
        assert times[0] <= times[1] + 1e-9, family


@given(d=distances, v=speeds, a=accels, cable=cables, th=limits)
def test_trapezoid_is_never_slower(d, v, a, cable, th):
    plain = float(design("trapezoid", d, v, a, cable, th).duration)
    for family in FAMILIES[1:]:
        assert plain <= float(design(family, d, v, a, cable, th).duration) + 1e-9


def test_design_is_vectorised():
    d = np.linspace(0, 300, 12).reshape(3, 4)
    for family in FAMILIES:
        plan = design(family, d, 1.67, 0.3, 10.0, np.radians(1))
        assert plan.duration.shape == (3, 4) and plan.duration[0, 0] == 0
        one = design(family, np.array([d[2, 1]]), 1.67, 0.3, 10.0, np.radians(1))
        assert plan.duration[2, 1] == pytest.approx(one.duration[0])
