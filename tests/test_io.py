"""Instance files: reading, every invalid file rejected with a one-line message, round trips."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

import yardopt
from yardopt.errors import ModelError
from yardopt.io import instance_to_dict, parse_instance, read_instance, write_instance

from .conftest import DATA, INSTANCES

# file -> (field path the message names, what it says)
INVALID = {
    "missing_field": ("cranes[0].gantry", "is required"),
    "mistyped_field": ("moves[0].relase", "unknown field"),
    "wrong_type": ("cranes[0].gantry.speed", "must be a number"),
    "zero_speed": ("cranes[0].trolley.speed", "must be > 0"),
    "tiny_acceleration": ("cranes[0].trolley.acceleration", "outside what a crane can do"),
    "endless_rails": ("terminal.rails_length", "outside what a terminal has"),
    "negative_speed": ("cranes[0].hoist.speed_loaded", "must be > 0"),
    "unknown_flatcar": ("moves[0].to", "no flatcar 'W99'"),
    "unknown_slot": ("moves[1].to", "has no slot 'C'"),
    "unknown_lane": ("moves[0].from", "no truck lane 'L7'"),
    "block_out_of_range": ("moves[2].to", "tiers 1 to 2, got 9"),
    "duplicate_drop": ("moves[1].to", "is already the drop of move M1"),
    "same_origin_destination": ("moves[1].to", "same as the origin"),
    "duplicate_container": ("moves[1].container", "C001 is already moved by M1"),
    "duplicate_move_id": ("moves[1].id", "used twice"),
    "release_after_due": ("moves[0].due", "before release"),
    "out_of_reach": ("moves[0].from", "outside every crane's reach"),
    "bad_yaml": ("", "not valid YAML: line 17"),
    "bad_units": ("units.length", "yardopt works in m"),
    "bad_place_text": ("moves[0].from", "unknown place kind 'truck'"),
    "flatcar_off_rails": ("terminal.tracks[0].flatcars[1].x", "beyond the rails"),
    "above_travel_height": ("moves[2].to", "above the cranes' travel height"),
    "overweight": ("moves[1].weight", "exceeds every crane's capacity"),
    "bad_size": ("moves[1].size_ft", "must be one of"),
    "no_moves": ("moves", "at least one move"),
    "start_outside_reach": ("cranes[0].start", "outside the crane's reach"),
    "unknown_motion": ("cranes[0].motion", "unknown profile family"),
    "not_a_mapping": ("", "must be a mapping"),
    "missing_csv": ("moves_csv", "does not exist"),
    "bad_csv": ("row 2.weight", "must be a number"),
    "cut_csv": ("row 3", "has 3 cells, the header 5 (a line cut short?)"),
    "empty_csv": ("", "is empty"),
    "duplicate_key": ("", "key 'weight' given twice"),
    "unknown_move_crane": ("moves[1].cranes", "no crane 'C9'"),
    "missing_safety_distance": ("terminal.safety_distance", "required when several cranes"),
    "cranes_out_of_order": ("cranes[1].start", "list cranes in rail order"),
    "endless_release": ("moves[0].release", "more than 1,000,000,000 s (about 30 years)"),
    "endless_lock": ("cranes[0].lock_time", "outside what a spreader takes"),
    "crawling_gantry": ("cranes[0].gantry.speed", "outside what a crane can do [0.01, 20]"),
    "clock_time_without_start": ("moves[0].release", "needs the instance's start"),
    "unknown_timezone": ("timezone", "unknown time zone 'Mars/Olympus'"),
    "bad_start": ("start", "must be a date-time such as 2026-05-04T06:00"),
}


def test_every_invalid_file_is_in_the_table():
    on_disk = {p.stem for p in (DATA / "invalid").glob("*.yaml")}
    assert on_disk == set(INVALID)


@pytest.mark.parametrize("name", sorted(INVALID))
def test_invalid_file_is_rejected_naming_file_field_and_problem(name):
    field, problem = INVALID[name]
    with pytest.raises(yardopt.ModelError) as caught:
        read_instance(DATA / "invalid" / f"{name}.yaml")
    message = str(caught.value)
    assert "\n" not in message
    assert problem in message
    assert f"{field}:" in message if field else True
    in_csv = name.endswith("_csv") and name != "missing_csv"
    source = f"{name}.moves.csv" if in_csv else f"{name}.yaml"
    assert message.startswith(str(DATA / "invalid" / source)), message


def test_small_instance_reads_places_in_both_forms(small):
    assert small.n_moves == 3
    m3 = small.moves[2]
    assert m3.origin.label == "flatcar W02 slot A"
    assert m3.destination.label == "block B1 bay 4 row 3 tier 2"
    # the list form spreads slots evenly: W01 has one slot in the middle
    assert small.picks[1][0] == pytest.approx(70 + 1.5 * 6.5)
    assert small.drops[0][0] == pytest.approx(10 + 14.6 / 2)
    assert small.moves[0].kind == "truck->flatcar"


def test_moves_from_csv(tmp_path):
    inst = read_instance(DATA / "small_csv.yaml")
    assert [m.id for m in inst.moves] == ["M1", "M2"]
    assert inst.moves[0].weight == 21.5 and inst.moves[0].release == 30
    assert inst.moves[0].truck == "TRK1"
    assert inst.moves[1].release is None and inst.moves[1].kind == "flatcar->truck"


@pytest.mark.parametrize("path", sorted(INSTANCES.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_instances_round_trip(path, tmp_path):
    original = read_instance(path)
    for suffix, csv in ((".yaml", False), (".yaml", True), (".json", False)):
        out = tmp_path / f"copy{int(csv)}{suffix}"
        write_instance(original, out, moves_csv=csv)
        again = read_instance(out)
        assert again.moves == original.moves
        assert again.cranes == original.cranes
        assert again.terminal == original.terminal
        assert (again.picks == original.picks).all()


def test_json_is_accepted(tmp_path):
    data = yaml.safe_load((DATA / "small.yaml").read_text())
    path = tmp_path / "small.json"
    path.write_text(json.dumps(data))
    assert read_instance(path).n_moves == 3


def test_bad_json_names_the_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n "terminal": }')
    with pytest.raises(yardopt.ModelError, match=r"broken.json: not valid JSON: line 2"):
        read_instance(path)


def test_missing_file():
    with pytest.raises(yardopt.ModelError, match="no such file"):
        read_instance(Path("does/not/exist.yaml"))


def test_unknown_fields_anywhere_are_rejected():
    data = instance_to_dict(read_instance(DATA / "small.yaml"))
    data["cranes"][0]["gantry"]["sped"] = 3
    with pytest.raises(yardopt.ModelError, match=r"cranes\[0\]\.gantry\.sped: unknown field"):
        parse_instance(data)


def test_metadata_is_free_form():
    data = instance_to_dict(read_instance(DATA / "small.yaml"))
    data["metadata"] = {"shift": "night", "anything": [1, 2]}
    assert parse_instance(data).metadata["shift"] == "night"


def test_write_is_atomic_when_serialising_fails(tmp_path, monkeypatch):
    inst = read_instance(DATA / "small.yaml")
    out = tmp_path / "kept.yaml"
    out.write_text("old content")

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr("yardopt.io.atomic.os.replace", broken)
    with pytest.raises(RuntimeError):
        write_instance(inst, out)
    assert out.read_text() == "old content"
    assert [p.name for p in tmp_path.iterdir()] == ["kept.yaml"]


def test_a_symbolic_link_is_written_through(tmp_path):
    from yardopt.io import atomic_write

    real = tmp_path / "real.csv"
    real.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    atomic_write(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


@pytest.mark.parametrize("target", ["fifo", "folder", "missing/x.csv"])
def test_outputs_that_are_not_files_are_refused(tmp_path, target):
    import os

    from yardopt.io import atomic_write

    path = tmp_path / target
    if target == "fifo":
        os.mkfifo(path)
    elif target == "folder":
        path.mkdir()
    with pytest.raises(ModelError) as caught:
        atomic_write(path, "x")
    assert str(path) in str(caught.value) and ".tmp" not in str(caught.value)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize(
    "reader", ["read_instance", "read_events", "read_plan", "read_source", "read_dat", "tsplib"]
)
def test_inputs_that_are_not_regular_files_are_refused(tmp_path, reader):
    """A pipe would hang the reader and a device feed it without end."""
    import os

    import yardopt
    from yardopt.io.gcspet import read_gcspet
    from yardopt.io.tsplib import read_tsplib

    suffix = {"read_events": ".csv", "read_plan": ".csv", "read_dat": ".dat", "tsplib": ".tsp"}
    fifo = tmp_path / f"pipe{suffix.get(reader, '.yaml')}"
    os.mkfifo(fifo)
    read = {"read_dat": read_gcspet, "tsplib": read_tsplib}.get(reader) or getattr(yardopt, reader)
    with pytest.raises(ModelError, match="not a regular file"):
        read(fifo)


def test_a_moves_csv_that_is_a_pipe_is_refused(tmp_path):
    import os

    import yardopt

    text = (INSTANCES / "mixed_150.yaml").read_text()
    os.mkfifo(tmp_path / "pipe.csv")
    path = tmp_path / "x.yaml"
    path.write_text(text.replace("mixed_150.moves.csv", "pipe.csv"))
    with pytest.raises(ModelError, match="moves_csv: is not a regular file"):
        yardopt.read_instance(path)


@pytest.mark.parametrize("where", ["/proc/self/environ", "../outside.csv", "/etc/passwd"])
def test_a_moves_csv_outside_the_instance_folder_is_refused(tmp_path, where):
    import yardopt

    folder = tmp_path / "day"
    folder.mkdir()
    (tmp_path / "outside.csv").write_text("SECRET=1\n")
    text = (INSTANCES / "mixed_150.yaml").read_text()
    path = folder / "x.yaml"
    path.write_text(text.replace("mixed_150.moves.csv", where))
    with pytest.raises(ModelError, match="in the instance's folder") as caught:
        yardopt.read_instance(path)
    assert "SECRET" not in str(caught.value) and "PATH" not in str(caught.value)
