"""Composable stopping criteria (after PyVRP's ``pyvrp.stop``).

A criterion is started once when the search begins and then asked after
every iteration whether to stop. Combine criteria with ``|``: the search
stops when any of them says so.
"""

from __future__ import annotations

import math
import time
from typing import Protocol


class StoppingCriterion(Protocol):
    """Decides when a search ends."""

    def start(self) -> None:
        """Reset the clock and counters; called once when the search begins."""

    def __call__(self, best: float) -> bool:
        """Whether to stop, given the best cost so far (called once per iteration)."""

    def time_left(self) -> float | None:
        """Seconds left, or ``None`` if this criterion sets no time limit."""

    @property
    def reason(self) -> str:
        """Name of the reason this criterion stops for."""


class _Combinable:
    def __or__(self, other: StoppingCriterion) -> AnyOf:
        return AnyOf(self, other)  # type: ignore[arg-type]

    def time_left(self) -> float | None:
        return None


class MaxRuntime(_Combinable):
    """Stop after ``seconds`` of wall time."""

    reason = "time_limit"

    def __init__(self, seconds: float) -> None:
        if not seconds >= 0:
            raise ValueError(f"time limit must be >= 0, got {seconds!r}")
        self.seconds = float(seconds)
        self._started = time.perf_counter()

    def start(self) -> None:
        self._started = time.perf_counter()

    def __call__(self, best: float) -> bool:
        return self.time_left() <= 0  # type: ignore[operator]

    def time_left(self) -> float | None:
        return self.seconds - (time.perf_counter() - self._started)


class MaxIterations(_Combinable):
    """Stop after ``iterations`` iterations."""

    reason = "iterations"

    def __init__(self, iterations: int) -> None:
        if iterations < 0:
            raise ValueError(f"iterations must be >= 0, got {iterations!r}")
        self.iterations = int(iterations)
        self._done = 0

    def start(self) -> None:
        self._done = 0

    def __call__(self, best: float) -> bool:
        self._done += 1
        return self._done > self.iterations

    @property
    def exhausted(self) -> bool:
        return self._done >= self.iterations


class NoImprovement(_Combinable):
    """Stop after ``iterations`` consecutive iterations without a better cost."""

    reason = "no_improvement"

    def __init__(self, iterations: int) -> None:
        if iterations < 1:
            raise ValueError(f"iterations must be >= 1, got {iterations!r}")
        self.iterations = int(iterations)
        self._best = math.inf
        self._stale = 0

    def start(self) -> None:
        self._best, self._stale = math.inf, 0

    def __call__(self, best: float) -> bool:
        if best < self._best:
            self._best, self._stale = best, 0
        else:
            self._stale += 1
        return self._stale >= self.iterations


class AnyOf(_Combinable):
    """Stop when any of the criteria says so; ``reason`` names the one that did."""

    def __init__(self, *criteria: StoppingCriterion) -> None:
        self.criteria = criteria
        self.reason = "completed"

    def start(self) -> None:
        for criterion in self.criteria:
            criterion.start()

    def __call__(self, best: float) -> bool:
        for criterion in self.criteria:
            if criterion(best):
                self.reason = criterion.reason
                return True
        return False

    def time_left(self) -> float | None:
        left = [t for c in self.criteria if (t := c.time_left()) is not None]
        return min(left) if left else None


def make_stop(
    time_limit: float | None = None,
    max_iterations: int | None = None,
    no_improvement: int | None = None,
) -> StoppingCriterion:
    """The criterion for the usual keyword arguments; unbounded parts are left out."""
    parts: list[StoppingCriterion] = []
    if time_limit is not None:
        parts.append(MaxRuntime(time_limit))
    if max_iterations is not None:
        parts.append(MaxIterations(max_iterations))
    if no_improvement is not None:
        parts.append(NoImprovement(no_improvement))
    return AnyOf(*parts)
