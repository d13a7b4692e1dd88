"""Figures (matplotlib): one function per figure, each drawing on an optional ``ax``."""

from yardopt.plot.motion import plot_motion

__all__ = ["plot_motion"]
