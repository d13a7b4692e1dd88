"""Simulated days across runs: what each dispatch policy realised."""

from __future__ import annotations

from typing import Any

import pandas as pd

from yardopt.plot.common import plain_text, subplots

#: The two figures a planner compares policies on, with their axis labels.
_PANELS = (("truck_wait_mean", "mean truck wait (s)"), ("lateness", "train lateness (s)"))


@plain_text
def plot_runs(runs: pd.DataFrame) -> Any:
    """Per policy, the spread across drawn days of the trucks' mean wait and of the
    trains' lateness (the table of :func:`yardopt.day.simulation.simulate_runs`)."""
    fig, axes = subplots(1, len(_PANELS), figsize=(10, 4))
    policies = list(dict.fromkeys(runs["policy"]))
    for ax, (key, label) in zip(axes, _PANELS, strict=True):
        ax.boxplot([runs.loc[runs["policy"] == p, key].to_numpy() for p in policies])
        ax.set_xticks(range(1, len(policies) + 1), policies)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{runs['seed'].nunique()} drawn days per policy")
    return fig
