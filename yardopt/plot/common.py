"""What every figure shares: a new axis when none is given, and PNG output.

Figures are made with matplotlib's object API (:class:`matplotlib.figure.Figure`), not
pyplot: library code never switches the caller's backend, builds no global figure
state, and works headless; a notebook shows the returned figure as usual.
"""

from __future__ import annotations

import functools
import io
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


def plain_text(draw: F) -> F:
    """Draw with every text taken as written: a ``$`` in a crane's or a move's name is
    a dollar sign, not the start of a formula that swallows the rest of the label."""

    @functools.wraps(draw)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from matplotlib import rc_context

        with rc_context({"text.parse_math": False}):
            return draw(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def new_axes(ax: Any, figsize: tuple[float, float] = (7, 4.5)) -> Any:
    """``ax`` itself, or the axis of a new figure."""
    if ax is not None:
        return ax
    return subplots(figsize=figsize)[1]


def subplots(*args: Any, figsize: tuple[float, float] = (7, 4.5), **kwargs: Any) -> Any:
    """A new figure and its axes, as ``plt.subplots`` gives them, laid out constrained."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(*args, **kwargs)


def png_bytes(fig: Any, dpi: int = 110) -> bytes:
    """The figure as PNG bytes."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()
