"""TSPLIB benchmark (issues [3] and [4]): aco and ortools side by side.

Every ATSP instance in ../shared/data/tsplib/atsp (and with --symmetric the TSP
set), ``--seeds`` runs of ``--time-limit`` seconds per solver, ``--workers``
runs at a time (one core each). Writes the run table (CSV) and prints the
summary per instance and solver as Markdown.

Usage: python benchmarks/tsplib.py [--time-limit 10] [--seeds 10] [--workers 2]
       [--solvers aco,ortools] [--deterministic-runs 3] [--symmetric] [--out runs.csv]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

from yardopt.bench import run_sweep, specs_for, summary_markdown

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "tsplib"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--deterministic-runs", type=int, default=3, help="runs of solvers that ignore the seed"
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--solvers", default="aco,ortools")
    parser.add_argument("--symmetric", action="store_true", help="also the TSP set")
    parser.add_argument("--only", help="comma-separated instance names")
    parser.add_argument("--out", default="tsplib_runs.csv")
    args = parser.parse_args()
    paths: list[Path] = sorted((SHARED / "atsp").glob("*.atsp"))
    if args.symmetric:
        paths += sorted((SHARED / "tsp").glob("*.tsp"))
    if args.only:
        keep = set(args.only.split(","))
        paths = [p for p in paths if p.stem in keep]
    # seeded solvers run --seeds times, the others --deterministic-runs (their flag)
    specs = specs_for(
        paths,
        args.solvers.split(","),
        list(range(args.seeds)),
        args.time_limit,
        deterministic_runs=args.deterministic_runs,
    )
    started = time.perf_counter()

    def progress(row, done, total):
        gap = row.get("gap")
        shown = f"{100 * gap:.3f} %" if isinstance(gap, float) and gap == gap else row["status"]
        print(
            f"[{done}/{total}] {row['instance']} {row['solver']} seed {row['seed']}: {shown}",
            file=sys.stderr,
        )

    # written atomically after every run: an interrupted sweep resumes from --out
    runs = run_sweep(specs, workers=args.workers, out=args.out, progress=progress)
    print(
        f"# {len(runs)} runs, {args.time_limit:g} s each, {args.workers} worker(s), "
        f"{time.perf_counter() - started:.0f} s; machine {platform.machine()}, "
        f"{platform.python_version()}, numpy {np.__version__}\n"
    )
    print(summary_markdown(runs))


if __name__ == "__main__":
    main()
