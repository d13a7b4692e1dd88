"""Stopping criteria compose and report why they stopped."""

from __future__ import annotations

import time

import pytest

from yardopt import InvalidArgument
from yardopt.stop import Deadline, MaxIterations, MaxRuntime, NoImprovement, make_stop


def test_max_iterations():
    stop = MaxIterations(3)
    stop.start()
    # asked with the iterations done so far, before each next one
    assert [stop(1.0, done) for done in range(5)] == [False, False, False, True, True]
    assert stop.iterations_left(1) == 2


def test_no_improvement_counts_stale_iterations():
    stop = NoImprovement(2)
    stop.start()
    calls = [stop(c, i) for i, c in enumerate((5, 4, 4, 3, 3, 3))]
    assert calls == [False, False, False, False, False, True]
    # a solver that reports in chunks: 1000 steps without a better best
    chunky = NoImprovement(1000)
    chunky.start()
    assert not chunky((5,), 0) and not chunky((4,), 2000) and chunky((4,), 3000)


def test_max_runtime_and_time_left():
    stop = MaxRuntime(0.05)
    stop.start()
    assert not stop(1.0, 0) and 0 < stop.time_left() <= 0.05
    time.sleep(0.06)
    assert stop(1.0, 1)


def test_any_of_names_the_reason():
    stop = MaxRuntime(100) | MaxIterations(1)
    stop.start()
    assert not stop(1.0, 0)
    assert stop(1.0, 1) and stop.reason == "iterations"
    assert stop.time_left() == pytest.approx(100, abs=1)
    assert stop.iterations_left(0) == 1


def test_make_stop_without_limits_never_stops():
    stop = make_stop()
    stop.start()
    assert not any(stop(1.0, i) for i in range(100)) and stop.time_left() is None


@pytest.mark.parametrize(
    "bad",
    [
        lambda: MaxRuntime(-1),
        lambda: MaxRuntime("2"),
        lambda: MaxIterations(-1),
        lambda: MaxIterations(2.5),
        lambda: NoImprovement(0),
        lambda: Deadline(float("nan")),
        lambda: Deadline(float("inf")),
        lambda: Deadline(True),
        lambda: Deadline("3"),
    ],
)
def test_bad_limits(bad):
    with pytest.raises(InvalidArgument):
        bad()


class FakeClock:
    def __init__(self, now: float = 0.0) -> None:
        self.now = now

    def __call__(self) -> float:
        return self.now


def test_a_deadline_is_a_fixed_time_on_its_clock():
    clock = FakeClock(10.0)
    stop = Deadline(12.5, clock)
    stop.start()  # starting does not move it
    assert stop.time_left() == 2.5 and not stop(None, 0) and stop.reason == "time_limit"
    clock.now = 12.5
    assert stop.time_left() == 0 and stop(None, 1)
    stop.start(100.0)
    assert stop(None, 2)


def test_a_deadline_combines_with_the_other_criteria():
    clock = FakeClock()
    stop = Deadline(5.0, clock) | MaxRuntime(100) | NoImprovement(3)
    stop.start()
    assert stop.time_left() == 5.0  # the nearest limit
    assert not stop(1.0, 0)
    clock.now = 6.0
    assert stop(1.0, 1) and stop.reason == "time_limit"
