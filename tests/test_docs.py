"""The documentation builds (mkdocs, strict: no broken link, every docstring of the API
reference readable), and the tutorial notebook runs from top to bottom."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).parents[1]


def _builder():
    spec = importlib.util.spec_from_file_location("build_docs", ROOT / "docs" / "build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_notebook_is_stored_without_outputs():
    # outputs are made by running it (here and in the site), never edited in by hand
    cells = json.loads((ROOT / "docs" / "tutorial.ipynb").read_text())["cells"]
    assert all(not c.get("outputs") for c in cells if c["cell_type"] == "code")


def test_site_builds_with_the_tutorial_run(tmp_path):
    site = _builder().build(tmp_path / "site")
    for page in ("index", "tutorial/index", "api/index", "cli/index", "import/index",
                 "instance-format/index"):  # fmt: skip
        assert (site / f"{page}.html").is_file(), page
    tutorial = (site / "tutorial" / "index.html").read_text()
    # the run's own outputs: the plan's summary, the schedule table, figures, the re-plan
    assert "objective: terminal" in tutorial and "re-planned at 2400 s" in tutorial
    assert "<table" in tutorial and tutorial.count('<img alt="figure"') >= 2
    api = (site / "api" / "index.html").read_text()
    for name in ("solve", "Result", "InstanceBuilder", "replan", "import_instance"):
        assert f'id="yardopt.{name}"' in api or f"yardopt.{name}" in api, name
    cli = (site / "cli" / "index.html").read_text()
    assert "Exit status" in cli
