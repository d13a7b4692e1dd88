"""The ``yardopt`` command line: argument parsing and printing; the work is in the API.

One module per command or family of commands, each adding its parser with its own
``add_parser(subparsers)``; :mod:`yardopt.commands.common` holds what they share. The
package is the top floor: nothing in ``yardopt`` imports it but ``yardopt.__main__``
(and ``cli.py``, the console script).

Exit status: 0 done; 1 a checked schedule is invalid, or an internal error (a bug in
yardopt: the message asks for a report); 2 bad input (one line on stderr, no
traceback); 130 interrupted before any result.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import time
import traceback
from collections.abc import Sequence

import yardopt
from yardopt.commands import (
    bench,
    generate,
    importing,
    motion,
    replan,
    serve,
    simulate,
    solve,
    solver_list,
    tsp,
    warmup,
)
from yardopt.commands.common import (
    BadInput,
    Parser,
    Printable,
    Write,
    common_options,
    refuse_overwriting_inputs,
    say,
    writing_with,
)
from yardopt.errors import SolverError, YardoptError

#: The command modules, in the order ``yardopt --help`` lists their commands.
COMMANDS = (
    solve, solver_list, bench, tsp, motion, generate, warmup, importing, replan, simulate, serve,
)  # fmt: skip
#: Where internal errors should be reported.
BUG_REPORTS = "https://github.com/yardopt/yardopt/issues"


def build_parser() -> argparse.ArgumentParser:
    """The ``yardopt`` parser, each command's added by its module."""
    parser: argparse.ArgumentParser = Parser(
        prog="yardopt",
        description="Crane paths and schedules for rail-mounted gantry cranes.",
        parents=[common_options()],
    )
    parser.add_argument("--version", action="version", version=yardopt.__version__)
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        command.add_parser(subparsers)
    return parser


def main(argv: Sequence[str] | None, write: Write) -> int:
    """Run ``yardopt`` with ``argv`` (``None``: the process's arguments); the exit status.
    The console script (``cli.main``) owns the streams: every line goes out through its
    ``write``, with control characters shown as escapes."""
    streams = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = Printable(sys.stdout), Printable(sys.stderr)
    try:
        with writing_with(write):
            return _main(argv)
    finally:
        sys.stdout, sys.stderr = streams


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    started = time.perf_counter()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help, --version, or a usage error (already printed)
        return int(done.code or 0)
    args.started = started
    _log_to_stderr(args)
    return _run(args)


def _log_to_stderr(args: argparse.Namespace) -> None:
    """Notices (compiling kernels the first time) on stderr unless ``-q``; all with
    ``-v``."""
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(name)s: %(message)s"))
    log = logging.getLogger("yardopt")
    log.addHandler(handler)
    log.setLevel(logging.INFO if args.verbose else logging.ERROR if args.quiet else logging.WARNING)


def _run(args: argparse.Namespace) -> int:
    """The command's exit status: each kind of failure one line on stderr."""
    try:
        refuse_overwriting_inputs(args)
        return int(args.run(args))
    except YardoptError as err:
        say(f"yardopt: error: {err}".splitlines()[0], file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader (e.g. head) closed the pipe: not an error
        sys.stdout = open(os.devnull, "w")
        return 0
    except KeyboardInterrupt:
        say("yardopt: interrupted", file=sys.stderr)
        return 130
    except OSError as err:
        say(f"yardopt: error: {err.filename or ''}: {err.strerror or err}", file=sys.stderr)
        return 2
    except (SolverError, Exception) as err:  # a bug in yardopt, not the user's doing
        if args.verbose:
            say(traceback.format_exc().rstrip(), file=sys.stderr)
        text = f"{type(err).__name__}: {err}".splitlines()[0]
        say(
            f"yardopt: internal error: {text} (a bug in yardopt; please report it with the "
            f"command and the input at {BUG_REPORTS}; -v shows the traceback)",
            file=sys.stderr,
        )
        return 1


__all__ = ["COMMANDS", "BadInput", "build_parser", "main"]
