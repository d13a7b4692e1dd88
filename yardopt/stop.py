"""Composable stopping criteria (after PyVRP's ``pyvrp.stop``).

A criterion is started once, when :func:`yardopt.solve` is called (so the clock counts
everything: matrices, bounds, search, evaluation), and then asked whether to stop with
the best cost so far and the number of iterations the solver has done. What an
iteration is depends on the solver (a colony's round of ants, a late-acceptance step,
a solution found by OR-Tools or CP-SAT); each solver's docstring says. Combine
criteria with ``|``: the search stops when any of them says so.

A :class:`Deadline` is a fixed time on a clock: :meth:`yardopt.solver.SolveContext.share`
hands them out on the solve's own clock, so the parts of one search (a hint, then a
model) share the call's time limit instead of starting limits of their own.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from yardopt.errors import InvalidArgument


class StoppingCriterion(Protocol):
    """Decides when a search ends."""

    def start(self, at: float | None = None) -> None:
        """Reset the clock and counters; called once when the solve begins (``at``: the
        ``time.perf_counter()`` the clock started at, if earlier, e.g. before reading)."""

    def __call__(self, best: Any, iterations: int) -> bool:
        """Whether to stop, given the best cost so far (a number or a tuple of levels,
        compared as such) and the iterations done so far."""

    def time_left(self) -> float | None:
        """Seconds left, or ``None`` if this criterion sets no time limit."""

    def iterations_left(self, iterations: int) -> int | None:
        """Iterations left after ``iterations``, or ``None`` if unlimited."""

    @property
    def reason(self) -> str:
        """Name of the reason this criterion stops for."""


class _Combinable:
    reason = "completed"

    def __or__(self, other: StoppingCriterion) -> AnyOf:
        return AnyOf(self, other)  # type: ignore[arg-type]

    def time_left(self) -> float | None:
        return None

    def iterations_left(self, iterations: int) -> int | None:
        return None


class MaxRuntime(_Combinable):
    """Stop after ``seconds`` of wall time from :meth:`start`."""

    reason = "time_limit"

    def __init__(self, seconds: float) -> None:
        if isinstance(seconds, bool) or not isinstance(seconds, int | float):
            raise InvalidArgument(f"time limit must be a number of seconds, got {seconds!r}")
        if not seconds >= 0 or not math.isfinite(seconds):
            raise InvalidArgument(f"time limit must be a finite number >= 0, got {seconds!r}")
        self.seconds = float(seconds)
        self._started = time.perf_counter()

    def start(self, at: float | None = None) -> None:
        self._started = time.perf_counter() if at is None else at

    def __call__(self, best: Any, iterations: int) -> bool:
        return self.time_left() <= 0

    def time_left(self) -> float:
        return self.seconds - (time.perf_counter() - self._started)


class Deadline(_Combinable):
    """Stop once ``clock()`` reaches ``at`` (``time.perf_counter`` by default).

    Fixed when made: :meth:`start` does not move it, so a share of a solve's time
    handed to a part of the search ends when the share does, whoever starts it.
    """

    reason = "time_limit"

    def __init__(self, at: float, clock: Callable[[], float] = time.perf_counter) -> None:
        if isinstance(at, bool) or not isinstance(at, int | float) or not math.isfinite(at):
            raise InvalidArgument(f"a deadline must be a finite time, got {at!r}")
        self.at = float(at)
        self.clock = clock

    def start(self, at: float | None = None) -> None:
        pass

    def __call__(self, best: Any, iterations: int) -> bool:
        return self.time_left() <= 0

    def time_left(self) -> float:
        return self.at - self.clock()


class MaxIterations(_Combinable):
    """Stop once the solver has done ``iterations`` iterations."""

    reason = "iterations"

    def __init__(self, iterations: int) -> None:
        if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 0:
            raise InvalidArgument(f"iterations must be a whole number >= 0, got {iterations!r}")
        self.iterations = iterations

    def start(self, at: float | None = None) -> None:
        pass

    def __call__(self, best: Any, iterations: int) -> bool:
        return iterations >= self.iterations

    def iterations_left(self, iterations: int) -> int:
        return max(0, self.iterations - iterations)


class NoImprovement(_Combinable):
    """Stop after ``iterations`` iterations without a better best cost."""

    reason = "no_improvement"

    def __init__(self, iterations: int) -> None:
        if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 1:
            raise InvalidArgument(f"iterations must be a whole number >= 1, got {iterations!r}")
        self.iterations = iterations
        self._best: Any = None
        self._since = 0

    def start(self, at: float | None = None) -> None:
        self._best, self._since = None, 0

    def __call__(self, best: Any, iterations: int) -> bool:
        if self._best is None or (best is not None and best < self._best):
            self._best, self._since = best, iterations
        return iterations - self._since >= self.iterations

    def iterations_left(self, iterations: int) -> int:
        return max(0, self.iterations - (iterations - self._since))


class AnyOf(_Combinable):
    """Stop when any of the criteria says so; ``reason`` names the one that did."""

    def __init__(self, *criteria: StoppingCriterion) -> None:
        self.criteria: Sequence[StoppingCriterion] = criteria
        self.reason = "completed"

    def start(self, at: float | None = None) -> None:
        for criterion in self.criteria:
            criterion.start(at)

    def __call__(self, best: Any, iterations: int) -> bool:
        stop = False
        for criterion in self.criteria:
            # every criterion sees every call (no-improvement counts need it)
            if criterion(best, iterations) and not stop:
                self.reason = criterion.reason
                stop = True
        return stop

    def time_left(self) -> float | None:
        left = [t for c in self.criteria if (t := c.time_left()) is not None]
        return min(left) if left else None

    def iterations_left(self, iterations: int) -> int | None:
        left = [n for c in self.criteria if (n := c.iterations_left(iterations)) is not None]
        return min(left) if left else None


def make_stop(
    time_limit: float | None = None,
    max_iterations: int | None = None,
    no_improvement: int | None = None,
) -> AnyOf:
    """The criterion for the usual keyword arguments; unbounded parts are left out."""
    parts: list[StoppingCriterion] = []
    if time_limit is not None:
        parts.append(MaxRuntime(time_limit))
    if max_iterations is not None:
        parts.append(MaxIterations(max_iterations))
    if no_improvement is not None:
        parts.append(NoImprovement(no_improvement))
    return AnyOf(*parts)


__all__ = [
    "AnyOf",
    "Deadline",
    "MaxIterations",
    "MaxRuntime",
    "NoImprovement",
    "StoppingCriterion",
    "make_stop",
]
