"""A sweep of runs kept on disk as it goes, where its runs run, and the Ctrl-C that
ends it.

:class:`RunFile` is a CSV table that grows a line a finished run, so a sweep killed at
any point leaves the runs it finished and a later one resumes from them;
:class:`Workers` runs a sweep's tasks on a Dask cluster or on processes of this machine
and gives their results back as they finish (``yardopt bench`` and ``yardopt
simulate`` share it); :class:`Interrupts` sees every Ctrl-C, also the ones a solve
catches for itself; :func:`sigint_deferred` holds Ctrl-C off while a run is recorded.
"""

from __future__ import annotations

import contextlib
import io
import logging
import multiprocessing
import os
import queue
import signal
import threading
import time
import uuid
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from types import TracebackType
from typing import Any, TypeVar

import pandas as pd

from yardopt.errors import InvalidArgument, ModelError, UnsupportedProblem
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


#: The environment variable that names a Dask scheduler when no address is given.
SCHEDULER_VARIABLE = "YARDOPT_DASK_SCHEDULER"
#: How often a task that raised, or whose worker died under it, is run again.
RETRIES = 2
#: A task's progress lines go back to the sweep at most this often (seconds).
TELL_EVERY = 1.0

Item = TypeVar("Item")
Out = TypeVar("Out")


def scheduler(address: str | None) -> str | None:
    """The Dask scheduler a sweep goes to: ``address``, else the one
    :data:`SCHEDULER_VARIABLE` names, else none (this machine)."""
    return address or os.environ.get(SCHEDULER_VARIABLE) or None


class Workers:
    """Where a sweep's tasks run, and their results as each finishes.

    A task is a top-level function of one picklable argument, so that it can go to
    another process. On a Dask cluster each task is one of the cluster's tasks: one
    that raises is run again up to ``retries`` times, and one whose worker died under
    it is run again on another (up to the scheduler's
    ``distributed.scheduler.allowed-failures``). On processes of this machine a task
    that raises is run again as well, and a pool one of whose processes died is
    started again for the tasks left, up to ``retries`` times in a row without a task
    finishing. Tasks still running when the caller stops reading (Ctrl-C) are
    cancelled, the pool's processes ended.

    Parameters
    ----------
    workers
        Processes of this machine (fresh ones, started by ``spawn``: a script that
        asks for them needs the ``if __name__ == "__main__":`` guard); 1 runs every
        task here, one after the other. Ignored with ``cluster``.
    cluster
        A Dask scheduler's address, connected to now (an address that cannot be
        reached is one line: :class:`~yardopt.errors.InvalidArgument`), or a
        ``distributed.Client``, used as it is and left open.
    setup
        Run once in each worker before its tasks (e.g. compiling kernels).
    """

    def __init__(
        self,
        *,
        workers: int = 1,
        cluster: str | Any | None = None,
        setup: Callable[[], None] | None = None,
        retries: int = RETRIES,
    ) -> None:
        self.workers, self.setup, self.retries = max(1, workers), setup, retries
        self._client: Any = None
        self._owned = False
        if cluster is not None:
            self._client, self._owned = _connect(cluster)
            if setup is not None:
                self._client.run(setup)

    def completed(
        self,
        task: Callable[[Item], Out],
        items: Sequence[Item],
        progress: Callable[[str], None] | None = None,
    ) -> Generator[Out, None, None]:
        """``task(item)`` for every item, each result as it finishes (in the order they
        finish, here in the items' order). A task's lines through :func:`tell` go to
        ``progress``, in this process, at most every :data:`TELL_EVERY` seconds a task."""
        if self._client is not None:
            return self._on_dask(task, items, progress)
        if self.workers > 1 and len(items) > 1:
            return self._on_processes(task, items, progress)
        return self._in_this_process(task, items, progress)

    def close(self) -> None:
        """Disconnect from a cluster connected to here."""
        if self._owned:
            self._client.close()
            self._owned = False

    def __enter__(self) -> Workers:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def _in_this_process(
        self,
        task: Callable[[Item], Out],
        items: Sequence[Item],
        progress: Callable[[str], None] | None,
    ) -> Generator[Out, None, None]:
        if self.setup is not None:
            self.setup()
        for item in items:
            yield _told(progress, task, item)

    def _on_dask(
        self,
        task: Callable[[Item], Out],
        items: Sequence[Item],
        progress: Callable[[str], None] | None,
    ) -> Generator[Out, None, None]:
        from distributed import as_completed

        client = self._client
        topic = f"yardopt-progress-{uuid.uuid4().hex}" if progress is not None else None
        if progress is not None:
            client.subscribe_topic(topic, lambda event: progress(str(event[1])))
        futures = client.map(_on_a_dask_worker, list(items), task=task, topic=topic,
                             retries=self.retries, pure=False)  # fmt: skip
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:  # stopped early (Ctrl-C, a task that failed): the rest cancelled
            with contextlib.suppress(Exception):  # a cluster gone away has nothing to cancel
                client.cancel(futures)
                if topic is not None:
                    client.unsubscribe_topic(topic)

    def _on_processes(
        self,
        task: Callable[[Item], Out],
        items: Sequence[Item],
        progress: Callable[[str], None] | None,
    ) -> Generator[Out, None, None]:
        context = multiprocessing.get_context("spawn")  # no fork of numba's threads
        lines: Any = context.Queue() if progress is not None else None
        stop = threading.Event()
        reader = threading.Thread(target=_pass_on, args=(lines, progress, stop), daemon=True)
        if progress is not None:
            reader.start()
        level = logging.getLogger("yardopt").getEffectiveLevel()  # -q holds there too
        left = dict(enumerate(items))
        failed = dict.fromkeys(left, 0)
        restarts = 0
        try:
            while left:
                pool = ProcessPoolExecutor(min(self.workers, len(left)), mp_context=context,
                                           initializer=_start_process,
                                           initargs=(self.setup, lines, level))  # fmt: skip
                whole = False
                try:
                    pending: dict[Future[Out], int] = {
                        pool.submit(task, item): i for i, item in left.items()
                    }
                    broken = False
                    while pending and not broken:
                        finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                        for future in finished:
                            i = pending.pop(future)
                            try:
                                result = future.result()
                            except BrokenProcessPool:  # a process died: started again
                                broken = True
                                continue
                            except Exception:
                                failed[i] += 1
                                if failed[i] > self.retries:
                                    raise
                                if not broken:
                                    pending[pool.submit(task, left[i])] = i
                                continue
                            del left[i]
                            restarts = 0
                            yield result
                    if broken:
                        restarts += 1
                        if restarts > self.retries:
                            raise BrokenProcessPool(
                                f"a worker process died {restarts} times in a row, no task "
                                "finished in between"
                            )
                    whole = True
                finally:
                    _end(pool, at_once=not whole)
        finally:
            stop.set()
            if reader.is_alive():
                reader.join(timeout=1.0)  # the last lines passed on before the caller goes on


def _connect(cluster: str | Any) -> tuple[Any, bool]:
    """A client of ``cluster`` (an address or a client), and whether it was made here."""
    if hasattr(cluster, "submit"):
        return cluster, False
    try:
        from distributed import Client
    except ImportError:
        raise UnsupportedProblem("--cluster needs Dask: pip install 'yardopt[cluster]'") from None
    try:
        return Client(cluster), True
    except (OSError, ValueError, TypeError) as err:  # unreachable, or no address at all
        text = f"cluster: cannot reach a Dask scheduler at {cluster!r} ({err})"
        raise InvalidArgument(text.splitlines()[0]) from None


_task_local = threading.local()


def tell(text: str) -> None:
    """A line of progress from inside a task, for the sweep's ``progress`` (nothing if
    none was asked for); at most one a :data:`TELL_EVERY` seconds goes out."""
    send = getattr(_task_local, "send", None)
    now = time.monotonic()
    if send is None or now - getattr(_task_local, "last", -TELL_EVERY) < TELL_EVERY:
        return
    _task_local.last = now
    with contextlib.suppress(Exception):  # a line of progress never fails a task
        send(text)


def _told(progress: Callable[[str], None] | None, task: Callable[[Item], Out], item: Item) -> Out:
    previous = getattr(_task_local, "send", None)
    _task_local.send = progress
    try:
        return task(item)
    finally:
        _task_local.send = previous


def _on_a_dask_worker(item: Item, *, task: Callable[[Item], Out], topic: str | None) -> Out:
    """A task on a Dask worker, its :func:`tell` lines sent to the client as events."""
    send = None
    if topic is not None:
        from distributed import get_worker

        worker = get_worker()

        def send(text: str) -> None:
            worker.log_event(topic, text)

    return _told(send, task, item)


def _start_process(setup: Callable[[], None] | None, lines: Any, level: int) -> None:
    """A pool's process: Ctrl-C left to the sweep (which ends the process), its tasks'
    lines to the queue, notices at the sweep's level."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    logging.getLogger("yardopt").setLevel(level)
    if lines is not None:
        _task_local.send = lines.put
    if setup is not None:
        setup()


def _pass_on(lines: Any, progress: Callable[[str], None], stop: threading.Event) -> None:
    """The pool's progress lines passed on, in this process, until the sweep ends."""
    while not stop.is_set():
        try:
            text = lines.get(timeout=0.2)
        except queue.Empty:
            continue
        except Exception:  # a process ended in the middle of a line: no more lines
            return
        with contextlib.suppress(Exception):
            progress(str(text))


def _end(pool: ProcessPoolExecutor, *, at_once: bool) -> None:
    """A pool shut down: waited for when its tasks are done, else its processes ended
    now (a run under way is dropped, not waited for)."""
    if not at_once:
        pool.shutdown()
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())  # no public way
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        with contextlib.suppress(Exception):
            process.terminate()


__all__ = [
    "RETRIES",
    "SCHEDULER_VARIABLE",
    "Interrupts",
    "RunFile",
    "Workers",
    "scheduler",
    "sigint_deferred",
    "tell",
]
