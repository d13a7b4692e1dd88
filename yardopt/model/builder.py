"""The builder: an instance assembled piece by piece, for generators and scripts."""

from __future__ import annotations

import datetime as dt

from yardopt.errors import ModelError
from yardopt.model import clock
from yardopt.model.crane import AxisLimits, Crane, HoistLimits, Reach
from yardopt.model.instance import Instance, default_reach
from yardopt.model.move import Move
from yardopt.model.place import Place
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


class InstanceBuilder:
    """Assemble an :class:`Instance` piece by piece (for generators and scripts).

    Parameters
    ----------
    name, rails_length
        The instance's name and the rails' length (m).
    description, container_height, safety_distance
        As :class:`Terminal` and :class:`Instance` take them.
    start, timezone
        When time 0 is on the clock (a date-time or ISO text) and its IANA zone: times
        given to :meth:`add_train` and :meth:`add_move` may then be clock times.

    Examples
    --------
    >>> b = InstanceBuilder("demo", rails_length=200)
    >>> b.add_track("T1", y=4.0, deck_height=1.2)
    >>> _ = b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3})
    >>> _ = b.add_lane("L1", y=20.0)
    >>> _ = b.add_crane("RMG1", start=(0, 10, 12))
    >>> _ = b.add_move("M1", "CONT0001", "lane L1 x 40", "flatcar W01 slot A")
    >>> b.build().n_moves
    1
    """

    def __init__(
        self,
        name: str,
        rails_length: float,
        *,
        description: str = "",
        container_height: float = CONTAINER_HEIGHT,
        safety_distance: float | None = None,
        start: dt.datetime | str | None = None,
        timezone: str | None = None,
    ) -> None:
        tz = clock.zone(timezone, "timezone") if timezone is not None else None
        self.start = clock.parse_start(start, "start", tz) if start is not None else None
        self.name = name
        self.rails_length = rails_length
        self.safety_distance = safety_distance
        self.description = description
        self.container_height = container_height
        self.assumptions: list[str] = []
        self._tracks: dict[str, tuple[float, float, list[Flatcar]]] = {}
        self._trains: list[Train] = []
        self._lanes: list[Lane] = []
        self._blocks: list[Block] = []
        self._cranes: list[Crane] = []
        self._moves: list[Move] = []

    def add_track(self, track_id: str, y: float, deck_height: float = DECK_HEIGHT) -> None:
        self._tracks[track_id] = (y, deck_height, [])

    def add_flatcar(
        self,
        track_id: str,
        flatcar_id: str,
        x: float,
        length: float,
        slots: dict[str, float],
        *,
        train: str | None = None,
    ) -> Flatcar:
        if track_id not in self._tracks:
            known = ", ".join(self._tracks) or "none yet"
            raise ModelError("track", f"no track {track_id!r} (add_track first; known: {known})")
        car = Flatcar(flatcar_id, x, length, tuple(Slot(k, v) for k, v in slots.items()), train)
        self._tracks[track_id][2].append(car)
        return car

    def add_train(
        self, train_id: str, track_id: str, arrival: float | str, departure: float | str
    ) -> Train:
        """A train on a track; its wagons are added with ``add_flatcar(..., train=id)``.
        Times are seconds, or clock times when the builder has a ``start``."""
        train = Train(train_id, track_id, self._seconds(arrival, "arrival"),
                      self._seconds(departure, "departure"))  # fmt: skip
        self._trains.append(train)
        return train

    def add_lane(self, lane_id: str, y: float, chassis_height: float = CHASSIS_HEIGHT) -> Lane:
        lane = Lane(lane_id, y, chassis_height)
        self._lanes.append(lane)
        return lane

    def add_block(self, block: Block) -> Block:
        self._blocks.append(block)
        return block

    def add_crane(
        self,
        crane_id: str,
        start: tuple[float, float, float],
        *,
        gantry: AxisLimits | None = None,
        trolley: AxisLimits | None = None,
        hoist: HoistLimits | None = None,
        reach: Reach | None = None,
        travel_height: float = 12.0,
        **options: object,
    ) -> Crane:
        """Add a crane; unstated limits are the Liebherr RMG's (domain brief, section 3)."""
        crane = Crane(
            id=crane_id,
            start=tuple(float(v) for v in start),  # type: ignore[arg-type]
            gantry=gantry or AxisLimits(1.92, 0.1),
            trolley=trolley or AxisLimits(1.67, 0.3),
            hoist=hoist or HoistLimits(0.5, 1.0, 0.2),
            reach=reach or default_reach(self._terminal(), start[1]),
            travel_height=travel_height,
            **options,  # type: ignore[arg-type]
        )
        self._cranes.append(crane)
        return crane

    def add_move(
        self,
        move_id: str,
        container: str,
        origin: Place | str,
        destination: Place | str,
        **options: object,
    ) -> Move:
        """A move; ``release``, ``due`` and ``not_before`` may be clock times (text or
        :class:`~datetime.datetime`) when the builder has a ``start``."""
        origin = Place.parse(origin) if isinstance(origin, str) else origin
        destination = Place.parse(destination) if isinstance(destination, str) else destination
        for key in ("release", "due", "not_before"):
            if options.get(key) is not None:
                options[key] = self._seconds(options[key], key)
        move = Move(move_id, container, origin, destination, **options)  # type: ignore[arg-type]
        self._moves.append(move)
        return move

    def _seconds(self, value: object, field_name: str) -> float:
        return clock.seconds(value, field_name, self.start)

    def locate(self, place: Place) -> tuple[float, float, float]:
        """Coordinates of a place in the layout built so far."""
        return self._terminal().locate(place)

    def _terminal(self) -> Terminal:
        return Terminal(
            rails_length=self.rails_length,
            tracks=tuple(
                Track(tid, y, h, tuple(cars)) for tid, (y, h, cars) in self._tracks.items()
            ),
            lanes=tuple(self._lanes),
            blocks=tuple(self._blocks),
            container_height=self.container_height,
            safety_distance=self.safety_distance,
            trains=tuple(self._trains),
        )

    def build(self) -> Instance:
        terminal = self._terminal()
        return Instance(
            self.name,
            terminal,
            tuple(self._cranes),
            tuple(self._moves),
            description=self.description,
            assumptions=tuple(self.assumptions),
            start=self.start,
        )
