"""``yardopt generate``: a seeded random instance of each kind: a transshipment train
(``prncs``), a mixed train, a GCSPET job list, a terminal's day of trains and trucks."""

from __future__ import annotations

import argparse
from collections.abc import Callable

import yardopt
import yardopt.generate as generators
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    count,
    positive_float,
    say,
    seed,
)
from yardopt.io.gcspet import write_dat
from yardopt.model import Instance

#: What ``yardopt generate`` draws.
GENERATOR_KINDS = ("prncs", "mixed", "gcspet", "day")


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "generate", "write a seeded random instance", run,
                    writes=("out",))  # fmt: skip
    p.add_argument("kind", choices=sorted(GENERATOR_KINDS))
    p.add_argument("--moves", type=count, help="moves (GCSPET: jobs; day: truck moves)")
    p.add_argument("--cranes", type=count, help="cranes sharing the rails")
    p.add_argument(
        "--truck-share", type=float, default=0.3, help="GCSPET: share of truck jobs (0.1-0.5)"
    )
    p.add_argument("--flatcars", type=count, help="wagons in the train (prncs)")
    p.add_argument("--trains", type=count, default=16, help="day: trains in the day")
    p.add_argument("--wagons", type=count, default=25, help="day: 80 ft wagons a train")
    p.add_argument("--truck-moves", type=int, help="day: gate trucks to and from the yard")
    p.add_argument("--hours", type=positive_float, default=24.0, help="day: its length")
    p.add_argument("--tracks", type=count, default=4, help="day: tracks under the cranes")
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument("--name")
    p.add_argument("--csv", action="store_true", help="put the moves in a CSV beside the file")
    p.add_argument("--out", required=True)


def run(args: argparse.Namespace) -> int:
    say(WRITERS[args.kind](args))
    return 0


def _gcspet(args: argparse.Namespace) -> str:
    if args.moves is None:
        raise BadInput("generate gcspet: --moves (the jobs) is required")
    if args.flatcars is not None or args.csv:
        raise BadInput("--flatcars and --csv apply to yard instances only")
    inst = generators.gcspet(
        args.moves, args.cranes or 2, args.truck_share, seed=args.seed, name=args.name
    )
    write_dat(args.out, inst)
    return f"wrote {args.out}: GCSPET {inst.n_jobs} jobs, {inst.n_cranes} cranes"


def _day(args: argparse.Namespace) -> str:
    if args.flatcars is not None:
        raise BadInput("--flatcars applies to prncs instances only (day: --wagons)")
    truck_moves = args.truck_moves if args.truck_moves is not None else (
        args.moves if args.moves is not None else 500
    )  # fmt: skip
    instance = generators.day(
        args.trains, args.wagons, truck_moves, args.cranes or 4, args.hours,
        tracks=args.tracks, seed=args.seed, name=args.name,
    )  # fmt: skip
    yardopt.write_instance(instance, args.out, moves_csv=args.csv)
    return (
        f"wrote {args.out}: {instance.n_moves} moves, {len(instance.terminal.trains)} "
        f"trains, {len(instance.cranes)} cranes ({instance.description})"
    )


def _train(args: argparse.Namespace) -> str:
    """A train's moves: ``prncs`` (transshipment, ``--flatcars``) or ``mixed``."""
    if args.moves is None:
        raise BadInput(f"generate {args.kind}: --moves is required")
    instance: Instance
    if args.kind == "prncs":
        instance = generators.prncs(args.moves, args.flatcars, seed=args.seed, name=args.name)
    else:
        if args.flatcars is not None:
            raise BadInput("--flatcars applies to prncs instances only")
        instance = generators.mixed(args.moves, seed=args.seed, name=args.name)
    if args.cranes:
        instance = generators.with_cranes(instance, args.cranes)
    yardopt.write_instance(instance, args.out, moves_csv=args.csv)
    return f"wrote {args.out}: {instance.n_moves} moves ({instance.description})"


#: Per kind: draw the instance, write it, and say what was written.
WRITERS: dict[str, Callable[[argparse.Namespace], str]] = {
    "prncs": _train,
    "mixed": _train,
    "gcspet": _gcspet,
    "day": _day,
}
