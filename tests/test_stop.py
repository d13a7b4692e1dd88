"""Stopping criteria compose and report why they stopped."""

from __future__ import annotations

import time

import pytest

from solvers.stop import MaxIterations, MaxRuntime, NoImprovement, make_stop


def test_max_iterations():
    stop = MaxIterations(3)
    stop.start()
    assert [stop(1.0) for _ in range(4)] == [False, False, False, True]


def test_no_improvement_counts_stale_iterations():
    stop = NoImprovement(2)
    stop.start()
    assert [stop(c) for c in (5, 4, 4, 3, 3, 3)] == [False, False, False, False, False, True]


def test_max_runtime_and_time_left():
    stop = MaxRuntime(0.05)
    stop.start()
    assert not stop(1.0) and 0 < stop.time_left() <= 0.05
    time.sleep(0.06)
    assert stop(1.0)


def test_any_of_names_the_reason():
    stop = MaxRuntime(100) | MaxIterations(1)
    stop.start()
    assert not stop(1.0)
    assert stop(1.0) and stop.reason == "iterations"
    assert stop.time_left() == pytest.approx(100, abs=1)


def test_make_stop_without_limits_never_stops():
    stop = make_stop()
    stop.start()
    assert not any(stop(1.0) for _ in range(100)) and stop.time_left() is None


@pytest.mark.parametrize(
    "bad", [lambda: MaxRuntime(-1), lambda: MaxIterations(-1), lambda: NoImprovement(0)]
)
def test_bad_limits(bad):
    with pytest.raises(ValueError):
        bad()
