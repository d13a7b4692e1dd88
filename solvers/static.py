"""``static``: the given plan's order, re-timed.

It plans nothing: each crane keeps the warm start's order (and, where cranes meet, the
warm start's dispatch order) and the plan is timed again as the problem now stands, so
a crane waits where the plan waits. It is the "keep the morning plan" policy of a day
being worked (:func:`yardopt.day.replanning.replan` with ``solver="static"``, the
simulation's ``static`` policy), and the bar a re-plan must clear.
"""

from __future__ import annotations

from typing import ClassVar

from yardopt.errors import ScheduleError
from yardopt.objectives import COMPONENTS
from yardopt.result import Result
from yardopt.solver import Capabilities, SolveContext, SolverBase


class Static(SolverBase):
    """The given plan's order, re-timed; see the module docstring.

    It takes every objective and problem the plan can be timed for (it costs the plan,
    it does not search), needs a warm start, and returns it as the problem times it:
    in its dispatch order where one was given and the routes keep to it (else as the
    routes alone time it). One iteration.
    """

    name: ClassVar[str] = "static"
    description: ClassVar[str] = "the given plan's order, re-timed"
    capabilities: ClassVar[Capabilities] = Capabilities(
        several_cranes=True,
        release_times=True,
        precedence=True,
        components=frozenset(COMPONENTS),
        lexicographic=True,
        warm_start=True,
        warm_order=True,
        needs_warm_start=True,
        held_cranes=True,
    )
    stochastic: ClassVar[bool] = False

    def solve(self, context: SolveContext) -> Result:
        # yardopt.solve refuses a call without a warm start (needs_warm_start); a
        # context built by hand without one is a caller's bug
        if context.warm_start is None:
            raise ValueError("static: the context has no warm start to re-time")
        problem, routes, order = context.problem, context.warm_start, context.warm_order
        if order is not None:
            try:
                problem.objective_value(routes, order)
            except ScheduleError:
                order = None  # an order the routes cannot keep: the routes alone time it
        return context.result(
            routes,
            order=order if problem.rails is not None else None,
            message="the old plan's order, re-timed",
            iterations=1,
        )
