"""Two cranes against one on the shipped yard instances (issue [6]).

One crane: ``aco``. Two and three cranes (identical copies of the instance's crane,
``yardopt.generate.with_cranes``, 25 m gantry-to-gantry): ``fleet``, and ``fcfs``
(each crane its zone, arrival order) as the terminal's practice. Every plan is
evaluated and validated by ``yardopt.solve``; the table gives the makespan, its
reduction against one crane, the interference wait and the double cycles.

Usage: python benchmarks/cranes.py [--time-limit 10] [--seeds 3]
"""

from __future__ import annotations

import argparse
import platform
import resource
import time
from pathlib import Path

import numpy as np
import pandas as pd

import yardopt
from yardopt.generate import with_cranes
from yardopt.io.markdown import markdown_table

ROOT = Path(__file__).resolve().parent.parent
INSTANCES = ("ten_moves", "prncs_55", "mixed_150")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--cranes", default="1,2,3")
    args = parser.parse_args()
    rows = []
    started = time.perf_counter()
    for name in INSTANCES:
        base = yardopt.read_instance(ROOT / "instances" / f"{name}.yaml")
        for k in (int(v) for v in args.cranes.split(",")):
            instance = with_cranes(base, k)
            for solver in ("aco",) if k == 1 else ("fleet", "fcfs"):
                seeds = range(args.seeds) if solver != "fcfs" else range(1)
                for seed in seeds:
                    t0 = time.perf_counter()
                    result = yardopt.solve(instance, solver, time_limit=args.time_limit, seed=seed)
                    wall = time.perf_counter() - t0
                    kpis = result.kpis
                    rows.append(
                        {
                            "instance": name,
                            "cranes": k,
                            "solver": solver,
                            "seed": seed,
                            "makespan": kpis["makespan"],
                            "interference_wait": kpis["interference_wait"],
                            "truck_wait_mean": kpis["truck_wait_mean"],
                            "double_cycles": kpis.get("double_cycles", np.nan),
                            "gap": result.gap,
                            "time": wall,
                            "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                        }
                    )
    frame = pd.DataFrame(rows)
    table = (
        frame.groupby(["instance", "cranes", "solver"], sort=False)
        .agg(
            runs=("seed", "size"),
            makespan=("makespan", "mean"),
            interference_wait=("interference_wait", "mean"),
            truck_wait_mean=("truck_wait_mean", "mean"),
            double_cycles=("double_cycles", "mean"),
            gap_to_bound=("gap", lambda g: f"{100 * np.nanmean(g.astype(float)):.2f} %"),
            time_s=("time", "mean"),
            rss_mib=("rss_mib", "max"),
        )
        .reset_index()
    )
    one = table[table["cranes"] == 1].set_index("instance")["makespan"]
    table.insert(
        5,
        "vs one crane",
        [f"{100 * (m / one[i] - 1):+.1f} %" for i, m in zip(table["instance"], table["makespan"],
                                                           strict=True)],
    )  # fmt: skip
    print(
        f"# {len(frame)} runs, {args.time_limit:g} s each, {time.perf_counter() - started:.0f} s; "
        f"{platform.machine()}, python {platform.python_version()}, numpy {np.__version__}\n"
    )
    print(markdown_table(table, digits=1))


if __name__ == "__main__":
    main()
