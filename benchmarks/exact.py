"""Exact-solver benchmark (issue [4]): proving TSPLIB ATSP optima with CP-SAT.

For every shared ATSP instance: the plain circuit model (no pruning, no hint) and
yardopt's model (assignment reduced-cost pruning + a 1 s ant colony hint), each with
``--time-limit`` seconds and ``--workers`` CP-SAT workers. Also times the assignment
bound on a generated instance of ``--moves`` moves.

Usage: python benchmarks/exact.py [--time-limit 60] [--workers 2] [--moves 2000]
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

import numpy as np
import pandas as pd

import yardopt
from yardopt.generate import mixed
from yardopt.io.markdown import markdown_table
from yardopt.io.tsplib import read_tsplib
from yardopt.timing.bounds import assignment_bound

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "tsplib" / "atsp"
MODELS = {
    "plain": {"prune": False, "hint_seconds": 0.0},
    "pruned+hint": {"prune": True, "hint_seconds": 1.0},
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--moves", type=int, default=2000)
    parser.add_argument("--only", help="comma-separated instance names")
    args = parser.parse_args()
    rows = []
    paths = sorted(SHARED.glob("*.atsp"))
    if args.only:
        paths = [p for p in paths if p.stem in set(args.only.split(","))]
    for path in paths:
        inst = read_tsplib(path)
        for label, options in MODELS.items():
            started = time.perf_counter()
            result = yardopt.solve(
                inst.problem(),
                "exact",
                time_limit=args.time_limit,
                options={**options, "workers": args.workers},
            )
            rows.append(
                {
                    "instance": inst.name,
                    "n": inst.dimension,
                    "model": label,
                    "status": result.status,
                    "cost": result.cost,
                    "optimum": inst.optimum,
                    "bound": result.bound,
                    "seconds": round(time.perf_counter() - started, 2),
                    "note": result.message.split(";")[0],
                }
            )
            print(rows[-1], flush=True)
    table = pd.DataFrame(rows)
    wide = table.pivot(index=["instance", "n"], columns="model", values="seconds")
    status = table.pivot(index=["instance", "n"], columns="model", values="status")
    wide.columns = [f"{c}_s" for c in wide.columns]
    for c in status.columns:
        wide[f"{c}_status"] = status[c]
    wide["speedup"] = (wide["plain_s"] / wide["pruned+hint_s"]).round(2)
    print(
        f"\n# machine {platform.machine()}, python {platform.python_version()}, numpy "
        f"{np.__version__}; {args.workers} CP-SAT workers, {args.time_limit:g} s limit\n"
    )
    print(markdown_table(wide.reset_index()))
    proved = int((table[table.model == "pruned+hint"].status == "optimal").sum())
    print(f"\nproved optimal with pruning + hint: {proved} of {len(paths)}")
    instance = mixed(args.moves, seed=11)
    problem = yardopt.build_problem(instance)
    started = time.perf_counter()
    bound = assignment_bound(problem)
    print(
        f"\nassignment bound for {args.moves} moves: {bound * problem.unit:,.1f} s in "
        f"{time.perf_counter() - started:.2f} s"
    )


if __name__ == "__main__":
    main()
