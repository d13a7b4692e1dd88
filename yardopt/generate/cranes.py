"""``with_cranes``: an instance worked by several copies of its first crane."""

from __future__ import annotations

import dataclasses
import itertools
import math

from yardopt.errors import InvalidArgument
from yardopt.generate.equipment import LONGEST_RAILS, RMG_SAFETY_DISTANCE
from yardopt.model import Instance


def with_cranes(
    instance: Instance, n_cranes: int, *, safety_distance: float = RMG_SAFETY_DISTANCE
) -> Instance:
    """The instance worked by ``n_cranes`` copies of its first crane on the same rails.

    The rails run on ``(n_cranes - 1) * safety_distance`` past the far end, where
    the other cranes park while the first works there, so any crane can take any
    move. The cranes start evenly spread over the original rails (crane ``k`` at
    the middle of the ``k``-th equal stretch), in rail order, named ``RMG1``, ...
    """
    if n_cranes < 1:
        raise InvalidArgument("n_cranes must be >= 1")
    if n_cranes == 1:
        return instance
    first = instance.cranes[0]
    length = instance.terminal.rails_length
    # the cranes start a stretch apart: the model wants them the safety distance apart
    if (n_cranes - 1) * safety_distance > length or not _apart(
        _starts(n_cranes, length), safety_distance
    ):
        raise InvalidArgument(
            f"{n_cranes} cranes do not fit {safety_distance:g} m apart on the rails"
        )
    rails = length + (n_cranes - 1) * safety_distance
    if rails > LONGEST_RAILS:
        most = 1 + math.floor((LONGEST_RAILS - length) / safety_distance)
        while most > 1 and length + (most - 1) * safety_distance > LONGEST_RAILS:
            most -= 1
        raise InvalidArgument(
            f"n_cranes: at most {most} crane{'s' * (most > 1)} fit these rails: {n_cranes} "
            f"need them {rails - length:g} m longer to park, {rails:,.0f} m, longer than the "
            f"{LONGEST_RAILS:,.0f} m a terminal has"
        )
    cranes = []
    for k, x in enumerate(_starts(n_cranes, length)):
        reach = dataclasses.replace(first.reach, x_max=max(first.reach.x_max, rails)) if (
            first.reach.x_max >= length
        ) else first.reach  # fmt: skip
        cranes.append(
            dataclasses.replace(
                first, id=f"RMG{k + 1}", start=(x, first.start[1], first.start[2]), reach=reach
            )
        )
    terminal = dataclasses.replace(
        instance.terminal, safety_distance=safety_distance, rails_length=rails
    )
    note = (
        f"{n_cranes} identical cranes share the rails, starting evenly spread; adjacent "
        f"gantries keep {safety_distance:g} m apart (portal plus safety gap); the rails run "
        f"on {rails - length:g} m past the far end for parking"
    )
    return dataclasses.replace(
        instance,
        name=f"{instance.name}_{n_cranes}rmg",
        terminal=terminal,
        cranes=tuple(cranes),
        assumptions=(*instance.assumptions, note),
        best_known=None,
    )


def _starts(n_cranes: int, length: float) -> list[float]:
    """Where each crane starts: the middle of its equal stretch of the rails."""
    return [(k + 0.5) * length / n_cranes for k in range(n_cranes)]


def _apart(starts: list[float], safety_distance: float) -> bool:
    """Whether neighbours start the safety distance apart, as the model checks it."""
    return all(b - a >= safety_distance - 1e-9 for a, b in itertools.pairwise(starts))
