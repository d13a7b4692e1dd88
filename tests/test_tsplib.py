"""TSPLIB I/O: every weight format, published optimal tours re-costed, malformed files."""

from __future__ import annotations

import pytest

from yardopt import ModelError
from yardopt.io.tsplib import read_tour, read_tsplib, tour_cost, write_tour

from .conftest import DATA, SHARED

TSP = SHARED / "data" / "tsplib" / "tsp"
ATSP = SHARED / "data" / "tsplib" / "atsp"
HERE = DATA / "tsplib"
needs_shared = pytest.mark.skipif(not TSP.exists(), reason="../shared is not beside the repo")

SYMMETRIC_4 = [[0, 1, 2, 3], [1, 0, 4, 5], [2, 4, 0, 6], [3, 5, 6, 0]]


@pytest.mark.parametrize("name", ["tiny_upper", "tiny_upper_diag", "tiny_lower_diag"])
def test_triangular_formats(name):
    assert read_tsplib(HERE / f"{name}.tsp").matrix.tolist() == SYMMETRIC_4


def test_full_matrix_ignores_the_diagonal_placeholder():
    inst = read_tsplib(HERE / "tiny.atsp")
    assert inst.kind == "ATSP" and inst.matrix[0, 0] == 0 and inst.matrix[3, 0] == 4
    assert tour_cost(inst.matrix, [0, 1, 2, 3]) == 10


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("ceil", [[0, 6, 2], [6, 0, 5], [2, 5, 0]]),  # ceil of 5.16, 1.5, 4.04
        ("att", [[0, 16], [16, 0]]),  # pseudo-Euclidean: sqrt(250) = 15.8 -> 16
        ("geo", [[0, 509], [509, 0]]),  # ulysses16 cities 1 and 2
    ],
)
def test_coordinate_distances(name, expected):
    assert read_tsplib(HERE / f"{name}.tsp").matrix.tolist() == expected


BAD = {
    "short_matrix.atsp": ("EDGE_WEIGHT_SECTION", "matrix too short"),
    "wrong_dimension.atsp": ("DIMENSION", "must be a whole number"),
    "unknown_type.atsp": ("TYPE", "unknown type"),
    "non_numeric.atsp": ("EDGE_WEIGHT_SECTION", "non-numeric entry 'one'"),
    "unknown_weight_type.tsp": ("EDGE_WEIGHT_TYPE", "unsupported type"),
    "unknown_format.tsp": ("EDGE_WEIGHT_FORMAT", "unsupported format"),
    "missing_coords.tsp": ("NODE_COORD_SECTION", "is missing"),
    "fractional.atsp": ("EDGE_WEIGHT_SECTION", "entry 3.5 is not a whole number"),
    "huge_weight.atsp": ("EDGE_WEIGHT_SECTION", "is too large: a tour of 4 of them overflows"),
    "too_many_cities.atsp": ("DIMENSION", "more than the 10,000 cities"),
}


def test_a_line_starting_with_a_colon_is_a_header_line_not_a_crash():
    inst = read_tsplib(HERE / "bad" / "colon_line.atsp")
    assert inst.dimension == 4 and inst.matrix[0, 1] == 1


@pytest.mark.parametrize("name", sorted(BAD))
def test_malformed_files_are_rejected(name):
    field, problem = BAD[name]
    with pytest.raises(ModelError) as caught:
        read_tsplib(HERE / "bad" / name)
    message = str(caught.value)
    assert name in message and f"{field}: " in message and problem in message
    assert "\n" not in message


def test_tour_round_trip(tmp_path):
    path = tmp_path / "t.tour"
    write_tour(path, [0, 3, 1, 2], name="t", comment="test")
    text = path.read_text()
    assert "TOUR_SECTION\n1\n4\n2\n3\n-1\nEOF" in text
    assert read_tour(path) == [0, 3, 1, 2]


@needs_shared
@pytest.mark.parametrize("path", sorted(TSP.glob("*.opt.tour")), ids=lambda p: p.stem)
def test_published_optimal_tours_cost_the_optimum(path):
    inst = read_tsplib(TSP / path.name.replace(".opt.tour", ".tsp"))
    assert tour_cost(inst.matrix, read_tour(path)) == inst.optimum


@needs_shared
def test_optima_come_from_the_csv_beside_the_file():
    assert read_tsplib(ATSP / "br17.atsp").optimum == 39
    assert read_tsplib(ATSP / "ftv33.atsp").dimension == 34
    assert read_tsplib(ATSP / "br17.atsp", optimum=40).optimum == 40
