"""Plan files: the files a solved plan is written to, and how a written plan is checked
against its instance, independently of the solver that made it.

Every timed source writes the schedule files of :data:`SCHEDULE_SUFFIXES` (a schedule
CSV with, for several cranes, their trajectories beside it; the whole result as JSON;
an Excel workbook); GCSPET files also write GCSPET.jl's ``.sched`` (the instance and each
crane's trajectory). A yard schedule is checked by the validator
(:func:`~yardopt.timing.validate.schedule_problems`), a ``.sched`` file by GCSPET's rules
(:func:`~yardopt.timing.validate.gcspet_problems`) once its instance lines are found to
be the instance's. The sources (:mod:`yardopt.sources`) answer with these for their kind.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from yardopt.errors import ModelError
from yardopt.io.excel import write_workbook
from yardopt.io.gcspet import GcspetInstance, read_sched, trajectories_of, write_sched
from yardopt.io.schedule import CellError, read_pair, read_schedule, trajectory_path, write_schedule
from yardopt.model import Instance
from yardopt.result import Result
from yardopt.timing.problem import Problem
from yardopt.timing.validate import gcspet_problems, schedule_problems

#: The plan files every timed source writes: the schedule CSV (with several cranes
#: their trajectories beside it), the whole result as JSON, an Excel workbook.
SCHEDULE_SUFFIXES = (".csv", ".json", ".xlsx")
#: Every plan file some source writes (GCSPET's ``.sched`` besides the schedules).
PLAN_SUFFIXES = (*SCHEDULE_SUFFIXES, ".sched")


class DoesNotApply(ModelError):
    """An option or a plan file a source does not take: ``field`` names the option
    (``rails``, ``cranes``; empty for a plan file), ``problem`` says why."""


@dataclass(frozen=True)
class PlanCheck:
    """What checking a written plan against its instance found.

    Attributes
    ----------
    problems
        Each rule the plan breaks, one line each.
    mismatch
        Why the file is not a plan of this instance at all (``""`` where it is).
    summary
        A valid plan's headline ("makespan 1,234.5 s").
    """

    problems: tuple[str, ...] = ()
    mismatch: str = ""
    summary: str = ""

    @property
    def valid(self) -> bool:
        """Whether the plan is the instance's and breaks no rule."""
        return not self.problems and not self.mismatch


def cannot_write(path: str | Path, suffixes: tuple[str, ...]) -> DoesNotApply:
    """Why a source that writes ``suffixes`` cannot write ``path``."""
    suffix = Path(path).suffix.lower()
    if suffix == ".sched":
        problem = ".sched files hold GCSPET schedules only"
    elif not suffixes:
        problem = "this problem has no schedule to write"
    else:
        problem = f"unknown file type {suffix or '(none)'!r} ({', '.join(suffixes)})"
    return DoesNotApply("", problem, str(path))


def write_schedule_file(result: Result, path: str | Path, yard: Instance | None = None) -> None:
    """A schedule file by its suffix (:data:`SCHEDULE_SUFFIXES`), atomically; the
    workbook draws the ``yard``'s work orders where there is one.

    Raises
    ------
    DoesNotApply
        If the suffix is not a schedule file's, or the result has no schedule.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in SCHEDULE_SUFFIXES:
        raise cannot_write(path, SCHEDULE_SUFFIXES)
    if result.schedule is None:
        raise cannot_write(path, ())
    if suffix == ".xlsx":
        write_workbook(path, result, yard)
    else:  # with several cranes their trajectories beside it
        write_schedule(path, result)


def check_schedule_file(instance: Instance, path: str | Path) -> PlanCheck:
    """A schedule CSV checked by the validator; with several cranes with the
    trajectories written beside it (:func:`~yardopt.io.schedule.trajectory_path`),
    found to be written with it (:func:`~yardopt.io.schedule.read_pair`). A cell that is
    not what its column holds (text where a number belongs) is a problem of the plan.

    Raises
    ------
    ModelError
        If the schedule cannot be read, or with several cranes its trajectories, or the
        two files are not of one plan.
    """
    beside = trajectory_path(path)
    try:
        if len(instance.cranes) == 1:  # one crane never meets another: no trajectories
            schedule, trajectories = read_schedule(path), None
        else:
            schedule, trajectories = read_pair(path)
    except CellError as err:
        line = f"{err.field}: {err.problem}" if err.source == str(path) else str(err)
        return PlanCheck((line,))
    except ModelError as err:
        if err.source != str(beside):
            raise
        raise ModelError(
            "",
            "several cranes: the trajectories written beside the schedule are needed "
            f"({err.problem})",
            str(beside),
        ) from None
    if len(instance.cranes) > 1 and trajectories is None:
        raise ModelError(
            "",
            "several cranes: the trajectories written beside the schedule are needed "
            "(no such file)",
            str(beside),
        )
    problems = schedule_problems(instance, schedule, trajectories=trajectories)
    if problems:
        return PlanCheck(tuple(problems))
    return PlanCheck(summary=f"makespan {schedule['end'].max():,.1f} s")


def write_sched_file(
    instance: GcspetInstance, problem: Problem, result: Result, path: str | Path
) -> None:
    """A GCSPET result as a ``.sched`` file, its trajectories timed by the problem's
    interference timing, atomically."""
    timing = problem.interference_timing(result.routes, result.order)
    write_sched(path, instance, trajectories_of(instance, timing.trajectories))


def check_sched_file(instance: GcspetInstance, path: str | Path, name: str) -> PlanCheck:
    """A ``.sched`` file checked against GCSPET's rules, once its instance lines are
    found to be ``instance`` (``name`` says which in the verdict when they are not).

    Raises
    ------
    ModelError
        If the file is not a ``.sched`` file.
    """
    claimed, paths = read_sched(path, rails=instance.rails)
    if not same_jobs(claimed, instance):
        return PlanCheck(mismatch=f"its instance lines are not {name}")
    problems = gcspet_problems(claimed, paths)
    if problems:
        return PlanCheck(tuple(problems))
    ends = max(float(t.max()) for _, t, _ in paths.values())
    return PlanCheck(summary=f"last trajectory point at t = {ends:g}")


def same_jobs(claimed: GcspetInstance, instance: GcspetInstance) -> bool:
    """Whether a ``.sched`` file's copy of the instance is ``instance``: the same cranes
    and jobs, in the same columns or in the ``.dat``'s order by job id."""
    if claimed.n_jobs != instance.n_jobs or claimed.n_cranes != instance.n_cranes:
        return False
    if not (claimed.crane_starts == instance.crane_starts).all():
        return False
    by_id = {int(i): c for c, i in enumerate(claimed.ids)}
    orders = [list(range(instance.n_jobs)), [by_id.get(c, -1) for c in range(instance.n_jobs)]]
    fields = ("positions", "truck", "processing", "loading", "arrival")
    return any(
        -1 not in cols
        and all((getattr(claimed, f)[cols] == getattr(instance, f)).all() for f in fields)
        for cols in orders
    )
