"""What the commands share: the bad-input error, the parser's classes and the options
several commands take, the checks of files before any work, the instance file as a
source with ``--rails`` and ``--cranes``, the progress display, the printed tables, and
the notes on stderr."""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, ClassVar, NoReturn, TypeAlias

import pandas as pd

import yardopt
import yardopt.formatting as formatting
import yardopt.tables as tables
from yardopt.errors import YardoptError
from yardopt.io import atomic_write
from yardopt.io.cells import csv_text
from yardopt.io.gcspet import RAILS
from yardopt.io.schedule import trajectory_path
from yardopt.model import MAX_TIME
from yardopt.objectives import COMPONENTS, OBJECTIVE_HELP
from yardopt.plan_files import DoesNotApply
from yardopt.progress import ProgressDisplay
from yardopt.sources import Source
from yardopt.sources import read_source as read_file_source

#: argparse's type of ``add_subparsers()``, where each command adds its parser.
if TYPE_CHECKING:
    Subparsers: TypeAlias = argparse._SubParsersAction[argparse.ArgumentParser]
else:  # not subscriptable at run time
    Subparsers = argparse._SubParsersAction


class BadInput(YardoptError):
    """A command-line argument the user must fix."""


# ---------------------------------------------------------------- the parser


class Parser(argparse.ArgumentParser):
    """A parser whose usage errors are one line with status 2, like every bad input."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


class Help(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults in ``--help``; descriptions as written."""


def positive_float(text: str) -> float:
    """A finite number above 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def nonnegative_float(text: str) -> float:
    """A finite number, 0 or above."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value >= 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a number >= 0, got {text!r}")
    return value


def png_file(text: str) -> str:
    """A PNG file to write (``--plot``): its name ends in ``.png``, so a figure never
    goes out under a name that says it is something else."""
    if Path(text).suffix.lower() != ".png":
        raise argparse.ArgumentTypeError(f"writes a PNG: name a .png file, got {text!r}")
    return text


def figure_folder(text: str) -> str:
    """A folder the figures go in (``solve --plot``): not a file, nor a name that
    says PNG (the figures would be files inside a folder of that name)."""
    path = Path(text)
    if path.suffix.lower() == ".png":
        raise argparse.ArgumentTypeError(f"names a folder for the figures, got {text!r}")
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"names a folder for the figures; {text!r} is a file")
    return text


def whole(minimum: int) -> Callable[[str], int]:
    """A whole number of at least ``minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {text!r}")
        return value

    return parse


count, seed = whole(1), whole(0)


def common_options() -> Parser:
    """Options every command takes, before or after its name."""
    common = Parser(add_help=False)
    common.add_argument("-v", "--verbose", action="store_true", help="log to stderr")
    common.add_argument("-q", "--quiet", action="store_true", help="nothing but results")
    return common


def add_command(
    subparsers: Subparsers,
    name: str,
    text: str,
    run: Callable[[argparse.Namespace], int],
    *,
    reads: Sequence[str] = (),
    writes: Sequence[str] = (),
) -> argparse.ArgumentParser:
    """A command's parser: ``run`` does its work; ``reads`` and ``writes`` name the
    arguments holding the files it reads and writes (an output that is an input is
    refused before any work)."""
    parser: argparse.ArgumentParser = subparsers.add_parser(
        name, help=text, description=text, parents=[common_options()], formatter_class=Help
    )
    parser.set_defaults(run=run, reads=tuple(reads), writes=tuple(writes))
    return parser


def _objective_help() -> str:
    named = "; ".join(f"{k}: {v}" for k, v in OBJECTIVE_HELP.items())
    return (
        "a name, or levels compared lexicographically ('lateness>truck_waiting') each a "
        "weighted sum ('lateness=1000,truck_waiting=1,empty_travel=0.1'); components: "
        f"{', '.join(COMPONENTS)}. Names: {named}. Default: terminal (yard), "
        "makespan_waiting (GCSPET), tour (TSPLIB)"
    )


def add_solve_options(
    parser: argparse.ArgumentParser, *, solver: str, time_limit: float | None
) -> None:
    """The options of every command that solves: solver, limits, seed, objective."""
    parser.add_argument(
        "--solver",
        default=solver,
        help="solver name (see 'yardopt solvers'), or auto: aco for one crane's tour-like "
        "objectives, fleet otherwise",
    )
    parser.add_argument(
        "--time-limit",
        type=positive_float,
        default=time_limit,
        help="seconds of wall time, everything counted",
    )
    parser.add_argument("--iterations", type=count, help="iteration limit")
    parser.add_argument("--seed", type=seed, default=0, help="seed of stochastic solvers")
    parser.add_argument("--objective", help=_objective_help())


def add_replan_options(parser: argparse.ArgumentParser) -> None:
    """The options of the commands that re-plan a day (``replan``, ``serve``): what a
    work order of the horizon is worth keeping on its crane, the horizon, time in hand."""
    parser.add_argument("--stability", type=nonnegative_float, default=300.0,
                        help="seconds of truck waiting a work order of the next hour is "
                        "worth keeping on its crane (0: free to move)")  # fmt: skip
    parser.add_argument("--horizon", type=positive_float, default=3600.0,
                        help="work orders issued this far ahead (s)")  # fmt: skip
    parser.add_argument("--slack", type=nonnegative_float, default=0.0,
                        help="plan each due move (a train's) to end this many s early")  # fmt: skip


def check_seconds(args: argparse.Namespace, names: Sequence[str]) -> None:
    """Options in seconds that no plan can hold (beyond :data:`~yardopt.model.MAX_TIME`)
    refused before any work, each by its name (argparse has checked type and sign)."""
    for name in names:
        value = getattr(args, name)
        if value is not None and value > MAX_TIME:
            raise BadInput(
                f"--{name.replace('_', '-')}: {value:g} s is more than {MAX_TIME:,.0f} s "
                "(about 30 years)"
            )


def add_rails_option(parser: argparse.ArgumentParser) -> None:
    """``--rails``: how GCSPET's cranes may run (see :meth:`Source.with_options`)."""
    parser.add_argument("--rails", choices=RAILS, default=None,
                        help="GCSPET files: 'bounded', GCSPET.jl's crane zones inside bays 1 "
                        "to n (the default), or 'open', the rails running on past the end "
                        "bays")  # fmt: skip


def solve_options(args: argparse.Namespace) -> dict[str, Any]:
    """What a solving command passes to :func:`yardopt.solve` besides the source."""
    return {
        # the limit is the command's: reading the file counts (compiling does not)
        "started": args.started,
        "time_limit": args.time_limit,
        "seed": args.seed,
        "objective": args.objective,
        "max_iterations": args.iterations,
    }


def chosen_solvers(text: str) -> list[str]:
    """The solvers named in a comma list, each installed."""
    installed = yardopt.available_solvers()
    names = [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in names if s not in installed]
    if unknown:
        raise BadInput(
            f"--solvers: unknown solver {unknown[0]!r} (installed: {', '.join(sorted(installed))})"
        )
    return names


# ---------------------------------------------------------------- inputs and outputs


def _files(args: argparse.Namespace, names: Sequence[str]) -> list[Path]:
    paths: list[Path] = []
    for name in names:
        value = getattr(args, name, None)
        for item in value if isinstance(value, list) else [value]:
            if item:
                path = Path(item)
                paths.append(path)
                if path.suffix.lower() == ".csv":  # a schedule's trajectories ride along
                    paths.append(trajectory_path(path))
    return paths


def refuse_overwriting_inputs(args: argparse.Namespace) -> None:
    """An output that is one of the command's inputs would destroy it: refused."""
    inputs = [p for p in _files(args, getattr(args, "reads", ())) if p.exists()]
    for out in _files(args, getattr(args, "writes", ())):
        for source in inputs:
            same = out.exists() and os.path.samefile(out, source)
            if same or out.resolve() == source.resolve():
                raise BadInput(f"{out}: is an input of this command ({source}); write elsewhere")


def check_out(path: str | None, suffixes: Sequence[str]) -> None:
    """Refuse an ``--out`` that cannot be written before any work is done."""
    if not path:
        return
    out = Path(path)
    if out.suffix.lower() not in suffixes:
        shown = out.suffix or "(none)"
        raise BadInput(f"--out: unknown file type {shown!r} ({', '.join(suffixes)})")
    if not out.parent.is_dir():
        raise BadInput(f"--out: {out}: the folder {out.parent} does not exist")


def read_source(args: argparse.Namespace) -> Source:
    """The instance file as a source (:mod:`yardopt.sources`), with ``--rails`` and
    ``--cranes`` where the command takes them; an option the file's kind does not take
    is refused by name."""
    source = read_file_source(args.instance)
    try:
        return source.with_options(
            rails=getattr(args, "rails", None), cranes=getattr(args, "cranes", None)
        )
    except DoesNotApply as err:
        raise BadInput(f"{args.instance}: --{err.field} {err.problem}") from None


def write_plan(source: Source, result: yardopt.Result, out: Path) -> None:
    """``--out``: the plan written by the source, by the file's suffix."""
    try:
        source.write_plan(result, out)
    except DoesNotApply as err:
        raise BadInput(f"--out: {err.problem}") from None


def write_csv(path: str | Path, frame: pd.DataFrame) -> None:
    """A table as a CSV file without its index, atomically, no text cell a spreadsheet
    would run (:func:`yardopt.io.cells.csv_text`: ``'=...``); every command's table
    (simulate's runs and trains, motion's replay) goes through here."""
    atomic_write(Path(path), csv_text(frame))


def plotting() -> ModuleType:
    """:mod:`yardopt.plot`, imported only by the commands that draw: it imports
    matplotlib (most of a second at every start otherwise), and a broken matplotlib
    is then one line of bad input for those commands alone."""
    try:
        import yardopt.plot as plot
    except ImportError:
        raise BadInput("plots need matplotlib: pip install matplotlib") from None
    return plot


def save_png(fig: Any, path: Path) -> Path:
    """A figure as a PNG file, atomically; a name that does not end in ``.png`` is
    refused (``--plot`` takes :func:`png_file`, which refuses it before any work)."""
    from yardopt.plot.common import png_bytes  # lazy, as plotting(): matplotlib

    if path.suffix.lower() != ".png":
        raise BadInput(f"--plot: writes a PNG: name a .png file, got {str(path)!r}")
    atomic_write(path, png_bytes(fig))
    return path


# ---------------------------------------------------------------- printing


@contextlib.contextmanager
def progress(args: argparse.Namespace) -> Iterator[list[Any]]:
    """The solver callbacks showing progress on stderr (none with ``-q`` or ``--json``):
    a live display on a terminal, a best-so-far line every 5 s elsewhere."""
    if getattr(args, "quiet", False) or getattr(args, "json", False):
        yield []
        return
    # the display prints numbers and solver names only: the raw stream is safe
    stream = sys.stderr.raw if isinstance(sys.stderr, Printable) else sys.stderr
    with ProgressDisplay(stream) as display:
        yield [display]


#: How the console script writes a line: ``write(text, to_stderr)``. The streams are
#: the script's (``cli.py``); the commands hand it their lines (:func:`say`).
Write: TypeAlias = Callable[[str, bool], None]
_WRITERS: list[Write] = []


@contextlib.contextmanager
def writing_with(write: Write) -> Iterator[None]:
    """Inside, :func:`say` hands its lines to ``write`` (the console script's)."""
    _WRITERS.append(write)
    try:
        yield
    finally:
        _WRITERS.pop()


def say(text: object = "", *, file: Any = None) -> None:
    """One line of the command's output, on stdout, or on stderr with
    ``file=sys.stderr``: written by the console script that runs the command."""
    if not _WRITERS:
        raise RuntimeError("the commands write through the console script: call cli.main")
    _WRITERS[-1](str(text), file is sys.stderr)


def note(args: argparse.Namespace, text: str) -> None:
    """What was written where: on stderr, so stdout holds results only."""
    if not getattr(args, "quiet", False):
        say(text, file=sys.stderr)


def kpi_table(results: dict[str, yardopt.Result], *, seconds: bool = True) -> str:
    """KPIs side by side; ``seconds`` False for a file's own time units."""
    return formatting.kpi_text(tables.kpi_table(results, units=seconds))


def level_lines(result: yardopt.Result, unit: str) -> list[str]:
    """The objective, level by level, with each level's bound and gap."""
    levels = formatting.level_lines(tables.level_table(result), unit)
    return [f"objective {result.objective_name}:", *levels]


class Printable(io.TextIOBase):
    """A text stream that shows control characters as escapes: a name in a file cannot
    move the cursor, clear the screen or retitle the terminal when it is printed."""

    _CONTROL: ClassVar[dict[int, str]] = {
        c: f"\\x{c:02x}" for c in [*range(32), 127] if chr(c) not in "\n\t"
    }

    def __init__(self, stream: Any) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        self._stream.write(text.translate(self._CONTROL))
        return len(text)

    def flush(self) -> None:
        self._stream.flush()

    def isatty(self) -> bool:
        try:
            return bool(self._stream.isatty())
        except ValueError:  # closed (pytest's capture, at exit)
            return False

    @property
    def raw(self) -> Any:
        """The stream itself, for yardopt's own display (carriage returns and all)."""
        return self._stream

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)
