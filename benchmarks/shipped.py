"""The README's table: every shipped instance, every solver that takes it, the default
objective (``terminal``: lateness, then truck waiting, then empty travel, then the
makespan), one run each.

Usage: python benchmarks/shipped.py [--time-limit 10]
"""

from __future__ import annotations

import argparse
import math
import platform
import time
from pathlib import Path

import numpy as np
import pandas as pd

import yardopt
from yardopt.io.markdown import markdown_table

ROOT = Path(__file__).resolve().parent.parent
INSTANCES = ("ten_moves", "prncs_55", "mixed_150", "prncs_55_2rmg", "day_800_3rmg")
SOLVERS = ("fcfs", "nearest", "aco", "fleet", "ortools", "exact")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=10.0)
    args = parser.parse_args()
    rows = []
    started = time.perf_counter()
    for name in INSTANCES:
        instance = yardopt.read_instance(ROOT / "instances" / f"{name}.yaml")
        problem = yardopt.build_problem(instance)
        for solver in SOLVERS:
            if yardopt.available_solvers()[solver].supports(problem):
                continue
            result = yardopt.solve(instance, solver, time_limit=args.time_limit, seed=0)
            k = result.kpis or {}
            gap = result.gap
            rows.append(
                {
                    "instance": name,
                    "solver": solver,
                    "late moves": int(k["due_violations"]),
                    "lateness (s)": k["lateness"],
                    "mean truck wait (s)": k["truck_wait_mean"],
                    "empty travel (s)": k["empty_travel"],
                    "makespan (s)": k["makespan"],
                    "gap": "optimal"
                    if result.status == "optimal"
                    else (
                        ""
                        if gap is None
                        else "unbounded"
                        if math.isinf(gap)
                        else f"{100 * gap:.2f} % ({_level(result)})"
                    ),
                }
            )
    print(
        f"# {len(rows)} runs, {args.time_limit:g} s each, {time.perf_counter() - started:.0f} s; "
        f"{platform.machine()}, python {platform.python_version()}, numpy {np.__version__}\n"
    )
    print(markdown_table(pd.DataFrame(rows), digits=1))


def _level(result: yardopt.Result) -> str:
    """The level the lexicographic gap is on."""
    assert result.bound is not None
    for name, value, low in zip(result.cost.names, result.cost, result.bound, strict=True):
        if value > low + 1e-9 * max(1.0, abs(low)):
            return str(name)
    return ""


if __name__ == "__main__":
    main()
