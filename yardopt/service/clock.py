"""The day's clock: wall time mapped to seconds of the day.

A terminal's service runs on real time: the day's ``start`` (the instance's start
date-time) is second 0, so at 06:20 it is 22,800 s into a day starting at midnight.
A day without a start, and every test and the load benchmark, run on a simulated
clock: second ``day`` of the day at wall time ``wall``, running ``speed`` times as fast
as real time. The mapping is stored with the day, so a restarted service goes on from
where the day has got to, the time it was down included.
"""

from __future__ import annotations

import datetime as dt
import time
from dataclasses import dataclass


@dataclass(frozen=True)
class DayClock:
    """Seconds of the day ``day + (wall_now - wall) * speed``."""

    wall: float
    day: float
    speed: float = 1.0

    @classmethod
    def real(cls, start: dt.datetime) -> DayClock:
        """Real time from the day's ``start``."""
        return cls(wall=start.timestamp(), day=0.0, speed=1.0)

    @classmethod
    def simulated(cls, day: float, speed: float) -> DayClock:
        """Second ``day`` now, running ``speed`` times as fast as real time."""
        return cls(wall=time.time(), day=day, speed=speed)

    def now(self, wall: float | None = None) -> float:
        """The day's seconds at ``wall`` (default: now)."""
        wall = time.time() if wall is None else wall
        return self.day + (wall - self.wall) * self.speed

    def wall_of(self, seconds: float) -> float:
        """The wall time (Unix seconds) at which the day reaches ``seconds``."""
        return self.wall + (seconds - self.day) / self.speed


__all__ = ["DayClock"]
