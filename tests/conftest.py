"""Shared fixtures: paths to shipped instances, test data and ../shared."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
INSTANCES = ROOT / "instances"
SHARED = ROOT.parent / "shared"

# CI machines are shared and slow: judge properties, not speed
settings.register_profile(
    "ci", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None, max_examples=40)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def ten_moves():
    import yardopt

    return yardopt.read_instance(INSTANCES / "ten_moves.yaml")


@pytest.fixture(scope="session")
def prncs_55():
    import yardopt

    return yardopt.read_instance(INSTANCES / "prncs_55.yaml")


@pytest.fixture(scope="session")
def mixed_150():
    import yardopt

    return yardopt.read_instance(INSTANCES / "mixed_150.yaml")


@pytest.fixture(scope="session")
def small():
    import yardopt

    return yardopt.read_instance(DATA / "small.yaml")


class SigintAt:
    """A stopping criterion that presses Ctrl-C (sends SIGINT to this process) once the
    solver has done ``iterations`` iterations, and otherwise never stops the search."""

    reason = "completed"

    def __init__(self, iterations: int = 0, seconds: float | None = None) -> None:
        self.iterations = iterations
        self.seconds = seconds
        self.sent = False

    def start(self, at=None) -> None:
        import time

        self._started = time.perf_counter() if at is None else at

    def __call__(self, best, iterations):
        import os
        import signal
        import time

        due = iterations >= self.iterations
        if self.seconds is not None:
            due = due and time.perf_counter() - self._started >= self.seconds
        if due and not self.sent:
            self.sent = True
            os.kill(os.getpid(), signal.SIGINT)
        return False

    def time_left(self):
        return None

    def iterations_left(self, iterations):
        return None

    def __or__(self, other):
        from yardopt.stop import AnyOf

        return AnyOf(self, other)


@pytest.fixture(scope="session")
def prncs_2rmg():
    import yardopt

    return yardopt.read_instance(INSTANCES / "prncs_55_2rmg.yaml")


@pytest.fixture(scope="session")
def late_day():
    """A generated day, one crane, whose train leaves 30 s after its last box can be
    worked: some of its moves must end late."""
    import dataclasses

    from yardopt.generate import day

    instance = day(1, 4, 6, 1, 4.0, tracks=1, seed=0)
    first = instance.terminal.trains[0]
    ready = max(instance.window(i)[0] for i in range(instance.n_moves)
                if instance.train_of(i) == first.id)  # fmt: skip
    train = dataclasses.replace(first, departure=ready + 30)
    terminal = dataclasses.replace(instance.terminal, trains=(train,))
    return dataclasses.replace(instance, terminal=terminal)
