"""A sweep of runs kept on disk as it goes, and the Ctrl-C that ends it.

:class:`RunFile` is a CSV table that grows a line a finished run, so a sweep killed at
any point leaves the runs it finished and a later one resumes from them;
:class:`Interrupts` sees every Ctrl-C, also the ones a solve catches for itself;
:func:`sigint_deferred` holds Ctrl-C off while a run is recorded.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write
from yardopt.io.cells import neutral_frame, restored_frame


class RunFile:
    """A table of runs on disk: a header, then one line a finished run, appended as it
    ends; its last column (``complete``, True) is the one a line cut short lacks.

    Appending, not rewriting: a sweep of 100 000 days would rewrite a file of a
    hundred megabytes after every run. Each line goes out in one write and is flushed
    to disk (``fsync``) with Ctrl-C held off, so a kill leaves whole lines; a power cut
    may leave the last one short, and :meth:`read` drops it (it lacks the ``complete``
    column, or its line end) and rewrites the file without it, atomically.
    """

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = path
        self.columns = list(columns)
        self.header = ",".join(columns) + "\n"

    def read(self) -> pd.DataFrame:
        """The finished runs in the file; a missing file is made now with its header
        only, so a folder that cannot be written is found before the first run."""
        path = self.path
        if path.exists() and not path.is_file():
            raise ModelError("", "is not a file (a folder?): name the runs CSV", str(path))
        if not path.exists() or path.stat().st_size == 0:
            atomic_write(path, self.header)
            return pd.DataFrame(columns=self.columns)
        data = path.read_bytes()
        if not data.startswith(self.header.encode()):
            raise ModelError("", "is not a runs file of yardopt simulate (its columns differ):"
                             " name another --out, or move it away", str(path))  # fmt: skip
        if not data.endswith(b"\n"):  # a last line cut short: no run of it was kept
            data = data[: data.rindex(b"\n") + 1]
            atomic_write(path, data)
        try:
            frame = pd.read_csv(io.BytesIO(data), dtype={"policy": str, "options": str,
                                                          "trains": str})  # fmt: skip
        except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as err:
            text = f"cannot resume from it: {err}".splitlines()[0]
            raise ModelError("", text, str(path)) from None
        frame = restored_frame(frame)
        whole = frame[frame[self.columns[-1]].astype(str) == "True"]
        return whole.reset_index(drop=True)

    def append(self, row: dict[str, Any]) -> None:
        """One finished run, as a whole line at the file's end, on disk when this
        returns."""
        # the instance's name and the options are the user's texts: inert in a
        # spreadsheet, read back as they were (yardopt.io.cells)
        line = neutral_frame(pd.DataFrame([row], columns=self.columns)).to_csv(
            header=False, index=False, lineterminator="\n"
        )
        data = line.encode("utf-8")
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        try:
            while data:
                data = data[os.write(fd, data) :]
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def sigint_deferred() -> Iterator[None]:
    """Ctrl-C held off until the block is done (then raised), so a run is recorded
    whole or not at all."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pressed: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: pressed.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pressed:
        raise KeyboardInterrupt


class Interrupts:
    """Whether Ctrl-C was pressed since the last look, wherever it landed.

    A solve catches the first Ctrl-C itself and returns its best so far, and one that
    lands after its search (while the plan is checked) shows in no result at all: three
    Ctrl-Cs could go by unseen, each in another re-plan. The interpreter writes every
    caught signal's number to its wake-up file descriptor whichever handler is set, so
    a pipe there sees them all (what it reads is passed on to a descriptor set before,
    an event loop's).

    A process started with Ctrl-C ignored (a shell script's background job: ``cmd &``)
    would lose every Ctrl-C that comes between two solves, which catch it whatever the
    process inherited: inside, Ctrl-C raises ``KeyboardInterrupt`` there too.
    """

    def __enter__(self) -> Interrupts:
        self._read, self._write, self._previous = -1, -1, -1
        self._disposition: Any = None
        if threading.current_thread() is not threading.main_thread():
            return self
        if signal.getsignal(signal.SIGINT) in (signal.SIG_IGN, signal.SIG_DFL, None):
            self._disposition = signal.signal(signal.SIGINT, signal.default_int_handler)
        read, write = os.pipe()
        try:
            os.set_blocking(read, False)
            os.set_blocking(write, False)
            self._previous = signal.set_wakeup_fd(write, warn_on_full_buffer=False)
        except (OSError, ValueError):  # no wake-up descriptor here: results alone tell
            os.close(read)
            os.close(write)
            return self
        self._read, self._write = read, write
        return self

    def pending(self) -> bool:
        """Whether a Ctrl-C came since the last call."""
        if self._read < 0:
            return False
        seen = b""
        with contextlib.suppress(BlockingIOError):
            while chunk := os.read(self._read, 512):
                seen += chunk
        if seen and self._previous >= 0:
            with contextlib.suppress(OSError):
                os.write(self._previous, seen)
        return signal.SIGINT in seen

    def __exit__(self, *exc: object) -> None:
        if self._disposition is not None:
            signal.signal(signal.SIGINT, self._disposition)
        if self._read < 0:
            return
        self.pending()
        signal.set_wakeup_fd(self._previous)
        os.close(self._read)
        os.close(self._write)


__all__ = ["Interrupts", "RunFile", "sigint_deferred"]
