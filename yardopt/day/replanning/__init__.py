"""Re-planning during the day: the rest of the day planned again from where it stands.

:func:`replan` takes the day's instance, the plan being worked (a schedule, with the
cranes' trajectories when several share the rails), the events known so far
(:mod:`yardopt.day.events`) and the time ``now``, and returns the whole day: the moves
picked before ``now`` as they were done (crane and times kept; a move still under way
finishes, later if it was reported delayed), the rest planned again by a solver from
where every crane stands at ``now``, warm-started from the old plan.

The rest of the day is an ordinary :class:`~yardopt.model.Instance` (the *residual*,
:mod:`~yardopt.day.replanning.residual`): its moves are the open ones; each crane
carries a :class:`~yardopt.model.Hold` (what it is still busy with, where it is, an
outage) and starts from where it last put a box down; a move waiting for a box still on
a spreader gets ``not_before``; the old plan's work orders for the next ``horizon``
seconds become the residual's ``work_orders``, each priced ``stability`` seconds of
truck waiting when given to another crane (objective ``replan``). Every solver that
declares re-planning (``held_cranes``) plans it, on the call's one clock; those that
declare a dispatch order (``warm_order``) get the old plan's beside its routes. The
whole day is then merged (:mod:`~yardopt.day.replanning.merge`) and checked by the
validator against the day as it stands, outages included
(:mod:`~yardopt.day.replanning.replan`). Plans are read and written by
:mod:`yardopt.io.schedule`.
"""

from yardopt.day.replanning.merge import merge
from yardopt.day.replanning.replan import check_day, replan
from yardopt.day.replanning.residual import Residual, residual
from yardopt.io.schedule import Plan, read_plan

__all__ = ["Plan", "Residual", "check_day", "merge", "read_plan", "replan", "residual"]
