"""GCSPET files: Guo et al.'s gantry crane instances (``.dat``) and schedules (``.sched``).

The format is the one published with the Julia package GCSPET.jl for Guo,
Cheng, Wang & Boysen, "Gantry crane scheduling in intermodal rail-road
container terminals", IJPR 56(16) 2018. An instance is eight lines of
comma-separated integers::

    jobs / cranes / crane start positions / job positions /
    job type (1 train, 2 truck) / processing times /
    move type (1 unloading, 2 loading) / arrival times

A schedule repeats them with a line of job ids after the crane starts (so the
columns may come in any order), then per crane its id and three trajectory
lines ``x,...``, ``t,...`` and ``j,...`` (the job in progress, -1 none); the
crane moves linearly between consecutive points, and a job occupies two
consecutive points, its start and end. Cranes take ``speed`` time units a bay
(GCSPET.jl multiplies a distance by it; 1 in every published file) and keep one
free bay between them (``safety``).

At one position, jobs keep GCSPET.jl's order: truck jobs before train jobs,
and unloading before loading.

Two readings of the rails (``rails``):

``bounded`` (GCSPET.jl's, the default)
    The bays are 1 to n (n the number of jobs, as GCSPET.jl's generator draws
    positions; more if a file places a job or a crane beyond): crane c (1-based) of
    K keeps to bays ``[(c - 1)(s + 1) + 1, n - (K - c)(s + 1)]``, leaving room for
    the others inside the rails.
``open``
    The rails run on past both end bays, so any crane can serve any bay while the
    others park beyond it (the optimum can only be lower).

Job ids: a ``.dat`` file gives none; yardopt numbers its jobs from 0 in column
order, as GCSPET.jl's ``.sched`` files number them (GCSPET.jl's own ``.dat``
reader counts from 1). A ``.sched`` whose ids line runs from 1 is refused.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write, regular_file
from yardopt.objectives import Objective
from yardopt.objectives import objective as resolve_objective
from yardopt.timing.interference import Rails
from yardopt.timing.problem import NO_DUE, Problem

#: Number of instance lines after the two counts (without / with the ids line).
_LINES = ("crane start positions", "job positions", "job types", "processing times",
          "move types", "arrival times")  # fmt: skip
#: The readings of the rails (module docstring).
RAILS = ("bounded", "open")
#: Suffixes recognised as GCSPET files.
SUFFIXES = (".dat", ".sched")

Trajectory = tuple[np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True, eq=False)
class GcspetInstance:
    """One GCSPET instance: jobs on a line of bays served by non-crossing cranes.

    Attributes
    ----------
    ids
        Job ids in column order (0-based when the file gives none).
    truck, loading
        Per job: a truck job (else train), a loading move (else unloading).
    safety
        Free bays kept between adjacent cranes (gantry distance ``safety + 1``).
    speed
        Time units a crane takes per bay.
    rails
        ``bounded`` (GCSPET.jl's crane zones) or ``open``; see the module docstring.
    """

    name: str
    crane_starts: np.ndarray
    ids: np.ndarray
    positions: np.ndarray
    truck: np.ndarray
    processing: np.ndarray
    loading: np.ndarray
    arrival: np.ndarray
    safety: int = 1
    speed: int = 1
    has_ids: bool = False
    crane_ids: tuple[int, ...] = field(default=())
    rails: str = "bounded"

    def __post_init__(self) -> None:
        n = self.ids.size
        if self.rails not in RAILS:
            raise ModelError("rails", f"must be one of {', '.join(RAILS)}, got {self.rails!r}")
        if (
            isinstance(self.speed, bool)
            or not isinstance(self.speed, int | np.integer)
            or (self.speed < 1)
        ):
            raise ModelError("speed", f"must be a whole number of time units >= 1, got "
                             f"{self.speed!r}")  # fmt: skip
        for name in ("positions", "truck", "processing", "loading", "arrival"):
            if getattr(self, name).size != n:
                raise ModelError(name, f"has {getattr(self, name).size} values, expected {n}")
        if len(set(self.ids.tolist())) != n:
            raise ModelError("ids", "job ids must be unique")
        if (self.processing <= 0).any():
            raise ModelError("processing times", "must be > 0")
        if (self.arrival < 0).any():
            raise ModelError("arrival times", "must be >= 0")
        if (np.diff(self.crane_starts) < self.safety + 1).any():
            raise ModelError(
                "crane start positions",
                f"cranes must be listed in rail order, {self.safety + 1} bays apart or more",
            )
        if not self.crane_ids:
            object.__setattr__(self, "crane_ids", tuple(range(self.crane_starts.size)))

    @property
    def bays(self) -> int:
        """The last bay: the number of jobs (GCSPET.jl's positions are 1 to n), or the
        farthest job or crane start if a file puts one beyond."""
        far = max(int(self.positions.max(initial=0)), int(self.crane_starts.max(initial=0)))
        return max(self.n_jobs, far)

    def zones(self) -> np.ndarray:
        """``(K, 2)``: the bays each crane may be at, under :attr:`rails`."""
        k, gap = self.n_cranes, self.safety + 1
        c = np.arange(k)
        if self.rails == "bounded":
            return np.stack([1 + c * gap, self.bays - (k - 1 - c) * gap], axis=1).astype(float)
        # the others park beyond the end bays
        low = float(min(1, self.positions.min(initial=1), self.crane_starts.min(initial=1)))
        room = gap * (k - 1)
        return np.stack([low - room + c * gap, self.bays + room - (k - 1 - c) * gap], axis=1)

    @property
    def n_jobs(self) -> int:
        return int(self.ids.size)

    @property
    def n_cranes(self) -> int:
        return int(self.crane_starts.size)

    @property
    def n_moves(self) -> int:
        """The jobs, named as yard instances name their moves."""
        return self.n_jobs

    def precedence(self) -> np.ndarray:
        """``(P, 2)`` column pairs (0-based) at one position: the first goes first."""
        pairs = []
        rank = 2 * (~self.truck).astype(int) + self.loading.astype(int)
        for i in range(self.n_jobs):
            for j in range(self.n_jobs):
                if i != j and self.positions[i] == self.positions[j] and rank[i] < rank[j]:
                    pairs.append((i, j))
        return np.array(pairs, np.int64).reshape(-1, 2)

    def problem(
        self, objective: str | Objective | None = None, waiting_weight: float = 1.0
    ) -> Problem:
        """The routing problem: node ``c + 1`` is column ``c``; unit time per bay.

        The default objective is Guo et al.'s: makespan plus total truck sojourn.
        """
        chosen = resolve_objective(
            objective, default="makespan_waiting", waiting_weight=waiting_weight
        )
        k, n = self.n_cranes, self.n_jobs
        pos = np.concatenate([[0.0], self.positions.astype(float)])
        travel = np.zeros((k, n + 1, n + 1), np.int64)
        for c in range(k):
            origin = pos.copy()
            origin[0] = self.crane_starts[c]
            # GCSPET.jl: a distance times the speed (time units per bay)
            travel[c] = np.abs(origin[:, None] - pos[None, :]).astype(np.int64) * self.speed
            travel[c, :, 0] = 0
        service = np.zeros((k, n + 1), np.int64)
        service[:, 1:] = self.processing
        gap = float(self.safety + 1)
        zones = self.zones()
        try:
            rails = Rails(self.crane_starts.astype(float), gap, 1.0 / self.speed,
                          zones[:, 0], zones[:, 1])  # fmt: skip
        except ModelError as err:
            raise ModelError(
                "crane start positions",
                f"{err.problem} (rails {self.rails}: --rails open "
                "lets the cranes run on past the end bays)",
            ) from None
        eligible = np.ones((k, n + 1), bool)
        for c in range(k):
            eligible[c, 1:] = (pos[1:] >= rails.low[c] - 1e-9) & (pos[1:] <= rails.high[c] + 1e-9)
        orphans = np.flatnonzero(~eligible[:, 1:].any(axis=0))
        if orphans.size:  # no crane reaches it: the file's error, not a solver's
            j = int(orphans[0])
            raise ModelError(
                "job positions",
                f"job {self.ids[j]} at bay {pos[j + 1]:g} is beyond every crane's reach "
                f"(bays {rails.low.min():g} to {rails.high.max():g} under rails {self.rails})",
            )
        return Problem.from_travel(
            travel,
            name=self.name,
            service=service,
            release=np.concatenate([[0], self.arrival]).astype(np.int64),
            due=np.full(n + 1, NO_DUE, np.int64),
            eligible=eligible,
            objective=chosen,
            unit=1.0,
            move_ids=tuple(str(i) for i in self.ids),
            crane_ids=tuple(str(c) for c in self.crane_ids),
            truck_moves=np.concatenate([[0], np.where(self.truck, 2, 0)]).astype(np.int8),
            rails=rails,
            pick_x=pos,
            drop_x=pos,
            precedence=self.precedence() + 1,
        )

    def lines(self, *, with_ids: bool | None = None) -> list[str]:
        """The instance lines of a ``.dat`` file (or of a ``.sched``, with ids)."""

        def row(values: np.ndarray) -> str:
            return ",".join(str(int(v)) for v in values)

        out = [str(self.n_jobs), str(self.n_cranes), row(self.crane_starts)]
        if self.has_ids if with_ids is None else with_ids:
            out.append(row(self.ids))
        out += [
            row(self.positions),
            row(np.where(self.truck, 2, 1)),
            row(self.processing),
            row(np.where(self.loading, 2, 1)),
            row(self.arrival),
        ]
        return out


def is_gcspet(path: str | Path) -> bool:
    return Path(path).suffix.lower() in SUFFIXES


def _ints(text: str, where: str, *, strip_label: str | None = None) -> np.ndarray:
    body = text.strip()
    if strip_label is not None:
        if not body.startswith(strip_label):
            raise ModelError(where, f"expected a line starting with {strip_label!r}")
        body = body[len(strip_label) :].lstrip(",")
    try:
        return np.array([int(v) for v in body.split(",") if v.strip() != ""], np.int64)
    except ValueError:
        shown = text.strip()[:60]
        raise ModelError(where, f"expected comma-separated integers, got {shown!r}") from None
    except OverflowError:
        raise ModelError(where, "a value is beyond 64-bit integers") from None


def _one_int(text: str, where: str) -> int:
    """The line's one integer (a count, an id); a blank or a list is the file's error."""
    values = _ints(text, where)
    if values.size != 1:
        shown = text.strip()[:60]
        raise ModelError(where, f"expected one integer, got {shown!r}")
    return int(values[0])


def _coded(values: np.ndarray, where: str) -> np.ndarray:
    if not np.isin(values, (1, 2)).all():
        raise ModelError(where, "values must be 1 or 2")
    return values == 2


def _split(path: Path) -> list[str]:
    regular_file(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise ModelError("file", f"cannot read: {err.strerror}").in_file(str(path)) from None
    except UnicodeDecodeError:
        raise ModelError("file", "is not a text file (UTF-8)").in_file(str(path)) from None
    lines = [re.sub(r"#.*", "", line).strip() for line in text.splitlines()]
    return [line for line in lines if line]


def _instance(
    lines: list[str], name: str, with_ids: bool, rails: str = "bounded"
) -> tuple[GcspetInstance, int]:
    if len(lines) < 2 + len(_LINES) + with_ids:
        raise ModelError("file", "too few lines for a GCSPET instance")
    n = _one_int(lines[0], "line 1 (jobs)")
    k = _one_int(lines[1], "line 2 (cranes)")
    if n < 1 or k < 1:
        raise ModelError("line 1-2", "needs at least one job and one crane")
    starts = _ints(lines[2], "line 3 (crane start positions)")
    if starts.size != k:
        raise ModelError(
            "line 3 (crane start positions)", f"has {starts.size} values, expected {k}"
        )
    at = 3
    ids = None
    if with_ids:
        ids = _ints(lines[at], "line 4 (job ids)")
        if ids.size == n and n > 1 and sorted(ids.tolist()) == list(range(1, n + 1)):
            raise ModelError(
                "line 4 (job ids)",
                f"numbers the jobs 1 to {n}, as .dat files count them; a .sched numbers "
                f"them 0 to {n - 1} (GCSPET.jl's schedules, and yardopt's): subtract 1 "
                "from the ids and the trajectories' j lines",
            )
        at += 1
    cols = []
    for offset, label in enumerate(_LINES[1:]):
        line_no = at + offset + 1
        values = _ints(lines[at + offset], f"line {line_no} ({label})")
        if values.size != n:
            raise ModelError(f"line {line_no} ({label})", f"has {values.size} values, expected {n}")
        cols.append(values)
    positions, jtype, processing, mtype, arrival = cols
    if ids is None:  # only now: the lines have shown the count is true (not 10^9)
        ids = np.arange(n, dtype=np.int64)
    where = at + 2
    inst = GcspetInstance(
        name=name,
        crane_starts=starts,
        ids=ids,
        positions=positions,
        truck=_coded(jtype, f"line {where} (job types)"),
        processing=processing,
        loading=_coded(mtype, f"line {where + 2} (move types)"),
        arrival=arrival,
        has_ids=with_ids,
        rails=rails,
    )
    return inst, at + len(_LINES) - 1


def read_gcspet(path: str | Path, *, rails: str = "bounded") -> GcspetInstance:
    """Read a ``.dat`` instance (or the instance part of a ``.sched``), under a reading
    of the rails (``bounded``: GCSPET.jl's crane zones; ``open``)."""
    path = Path(path)
    lines = _split(path)
    try:
        return _instance(lines, path.stem, path.suffix.lower() == ".sched", rails)[0]
    except ModelError as err:
        raise err.in_file(str(path)) from None


def read_sched(
    path: str | Path, *, rails: str = "bounded"
) -> tuple[GcspetInstance, dict[int, Trajectory]]:
    """Read a ``.sched`` schedule: the instance and ``crane id -> (x, t, j)``."""
    path = Path(path)
    lines = _split(path)
    try:
        inst, at = _instance(lines, path.stem, True, rails)
        trajectories: dict[int, Trajectory] = {}
        crane_ids = []
        for c in range(inst.n_cranes):
            if at + 4 > len(lines):
                raise ModelError("trajectories", f"missing the trajectory of crane {c + 1}")
            crane = _one_int(lines[at], f"line {at + 1} (crane id)")
            x = _ints(lines[at + 1], f"line {at + 2} (x)", strip_label="x")
            t = _ints(lines[at + 2], f"line {at + 3} (t)", strip_label="t")
            j = _ints(lines[at + 3], f"line {at + 4} (j)", strip_label="j")
            if not x.size == t.size == j.size:
                raise ModelError(f"line {at + 2}-{at + 4}", "x, t and j must have equal lengths")
            trajectories[crane] = (x, t, j)
            crane_ids.append(crane)
            at += 4
    except ModelError as err:
        raise err.in_file(str(path)) from None
    object.__setattr__(inst, "crane_ids", tuple(crane_ids))
    return inst, trajectories


def sched_text(inst: GcspetInstance, trajectories: dict[int, Trajectory]) -> str:
    """The text of a ``.sched`` file (trajectories keyed by crane id, in rail order)."""

    def row(label: str, values: np.ndarray) -> str:
        cells = [str(int(v)) if float(v).is_integer() else f"{float(v):g}" for v in values]
        return ",".join([label, *cells])

    out = inst.lines(with_ids=True)
    for crane, (x, t, j) in trajectories.items():
        out += [str(crane), row("x", x), row("t", t), row("j", j)]
    return "\n".join(out) + "\n"


def write_sched(
    path: str | Path, inst: GcspetInstance, trajectories: dict[int, Trajectory]
) -> None:
    """Write a ``.sched`` file atomically."""
    atomic_write(path, sched_text(inst, trajectories))


def write_dat(path: str | Path, inst: GcspetInstance) -> None:
    """Write a ``.dat`` instance atomically."""
    atomic_write(path, "\n".join(inst.lines(with_ids=False)) + "\n")


def trajectories_of(
    inst: GcspetInstance, timing_trajectories: tuple[Trajectory, ...]
) -> dict[int, Trajectory]:
    """Solver trajectories (node numbers) as GCSPET's (job ids), keyed by crane id."""
    out = {}
    for crane, (t, x, node) in zip(inst.crane_ids, timing_trajectories, strict=True):
        jobs = np.where(node > 0, inst.ids[np.maximum(node, 1) - 1], -1)
        out[crane] = (x, t, jobs)
    return out
