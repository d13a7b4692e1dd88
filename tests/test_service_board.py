"""The plan board (yardopt/service/board/) in headless Chromium against the real service:
``yardopt serve`` started as a subprocess on ten_moves, the page opened with a token in
its address, the Gantt, the time-space chart and the jobs checked against the API, then
an event posted and the board followed over the stream to the new version without a
reload. Skipped without Chromium unless YARDOPT_REQUIRE_CHROMIUM is set (CI)."""

from __future__ import annotations

import os
import re
import shutil
from collections.abc import Iterator
from typing import Any

import pytest

from .conftest import INSTANCES
from .serving import Served, add_token

FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update",
         "--disable-sync"]  # fmt: skip
BEFORE_S, AFTER_S = 15 * 60, 4 * 3600  # the board's default window around the plan's now
WAIT_MS = 20_000


def _chromium() -> str | None:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None and os.environ.get("YARDOPT_REQUIRE_CHROMIUM"):
        pytest.fail("chromium is required here (YARDOPT_REQUIRE_CHROMIUM) but not installed")
    return found


@pytest.fixture(scope="module")
def service(tmp_path_factory) -> Iterator[dict[str, Any]]:
    """``yardopt serve`` on ten_moves (a simulated clock x10), a planner's token, the
    first plan made; stopped at the end."""
    where = tmp_path_factory.mktemp("board")
    db = f"sqlite:///{where / 'day.db'}"
    token = add_token(db, "board", "planner", where)
    server = Served(db, where, INSTANCES / "ten_moves.yaml",
                    ["--plan-time", "2", "--replan-time", "0.5", "--speed", "10"])  # fmt: skip
    try:
        server.wait_for_plan(token, timeout=90)
        yield {"base": server.base, "token": token,
               "headers": {"Authorization": f"Bearer {token}"}, "log": server.log_path}  # fmt: skip
    finally:
        server.stop()


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    executable = _chromium()
    if executable is None:
        pytest.skip("chromium is not installed (.ci/run installs Debian's package)")
    if os.environ.get("YARDOPT_REQUIRE_CHROMIUM"):
        import playwright.sync_api as playwright
    else:
        playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        launched = p.chromium.launch(executable_path=executable, args=FLAGS)
        try:
            yield launched
        finally:
            launched.close()


def _page(browser: Any) -> tuple[Any, Any, list[str]]:
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    errors: list[str] = []
    page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
    return context, page, errors


def _get(service: dict[str, Any], path: str) -> Any:
    import httpx

    answer = httpx.get(service["base"] + path, headers=service["headers"], timeout=10)
    assert answer.status_code == 200, answer.text
    return answer.json()


def _in_window(plan: dict[str, Any]) -> list[tuple[str, str]]:
    since, until = plan["now"] - BEFORE_S, plan["now"] + AFTER_S
    return sorted((m["move"], m["crane"]) for m in plan["moves"]
                  if m["end"] >= since and m["pick"] <= until)  # fmt: skip


def _bars(page: Any) -> list[tuple[str, str]]:
    shown = page.eval_on_selector_all(
        "#gantt rect.move", "rs => rs.map(r => [r.dataset.move, r.dataset.crane])"
    )
    return sorted((move, crane) for move, crane in shown)


def _check_board(page: Any, plan: dict[str, Any]) -> None:
    """What the board shows is the plan ``plan`` (its version, moves and cranes)."""
    version = str(plan["version"])
    assert page.evaluate("document.body.dataset.version") == version
    assert page.inner_text("#version").strip() == version
    assert page.inner_text("#now").strip()
    bars = _bars(page)
    assert bars and bars == _in_window(plan)
    paths = page.eval_on_selector_all(
        "#timespace polyline.path", "ps => ps.map(p => [p.dataset.crane, p.getAttribute('points')])"
    )
    assert sorted(crane for crane, _ in paths) == sorted(plan["cranes"])
    assert all(points.strip() for _, points in paths), paths
    tables = page.eval_on_selector_all("#jobs table.jobs", "ts => ts.map(t => t.dataset.crane)")
    assert sorted(tables) == sorted(plan["cranes"])
    assert page.locator("#kpis .kpi").count() == 6
    if not plan["late_trains"]:
        assert "no train late" in page.inner_text("#late-trains")


def test_board_follows_the_plan_over_the_stream(browser, service):
    context, page, errors = _page(browser)
    try:
        page.goto(f"{service['base']}/#token={service['token']}")
        page.wait_for_function("document.body.dataset.version", timeout=WAIT_MS)
        # the token was taken from the address, kept, and the address cleaned
        assert "#token" not in page.url and "token=" not in page.url
        assert page.evaluate("localStorage.getItem('yardopt-token')") == service["token"]
        plan = _get(service, "/api/plan")
        _check_board(page, plan)
        crane = plan["cranes"][0]
        rows = page.eval_on_selector_all(
            "#jobs table.jobs",
            "(ts, c) => ts.filter(t => t.dataset.crane === c)"
            ".map(t => [...t.querySelectorAll('tr[data-move]')].map(r => r.dataset.move))",
            crane,
        )
        assert len(rows) == 1 and rows[0], rows
        assert set(rows[0]) <= {m["move"] for m in plan["moves"]}
        page.wait_for_function(
            "document.querySelector('#status').textContent.includes('connected')",
            timeout=WAIT_MS,
        )
        # an event through the API: the crane out of service for 20 minutes from now
        import httpx

        page.evaluate("window.__notReloaded = true")
        now = _get(service, "/api/health")["now"]
        posted = httpx.post(f"{service['base']}/api/events", headers=service["headers"],
                            json=[{"kind": "crane_down", "crane": crane, "until": now + 1200}],
                            timeout=10)  # fmt: skip
        assert posted.status_code == 202, posted.text
        page.wait_for_function(
            "old => Number(document.body.dataset.version) > old",
            arg=plan["version"],
            timeout=WAIT_MS,
        )
        assert page.evaluate("window.__notReloaded === true")
        new = _get(service, "/api/plan")
        assert new["version"] > plan["version"]
        _check_board(page, new)
        # the bars carry the new plan's times (their tooltips)
        window = {move for move, _ in _in_window(new)}
        shown = {
            m["move"]: m for m in new["moves"] if m["status"] == "planned" and m["move"] in window
        }
        if shown:
            move = sorted(shown)[0]
            title = page.eval_on_selector_all(
                "#gantt rect.move",
                "(rs, id) => rs.filter(r => r.dataset.move === id)"
                ".map(r => r.querySelector('title').textContent)",
                move,
            )
            pick = re.search(r"\d{2}:\d{2}:\d{2}", shown[move]["pick_clock"])
            assert pick and len(title) == 1 and pick.group() in title[0], title
        assert "failure" not in page.inner_text("#status")
        shot = os.environ.get("YARDOPT_BOARD_SHOT")
        page.screenshot(path=shot or str(service["log"].with_name("board.png")), full_page=True)
        assert errors == [], errors
    finally:
        context.close()


def test_board_without_a_token_asks_for_one(browser, service):
    context, page, errors = _page(browser)
    try:
        page.goto(f"{service['base']}/")
        page.wait_for_selector("#token", state="visible", timeout=WAIT_MS)
        assert page.is_visible("#token-save")
        assert not page.is_visible("#board")
        assert page.locator("#gantt rect, #timespace polyline, #jobs table").count() == 0
        assert page.inner_text("#version") == ""
        assert not page.evaluate("document.body.dataset.version")
        assert errors == [], errors
        # a wrong token is refused: asked again, nothing kept
        page.goto(f"{service['base']}/#token=not-a-token")
        page.wait_for_selector("#token-message", state="visible", timeout=WAIT_MS)
        assert page.is_visible("#token") and not page.is_visible("#board")
        assert page.evaluate("localStorage.getItem('yardopt-token')") is None
        # the form: the board comes up with the good one
        page.fill("#token", service["token"])
        page.click("#token-save")
        page.wait_for_function("document.body.dataset.version", timeout=WAIT_MS)
        assert page.is_visible("#board") and not page.is_visible("#token")
        assert page.locator("#gantt rect.move").count() > 0
    finally:
        context.close()
