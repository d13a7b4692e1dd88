"""An instance written: the canonical mapping's fields in their order, the start with its
zone, the moves in the file or in a CSV beside it, and a re-planning state refused."""

from __future__ import annotations

import dataclasses
import json

import pytest

from yardopt import InstanceBuilder
from yardopt.errors import ModelError
from yardopt.io.instance_file import (
    FORMAT,
    UNITS,
    instance_to_dict,
    read_instance,
    write_instance,
)
from yardopt.model import Hold


def _instance(release=1 / 3, **builder_options):
    b = InstanceBuilder("demo", rails_length=200.5, safety_distance=25, **builder_options)
    b.add_track("T1", y=4.0)
    b.add_train("TR1", "T1", 100.0, 1000.0)
    b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3}, train="TR1")
    b.add_lane("L1", y=20.0)
    b.add_crane("RMG1", start=(20, 10, 12), empty_swing_limit_deg=3.0)
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release=release,
               metadata={"vessel": "MSC"})  # fmt: skip
    b.assumptions = ["assumed"]
    return b.build()


def test_the_mapping_has_every_field_in_the_formats_order():
    data = instance_to_dict(_instance())
    assert list(data) == [
        "format", "name", "description", "units", "assumptions", "terminal", "cranes", "moves",
    ]  # fmt: skip
    assert data["format"] == FORMAT and data["units"] == UNITS
    terminal = data["terminal"]
    assert list(terminal) == [
        "rails_length", "container_height", "safety_distance", "tracks", "trains", "lanes",
        "blocks",
    ]  # fmt: skip
    assert terminal["rails_length"] == 200.5 and terminal["safety_distance"] == 25
    assert terminal["tracks"][0]["flatcars"][0] == {
        "id": "W01", "x": 10, "length": 14.6, "slots": {"A": 7.3}, "train": "TR1",
    }  # fmt: skip
    crane = data["cranes"][0]
    assert crane["reach"] == {"x": [0, 200.5], "y": [3, 21]}
    assert crane["motion"] == "zv" and list(crane)[-1] == "empty_swing_limit_deg"
    assert data["moves"][0]["release"] == 0.333333
    assert data["moves"][0]["metadata"] == {"vessel": "MSC"}


def test_the_start_is_written_with_its_zone():
    zoned = instance_to_dict(_instance(start="2026-05-04T06:00", timezone="Europe/Berlin"))
    assert (zoned["start"], zoned["timezone"]) == ("2026-05-04T06:00:00", "Europe/Berlin")
    offset = instance_to_dict(_instance(start="2026-05-04T06:00+02:00"))
    assert offset["start"] == "2026-05-04T06:00:00+02:00" and "timezone" not in offset


def test_best_known_metadata_and_moves_csv_are_written_when_there():
    inst = dataclasses.replace(_instance(), best_known=1234.5, metadata={"source": "test"})
    data = instance_to_dict(inst, moves_csv="demo.moves.csv")
    assert data["best_known"] == 1234.5 and data["metadata"] == {"source": "test"}
    assert data["moves_csv"] == "demo.moves.csv" and "moves" not in data


@pytest.mark.parametrize(("suffix", "moves_csv"), [(".yaml", False), (".json", False),
                                                    (".yaml", True)])  # fmt: skip
def test_what_is_written_reads_back_the_same(tmp_path, suffix, moves_csv):
    # times are written to 6 places: exact here
    inst = _instance(30.25, start="2026-05-04T06:00", timezone="Europe/Berlin")
    path = tmp_path / f"demo{suffix}"
    write_instance(inst, path, moves_csv=moves_csv)
    assert (tmp_path / "demo.moves.csv").exists() == moves_csv
    back = read_instance(path)
    assert back == inst and back.start == inst.start
    if suffix == ".json":
        assert json.loads(path.read_text())["name"] == "demo"
    elif not moves_csv:
        # each move on one line, the rest in block style
        assert "- {id: M1, container: C1" in path.read_text()


def test_a_replanning_state_is_not_an_instance_file():
    inst = _instance()
    held = dataclasses.replace(inst.cranes[0], hold=Hold.free(10.0, 20.0))
    for state in (
        dataclasses.replace(inst, cranes=(held,)),
        dataclasses.replace(inst, work_orders=(("M1", "RMG1"),)),
    ):
        with pytest.raises(ModelError, match=r"cranes\.hold: a re-planning state"):
            instance_to_dict(state)
