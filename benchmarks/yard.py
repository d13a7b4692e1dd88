"""Yard benchmark (issues [3]-[5]): the shipped instances and generated ones of 50, 150,
500 and 2,000 moves (``mixed``, seeds 50/150/500/2000), every installed yard solver.

Gaps are to the assignment lower bound (no optimum is known for these). Generated
files go to ``--folder`` (not committed; the seeds make them reproducible).

Usage: python benchmarks/yard.py [--time-limit 10] [--seeds 3] [--workers 2]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

from yardopt.bench import instance_paths, run_sweep, specs_for, summary_markdown
from yardopt.generate import mixed
from yardopt.io import write_instance

ROOT = Path(__file__).resolve().parent.parent
SIZES = (50, 150, 500, 2000)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--solvers", default="fcfs,nearest,aco,ortools")
    parser.add_argument("--folder", default="bench_yard_instances")
    parser.add_argument("--out", default="yard_runs.csv")
    args = parser.parse_args()
    folder = Path(args.folder)
    folder.mkdir(exist_ok=True)
    paths = instance_paths([ROOT / "instances"])
    for size in SIZES:
        path = folder / f"gen_mixed_{size}.yaml"  # not to be confused with shipped ones
        if not path.exists():
            write_instance(mixed(size, seed=size, name=f"gen_mixed_{size}"), path, moves_csv=True)
        paths.append(str(path))
    specs = specs_for(
        paths,
        args.solvers.split(","),
        list(range(args.seeds)),
        args.time_limit,
        cores=max(1, 2 // args.workers),
    )
    started = time.perf_counter()
    runs = run_sweep(
        specs,
        workers=args.workers,
        out=args.out,
        progress=lambda r, d, t: print(
            f"[{d}/{t}] {r['instance']} {r['solver']} {r.get('gap')}", file=sys.stderr
        ),
    )
    print(
        f"# {len(runs)} runs, {args.time_limit:g} s each, {args.workers} worker(s), "
        f"{time.perf_counter() - started:.0f} s; {platform.machine()}, python "
        f"{platform.python_version()}, numpy {np.__version__}\n"
    )
    print(summary_markdown(runs))


if __name__ == "__main__":
    main()
