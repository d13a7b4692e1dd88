"""Simulated days on a Dask cluster and on processes of this machine: with iteration
limits the rows are those of a run here, number for number (but the latencies); a
worker killed mid-run has its day run again; the rows stream into the runs file and
the same command resumes from it; a scheduler out of reach is one line and exit 2."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pandas as pd
import pytest

distributed = pytest.importorskip(
    "distributed", reason="the cluster needs Dask: pip install 'yardopt[cluster]'"
)

# the tasks of the tests below are this module's functions: kept light to import (no
# yardopt at the top), as the processes that run them import it

#: iteration limits (the machine-independent mode): three days under every policy
ARGS = {"runs": 3, "iterations": (50, 10), "every": 600.0, "deviations": "truck=N(0,600)"}


@pytest.fixture(scope="module")
def tiny():
    """A day of nine moves, one crane, one train."""
    from yardopt.generate import day

    return day(1, 2, 4, 1, 4.0, tracks=1, seed=0)


@pytest.fixture(scope="module")
def here(tiny):
    """The three days run here, one after the other."""
    from yardopt.day.simulation import run_days

    return run_days(tiny, **ARGS).table


@pytest.fixture(scope="module")
def client():
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                 host="127.0.0.1", dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):  # fmt: skip
        yield client


def _numbers(table: pd.DataFrame) -> pd.DataFrame:
    """A runs table without the re-plans' latencies (this machine's seconds)."""
    return table[[c for c in table.columns if not c.startswith("latency")]]


def test_a_cluster_gives_the_rows_of_a_run_here_a_killed_worker_s_day_run_again(
    tiny, here, client, tmp_path
):
    from yardopt.day.simulation import run_days

    out, killed, told = tmp_path / "runs.csv", [], []

    def on_run(run, done, todo):
        told.append((done, todo))
        busy = [worker for worker, keys in client.processing().items() if keys]
        if not killed and busy:  # a day under way on it: lost with it, run again
            pid = client.run(os.getpid, workers=busy[:1])[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    lines: list[str] = []
    there = run_days(tiny, **ARGS, out=out, cluster=client, on_run=on_run, progress=lines.append)
    assert killed, "no worker was busy when the first day came back"
    assert not there.interrupted and told == [(i, 12) for i in range(1, 13)]
    pd.testing.assert_frame_equal(_numbers(there.table), _numbers(here))
    # each row in the file as its day came back, every one whole, read back the same
    written = pd.read_csv(out)
    assert len(written) == 12 and (written["complete"] == True).all()  # noqa: E712
    assert sorted(zip(written["policy"], written["seed"], strict=True)) == sorted(
        zip(here["policy"], here["seed"], strict=True)
    )
    assert any(" re-plans, " in line for line in lines)  # the workers' progress came back
    again = run_days(tiny, **ARGS, out=out, cluster=client)
    assert again.resumed == again.asked == 12
    pd.testing.assert_frame_equal(_numbers(again.table), _numbers(here), check_dtype=False)


def _fails_once(item: tuple[str, str]) -> str:
    """A task that raises the first time any of them runs."""
    marker, name = item
    if not Path(marker).exists():
        Path(marker).touch()
        raise RuntimeError("the first try fails")
    return name


def _dies_once(item: tuple[str, str]) -> str:
    """A task whose process dies under it the first time any of them runs."""
    marker, name = item
    if not Path(marker).exists():
        Path(marker).touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return name


@pytest.mark.parametrize("task", [_fails_once, _dies_once], ids=["raises", "its_worker_dies"])
@pytest.mark.parametrize("where", ["cluster", "processes"])
def test_a_task_that_fails_once_is_run_again(task, where, client, tmp_path):
    from yardopt.day.sweep import Workers

    items = [(str(tmp_path / "tried"), f"task{i}") for i in range(3)]
    options = {"cluster": client} if where == "cluster" else {"workers": 2}
    with Workers(**options) as workers:
        assert sorted(workers.completed(task, items)) == ["task0", "task1", "task2"]
    assert (tmp_path / "tried").exists()  # it did fail once


def test_the_command_on_processes_and_on_a_cluster_resumes_from_its_runs(
    tiny, client, tmp_path, capfd
):
    import yardopt
    from cli import main

    day = tmp_path / "tiny.yaml"
    yardopt.write_instance(tiny, day)
    out = tmp_path / "runs.csv"
    args = ["simulate", str(day), "--policy", "static,replan", "--plan-time", "0.2",
            "--replan-time", "0.05", "--every", "600", "--out", str(out)]  # fmt: skip
    assert main([*args, "--runs", "2", "--workers", "2", "-q"]) == 0
    captured = capfd.readouterr()  # the processes' own lines too
    assert captured.err == "" and "2 drawn days" in captured.out
    assert sorted(pd.read_csv(out)["seed"]) == [0, 0, 1, 1]
    address = client.scheduler.address
    assert main([*args, "--runs", "4", "--cluster", address]) == 0
    err = capfd.readouterr().err.splitlines()
    assert err[0].startswith("simulate: 4 runs to do (4 days x 2 policies, 4 of them done in ")
    assert err[0].endswith(f" on the Dask cluster at {address}, a task a day")
    assert sum(line.startswith("run ") and "/4 " in line for line in err) == 4
    frame = pd.read_csv(out)
    assert len(frame) == 8 and sorted(set(frame["seed"])) == [0, 1, 2, 3]


@pytest.mark.parametrize(
    ("given", "says"),
    [
        (["--cluster", "tcp://127.0.0.1:1"], "Timed out trying to connect"),
        (["--cluster", "nonsense:::"], "invalid address"),
        ([], "Timed out trying to connect to tcp://127.0.0.1:1"),  # YARDOPT_DASK_SCHEDULER
    ],
    ids=["unreachable", "not_an_address", "from_the_environment"],
)
def test_a_scheduler_out_of_reach_is_one_line_and_exit_2(
    tiny, tmp_path, capsys, monkeypatch, given, says
):
    import dask

    import yardopt
    from cli import main

    monkeypatch.setenv("YARDOPT_DASK_SCHEDULER", "tcp://127.0.0.1:1")
    day = tmp_path / "tiny.yaml"
    yardopt.write_instance(tiny, day)
    out = tmp_path / "runs.csv"
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        status = main(["simulate", str(day), "--out", str(out), *given])
    err = capsys.readouterr().err
    assert status == 2 and len(err.splitlines()) == 1, err
    assert err.startswith("yardopt: error: cluster: cannot reach a Dask scheduler at ")
    assert says in err and not out.exists()  # nothing run, nothing written
