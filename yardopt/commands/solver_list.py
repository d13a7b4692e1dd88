"""``yardopt solvers``: the installed solvers, what each takes, and why any declared one
is missing."""

from __future__ import annotations

import argparse

import yardopt
from yardopt.commands.common import Subparsers, add_command, say
from yardopt.objectives import COMPONENTS
from yardopt.registry import unavailable


def add_parser(subparsers: Subparsers) -> None:
    add_command(subparsers, "solvers", "list installed solvers and what each supports", run)


def run(args: argparse.Namespace) -> int:
    for name, solver in sorted(yardopt.available_solvers().items()):
        caps = solver.capabilities
        words = ", ".join([*caps.words(), "objectives: " + ", ".join(
            c for c in COMPONENTS if c in caps.components
        )])  # fmt: skip
        say(f"{name:<10} {solver.description}  [{words}]")
    for name, reason in sorted(unavailable().items()):
        say(f"{name:<10} not available: {reason}")
    return 0
