"""The motion figure: position, velocity and swing of each profile family."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from yardopt.plot.common import plain_text, subplots


@plain_text
def plot_motion(
    runs: Mapping[str, pd.DataFrame],
    axes: Sequence[Any] | None = None,
    *,
    swing_limit_deg: float | None = None,
) -> Any:
    """Position, velocity and swing angle against time, one line per family.

    Parameters
    ----------
    runs
        Simulations by family, as :func:`yardopt.motion.pendulum.simulate` returns.
    axes
        Three matplotlib axes to draw on; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if axes is None:
        _, axes = subplots(3, 1, figsize=(8, 8), sharex=True)
    fig = axes[0].figure
    for family, run in runs.items():
        axes[0].plot(run["t"], run["x"], label=family)
        axes[1].plot(run["t"], run["v"], label=family)
        axes[2].plot(run["t"], np.degrees(run["theta"]), label=family)
    if swing_limit_deg is not None:
        for sign in (1, -1):
            axes[2].axhline(sign * swing_limit_deg, color="grey", linestyle="--", linewidth=0.8)
    axes[0].set_ylabel("position (m)")
    axes[1].set_ylabel("velocity (m/s)")
    axes[2].set_ylabel("swing angle (deg)")
    axes[2].set_xlabel("time (s)")
    axes[0].legend(loc="lower right", fontsize="small")
    for ax in axes:
        ax.grid(True, linewidth=0.3)
    return fig
