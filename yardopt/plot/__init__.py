"""Figures (matplotlib): one function per figure, each drawing on an optional ``ax``."""

from yardopt.plot.bench import plot_bench, plot_convergence, plot_gaps
from yardopt.plot.motion import plot_motion

__all__ = ["plot_bench", "plot_convergence", "plot_gaps", "plot_motion"]
