"""The non-linear pendulum: exact cases, the two Lagrange forms, hoisting, and every
swing promise of every profile family checked by integration."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from yardopt.motion.compare import SWING_TOLERANCE, compare_profiles
from yardopt.motion.pendulum import Hoisting, simulate, simulate_force, swing_amplitude
from yardopt.motion.profiles import (
    FAMILIES,
    PROMISES,
    G,
    Profile,
    fastest_profile,
    pendulum_period,
    trapezoid_profile,
)


def _constant(a: float, seconds: float) -> Profile:
    return Profile(np.array([0.0, seconds]), np.array([a]))


@pytest.mark.parametrize("a", [0.1, 0.5, 2.0])
def test_constant_acceleration_swings_to_twice_the_equilibrium(a):
    # in the accelerating frame gravity tilts by atan(a/g): the load swings from 0 to
    # twice that, exactly, also for large angles
    run = simulate(_constant(a, 30.0), 8.0, settle=0.0)
    assert run.attrs["peak"] == pytest.approx(2 * np.arctan(a / G), rel=1e-5)


def test_small_swing_period():
    run = simulate(_constant(0.0, 1.0), 10.0, theta0=np.radians(0.5), settle=20.0)
    t, th = run["t"].to_numpy(), run["theta"].to_numpy()
    crossings = t[1:][np.diff(np.sign(th)) != 0]
    assert np.diff(crossings).mean() * 2 == pytest.approx(float(pendulum_period(10.0)), rel=1e-4)


def test_residual_after_a_ramp_matches_the_closed_form():
    # residual swing 2 atan(a/g) |sin(pi t_a / T)| after a ramp of t_a (domain brief)
    length, a = 12.0, 0.3
    period = float(pendulum_period(length))
    for share in (0.25, 0.5, 1.0, 1.5):
        run = simulate(_constant(a, share * period), length)
        expected = 2 * np.arctan(a / G) * abs(np.sin(np.pi * share))
        assert run.attrs["residual"] == pytest.approx(expected, abs=2e-4)


def test_force_driven_form_agrees_with_the_prescribed_form():
    length, big, small = 9.0, 30e3, 25e3
    profile = trapezoid_profile(5.0, 4.0, 0.4, "t")
    run = simulate(profile, length, samples_per_period=2000, settle=3.0)
    t = run["t"].to_numpy()
    th, om = run["theta"].to_numpy(), run["omega"].to_numpy()
    acc = run["a"].to_numpy()
    thdd = -(acc * np.cos(th) + G * np.sin(th)) / length
    needed = (big + small) * acc + small * length * (thdd * np.cos(th) - om**2 * np.sin(th))

    def force(ti: float) -> float:
        return float(np.interp(ti, t, needed))

    forced = simulate_force(
        force,
        trolley_mass=big,
        payload_mass=small,
        cable_length=length,
        t_end=float(t[-1]),
        knots=profile.times,
    )
    assert np.interp(forced["t"], t, run["x"]) == pytest.approx(forced["x"], abs=2e-3)
    assert np.interp(forced["t"], t, th) == pytest.approx(forced["theta"], abs=2e-4)


def test_slow_hoisting_keeps_the_adiabatic_invariant():
    # a slowly shortened pendulum keeps E / omega: amplitude grows as l^(-3/4)
    hoist = trapezoid_profile(20.0, 160.0, 0.0003, "hoist")
    cable = Hoisting(10.0, hoist, direction=-1)
    end_length = cable(hoist.duration)[0]
    still = _constant(0.0, hoist.duration)
    run = simulate(still, cable, theta0=np.radians(1.0), settle=0.0)
    last = run.iloc[-1]
    amplitude = swing_amplitude(last.theta, last.omega, end_length)
    assert amplitude == pytest.approx(np.radians(1.0) * (end_length / 10.0) ** -0.75, rel=0.03)


def test_swing_amplitude_from_energy():
    assert swing_amplitude(0.1, 0.0, 5.0) == pytest.approx(0.1)
    # through the bottom at rate w: 1 - cos(amp) = l w^2 / (2 g)
    w = 0.2
    assert swing_amplitude(0.0, w, 5.0) == pytest.approx(np.arccos(1 - 5.0 * w**2 / (2 * G)))


@settings(max_examples=12, deadline=None)
@given(
    d=st.floats(0.1, 800.0),
    cable=st.floats(2.0, 100.0),
    v=st.floats(0.8, 2.5),
    a=st.floats(0.08, 0.6),
    th=st.floats(0.3, 3.0),
    res=st.floats(0.2, 1.0),
)
def test_every_promise_holds_in_the_non_linear_simulation(d, cable, v, a, th, res):
    """Peak <= swing limit and residual <= residual limit, to SWING_TOLERANCE rad."""
    table, _, _ = compare_profiles(d, v, a, cable, th, res)
    for family in FAMILIES:
        row = table.loc[family]
        peak_ok, residual_ok = PROMISES[family]
        if peak_ok:
            assert np.radians(row.peak_swing) <= np.radians(th) + SWING_TOLERANCE, family
        if residual_ok:
            assert np.radians(row.residual_swing) <= np.radians(res) + SWING_TOLERANCE, family
        assert row.ok


def test_the_plain_trapezoid_breaks_the_limit_the_others_keep():
    table, _, _ = compare_profiles(30.0, 1.67, 0.3, 12.0, 0.5, 0.5)
    assert table.loc["trapezoid", "peak_swing"] > 0.5
    assert (table.loc[["swing_limited", "period_matched", "zv", "zvd"], "peak_swing"] <= 0.5).all()
    assert (table["overhead"].iloc[1:] > 0).all()


@pytest.mark.parametrize("family", FAMILIES)
def test_gantry_direction_uses_the_same_model(family):
    # the gantry is the same pendulum in the other plane: same profile, same swing
    p = fastest_profile(family, 120.0, 1.92, 0.1, 7.3, np.radians(1.0))
    assert simulate(p, 7.3).attrs["peak"] <= np.radians(1.0) + SWING_TOLERANCE or family == (
        "trapezoid"
    )
