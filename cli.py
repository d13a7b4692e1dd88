"""The ``yardopt`` command line: argument parsing and printing; the work is in the API.

Exit status: 0 done; 1 a checked schedule is invalid, or an internal error (a bug in
yardopt: the message asks for a report); 2 bad input (one line on stderr, no
traceback); 130 interrupted before any result.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import logging
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, ClassVar, NoReturn

import pandas as pd

import yardopt
from yardopt.errors import ModelError, SolverError, YardoptError
from yardopt.io import atomic_write
from yardopt.io.atomic import regular_file
from yardopt.motion.profiles import FAMILIES
from yardopt.objectives import COMPONENTS, OBJECTIVE_HELP
from yardopt.timing.evaluate import KPI_UNITS, is_count

#: What ``yardopt generate`` draws.
GENERATOR_KINDS = ("prncs", "mixed", "gcspet", "day")
#: Where internal errors should be reported.
BUG_REPORTS = "https://github.com/yardopt/yardopt/issues"


class BadInput(YardoptError):
    """A command-line argument the user must fix."""


# ---------------------------------------------------------------- printing


@contextlib.contextmanager
def _progress(args: argparse.Namespace) -> Iterator[list[Any]]:
    """The solver callbacks showing progress on stderr (none with ``-q`` or ``--json``):
    a live display on a terminal, a best-so-far line every 5 s elsewhere."""
    if getattr(args, "quiet", False) or getattr(args, "json", False):
        yield []
        return
    from yardopt.progress import ProgressDisplay

    # the display prints numbers and solver names only: the raw stream is safe
    stream = sys.stderr.raw if isinstance(sys.stderr, _Printable) else sys.stderr
    with ProgressDisplay(stream) as display:
        yield [display]


def _kpi_table(results: dict[str, yardopt.Result], *, seconds: bool = True) -> str:
    """KPIs side by side; ``seconds`` False for GCSPET's own time units."""
    names = list(results)
    keys = list(next(iter(results.values())).kpis or {})
    rows = []
    for key in keys:
        row: dict[str, Any] = {"kpi": key, "unit": KPI_UNITS.get(key, "") if seconds else ""}
        for name in names:
            value = (results[name].kpis or {}).get(key, math.nan)
            row[name] = f"{round(value):,}" if is_count(key) else f"{value:,.1f}"
        if len(names) == 2:
            new = (results[names[0]].kpis or {}).get(key, math.nan)
            base = (results[names[1]].kpis or {}).get(key, math.nan)
            # a change is a share of a positive baseline only
            row["change"] = f"{100 * (new - base) / base:+.1f} %" if base > 0 else ""
        rows.append(row)
    return pd.DataFrame(rows).set_index("kpi").to_string()


def _level_lines(result: yardopt.Result, unit: str) -> list[str]:
    """The objective, level by level, with each level's bound and gap."""
    from yardopt.objectives import gap_text, lexicographic_gap

    cost, bound = result.cost, result.bound
    lines = [f"objective {result.objective_name}:"]
    for i, (name, value) in enumerate(zip(cost.names, cost, strict=True)):
        text = f"  {name:<24} {value:>14,.1f}{unit}"
        if bound is not None:
            gap = lexicographic_gap((value,), (bound[i],)) or 0.0
            text += f"   lower bound {bound[i]:,.1f}{unit}, gap {gap_text(gap)}"
        lines.append(text)
    return lines


def _write_schedule(result: yardopt.Result, out: Path, instance: Any = None) -> None:
    if result.schedule is None:
        raise BadInput("--out: this problem has no schedule to write")
    suffix = out.suffix.lower()
    if suffix == ".xlsx":
        from yardopt.io.excel import write_workbook

        write_workbook(out, result, instance)
    elif suffix == ".json":
        atomic_write(out, json.dumps(result.to_dict(), indent=1, default=str))
    elif suffix == ".csv":
        buffer = io.StringIO()
        result.schedule.to_csv(buffer, index=False)
        atomic_write(out, buffer.getvalue())
        if result.trajectories is not None:  # several cranes: their gantry paths beside it
            buffer = io.StringIO()
            result.trajectories.to_csv(buffer, index=False)
            atomic_write(_trajectory_path(out), buffer.getvalue())
    else:
        raise BadInput(f"--out: unknown file type {suffix or '(none)'!r} (.csv, .json or .xlsx)")


def _write_sched(source: Any, result: yardopt.Result, out: Path) -> None:
    from yardopt.io.gcspet import trajectories_of, write_sched

    problem = source.problem(yardopt.parse_objective(result.objective_name))
    timing = problem.interference_timing(result.routes, result.order)
    write_sched(out, source.instance, trajectories_of(source.instance, timing.trajectories))


def _write_out(source: Any, result: yardopt.Result, out: Path) -> None:
    """``--out`` by the file's suffix and what the source can write."""
    if out.suffix.lower() == ".sched":
        if source.kind != "gcspet":
            raise BadInput("--out: .sched files hold GCSPET schedules only")
        _write_sched(source, result, out)
    else:
        _write_schedule(result, out, source.instance if source.kind == "yard" else None)


def _trajectory_path(schedule: Path) -> Path:
    return schedule.with_name(schedule.stem + ".trajectories.csv")


# ---------------------------------------------------------------- inputs and outputs

#: Per command, the arguments naming files it reads and files it writes.
READS = {
    "solve": ("instance",), "report": ("instance",), "validate": ("instance", "schedule"),
    "tsp": ("file",), "replan": ("instance", "plan", "events"), "simulate": ("instance",),
    "bench": ("instances",), "import": ("export", "mapping", "terminal"),
}  # fmt: skip
WRITES = {
    "solve": ("out",), "report": ("out",), "tsp": ("tour",), "replan": ("out",),
    "simulate": ("out", "trains_out", "plot"), "bench": ("out", "markdown", "plot"),
    "generate": ("out",), "motion": ("csv", "plot"), "import": ("out",),
}  # fmt: skip


def _files(args: argparse.Namespace, names: Sequence[str]) -> list[Path]:
    paths: list[Path] = []
    for name in names:
        value = getattr(args, name, None)
        for item in value if isinstance(value, list) else [value]:
            if item:
                path = Path(item)
                paths.append(path)
                if path.suffix.lower() == ".csv":  # a schedule's trajectories ride along
                    paths.append(_trajectory_path(path))
    return paths


def _refuse_overwriting_inputs(args: argparse.Namespace) -> None:
    """An output that is one of the command's inputs would destroy it: refused."""
    inputs = [p for p in _files(args, READS.get(args.command, ())) if p.exists()]
    for out in _files(args, WRITES.get(args.command, ())):
        for source in inputs:
            same = out.exists() and os.path.samefile(out, source)
            if same or out.resolve() == source.resolve():
                raise BadInput(f"{out}: is an input of this command ({source}); write elsewhere")


# ---------------------------------------------------------------- commands


def _solve_args(args: argparse.Namespace) -> dict[str, Any]:
    return {
        # the limit is the command's: reading the file counts (compiling does not)
        "started": args.started,
        "time_limit": args.time_limit,
        "seed": args.seed,
        "objective": args.objective,
        "max_iterations": args.iterations,
    }


def _source(args: argparse.Namespace, *, yard_only: bool = False) -> Any:
    """The instance file as a source (:mod:`yardopt.sources`), with ``--cranes``."""
    from yardopt.sources import YardSource, read_source

    source = read_source(args.instance)
    rails = getattr(args, "rails", None)
    if rails:
        if source.kind != "gcspet":
            raise BadInput(f"{args.instance}: --rails applies to GCSPET files")
        from dataclasses import replace

        from yardopt.sources import GcspetSource

        source = GcspetSource(replace(source.instance, rails=rails))
    cranes = getattr(args, "cranes", None)
    if (cranes or yard_only) and source.kind != "yard":
        what = "--cranes applies" if cranes else f"{args.command} applies"
        raise BadInput(f"{args.instance}: {what} to yard instances, not {source.kind} files")
    if cranes:
        from yardopt.generate import with_cranes

        source = YardSource(with_cranes(source.instance, cranes))
    return source


def _compare(args: argparse.Namespace, source: Any, solve_args: dict[str, Any]) -> Any:
    """The ``--compare`` baseline's result (no progress lines), or ``None``."""
    if not args.compare:
        return None
    if args.compare == args.solver:
        raise BadInput(f"--compare: {args.compare} is the solver itself")
    return yardopt.solve(source, args.compare, **(solve_args | {"started": None}))


def _save_png(fig: Any, path: Path) -> Path:
    from yardopt.plot.common import png_bytes

    atomic_write(path, png_bytes(fig))
    return path


#: What ``--out`` of solve and replan can write, by suffix.
SCHEDULE_SUFFIXES = (".csv", ".json", ".xlsx")


def _check_out(path: str | None, suffixes: Sequence[str]) -> None:
    """Refuse an ``--out`` that cannot be written before any work is done."""
    if not path:
        return
    out = Path(path)
    if out.suffix.lower() not in suffixes:
        shown = out.suffix or "(none)"
        raise BadInput(f"--out: unknown file type {shown!r} ({', '.join(suffixes)})")
    if not out.parent.is_dir():
        raise BadInput(f"--out: {out}: the folder {out.parent} does not exist")


def cmd_solve(args: argparse.Namespace) -> int:
    _check_out(args.out, (*SCHEDULE_SUFFIXES, ".sched"))
    source = _source(args)
    solve_args = _solve_args(args)
    with _progress(args) as callbacks:
        result = yardopt.solve(source, args.solver, **solve_args, callbacks=callbacks)
    results = {args.solver: result}
    compare = _compare(args, source, solve_args)
    if compare is not None:
        results[args.compare] = compare
    if args.out:
        _write_out(source, result, Path(args.out))
    written = _write_figures(source, results, Path(args.plot)) if args.plot else []
    if args.json:
        payload = result.to_dict()
        payload.pop("schedule", None)
        if args.compare:
            payload["compare"] = results[args.compare].to_dict()
            payload["compare"].pop("schedule", None)
        print(json.dumps(payload, indent=1, default=str))
    else:
        seconds = source.kind == "yard"
        print(
            f"{source.name}: {source.n_moves} moves, {source.n_cranes} crane(s)"
            + ("" if seconds else f" ({source.kind})")
            + f"; solver {result.solver}: {result.status} ({result.stop_reason}) in "
            f"{result.runtime:.2f} s"
        )
        for line in _level_lines(result, " s" if seconds else ""):
            print(line)
        for line in result.late_trains():
            print(line)
        if result.kpis:
            print(_kpi_table(results, seconds=seconds))
    if args.out:
        _note(args, f"schedule written to {args.out}")
    for path in written:
        _note(args, f"figure written to {path}")
    return 0


def _note(args: argparse.Namespace, text: str) -> None:
    """What was written where: on stderr, so stdout holds results only."""
    if not getattr(args, "quiet", False):
        print(text, file=sys.stderr)


def _plotting() -> Any:
    try:
        import yardopt.plot as plot
    except ImportError:
        raise BadInput("plots need matplotlib: pip install matplotlib") from None
    return plot


def _write_figures(source: Any, results: dict[str, Any], folder: Path) -> list[Path]:
    """The plan's figures as PNG files in ``folder`` (made if missing; atomically, one by
    one)."""
    plot = _plotting()
    folder.mkdir(parents=True, exist_ok=True)
    main = next(iter(results.values()))
    if source.kind == "gcspet":  # no yard layout: the cranes along the rails only
        inst = source.instance
        fig = plot.plot_time_space(
            main, safety_distance=float(inst.safety + 1), units=("bays", "time units")
        )
        return [_save_png(fig, folder / "time_space.png")]
    if source.kind != "yard":
        raise BadInput("--plot: figures are drawn for yard and GCSPET plans")
    instance = source.instance
    safety = instance.terminal.safety_distance if len(instance.cranes) > 1 else None
    figures = {
        "gantt.png": plot.plot_gantt(main),
        "time_space.png": plot.plot_time_space(main, safety_distance=safety),
        "yard_map.png": plot.plot_yard_compare(instance, dict(reversed(list(results.items()))))
        if len(results) > 1
        else plot.plot_yard_map(instance, main),
    }
    return [_save_png(fig, folder / name) for name, fig in figures.items()]


def cmd_report(args: argparse.Namespace) -> int:
    from yardopt.report import write_report

    _check_out(args.out, (".html", ".htm"))
    _plotting()
    source = _source(args, yard_only=True)
    solve_args = _solve_args(args)
    with _progress(args) as callbacks:
        result = yardopt.solve(source, args.solver, **solve_args, callbacks=callbacks)
    compare = _compare(args, source, solve_args)
    write_report(args.out, source.instance, result, compare)
    _note(args, f"report written to {args.out}")
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    source = _source(args)
    if source.kind == "gcspet":
        return _validate_gcspet(args, source.instance)
    if source.kind != "yard":
        raise BadInput(f"{args.instance}: validate checks yard and GCSPET files")
    instance = source.instance
    print(
        f"{args.instance}: valid instance {instance.name!r}: {instance.n_moves} moves, "
        f"{len(instance.cranes)} crane(s), {len(instance.terminal.tracks)} track(s), "
        f"{len(instance.terminal.trains)} train(s), {len(instance.terminal.lanes)} lane(s), "
        f"{len(instance.terminal.blocks)} block(s)"
    )
    if not args.schedule:
        return 0
    path = regular_file(args.schedule)
    try:
        schedule = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise BadInput(f"{path}: cannot read the schedule: {err}".splitlines()[0]) from None
    trajectories = None
    if len(instance.cranes) > 1:
        beside = _trajectory_path(path)
        try:
            trajectories = pd.read_csv(beside, keep_default_na=False, dtype={"move": str})
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError):
            raise BadInput(
                f"{beside}: several cranes: the trajectories written beside the schedule are needed"
            ) from None
    problems = yardopt.schedule_problems(instance, schedule, trajectories=trajectories)
    if problems:
        for line in problems:
            print(f"{path}: {line}")
        print(f"{path}: INVALID ({len(problems)} problem(s))")
        return 1
    print(f"{path}: valid schedule, makespan {schedule['end'].max():,.1f} s")
    return 0


def _validate_gcspet(args: argparse.Namespace, instance: Any) -> int:
    from yardopt.io.gcspet import read_sched
    from yardopt.timing.validate import gcspet_problems

    print(
        f"{args.instance}: valid GCSPET instance: {instance.n_jobs} jobs, "
        f"{instance.n_cranes} cranes, {int(instance.truck.sum())} truck jobs; rails "
        f"{instance.rails}, jobs numbered 0 to {instance.n_jobs - 1} in column order"
    )
    if not args.schedule:
        return 0
    path = Path(args.schedule)
    claimed, paths = read_sched(path, rails=instance.rails)
    fields = ("positions", "truck", "processing", "loading", "arrival")
    same = claimed.n_jobs == instance.n_jobs and claimed.n_cranes == instance.n_cranes
    if same:  # the schedule's copy of the instance: the same columns, or the .dat's by id
        by_id = {int(i): c for c, i in enumerate(claimed.ids)}
        orders = [list(range(instance.n_jobs)), [by_id.get(c, -1) for c in range(instance.n_jobs)]]
        same = (claimed.crane_starts == instance.crane_starts).all() and any(
            -1 not in cols and all((getattr(claimed, f)[cols] == getattr(instance, f)).all()
                                   for f in fields)
            for cols in orders
        )  # fmt: skip
    if not same:
        print(f"{path}: INVALID (its instance lines are not {args.instance})")
        return 1
    problems = gcspet_problems(claimed, paths)
    if problems:
        for line in problems:
            print(f"{path}: {line}")
        print(f"{path}: INVALID ({len(problems)} problem(s))")
        return 1
    ends = max(float(t.max()) for _, t, _ in paths.values())
    print(f"{path}: valid schedule, last trajectory point at t = {ends:g}")
    return 0


def cmd_solvers(args: argparse.Namespace) -> int:
    from yardopt.registry import unavailable

    for name, solver in sorted(yardopt.available_solvers().items()):
        caps = solver.capabilities
        words = ", ".join([*caps.words(), "objectives: " + ", ".join(
            c for c in COMPONENTS if c in caps.components
        )])  # fmt: skip
        print(f"{name:<10} {solver.description}  [{words}]")
    for name, reason in sorted(unavailable().items()):
        print(f"{name:<10} not available: {reason}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from yardopt.bench import instance_paths, run_sweep, specs_for, summary_markdown

    paths = instance_paths(args.instances)
    if not paths:
        raise BadInput("bench: no instance files found")
    for path in paths:
        if not Path(path).exists():
            raise BadInput(f"{path}: no such file")
    installed = yardopt.available_solvers()
    solvers = [s.strip() for s in args.solvers.split(",") if s.strip()]
    unknown = [s for s in solvers if s not in installed]
    if unknown:
        raise BadInput(
            f"--solvers: unknown solver {unknown[0]!r} (installed: {', '.join(sorted(installed))})"
        )
    cluster = args.cluster or os.environ.get("YARDOPT_DASK_SCHEDULER")
    cores = max(1, (os.cpu_count() or 1) // max(1, args.workers)) if not cluster else 1
    specs = specs_for(
        paths,
        solvers,
        list(range(args.seeds)),
        args.time_limit,
        iterations=args.iterations,
        deterministic_runs=args.deterministic_runs,
        cores=cores,
    )
    where = f"Dask cluster {cluster}" if cluster else f"{args.workers} worker process(es)"
    if not args.quiet:
        most = sum(spec.time_limit or 0.0 for spec in specs) / max(1, args.workers)
        print(
            f"bench: {len(specs)} runs on {where}, {cores} core(s) per run; at most about "
            f"{most:,.0f} s of search (the time limits)",
            file=sys.stderr,
        )
    started = time.perf_counter()

    def progress(row: dict[str, Any], done: int, total: int) -> None:
        if args.quiet:
            return
        gap = row.get("gap")
        shown = f"{100 * gap:.3f} %" if isinstance(gap, float) and gap == gap else row["status"]
        filled = int(30 * done / max(total, 1))
        elapsed = time.perf_counter() - started
        # what is left at the pace so far (done and total count only runs not resumed)
        eta = elapsed / max(done, 1) * (total - done)
        print(
            f"[{'#' * filled}{'.' * (30 - filled)}] {done}/{total} {elapsed:6.0f} s, "
            f"about {eta:,.0f} s left  {row['instance']} {row['solver']} seed {row['seed']}: "
            f"{shown}",
            file=sys.stderr,
        )

    runs = run_sweep(specs, workers=args.workers, out=args.out, cluster=cluster, progress=progress)
    text = summary_markdown(runs)
    print(text)
    if args.markdown:
        atomic_write(args.markdown, text + "\n")
    if args.plot:
        _save_png(_plotting().plot_bench(runs), Path(args.plot))
    return 0


def cmd_tsp(args: argparse.Namespace) -> int:
    from yardopt.io.tsplib import write_tour
    from yardopt.sources import TsplibSource, read_source

    source = read_source(args.file)
    if not isinstance(source, TsplibSource):
        raise BadInput(f"{args.file}: tsp takes TSPLIB .tsp or .atsp files")
    if args.optimum is not None:
        from dataclasses import replace

        source = TsplibSource(replace(source.instance, optimum=args.optimum))
    instance = source.instance
    with _progress(args) as callbacks:
        result = yardopt.solve(
            source,
            args.solver,
            time_limit=args.time_limit,
            max_iterations=args.iterations,
            seed=args.seed,
            callbacks=callbacks,
        )
    tour = [0, *result.routes[0]]
    cost = result.components["tour"]  # re-costed from the file's matrix by the source
    line = (
        f"{instance.name} ({instance.kind}, {instance.dimension} nodes): {args.solver} "
        f"tour cost {cost:g} in {result.runtime:.2f} s, {result.iterations} iterations"
    )
    if instance.optimum:
        line += f"; optimum {instance.optimum:g}, gap {100 * (cost / instance.optimum - 1):.3f} %"
    print(line)
    if args.tour:
        write_tour(
            args.tour,
            tour,
            name=f"{instance.name}.{args.solver}.tour",
            comment=f"cost {cost:g}, yardopt {args.solver} seed {args.seed}",
        )
        _note(args, f"tour written to {args.tour}")
    return 0


#: Default axis limits for ``yardopt motion``: Liebherr RMG speeds, assumed accelerations.
AXIS_DEFAULTS = {"trolley": (1.67, 0.3), "gantry": (1.92, 0.1)}


def cmd_motion(args: argparse.Namespace) -> int:
    from yardopt.motion.compare import compare_profiles

    speed, accel = AXIS_DEFAULTS[args.axis]
    speed = args.speed or speed
    accel = args.acceleration or accel
    yardopt.AxisLimits(speed, accel)  # the bounds of a crane's drives, before any table
    table, _, runs = compare_profiles(
        args.distance, speed, accel, args.cable_length, args.swing_limit, args.residual_limit
    )
    print(
        f"{args.axis}: {args.distance:g} m at up to {speed:g} m/s and {accel:g} m/s^2, cable "
        f"{args.cable_length:g} m, swing limit {args.swing_limit:g} deg, residual limit "
        f"{args.residual_limit:g} deg (swing simulated non-linearly)"
    )
    shown = table.copy()
    for col in ("duration", "overhead"):
        shown[col] = shown[col].map(lambda v: f"{v:.2f} s")
    for col in ("peak_swing", "residual_swing"):
        shown[col] = shown[col].map(lambda v: f"{v:.3f} deg")
    shown["ok"] = shown["ok"].map({True: "yes", False: "NO"})
    print(shown.to_string())
    run = runs[args.profile]
    if args.csv:
        buffer = io.StringIO()
        run[["t", "x", "v", "a", "theta"]].to_csv(buffer, index=False)
        atomic_write(args.csv, buffer.getvalue())
        _note(args, f"{args.profile} profile written to {args.csv}")
    if args.plot:
        _save_png(_plotting().plot_motion(runs, swing_limit_deg=args.swing_limit), Path(args.plot))
        _note(args, f"figure written to {args.plot}")
    return 0


def cmd_generate(args: argparse.Namespace) -> int:
    from yardopt import generate

    if args.kind == "gcspet":
        from yardopt.io.gcspet import write_dat

        if args.moves is None:
            raise BadInput("generate gcspet: --moves (the jobs) is required")
        if args.flatcars is not None or args.csv:
            raise BadInput("--flatcars and --csv apply to yard instances only")
        inst = generate.gcspet(
            args.moves, args.cranes or 2, args.truck_share, seed=args.seed, name=args.name
        )
        write_dat(args.out, inst)
        print(f"wrote {args.out}: GCSPET {inst.n_jobs} jobs, {inst.n_cranes} cranes")
        return 0
    if args.kind == "day":
        if args.flatcars is not None:
            raise BadInput("--flatcars applies to prncs instances only (day: --wagons)")
        instance = generate.day(
            args.trains, args.wagons, args.truck_moves if args.truck_moves is not None else (
                args.moves if args.moves is not None else 500
            ), args.cranes or 4, args.hours, tracks=args.tracks, seed=args.seed, name=args.name,
        )  # fmt: skip
        yardopt.write_instance(instance, args.out, moves_csv=args.csv)
        print(
            f"wrote {args.out}: {instance.n_moves} moves, {len(instance.terminal.trains)} "
            f"trains, {len(instance.cranes)} cranes ({instance.description})"
        )
        return 0
    if args.moves is None:
        raise BadInput(f"generate {args.kind}: --moves is required")
    if args.kind == "prncs":
        instance = generate.prncs(args.moves, args.flatcars, seed=args.seed, name=args.name)
    else:
        if args.flatcars is not None:
            raise BadInput("--flatcars applies to prncs instances only")
        instance = generate.mixed(args.moves, seed=args.seed, name=args.name)
    if args.cranes:
        from yardopt.generate import with_cranes

        instance = with_cranes(instance, args.cranes)
    yardopt.write_instance(instance, args.out, moves_csv=args.csv)
    print(f"wrote {args.out}: {instance.n_moves} moves ({instance.description})")
    return 0


def cmd_warmup(args: argparse.Namespace) -> int:
    from yardopt.api import prepare

    installed = yardopt.available_solvers()
    names = [s.strip() for s in args.solvers.split(",") if s.strip()] or sorted(installed)
    unknown = [n for n in names if n not in installed]
    if unknown:
        raise BadInput(f"--solvers: unknown solver {unknown[0]!r} (installed: "
                       f"{', '.join(sorted(installed))})")  # fmt: skip
    for name in names:
        began = time.perf_counter()
        prepare(name)  # the timing kernels, and the solver's own where it has some
        what = "compiled" if installed[name].kernels else "no kernels of its own"
        print(f"{name}: ready, {what} ({time.perf_counter() - began:.1f} s)")
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    from yardopt.io.tos import import_instance

    if Path(args.out).suffix.lower() not in (".yaml", ".yml", ".json"):
        raise BadInput(f"--out: an instance file is .yaml or .json, got {args.out!r}")
    instance = import_instance(args.export, args.mapping, args.terminal, name=args.name)
    yardopt.write_instance(instance, args.out, moves_csv=args.csv)
    kept = sorted({k for m in instance.moves for k, _ in m.metadata})
    start = f", day starts {instance.start.isoformat()}" if instance.start else ""
    print(
        f"wrote {args.out}: {instance.n_moves} moves from {args.export} on "
        f"{len(instance.cranes)} cranes{start}"
        + (f"; kept as move fields: {', '.join(kept)}" if kept else "")
    )
    return 0


def cmd_replan(args: argparse.Namespace) -> int:
    from yardopt.model import clock

    _check_out(args.out, SCHEDULE_SUFFIXES)
    instance = yardopt.read_instance(args.instance)
    now = clock.seconds(args.now, "--now", instance.start)
    if not (math.isfinite(now) and now >= 0):
        raise BadInput(f"--now: must be at or after the instance's start, got {args.now!r}")
    plan = yardopt.read_plan(args.plan)
    events = yardopt.read_events(args.events, instance.start) if args.events else []
    try:
        with _progress(args) as callbacks:
            result = yardopt.replan(
                instance,
                plan,
                events,
                now,
                solver=args.solver,
                time_limit=args.time_limit,
                max_iterations=args.iterations,
                seed=args.seed,
                objective=args.objective,
                stability=args.stability,
                horizon=args.horizon,
                slack=args.slack,
                callbacks=callbacks,
                started=args.started,
            )
    except ModelError as err:  # the plan or the events do not fit the day: say which file
        if err.source:
            raise
        named = {"events": args.events, "plan": args.plan, "now": "--now"}.get(err.field)
        raise ModelError(err.field, err.problem, named or args.plan) from None
    _write_schedule(result, Path(args.out), instance)
    if args.json:
        payload = result.to_dict()
        payload.pop("schedule", None)
        print(json.dumps(payload, indent=1, default=str))
    else:
        print(f"{instance.name}: {result.message}")
        print(f"solver {result.solver}: {result.status} in {result.runtime:.2f} s (the whole call)")
        for line in result.late_trains():
            print(line)
        print(_kpi_table({"whole day": result}))
    _note(args, f"schedule written to {args.out}")
    return 0


def _throttled(every: float) -> Callable[[str], None]:
    """A progress line on stderr at most every ``every`` seconds (a run's end always)."""
    last = [-math.inf]

    def say(text: str) -> None:
        now = time.perf_counter()
        if text.startswith("run ") or now - last[0] >= every:
            last[0] = now
            print(text, file=sys.stderr)

    return say


def cmd_simulate(args: argparse.Namespace) -> int:
    from yardopt.day.simulation import POLICIES, summary

    instance = yardopt.read_instance(args.instance)
    policies = [p.strip() for p in args.policy.split(",") if p.strip()]
    unknown = [p for p in policies if p not in POLICIES]
    if unknown or not policies:
        raise BadInput(f"--policy: unknown {unknown[0] if unknown else '(none)'!r} "
                       f"(one or more of {', '.join(POLICIES)})")  # fmt: skip
    deviations = yardopt.parse_deviations(args.deviation)
    progress = None if args.quiet else _throttled(5.0)
    kept: list[Any] = []
    runs = yardopt.simulate_runs(
        instance,
        policies,
        deviations,
        runs=args.runs,
        seed=args.seed,
        plan_time=args.plan_time,
        replan_time=args.replan_time,
        every=args.every,
        stability=args.stability,
        slack=args.slack,
        progress=progress,
        keep=kept,
    )
    buffer = io.StringIO()
    runs.to_csv(buffer, index=False)
    atomic_write(Path(args.out), buffer.getvalue())
    if args.trains_out:
        from yardopt.day.simulation import trains_table

        buffer = io.StringIO()
        trains_table(kept).to_csv(buffer, index=False)
        atomic_write(Path(args.trains_out), buffer.getvalue())
        _note(args, f"per-train lateness written to {args.trains_out}")
    table = summary(runs)
    if args.json:
        print(table.to_json(orient="records", indent=1))
    else:
        print(f"{instance.name}: {args.runs} drawn days ({deviations}) per policy")
        print(table.set_index("policy").T.to_string(float_format=lambda v: f"{v:,.2f}"))
    _note(args, f"runs written to {args.out}")
    if args.plot:
        _save_png(_plotting().plot_runs(runs), Path(args.plot))
        _note(args, f"figure written to {args.plot}")
    return 0


# ---------------------------------------------------------------- parser


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _whole(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {text!r}")
        return value

    return parse


_count, _seed = _whole(1), _whole(0)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, status 2, like every bad input
        self.exit(2, f"{self.prog}: error: {message}\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults in ``--help``; descriptions as written."""


def _objective_help() -> str:
    named = "; ".join(f"{k}: {v}" for k, v in OBJECTIVE_HELP.items())
    return (
        "a name, or levels compared lexicographically ('lateness>truck_waiting') each a "
        "weighted sum ('lateness=1000,truck_waiting=1,empty_travel=0.1'); components: "
        f"{', '.join(COMPONENTS)}. Names: {named}. Default: terminal (yard), "
        "makespan_waiting (GCSPET), tour (TSPLIB)"
    )


def _common() -> _Parser:
    """Options every subcommand takes."""
    common = _Parser(add_help=False)
    common.add_argument("-v", "--verbose", action="store_true", help="log to stderr")
    common.add_argument("-q", "--quiet", action="store_true", help="nothing but results")
    return common


def _add_solve_options(
    p: argparse.ArgumentParser, *, solver: str, time_limit: float | None
) -> None:
    """The options of every command that solves: solver, limits, seed, objective."""
    p.add_argument(
        "--solver",
        default=solver,
        help="solver name (see 'yardopt solvers'), or auto: aco for one crane's tour-like "
        "objectives, fleet otherwise",
    )
    p.add_argument(
        "--time-limit",
        type=_positive_float,
        default=time_limit,
        help="seconds of wall time, everything counted",
    )
    p.add_argument("--iterations", type=_count, help="iteration limit")
    p.add_argument("--seed", type=_seed, default=0, help="seed of stochastic solvers")
    p.add_argument("--objective", help=_objective_help())


def _add_rails_option(p: argparse.ArgumentParser) -> None:
    from yardopt.io.gcspet import RAILS

    p.add_argument("--rails", choices=RAILS, default=None,
                   help="GCSPET files: 'bounded', GCSPET.jl's crane zones inside bays 1 to n "
                   "(the default), or 'open', the rails running on past the end bays")  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    common = _common()
    parser: argparse.ArgumentParser = _Parser(
        prog="yardopt",
        description="Crane paths and schedules for rail-mounted gantry cranes.",
        parents=[common],
    )
    parser.add_argument("--version", action="version", version=yardopt.__version__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name: str, text: str) -> Any:
        return sub.add_parser(name, help=text, description=text, parents=[common],
                              formatter_class=_Help)  # fmt: skip

    p = command("solve", "optimise an instance's move order and print its KPIs")
    p.add_argument("instance", help="instance file (.yaml, .json, GCSPET .dat, TSPLIB)")
    _add_solve_options(p, solver="nearest", time_limit=30.0)
    p.add_argument("--cranes", type=_count, help="work a yard instance with this many cranes")
    p.add_argument("--compare", help="also run this solver (e.g. fcfs) and show the change")
    p.add_argument(
        "--out",
        help="write the schedule (.csv, .json with the full result, .xlsx workbook with a "
        "sheet per crane's work order, .sched for GCSPET)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", help="write gantt.png, time_space.png and yard_map.png here")
    _add_rails_option(p)
    p.set_defaults(run=cmd_solve)

    p = command("report", "write a self-contained HTML plan with work orders")
    p.add_argument("instance", help="instance file (.yaml or .json)")
    _add_solve_options(p, solver="auto", time_limit=10.0)
    p.add_argument("--compare", default="fcfs", help="baseline to compare with ('' for none)")
    p.add_argument("--cranes", type=_count, help="work the instance with this many cranes")
    p.add_argument("--out", required=True, help="HTML file to write")
    p.set_defaults(run=cmd_report, json=False)

    p = command("validate", "check an instance file (and a schedule against it)")
    p.add_argument("instance")
    p.add_argument("--cranes", type=_count, help="as solve --cranes: check a plan made so")
    p.add_argument(
        "--schedule", help="schedule CSV (or GCSPET .sched) as written by 'yardopt solve --out'"
    )
    _add_rails_option(p)
    p.set_defaults(run=cmd_validate)

    p = command("solvers", "list installed solvers and what each supports")
    p.set_defaults(run=cmd_solvers)

    p = command("bench", "benchmark solvers on instance files or folders")
    p.add_argument("instances", nargs="+", help="yard, GCSPET and TSPLIB files, or folders")
    p.add_argument("--solvers", default="aco,ortools,nearest,fcfs")
    p.add_argument("--seeds", type=_count, default=10)
    p.add_argument(
        "--deterministic-runs", type=_count, default=1, help="runs of solvers that ignore the seed"
    )
    p.add_argument("--time-limit", type=_positive_float, default=10.0, help="seconds per run")
    p.add_argument("--iterations", type=_count, help="iteration limit per run")
    p.add_argument("--workers", type=_count, default=1, help="parallel runs on this machine")
    p.add_argument("--cluster", help="Dask scheduler address (or YARDOPT_DASK_SCHEDULER)")
    p.add_argument("--out", default="bench_runs.csv", help="run table; resumed if it exists")
    p.add_argument("--markdown", help="write the summary table")
    p.add_argument("--plot", help="write gap-vs-time and convergence figures (PNG)")
    p.set_defaults(run=cmd_bench)

    p = command("tsp", "solve a TSPLIB TSP/ATSP file (closed tour)")
    p.add_argument("file", help=".tsp or .atsp file")
    p.add_argument("--solver", default="aco")
    p.add_argument("--time-limit", type=_positive_float, default=10.0, help="seconds")
    p.add_argument("--iterations", type=_count)
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument(
        "--optimum",
        type=_positive_float,
        help="known optimum, for the gap (default: optima.csv beside the file)",
    )
    p.add_argument("--tour", help="write a TSPLIB TOUR file")
    p.set_defaults(run=cmd_tsp)

    p = command("motion", "compare swing-control profiles for one axis move")
    p.add_argument("--distance", type=_positive_float, required=True, help="m")
    p.add_argument("--cable-length", type=_positive_float, required=True, help="m")
    p.add_argument("--axis", choices=["trolley", "gantry"], default="trolley")
    p.add_argument(
        "--profile", choices=list(FAMILIES), default="zv", help="family written by --csv"
    )
    p.add_argument("--swing-limit", type=_positive_float, default=2.0, help="deg")
    p.add_argument("--residual-limit", type=_positive_float, default=0.5, help="deg")
    p.add_argument("--speed", type=_positive_float, help="m/s (default: the axis's)")
    p.add_argument("--acceleration", type=_positive_float, help="m/s^2")
    p.add_argument("--csv", help="write the chosen profile's replay: t, x, v, a, theta")
    p.add_argument("--plot", help="write a PNG of position, velocity and swing")
    p.set_defaults(run=cmd_motion)

    p = command("generate", "write a seeded random instance")
    p.add_argument("kind", choices=sorted(GENERATOR_KINDS))
    p.add_argument("--moves", type=_count, help="moves (GCSPET: jobs; day: truck moves)")
    p.add_argument("--cranes", type=_count, help="cranes sharing the rails")
    p.add_argument(
        "--truck-share", type=float, default=0.3, help="GCSPET: share of truck jobs (0.1-0.5)"
    )
    p.add_argument("--flatcars", type=_count, help="wagons in the train (prncs)")
    p.add_argument("--trains", type=_count, default=16, help="day: trains in the day")
    p.add_argument("--wagons", type=_count, default=25, help="day: 80 ft wagons a train")
    p.add_argument("--truck-moves", type=int, help="day: gate trucks to and from the yard")
    p.add_argument("--hours", type=_positive_float, default=24.0, help="day: its length")
    p.add_argument("--tracks", type=_count, default=4, help="day: tracks under the cranes")
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--name")
    p.add_argument("--csv", action="store_true", help="put the moves in a CSV beside the file")
    p.add_argument("--out", required=True)
    p.set_defaults(run=cmd_generate)

    p = command("warmup", "compile the solvers' kernels now (once per version), not in a solve")
    p.add_argument("--solvers", default="", help="comma-separated (default: every installed)")
    p.set_defaults(run=cmd_warmup)

    p = command("import", "turn a terminal operating system's CSV export into an instance")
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
    p.set_defaults(run=cmd_import)

    p = command("replan", "plan the rest of the day again after events, keeping what is under way")
    p.add_argument("instance", help="the day's instance file (.yaml or .json)")
    p.add_argument("--plan", required=True, help="the plan being worked (yardopt solve --out CSV)")
    p.add_argument("--events", help="what has changed: events CSV or JSON (docs/replanning.md)")
    p.add_argument("--now", required=True,
                   help="time of the re-plan: seconds, HH:MM (a clock time when the instance "
                   "has a start, else from 0) or a date-time")  # fmt: skip
    p.add_argument("--out", required=True, help="write the whole day's new schedule (.csv/.json)")
    _add_solve_options(p, solver="fleet", time_limit=1.0)
    p.add_argument(
        "--stability",
        type=float,
        default=300.0,
        help="seconds of truck waiting a work order of the next hour is worth keeping on "
        "its crane (0: free to move)",
    )
    p.add_argument("--horizon", type=_positive_float, default=3600.0,
                   help="work orders issued this far ahead (s)")  # fmt: skip
    p.add_argument("--slack", type=float, default=0.0,
                   help="plan each due move (a train's) to end this many s early")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=cmd_replan)

    p = command("simulate", "run drawn days under dispatch policies and compare what they realise")
    p.add_argument("instance", help="the day's instance file (.yaml or .json)")
    p.add_argument("--policy", default="static,replan,fcfs,nearest",
                   help="comma list of static, replan, fcfs, nearest")  # fmt: skip
    p.add_argument(
        "--deviation",
        default="truck=N(0,600),train=N(0,900)",
        help="what differs from the plan: truck=N(mean,sd), train=N(mean,sd), noshow=SHARE, "
        "breakdown=PER_CRANE_DAY@REPAIR_S, delay=SHARE@EXTRA_S, truck_notice=S, train_notice=S",
    )
    p.add_argument(
        "--seed", type=_seed, default=0, help="first run's seed (runs: seed, seed+1, ...)"
    )
    p.add_argument("--runs", type=_count, default=30,
                   help="drawn days per policy (800 moves: minutes a run)")  # fmt: skip
    p.add_argument("--plan-time", type=_positive_float, default=30.0,
                   help="seconds for the morning plan (fleet)")  # fmt: skip
    p.add_argument("--replan-time", type=_positive_float, default=0.5,
                   help="seconds per re-plan (policy replan)")  # fmt: skip
    p.add_argument("--every", type=float, default=300.0,
                   help="the planner's cycle (s): news is planned in at its next tick")  # fmt: skip
    p.add_argument("--stability", type=float, default=300.0, help="as in yardopt replan")
    p.add_argument("--slack", type=float, default=900.0,
                   help="the replan policy's time in hand before due times (s)")  # fmt: skip
    p.add_argument("--out", default="runs.csv", help="the runs table (CSV)")
    p.add_argument("--trains-out", help="also write every train's lateness per run (CSV)")
    p.add_argument("--plot", help="write a PNG comparing the policies across runs")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=cmd_simulate)
    return parser


class _Printable(io.TextIOBase):
    """A text stream that shows control characters as escapes: a name in a file cannot
    move the cursor, clear the screen or retitle the terminal when it is printed."""

    _CONTROL: ClassVar[dict[int, str]] = {
        c: f"\\x{c:02x}" for c in [*range(32), 127] if chr(c) not in "\n\t"
    }

    def __init__(self, stream: Any) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        self._stream.write(text.translate(self._CONTROL))
        return len(text)

    def flush(self) -> None:
        self._stream.flush()

    def isatty(self) -> bool:
        try:
            return bool(self._stream.isatty())
        except ValueError:  # closed (pytest's capture, at exit)
            return False

    @property
    def raw(self) -> Any:
        """The stream itself, for yardopt's own display (carriage returns and all)."""
        return self._stream

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def main(argv: Sequence[str] | None = None) -> int:
    streams = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = _Printable(sys.stdout), _Printable(sys.stderr)
    try:
        return _main(argv)
    finally:
        sys.stdout, sys.stderr = streams


def _main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    started = time.perf_counter()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help, --version, or a usage error (already printed)
        return int(done.code or 0)
    args.started = started
    # notices (compiling kernels the first time) on stderr unless -q; all with -v
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(name)s: %(message)s"))
    log = logging.getLogger("yardopt")
    log.addHandler(handler)
    log.setLevel(logging.INFO if args.verbose else logging.ERROR if args.quiet else logging.WARNING)
    try:
        _refuse_overwriting_inputs(args)
        return int(args.run(args))
    except YardoptError as err:
        print(f"yardopt: error: {err}".splitlines()[0], file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader (e.g. head) closed the pipe: not an error
        sys.stdout = open(os.devnull, "w")
        return 0
    except KeyboardInterrupt:
        print("yardopt: interrupted", file=sys.stderr)
        return 130
    except OSError as err:
        print(f"yardopt: error: {err.filename or ''}: {err.strerror or err}", file=sys.stderr)
        return 2
    except (SolverError, Exception) as err:  # a bug in yardopt, not the user's doing
        if args.verbose:
            import traceback

            traceback.print_exc()
        text = f"{type(err).__name__}: {err}".splitlines()[0]
        print(
            f"yardopt: internal error: {text} (a bug in yardopt; please report it with the "
            f"command and the input at {BUG_REPORTS}; -v shows the traceback)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
