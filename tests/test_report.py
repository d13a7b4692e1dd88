"""The HTML report: every section, work orders that match the schedule, and a real
browser (headless Chromium) that renders it."""

from __future__ import annotations

import os
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import cli
import yardopt
from yardopt.generate import with_cranes
from yardopt.report import report_html, write_report

SECTIONS = ("summary", "kpis", "figures", "work-orders")


class _Tables(HTMLParser):
    """Collects the text of each table's body rows, by table id, and element ids."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.ids: set[str] = set()
        self.images = 0
        self._table: str | None = None
        self._row: list[str] | None = None
        self._cell: list[str] | None = None
        self._in_body = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        if tag == "img" and attrs.get("src", "").startswith("data:image/png;base64,"):
            self.images += 1
        if tag == "table":
            self._table = attrs.get("id", "")
            self.tables[self._table] = []
        elif tag == "tbody":
            self._in_body = True
        elif tag == "tr" and self._in_body:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append("".join(self._cell))
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._table].append(self._row)
            self._row = None
        elif tag == "tbody":
            self._in_body = False

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


@pytest.fixture(scope="module")
def two_crane_report(ten_moves):
    two = with_cranes(ten_moves, 2)
    plan = yardopt.solve(two, "fleet", time_limit=1, seed=0)
    base = yardopt.solve(two, "fcfs")
    return two, plan, base, report_html(two, plan, base)


def test_report_has_every_section(two_crane_report):
    _, plan, _, text = two_crane_report
    parsed = _Tables()
    parsed.feed(text)
    assert set(SECTIONS) <= parsed.ids
    # Gantt, time-space, the whole plan's yard maps (10 moves), a map per crane
    assert parsed.images == 3 + len(two_crane_report[0].cranes)
    assert "print-orders" in parsed.ids
    assert "http://" not in text and "https://" not in text  # nothing to fetch
    kpis = {row[0]: row for row in parsed.tables["kpi-table"]}
    assert float(kpis["makespan"][2].replace(",", "")) == pytest.approx(
        plan.kpis["makespan"], abs=0.05
    )
    assert kpis["makespan"][4].endswith("%")  # the change against fcfs
    assert "@page { size: A4" in text


def test_work_orders_match_the_schedule(two_crane_report):
    _, plan, _, text = two_crane_report
    parsed = _Tables()
    parsed.feed(text)
    schedule = plan.schedule
    for k, (crane, rows) in enumerate(schedule.groupby("crane")):
        table = parsed.tables[f"work-order-{k + 1}-{crane}"]
        rows = rows.sort_values("seq")
        assert [r[1] for r in table] == list(rows["move"])
        assert [r[2] for r in table] == list(rows["container"])
        assert [r[3] for r in table] == list(rows["origin"])
        for row, pick, end in zip(table, rows["pick"], rows["end"], strict=True):
            h, m, s = map(int, row[5].split(":"))
            assert abs(3600 * h + 60 * m + s - pick) <= 0.5
            h, m, s = map(int, row[6].split(":"))
            assert abs(3600 * h + 60 * m + s - end) <= 0.5
    assert (
        sum(len(parsed.tables[f"work-order-{k}-{c}"]) for k, c in ((1, "RMG1"), (2, "RMG2"))) == 10
    )


def test_crane_ids_differing_in_punctuation_get_distinct_html_ids(ten_moves):
    import dataclasses
    import re

    import yardopt
    from yardopt.generate import with_cranes
    from yardopt.report import report_html

    two = with_cranes(ten_moves, 2)
    cranes = tuple(
        dataclasses.replace(c, id=i) for c, i in zip(two.cranes, ("RMG-1", "RMG_1"), strict=True)
    )
    inst = dataclasses.replace(two, cranes=cranes)
    text = report_html(inst, yardopt.solve(inst, "fcfs"), None)
    ids = re.findall(r'id="([^"]+)"', text)
    assert len(ids) == len(set(ids))


def test_cli_report_and_plot(tmp_path, capsys):
    out = tmp_path / "plan.html"
    code = cli.main(["report", "instances/ten_moves.yaml", "--time-limit", "1", "--out", str(out),
                     "-q"])  # fmt: skip
    assert code == 0 and out.read_text().startswith("<!DOCTYPE html>")
    figures = tmp_path / "figures"
    code = cli.main(["solve", "instances/ten_moves.yaml", "--compare", "fcfs", "--plot",
                     str(figures), "-q"])  # fmt: skip
    assert code == 0
    assert sorted(p.name for p in figures.iterdir()) == [
        "gantt.png",
        "time_space.png",
        "yard_map.png",
    ]
    assert cli.main(["report", "tests/data/gcspet/example.dat", "--out", str(out)]) == 2


def _chromium() -> str | None:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None and os.environ.get("YARDOPT_REQUIRE_CHROMIUM"):
        pytest.fail("chromium is required here (YARDOPT_REQUIRE_CHROMIUM) but not installed")
    return found


def test_report_renders_in_headless_chromium(two_crane_report, tmp_path):
    browser = _chromium()
    if browser is None:
        pytest.skip("chromium is not installed (.ci/run installs Debian's package)")
    two, plan, base, _ = two_crane_report
    page = tmp_path / "plan.html"
    write_report(str(page), two, plan, base)
    shot = tmp_path / "shot.png"
    flags = [
        browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
        "--no-first-run", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}", "--hide-scrollbars",
        "--enable-logging=stderr", "--v=0",
    ]  # fmt: skip
    run = subprocess.run(
        [*flags, "--window-size=1100,1500", f"--screenshot={shot}", page.as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    console = [line for line in run.stderr.splitlines() if "CONSOLE" in line or "net::ERR" in line]
    assert console == [], console
    dom = subprocess.run([*flags, "--dump-dom", page.as_uri()], capture_output=True, text=True,
                         timeout=120)  # fmt: skip
    parsed = _Tables()
    parsed.feed(dom.stdout)
    assert set(SECTIONS) <= parsed.ids and parsed.images == 3 + len(two.cranes)
    assert "print-orders" in parsed.ids
    orders = [t for name, t in parsed.tables.items() if name.startswith("work-order-")]
    assert len(orders) == len(two.cranes) and all(row[-1] == "\u2610" for t in orders for row in t)
    from matplotlib.image import imread

    pixels = imread(shot)[..., :3]
    ink = (pixels.mean(axis=2) < 0.9).mean()
    assert pixels.shape[0] >= 1400 and ink > 0.02 and float(np.std(pixels)) > 0.05


def test_report_of_a_day_on_the_clock(tmp_path):
    """An imported day (clock times, 208 moves): work orders in clock time with the
    track, no whole-plan map (unreadable at this size) but one per crane."""
    from yardopt.io.tos import import_instance

    tos = "instances/tos/"
    day = import_instance(tos + "export.csv", tos + "mapping.yaml", tos + "terminal.yaml")
    plan = yardopt.solve(day, "nearest")
    text = report_html(day, plan)
    parsed = _Tables()
    parsed.feed(text)
    assert parsed.images == 2 + len(day.cranes)  # Gantt, time-space, a map per crane
    assert "the day starts 2026-05-04 06:00" in text
    rows = [r for name, t in parsed.tables.items() if name.startswith("work-order-") for r in t]
    assert len(rows) == day.n_moves
    starts = {r[1]: r[5] for r in rows}
    schedule = plan.schedule.set_index("move")
    for move in list(starts)[:20]:
        assert starts[move] == schedule.at[move, "pick_clock"].strftime("%H:%M:%S")
    assert any(r[8] == "T2" for r in rows)  # the track of a train's move


def test_report_marks_late_moves(late_day):
    plan = yardopt.solve(late_day, "nearest")
    text = report_html(late_day, plan)
    assert text.count('<tr class="late">') == plan.kpis["due_violations"] > 0
    assert f", {plan.kpis['due_violations']} late</h3>" in text
