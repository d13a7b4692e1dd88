"""An instance file's document: its YAML or JSON text read into plain Python values,
with the checks instance files get (no key given twice, no nesting too deep)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader, in C where libyaml is there (five times faster on a big day's
    file than the pure-Python one), refusing a key given twice in one mapping (YAML
    would keep the last silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if isinstance(key, str | int | float | bool):
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"key {key!r} given twice", key_node.start_mark
                    )
                seen.add(key)
        return super().construct_mapping(node, deep)


def _load_yaml(text: str) -> Any:
    loader = _Loader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {key!r} given twice")
        out[key] = value
    return out


def load_document(path: str | Path) -> Any:
    """A YAML or JSON file's contents (by suffix), with the checks instance files get:
    no key given twice, no nesting too deep; errors are one line naming the file."""
    path = regular_file(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as err:
        raise ModelError("", f"cannot read: {err.__class__.__name__}", str(path)) from None
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text, object_pairs_hook=_unique_keys)
        else:
            data = _load_yaml(text)
    except json.JSONDecodeError as err:
        raise ModelError("", f"not valid JSON: line {err.lineno}: {err.msg}", str(path)) from None
    except ValueError as err:  # a duplicate key (JSON)
        raise ModelError("", f"not valid JSON: {err}", str(path)) from None
    except RecursionError:
        raise ModelError("", "nested too deeply to be an instance", str(path)) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        what = getattr(err, "problem", None) or "syntax error"
        raise ModelError("", f"not valid YAML: {where}{what}", str(path)) from None
    return data
