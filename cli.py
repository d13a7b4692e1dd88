"""The ``yardopt`` console script (``[project.scripts] yardopt = "cli:main"``) and
``python cli.py``: the command line itself is :mod:`yardopt.commands`; this script owns
the streams, and every line the commands say is written here.

Exit status: 0 done; 1 a checked schedule is invalid, or an internal error (a bug in
yardopt: the message asks for a report); 2 bad input (one line on stderr, no
traceback); 130 interrupted before any result.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from yardopt import commands
from yardopt.commands import BadInput, build_parser


def write(text: str, to_stderr: bool) -> None:
    """One line of the command line's output: results on stdout, notes and errors on
    stderr (the streams as they are now, so a test's capture sees them)."""
    print(text, file=sys.stderr if to_stderr else sys.stdout)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``yardopt`` with ``argv`` (default: the process's arguments); the exit status."""
    return commands.main(argv, write)


__all__ = ["BadInput", "build_parser", "main", "write"]

if __name__ == "__main__":
    sys.exit(main())
