"""``yardopt import``: a terminal operating system's CSV export onto a terminal file,
written as an instance (docs/import.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

import yardopt
from yardopt.commands.common import BadInput, Subparsers, add_command, say
from yardopt.io.tos import import_instance


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "import",
                    "turn a terminal operating system's CSV export into an instance", run,
                    reads=("export", "mapping", "terminal"), writes=("out",))  # fmt: skip
    p.add_argument("export", help="the TOS's CSV export, one work order a row")
    p.add_argument(
        "--mapping",
        required=True,
        help="YAML: columns, place codes, time format (instances/tos/mapping.yaml)",
    )
    p.add_argument(
        "--terminal",
        required=True,
        help="instance file with the layout, cranes, trains and start (its moves are replaced)",
    )
    p.add_argument("--out", required=True, help="the instance file to write (.yaml or .json)")
    p.add_argument("--csv", action="store_true", help="put the moves in a CSV beside it")
    p.add_argument("--name", help="the instance's name (default: the export's file name)")


def run(args: argparse.Namespace) -> int:
    if Path(args.out).suffix.lower() not in (".yaml", ".yml", ".json"):
        raise BadInput(f"--out: an instance file is .yaml or .json, got {args.out!r}")
    instance = import_instance(args.export, args.mapping, args.terminal, name=args.name)
    yardopt.write_instance(instance, args.out, moves_csv=args.csv)
    kept = sorted({k for m in instance.moves for k, _ in m.metadata})
    start = f", day starts {instance.start.isoformat()}" if instance.start else ""
    say(
        f"wrote {args.out}: {instance.n_moves} moves from {args.export} on "
        f"{len(instance.cranes)} cranes{start}"
        + (f"; kept as move fields: {', '.join(kept)}" if kept else "")
    )
    return 0
