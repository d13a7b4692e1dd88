"""``yardopt tsp``: a closed tour of a TSPLIB ``.tsp`` or ``.atsp`` file, its cost from the
file's own matrix, and the gap to a known optimum."""

from __future__ import annotations

import argparse
from dataclasses import replace

import yardopt
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    count,
    note,
    positive_float,
    progress,
    say,
    seed,
)
from yardopt.io.tsplib import write_tour
from yardopt.sources import TsplibSource, read_source


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "tsp", "solve a TSPLIB TSP/ATSP file (closed tour)", run,
                    reads=("file",), writes=("tour",))  # fmt: skip
    p.add_argument("file", help=".tsp or .atsp file")
    p.add_argument("--solver", default="aco")
    p.add_argument("--time-limit", type=positive_float, default=10.0, help="seconds")
    p.add_argument("--iterations", type=count)
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument(
        "--optimum",
        type=positive_float,
        help="known optimum, for the gap (default: optima.csv beside the file)",
    )
    p.add_argument("--tour", help="write a TSPLIB TOUR file")


def run(args: argparse.Namespace) -> int:
    source = read_source(args.file)
    if not isinstance(source, TsplibSource):  # the command is TSPLIB's own
        raise BadInput(f"{args.file}: tsp takes TSPLIB .tsp or .atsp files")
    if args.optimum is not None:
        source = TsplibSource(replace(source.instance, optimum=args.optimum))
    instance = source.instance
    with progress(args) as callbacks:
        result = yardopt.solve(
            source,
            args.solver,
            time_limit=args.time_limit,
            max_iterations=args.iterations,
            seed=args.seed,
            callbacks=callbacks,
        )
    cost = result.components["tour"]  # re-costed from the file's matrix by the source
    line = (
        f"{instance.name} ({instance.kind}, {instance.dimension} nodes): {args.solver} "
        f"tour cost {cost:g} in {result.runtime:.2f} s, {result.iterations} iterations"
    )
    if instance.optimum:
        line += f"; optimum {instance.optimum:g}, gap {100 * (cost / instance.optimum - 1):.3f} %"
    say(line)
    if args.tour:
        write_tour(
            args.tour,
            [0, *result.routes[0]],
            name=f"{instance.name}.{args.solver}.tour",
            comment=f"cost {cost:g}, yardopt {args.solver} seed {args.seed}",
        )
        note(args, f"tour written to {args.tour}")
    return 0
