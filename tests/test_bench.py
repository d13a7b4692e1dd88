"""The benchmark runner: re-checked rows, gaps, skips, resume, and a Dask cluster."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from cli import main
from yardopt.bench import RunSpec, instance_paths, run_sweep, specs_for, summarise

from .conftest import DATA, INSTANCES, SHARED

TINY = str(DATA / "tsplib" / "tiny.atsp")
TEN = str(INSTANCES / "ten_moves.yaml")
BR17 = SHARED / "data" / "tsplib" / "atsp" / "br17.atsp"


def _specs() -> list[RunSpec]:
    return specs_for([TINY, TEN], ["aco", "nearest", "fcfs"], [0, 1], None, iterations=15)


def test_small_sweep_rows_and_columns():
    runs = run_sweep(_specs(), workers=1)
    # aco twice (seeded), the deterministic baselines once, per instance
    assert len(runs) == 2 * (2 + 1 + 1)
    assert {
        "instance",
        "solver",
        "seed",
        "cost",
        "gap",
        "bound",
        "valid",
        "wall",
        "time_to_best",
        "iterations",
        "makespan",
        "history",
    } <= set(runs.columns)
    assert runs["valid"].all()
    yard = runs[runs.instance == "ten_moves"]
    assert (yard["gap_to"] == "bound").all() and (yard["makespan"] > 0).all()
    for row in runs.itertuples():
        # the history is the solver's integer cost: 0.1 s units, rounded once per arc
        assert json.loads(row.history)[-1][2] == pytest.approx(row.cost, abs=0.1 * row.n)
    table = summarise(runs)
    assert set(table.columns) >= {"mean_gap", "best_gap", "worst_gap", "hits", "mean_wall"}


@pytest.mark.skipif(not BR17.exists(), reason="../shared is not beside the repo")
def test_gap_against_the_known_optimum():
    runs = run_sweep([RunSpec(str(BR17), "nearest", 0, 1.0)])
    row = runs.iloc[0]
    assert row.optimum == 39 and row.gap_to == "optimum"
    assert row.gap == pytest.approx((row.cost - 39) / 39)


def test_unsupported_and_failing_runs_are_rows():
    runs = run_sweep(
        [
            RunSpec(TEN, "nearest", 0, 1.0, options=(("bogus", 1),)),
            RunSpec(TINY, "no-such-solver", 0, 1.0),
            RunSpec(TEN, "held_karp", 0, 1.0),
        ]
    )
    assert list(runs["status"]) == ["error", "error", "skipped"] and not runs["valid"].any()
    assert "held_karp does not optimise lateness, truck_waiting" in runs.iloc[2].message


def test_invalid_result_is_flagged(monkeypatch):
    import yardopt.sources as sources

    monkeypatch.setattr(sources, "tour_cost", lambda matrix, tour: -1)  # a lying re-cost
    runs = run_sweep([RunSpec(TINY, "nearest", 0, 1.0)])
    assert not runs.iloc[0].valid and pd.isna(runs.iloc[0].gap)


def test_resume_runs_only_what_is_missing(tmp_path):
    out = tmp_path / "runs.csv"
    specs = _specs()
    first = run_sweep(specs[:3], out=out)
    assert len(pd.read_csv(out)) == 3
    heard = []
    again = run_sweep(specs, out=out, progress=lambda row, done, total: heard.append(total))
    assert heard and set(heard) == {len(specs) - 3}
    assert len(again) == len(specs) == len(pd.read_csv(out))
    assert again.iloc[:3]["cost"].tolist() == first["cost"].tolist()


def test_instance_paths_walk_folders():
    found = instance_paths([INSTANCES, TINY])
    assert any(p.endswith("prncs_55.yaml") for p in found) and found[-1] == TINY
    assert not any(p.endswith(".csv") for p in found)


def test_bench_command(tmp_path, capsys):
    out, md = tmp_path / "r.csv", tmp_path / "t.md"
    assert (
        main(
            [
                "bench",
                TINY,
                "--solvers",
                "nearest,aco",
                "--seeds",
                "2",
                "--iterations",
                "5",
                "--out",
                str(out),
                "--markdown",
                str(md),
                "--plot",
                str(tmp_path / "p.png"),
                "-q",
            ]
        )
        == 0
    )
    assert "| tiny |" in md.read_text() and len(pd.read_csv(out)) == 3
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["bench", TINY, "--solvers", "magic", "-q"]) == 2


def test_dask_cluster_gives_the_local_results():
    distributed = pytest.importorskip("distributed")
    specs = _specs()
    local = run_sweep(specs, workers=1)
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = run_sweep(specs, cluster=client)
    keep = ["instance", "solver", "seed", "cost", "valid", "iterations"]
    assert remote[keep].reset_index(drop=True).equals(local[keep].reset_index(drop=True))
