"""``yardopt solve``, ``report`` and ``validate``: a plan for an instance file, printed,
written or drawn; an HTML plan with work orders; an instance file and a written plan
checked. The instance file is a source (:mod:`yardopt.sources`), which answers what
differs by its kind: its plan files, how a written plan is checked, which options
apply."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import yardopt
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    add_rails_option,
    add_solve_options,
    check_out,
    count,
    figure_folder,
    kpi_table,
    level_lines,
    note,
    plotting,
    progress,
    read_source,
    say,
    solve_options,
    write_plan,
)
from yardopt.commands.figures import write_figures
from yardopt.plan_files import PLAN_SUFFIXES
from yardopt.sources import Source


def add_parser(subparsers: Subparsers) -> None:
    """``solve``, ``report`` and ``validate``."""
    p = add_command(subparsers, "solve", "optimise an instance's move order and print its KPIs",
                    run_solve, reads=("instance",), writes=("out",))  # fmt: skip
    p.add_argument("instance", help="instance file (.yaml, .json, GCSPET .dat, TSPLIB)")
    add_solve_options(p, solver="nearest", time_limit=30.0)
    p.add_argument("--cranes", type=count, help="work a yard instance with this many cranes")
    p.add_argument("--compare", help="also run this solver (e.g. fcfs) and show the change")
    p.add_argument(
        "--out",
        help="write the schedule (.csv, .json with the full result, .xlsx workbook with a "
        "sheet per crane's work order, .sched for GCSPET)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument(
        "--plot", type=figure_folder, help="write gantt.png, time_space.png and yard_map.png here"
    )
    add_rails_option(p)

    p = add_command(subparsers, "report", "write a self-contained HTML plan with work orders",
                    run_report, reads=("instance",), writes=("out",))  # fmt: skip
    p.add_argument("instance", help="instance file (.yaml or .json)")
    add_solve_options(p, solver="auto", time_limit=10.0)
    p.add_argument("--compare", default="fcfs", help="baseline to compare with ('' for none)")
    p.add_argument("--cranes", type=count, help="work the instance with this many cranes")
    p.add_argument("--out", required=True, help="HTML file to write")
    p.set_defaults(json=False)

    p = add_command(subparsers, "validate", "check an instance file (and a schedule against it)",
                    run_validate, reads=("instance", "schedule"))  # fmt: skip
    p.add_argument("instance")
    p.add_argument("--cranes", type=count, help="as solve --cranes: check a plan made so")
    p.add_argument(
        "--schedule", help="schedule CSV (or GCSPET .sched) as written by 'yardopt solve --out'"
    )
    add_rails_option(p)


def _solved(args: argparse.Namespace, source: Source) -> dict[str, yardopt.Result]:
    """The solver's result (progress on stderr) and the ``--compare`` baseline's (no
    progress lines), by solver name."""
    options: dict[str, Any] = dict(solve_options(args))
    with progress(args) as callbacks:
        result = yardopt.solve(source, args.solver, **options, callbacks=callbacks)
    results = {args.solver: result}
    if args.compare:
        if args.compare == args.solver:
            raise BadInput(f"--compare: {args.compare} is the solver itself")
        baseline: dict[str, Any] = {**options, "started": None}
        results[args.compare] = yardopt.solve(source, args.compare, **baseline)
    return results


def run_solve(args: argparse.Namespace) -> int:
    check_out(args.out, PLAN_SUFFIXES)
    source = read_source(args)
    results = _solved(args, source)
    result = results[args.solver]
    if args.out:
        write_plan(source, result, Path(args.out))
    written = write_figures(source, results, Path(args.plot)) if args.plot else []
    if args.json:
        say(json.dumps(_payload(results, args.compare), indent=1, default=str))
    else:
        for line in _solve_lines(source, results):
            say(line)
    if args.out:
        note(args, f"schedule written to {args.out}")
    for path in written:
        note(args, f"figure written to {path}")
    return 0


def _payload(results: dict[str, yardopt.Result], compare: str | None) -> dict[str, Any]:
    """``solve --json``: the result without its schedule, the baseline's inside it."""
    payload = next(iter(results.values())).to_dict()
    payload.pop("schedule", None)
    if compare:
        payload["compare"] = results[compare].to_dict()
        payload["compare"].pop("schedule", None)
    return payload


def _solve_lines(source: Source, results: dict[str, yardopt.Result]) -> list[str]:
    """What ``solve`` prints: the run, the objective level by level, late trains, the
    KPIs side by side (seconds, or the file's own units)."""
    result = next(iter(results.values()))
    seconds = result.time_unit == "s"
    lines = [
        f"{source.name}: {source.n_moves} moves, {source.n_cranes} crane(s)"
        + ("" if seconds else f" ({source.kind})")
        + f"; solver {result.solver}: {result.status} ({result.stop_reason}) in "
        f"{result.runtime:.2f} s",
        *level_lines(result, " s" if seconds else ""),
        *result.late_trains(),
    ]
    if result.kpis:
        lines.append(kpi_table(results, seconds=seconds))
    return lines


#: The kinds of source a report is written for: it draws the yard and its work orders.
REPORTED = ("yard",)


def run_report(args: argparse.Namespace) -> int:
    check_out(args.out, (".html", ".htm"))
    plotting()
    # lazy, as plotting(): the report draws its figures with matplotlib
    from yardopt.report import write_report

    source = read_source(args)
    if source.kind not in REPORTED:
        raise BadInput(
            f"{args.instance}: {args.command} applies to yard instances, not {source.kind} files"
        )
    results = _solved(args, source)
    compare = results.get(args.compare) if args.compare else None
    write_report(args.out, source.instance, results[args.solver], compare)
    note(args, f"report written to {args.out}")
    return 0


def run_validate(args: argparse.Namespace) -> int:
    source = read_source(args)
    if not source.plan_suffixes:  # no plan file to check against it
        raise BadInput(f"{args.instance}: validate checks yard and GCSPET files")
    say(f"{args.instance}: valid {source.describe()}")
    if not args.schedule:
        return 0
    path = Path(args.schedule)
    check = source.check_plan(path, instance_file=args.instance)
    if check.mismatch:
        say(f"{path}: INVALID ({check.mismatch})")
        return 1
    for line in check.problems:
        say(f"{path}: {line}")
    if check.problems:
        say(f"{path}: INVALID ({len(check.problems)} problem(s))")
        return 1
    say(f"{path}: valid schedule, {check.summary}")
    return 0
