"""Progress on stderr while a solver searches: a steady display on a terminal (elapsed,
remaining, best, bound and gap, refreshed twice a second by tqdm), or a best-so-far
line every few seconds where stderr is a file or a pipe (logs stay readable).

A :class:`ProgressDisplay` is a solver callback (:class:`yardopt.solver.Progress`)
and a context manager::

    with ProgressDisplay() as show:
        yardopt.solve(instance, "fleet", time_limit=30, callbacks=[show])
"""

from __future__ import annotations

import shutil
import sys
import threading
import time
from typing import IO, Any

from tqdm import tqdm

from yardopt.objectives import gap_text, lexicographic_gap
from yardopt.solver import Progress


def _costs(cost: Any, unit: str) -> str:
    """Level by level, the unit once: ``0 | 15,773 | 18,441 s``."""
    return " | ".join(f"{v:,.0f}" for v in cost) + (f" {unit}" if unit else "")


def _standing(p: Progress, with_bound: bool) -> str:
    """``best 0 | 15,773 s  [bound 0 | 2,420 s]  gap 530.19 %``."""
    text = f"best {_costs(p.best, p.time_unit)}"
    if p.bound is not None:
        gap = lexicographic_gap(p.best, p.bound)
        text += f"  bound {_costs(p.bound, p.time_unit)}" if with_bound else ""
        text += "" if gap is None else f"  gap {gap_text(gap)}"
    return text


class ProgressDisplay:
    """Show a solve's progress on ``stream`` (stderr).

    Parameters
    ----------
    stream
        Where to write; a terminal gets the live display, anything else a line per
        ``every`` seconds (and one at the end).
    every
        Seconds between lines when ``stream`` is not a terminal.
    live
        Force the live display on or off (default: whether ``stream`` is a terminal).
    """

    def __init__(
        self, stream: IO[str] | None = None, *, every: float = 5.0, live: bool | None = None
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.every = every
        isatty = getattr(self.stream, "isatty", None)
        self.live = live if live is not None else bool(isatty and isatty())
        self.last: Progress | None = None
        self._shown: Progress | None = None
        self._printed = -float("inf")
        self._bar: Any = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._ticker: threading.Thread | None = None
        self._heard = time.perf_counter()

    # the callback -------------------------------------------------------------
    def __call__(self, progress: Progress) -> None:
        with self._lock:
            self.last, self._heard = progress, time.perf_counter()
            if self.live:
                self._refresh()
            elif time.perf_counter() - self._printed >= self.every:
                self._line(progress)

    def _clock(self, p: Progress) -> float:
        """The solve's own clock now (its time at ``p``, and what has passed since)."""
        return p.time + (time.perf_counter() - self._heard)

    def _line(self, p: Progress, *, now: bool = False) -> None:
        self._printed, self._shown = time.perf_counter(), p
        shown = self._clock(p) if now else p.time
        text = f"[{p.solver}] {shown:7.1f} s  iteration {p.iteration:>8}  {_standing(p, True)}"
        self.stream.write(text + "\n")
        self.stream.flush()

    def _refresh(self) -> None:
        p = self.last
        if self._bar is None:
            total = None if p is None or p.time_limit is None else round(p.time_limit, 1)
            self._bar = tqdm(
                total=total,
                file=self.stream,
                unit="s",
                leave=True,
                # the terminal's width (a terminal that reports none: 100 columns)
                ncols=shutil.get_terminal_size((100, 20)).columns,
                # block characters only where the terminal can show them (a C locale
                # cannot, and tqdm then goes silent)
                ascii=not str(getattr(self.stream, "encoding", "") or "").lower().startswith("utf"),
                bar_format="{desc} {percentage:3.0f}%|{bar:20}| {elapsed}<{remaining} {postfix}"
                if total
                else "{desc} {elapsed} {postfix}",
            )
        if p is None:
            return
        bar = self._bar
        bar.set_description_str(f"[{p.solver}]", refresh=False)
        elapsed = self._clock(p)
        if bar.total:
            bar.n = min(round(elapsed, 1), bar.total)
        bar.set_postfix_str(_standing(p, False), refresh=False)
        bar.refresh()

    # the steady part ------------------------------------------------------------
    def _tick(self) -> None:
        # steady: the live line's clock moves, and a log gets a line every `every` s
        # even while the search finds nothing better
        beat = 0.5 if self.live else min(0.5, self.every)
        while not self._stop.wait(beat):
            with self._lock:
                if self.last is None:
                    continue
                if self.live:
                    self._refresh()
                elif time.perf_counter() - self._printed >= self.every:
                    self._line(self.last, now=True)

    def __enter__(self) -> ProgressDisplay:
        self._heard = time.perf_counter()
        self._ticker = threading.Thread(target=self._tick, daemon=True)
        self._ticker.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        if self._ticker is not None:
            self._ticker.join()
        with self._lock:
            if self._bar is not None:
                self._bar.close()
            elif not self.live and self.last is not None and self._shown is not self.last:
                self._line(self.last, now=True)  # where it ended
