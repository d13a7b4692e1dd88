"""Crane motion: travel-time models (the only place in yardopt that knows physics).

A :class:`TravelTimeModel` maps spreader start and end points to seconds,
vectorised with numpy broadcasting, so one call builds a whole matrix.
"""

from yardopt.motion.kinematic import KinematicModel, axis_time
from yardopt.motion.travel import TravelTimeModel, empty_matrix, loaded_times, model_for

__all__ = [
    "KinematicModel",
    "TravelTimeModel",
    "axis_time",
    "empty_matrix",
    "loaded_times",
    "model_for",
]
