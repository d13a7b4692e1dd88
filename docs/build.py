"""Build the documentation site: run the tutorial notebook, render it (with its
outputs) as the site's tutorial page, and build with mkdocs in strict mode (a broken
link, a missing page or a docstring the API reference cannot read is an error).

Usage: python docs/build.py [--site SITE_DIR]   (default: site/)

The notebook runs from the repository's root, as a user would run it from a clone.
"""

from __future__ import annotations

import argparse
import base64
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
NOTEBOOK = DOCS / "tutorial.ipynb"


def run_notebook(path: Path = NOTEBOOK, timeout: int = 600) -> object:
    """The notebook, executed (a failing cell raises ``CellExecutionError``)."""
    import nbformat
    from nbclient import NotebookClient

    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=timeout, kernel_name="python3",
                            resources={"metadata": {"path": str(ROOT)}})  # fmt: skip
    client.execute()
    return notebook


def to_markdown(notebook: object, images: Path) -> str:
    """The executed notebook as a markdown page; figures as PNG files in ``images``."""
    images.mkdir(parents=True, exist_ok=True)
    parts: list[str] = []
    for n, cell in enumerate(notebook.cells):  # type: ignore[attr-defined]
        if cell.cell_type == "markdown":
            parts.append(cell.source)
            continue
        code = "\n".join(x for x in cell.source.splitlines() if not x.startswith("%"))
        parts.append(f"```python\n{code}\n```")
        for k, out in enumerate(cell.get("outputs", [])):
            if out.output_type == "stream":
                parts.append(f"```text\n{out.text.rstrip()}\n```")
            elif out.output_type in ("execute_result", "display_data"):
                data = out.data
                if "image/png" in data:
                    name = f"cell{n}_{k}.png"
                    (images / name).write_bytes(base64.b64decode(data["image/png"]))
                    parts.append(f"![figure]({images.name}/{name})")
                elif "text/html" in data:
                    parts.append(f'<div class="output">\n{data["text/html"]}\n</div>')
                else:
                    parts.append(f"```text\n{data['text/plain']}\n```")
            elif out.output_type == "error":
                raise RuntimeError(f"tutorial cell {n} failed: {out.ename}: {out.evalue}")
    return "\n\n".join(parts) + "\n"


def build(site: Path) -> Path:
    """Run the tutorial and build the site into ``site``; returns ``site``."""
    notebook = run_notebook()
    with tempfile.TemporaryDirectory() as tmp:
        docs = Path(tmp) / "docs"
        shutil.copytree(DOCS, docs, ignore=shutil.ignore_patterns("build.py", "*.ipynb"))
        (docs / "tutorial.md").write_text(to_markdown(notebook, docs / "tutorial_files"))
        config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
        config["docs_dir"] = str(docs)
        config["site_dir"] = str(site.resolve())
        (Path(tmp) / "mkdocs.yml").write_text(yaml.safe_dump(config))
        subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet",
                        "-f", str(Path(tmp) / "mkdocs.yml")], check=True, cwd=ROOT)  # fmt: skip
    return site


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--site", default=str(ROOT / "site"))
    site = build(Path(parser.parse_args().site))
    print(f"site built in {site}")


if __name__ == "__main__":
    main()
