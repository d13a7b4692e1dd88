"""Moves in instance files: one move's mapping read and written, and the moves CSV read
and written (own fields as ``meta.`` columns), every error naming its row and file."""

from __future__ import annotations

import csv
import dataclasses
import datetime as dt
import io
from pathlib import Path

import pytest

from yardopt import Move, Place
from yardopt.errors import ModelError
from yardopt.io.instance_file import (
    MOVE_COLUMNS,
    move_to_dict,
    parse_move,
    read_moves_csv,
)
from yardopt.io.instance_file.moves import inside, moves_csv_text

RAW = {"id": "M1", "container": "C1", "from": "lane L1 x 40", "to": "flatcar W1 slot A"}


def test_a_move_reads_every_field():
    move = parse_move(
        {**RAW, "size_ft": 20.0, "weight": 12, "release": "06:30", "due": 9000, "truck": 7,
         "cranes": "RMG1 RMG2", "not_before": 60, "metadata": {"vessel": "MSC", "bay": None}},
        "moves[0]",
        dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC),
    )  # fmt: skip
    assert move == Move(
        "M1", "C1", Place.parse("lane L1 x 40"), Place.parse("flatcar W1 slot A"), size_ft=20,
        weight=12.0, release=1800.0, due=9000.0, truck="7", cranes=("RMG1", "RMG2"),
        not_before=60.0, metadata=(("vessel", "MSC"), ("bay", "")),
    )  # fmt: skip
    assert parse_move({**RAW, "to": {"flatcar": "W1", "slot": "A"}}, "m").destination == (
        move.destination
    )


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"id": None}, "moves[3].id: is required"),
        ({"relase": 5}, "moves[3].relase: unknown field"),
        ({"size_ft": "big"}, "moves[3].size_ft: must be a whole number, got 'big'"),
        ({"weight": "heavy"}, "moves[3].weight: must be a number, got 'heavy'"),
        ({"release": "soon"}, "moves[3].release: must be a time"),
        ({"metadata": ["a"]}, "moves[3].metadata: must be a mapping of field: text"),
        ({"cranes": []}, "moves[3].cranes: must be a list of crane ids"),
        ({"from": 5}, "moves[3].from: must be a place like 'flatcar W07 slot A', got 5"),
        ({"from": "truck T1"}, "moves[3].from: unknown place kind 'truck'"),
        ({"to": "lane L1 x 40"}, "moves[3].destination: same as the origin"),
        # the optional fields are read (and refused) before the id and the places
        ({"id": [1], "weight": "x"}, "moves[3].weight: must be a number"),
    ],
)
def test_bad_moves_name_the_field(changes, message):
    with pytest.raises(ModelError) as caught:
        parse_move({**RAW, **changes}, "moves[3]")
    assert str(caught.value).startswith(message)


def test_a_move_writes_what_it_reads():
    move = parse_move({**RAW, "release": 30.5, "cranes": ["RMG1"], "metadata": {"v": "1"}}, "m")
    row = move_to_dict(move)
    assert row == {**RAW, "size_ft": 40, "weight": 20, "release": 30.5, "cranes": "RMG1",
                   "metadata": {"v": "1"}}  # fmt: skip
    assert parse_move(row, "m") == move


def test_the_moves_csv_round_trips_with_its_own_fields(tmp_path):
    moves = [
        parse_move({**RAW, "release": 30, "metadata": {"vessel": "MSC", "berth": "2"}}, "m"),
        parse_move({**RAW, "id": "M2", "container": "C2", "from": "flatcar W2 slot A",
                    "to": "lane L1 x 60", "metadata": {"vessel": "CMA"}}, "m"),
    ]  # fmt: skip
    text = moves_csv_text(moves)
    assert text.splitlines()[0] == ",".join([*MOVE_COLUMNS, "meta.vessel", "meta.berth"])
    path = tmp_path / "moves.csv"
    path.write_text(text)
    first, second = read_moves_csv(path)
    assert first == moves[0]
    # a column is a field of every row: a move without it reads it as empty
    assert second.metadata == (("vessel", "CMA"), ("berth", ""))
    assert dataclasses.replace(second, metadata=moves[1].metadata) == moves[1]


def test_the_moves_csv_is_inert_in_a_spreadsheet_and_reads_back(tmp_path):
    # ids and fields from a terminal's export may begin like a formula (CSV injection)
    fields = {
        "id": '=HYPERLINK("http://x","y")',
        "container": "@SUM(1)",
        "truck": "+T1",
        "metadata": {"note": "=cmd|' /C calc'!A0", "q": "'quoted"},
    }
    move = parse_move({**RAW, **fields}, "m")
    text = moves_csv_text([move])
    cells = next(csv.reader(io.StringIO(text.splitlines()[1])))
    assert not [c for c in cells if c[:1] in ("=", "+", "@")]
    path = tmp_path / "moves.csv"
    path.write_text(text)
    assert read_moves_csv(path) == [move]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", ": is empty (a header row and one move a row)"),
        ("id,container,from,to,colour\n", ": colour: unknown column (allowed: id, container"),
        ("id,container,from,to\nM1,C1,lane L1 x 4\n", ": row 2: has 3 cells, the header 4"),
        ("id,container,from,to,weight\nM1,C1,lane L1 x 4,flatcar W1 slot A,x\n",
         ": row 2.weight: must be a number, got 'x'"),
        ("id,container,from,to\nM1,C1,lane L1 x 4,\n", ": row 2.to: is required"),
    ],
)  # fmt: skip
def test_a_bad_moves_csv_names_the_file_and_row(tmp_path, text, message):
    path = tmp_path / "moves.csv"
    path.write_text(text)
    with pytest.raises(ModelError) as caught:
        read_moves_csv(path)
    assert str(caught.value).startswith(f"{path}{message}")


def test_a_missing_moves_csv_and_one_outside_the_folder_are_refused(tmp_path):
    with pytest.raises(ModelError, match=r"moves_csv: file .* does not exist"):
        read_moves_csv(tmp_path / "none.csv")
    assert inside(tmp_path, Path("sub/m.csv")) == tmp_path / "sub" / "m.csv"
    for outside in (Path("../m.csv"), Path("/etc/passwd")):
        with pytest.raises(ModelError, match="moves_csv: must name a file in the instance's"):
            inside(tmp_path, outside)
