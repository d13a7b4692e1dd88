"""Tours per second: yardopt's aco against scikit-opt's ACA_TSP (issue [3]).

Both colonies run on kro124p's matrix. scikit-opt is timed over ``--iterations``
iterations of ``--ants`` ants (its tours are built and costed, no local search);
yardopt's aco runs ``--seconds`` and counts ants x iterations, each tour also
improved by 3-opt. scikit-opt is a peer for this comparison only, not a
dependency: ``pip install scikit-opt``.

Usage: python benchmarks/throughput.py [--instance kro124p] [--seconds 5]
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

import numpy as np

import yardopt
from yardopt.io.tsplib import read_tsplib

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "tsplib" / "atsp"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instance", default="kro124p")
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--ants", type=int, default=10)
    parser.add_argument("--iterations", type=int, default=20)
    args = parser.parse_args()
    inst = read_tsplib(SHARED / f"{args.instance}.atsp")
    matrix = inst.matrix.astype(float)
    print(
        f"# {inst.name} ({inst.dimension} nodes), machine {platform.machine()}, "
        f"python {platform.python_version()}, numpy {np.__version__}\n"
    )
    print("| solver | ants | iterations | seconds | tours/s | best cost | gap % |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    if not hasattr(np, "int"):
        np.int = int  # type: ignore[attr-defined]  # noqa: NPY001 - scikit-opt 0.6.6 needs it
    try:
        from sko.ACA import ACA_TSP
    except ImportError:
        print("| scikit-opt ACA_TSP | not installed (pip install scikit-opt) | | | | | |")
        sko_rate = None
    else:

        def length(route: np.ndarray) -> float:
            return float(matrix[route, np.roll(route, -1)].sum())

        colony = ACA_TSP(
            func=length,
            n_dim=inst.dimension,
            size_pop=args.ants,
            max_iter=args.iterations,
            distance_matrix=matrix + np.eye(len(matrix)),
        )
        started = time.perf_counter()
        _, best = colony.run()
        seconds = time.perf_counter() - started
        sko_rate = args.ants * args.iterations / seconds
        cost = float(np.ravel(best)[0])
        print(
            f"| scikit-opt ACA_TSP | {args.ants} | {args.iterations} | {seconds:.2f} | "
            f"{sko_rate:,.0f} | {cost:,.0f} | {100 * (cost / inst.optimum - 1):.2f} |"
        )
    result = yardopt.solve(
        inst.problem(), "aco", time_limit=args.seconds, seed=0, options={"ants": args.ants}
    )
    rate = args.ants * result.iterations / result.runtime
    print(
        f"| yardopt aco (ACS + 3-opt) | {args.ants} | {result.iterations} | "
        f"{result.runtime:.2f} | {rate:,.0f} | {result.cost:,.0f} | "
        f"{100 * (result.cost / inst.optimum - 1):.2f} |"
    )
    if sko_rate:
        print(f"\nyardopt builds and improves {rate / sko_rate:.0f} times as many tours per second")


if __name__ == "__main__":
    main()
