"""The immutable problem model: terminal layout, cranes and moves.

Every class is a frozen dataclass validated when it is built, so an
:class:`Instance` that exists is consistent: every place a move names exists,
lies within a crane's reach and is used by at most one drop. Coordinates are
SI: metres along the rails (``x``), across the span (``y``) and up (``z``);
times in seconds; masses in tonnes.

Code that assembles instances uses :class:`InstanceBuilder`; instance files
are read by :func:`yardopt.io.read_instance`.

The modules, each importing only those before it: :mod:`~yardopt.model.checks` (the
field checks and their limits), :mod:`~yardopt.model.place` (places),
:mod:`~yardopt.model.terminal` (rails, tracks, flatcars, trains, lanes, blocks),
:mod:`~yardopt.model.crane` (cranes and their motion families),
:mod:`~yardopt.model.move` (moves), :mod:`~yardopt.model.instance` (the instance),
:mod:`~yardopt.model.builder` (the builder), and :mod:`~yardopt.model.clock` (clock
times). Every name is importable from ``yardopt.model`` itself.
"""

from yardopt.model import clock
from yardopt.model.builder import InstanceBuilder
from yardopt.model.checks import (
    MAX_ACCELERATION,
    MAX_EXTENT,
    MAX_HANDLING,
    MAX_SPEED,
    MAX_TIME,
    MIN_ACCELERATION,
    MIN_SPEED,
)
from yardopt.model.crane import MOTION_PROFILES, AxisLimits, Crane, HoistLimits, Hold, Reach
from yardopt.model.instance import Instance, default_reach
from yardopt.model.move import CONTAINER_SIZES, Move
from yardopt.model.place import PLACE_ROLE, Place, PlaceKind
from yardopt.model.terminal import (
    CHASSIS_HEIGHT,
    CONTAINER_HEIGHT,
    DECK_HEIGHT,
    Block,
    Flatcar,
    Lane,
    Slot,
    Terminal,
    Track,
    Train,
)

__all__ = [
    "CHASSIS_HEIGHT",
    "CONTAINER_HEIGHT",
    "CONTAINER_SIZES",
    "DECK_HEIGHT",
    "MAX_ACCELERATION",
    "MAX_EXTENT",
    "MAX_HANDLING",
    "MAX_SPEED",
    "MAX_TIME",
    "MIN_ACCELERATION",
    "MIN_SPEED",
    "MOTION_PROFILES",
    "PLACE_ROLE",
    "AxisLimits",
    "Block",
    "Crane",
    "Flatcar",
    "HoistLimits",
    "Hold",
    "Instance",
    "InstanceBuilder",
    "Lane",
    "Move",
    "Place",
    "PlaceKind",
    "Reach",
    "Slot",
    "Terminal",
    "Track",
    "Train",
    "clock",
    "default_reach",
]
