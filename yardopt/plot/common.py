"""What every figure shares: a new axis when none is given, and PNG output."""

from __future__ import annotations

import io
from typing import Any


def new_axes(ax: Any, figsize: tuple[float, float] = (7, 4.5)) -> Any:
    """``ax`` itself, or the axis of a new figure (headless: the Agg backend)."""
    if ax is not None:
        return ax
    return subplots(figsize=figsize)[1]


def subplots(*args: Any, **kwargs: Any) -> Any:
    """``plt.subplots`` on the Agg backend with a constrained layout."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(*args, constrained_layout=True, **kwargs)


def png_bytes(fig: Any, dpi: int = 110) -> bytes:
    """The figure as PNG bytes; the figure is closed (no pyplot state builds up)."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return buffer.getvalue()
