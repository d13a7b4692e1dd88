"""The ``yardopt`` console script (``[project.scripts] yardopt = "cli:main"``) and
``python cli.py``: the command line itself is :mod:`yardopt.commands`.

Exit status: 0 done; 1 a checked schedule is invalid, or an internal error (a bug in
yardopt: the message asks for a report); 2 bad input (one line on stderr, no
traceback); 130 interrupted before any result.
"""

from __future__ import annotations

import sys

from yardopt.commands import BadInput, build_parser, main

__all__ = ["BadInput", "build_parser", "main"]

if __name__ == "__main__":
    sys.exit(main())
