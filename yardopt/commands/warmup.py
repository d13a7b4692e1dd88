"""``yardopt warmup``: compile the solvers' kernels now (once per version), so that no
solve spends its first minute on it."""

from __future__ import annotations

import argparse
import time

import yardopt
from yardopt.api import prepare
from yardopt.commands.common import Subparsers, add_command, chosen_solvers, say


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "warmup",
                    "compile the solvers' kernels now (once per version), not in a solve",
                    run)  # fmt: skip
    p.add_argument("--solvers", default="", help="comma-separated (default: every installed)")


def run(args: argparse.Namespace) -> int:
    installed = yardopt.available_solvers()
    for name in chosen_solvers(args.solvers) or sorted(installed):
        began = time.perf_counter()
        prepare(name)  # the timing kernels, and the solver's own where it has some
        what = "compiled" if installed[name].kernels else "no kernels of its own"
        say(f"{name}: ready, {what} ({time.perf_counter() - began:.1f} s)")
    return 0
