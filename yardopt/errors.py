"""Error types: every user-facing failure is one line naming where and what."""

from __future__ import annotations


class YardoptError(Exception):
    """Base class for errors a user can fix (bad input, unsupported request).

    The CLI prints ``str(error)`` on one line and exits with status 2.
    """


class ModelError(YardoptError, ValueError):
    """An invalid value in the problem model.

    Parameters
    ----------
    field
        Dotted field path inside the instance, e.g. ``moves[3].origin``.
    problem
        What is wrong, in a few words.
    source
        The file the value came from, when known.
    """

    def __init__(self, field: str, problem: str, source: str | None = None) -> None:
        self.field = field
        self.problem = problem
        self.source = source
        super().__init__(self._text())

    def _text(self) -> str:
        where = f"{self.source}: " if self.source else ""
        return f"{where}{self.field}: {self.problem}" if self.field else f"{where}{self.problem}"

    def within(self, prefix: str) -> ModelError:
        """The same error with ``prefix`` put in front of the field path."""
        if not self.field:
            field = prefix
        elif self.field.startswith("["):
            field = prefix + self.field
        else:
            field = f"{prefix}.{self.field}"
        return ModelError(field, self.problem, self.source)

    def in_file(self, source: str) -> ModelError:
        """The same error, naming the file it came from."""
        return ModelError(self.field, self.problem, source)


class UnsupportedProblem(YardoptError):
    """A solver was asked for something it does not support."""


class InvalidArgument(YardoptError, ValueError):
    """A call's argument is of the wrong type or out of range (one line naming it)."""


class SolverError(Exception):
    """A solver broke its contract (an invalid plan, a wrong cost): a bug in yardopt,
    not something the user can fix. The CLI exits with status 1 and asks for a report."""


class ScheduleError(YardoptError, ValueError):
    """A schedule that breaks a constraint (raised by :func:`yardopt.timing.validate`)."""
