"""An instance file's document: its YAML or JSON text read into plain Python values,
with the checks instance files get (no key given twice, no nesting too deep)."""

from __future__ import annotations

import gc
import json
import re
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import yaml

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader, in C where libyaml is there (five times faster on a big day's
    file than the pure-Python one), refusing a key given twice in one mapping (YAML
    would keep the last silently), and reading numbers as a planner writes them, not
    as YAML 1.1 does (:data:`_INT`, :data:`_FLOAT`)."""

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

    def construct_document(self, node: yaml.Node) -> Any:
        """The document as the constructor builds it, built directly where it holds only
        texts, numbers, booleans, nulls, lists and mappings of distinct keys (every
        instance file yardopt writes); anything else (an alias, a merge key, another
        tag, a key given twice, nesting past Python's depth) is built the usual way, so
        it reads, or fails, as before."""
        try:
            return self._plain(node, set())
        except (_NotPlain, RecursionError):
            self.constructed_objects: dict[Any, Any] = {}
            return super().construct_document(node)

    def _plain(self, node: yaml.Node, seen: set[int]) -> Any:
        if id(node) in seen:  # an alias: the usual way shares the one object
            raise _NotPlain
        seen.add(id(node))
        tag = node.tag
        if isinstance(node, yaml.ScalarNode):
            if tag == _STR_TAG:
                return node.value
            if tag in _PLAIN_SCALARS:
                return self.yaml_constructors[tag](self, node)
            raise _NotPlain
        if isinstance(node, yaml.SequenceNode) and tag == _SEQ_TAG:
            return [self._plain(child, seen) for child in node.value]
        if isinstance(node, yaml.MappingNode) and tag == _MAP_TAG:
            out: dict[Any, Any] = {}
            for key_node, value_node in node.value:
                if key_node.tag in _SPECIAL_KEYS:  # "<<" merges, "=" values
                    raise _NotPlain
                key = self._plain(key_node, seen)
                if not isinstance(key, str | int | float | bool | None) or key in out:
                    raise _NotPlain  # an unhashable key, or one given twice: said as before
                out[key] = self._plain(value_node, seen)
            return out
        raise _NotPlain


class _NotPlain(Exception):
    """A node :meth:`_Loader._plain` leaves to the usual constructor."""


_STR_TAG, _SEQ_TAG, _MAP_TAG = (f"tag:yaml.org,2002:{t}" for t in ("str", "seq", "map"))
_PLAIN_SCALARS = frozenset(f"tag:yaml.org,2002:{t}" for t in ("int", "float", "bool", "null"))
_SPECIAL_KEYS = frozenset(("tag:yaml.org,2002:merge", "tag:yaml.org,2002:value"))


_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
#: Plain scalars read as whole numbers: YAML 1.1's, less the base-60 ones (``12:30`` is
#: 750 there, ``13:45:00`` 49,500: a clock time read as seconds without a word) and
#: less those with a leading zero (octal there: ``0100`` is 64, ``08`` a text). These
#: stay texts, so a time field reads ``12:30`` as the clock time it is, a number field
#: refuses ``0100`` naming it, and an id ``007`` keeps its zeros.
_INT = re.compile(r"^(?:[-+]?0b[0-1_]+|[-+]?0x[0-9a-fA-F_]+|[-+]?(?:0|[1-9][0-9_]*))$")
#: Plain scalars read as floats: YAML 1.1's, less the base-60 ones (``1:30.5`` is 90.5
#: there, ``07:30:15.5`` is 27,015.5).
_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+][0-9]+)?
    |\.[0-9][0-9_]*(?:[eE][-+][0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.VERBOSE,
)
_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
    for first, resolvers in _Loader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+0123456789."))
_Loader.add_implicit_resolver(_INT_TAG, _INT, list("-+0123456789"))


def _no_base_60(construct: Any) -> Any:
    """A number's constructor refusing base 60 (``!!int 12:30``, ``!!float 1:30.5``)
    and leading zeros (YAML 1.1's octal), which only an explicit tag still reaches, and
    numbers too long to read, as YAML errors (a ``ValueError`` would leave the loader
    unlabelled)."""

    def checked(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
        digits = str(node.value).replace("_", "").lstrip("+-")
        octal = len(digits) > 1 and digits[0] == "0" and digits[1].isdigit() and "." not in digits
        if ":" in digits or (node.tag == _INT_TAG and octal):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"{node.value!r} is not read as a number (YAML 1.1 would read it in base "
                "60 or 8): write it in decimal, or a clock time in quotes",
                node.start_mark,
            )
        try:
            return construct(loader, node)
        except ValueError:  # more digits than Python turns into a number (4300)
            raise yaml.constructor.ConstructorError(
                None, None, "a number with too many digits", node.start_mark
            ) from None

    return checked


#: The implicit resolvers by a plain scalar's first character, the wildcard ones after
#: them: what ``BaseResolver.resolve`` concatenates for every scalar, joined once.
_BY_FIRST = {
    first: tuple(resolvers + _Loader.yaml_implicit_resolvers.get(None, []))
    for first, resolvers in _Loader.yaml_implicit_resolvers.items()
    if first is not None
}
_WILDCARD = tuple(_Loader.yaml_implicit_resolvers.get(None, []))


def _resolve(self: _Loader, kind: type, value: Any, implicit: tuple[bool, bool]) -> str:
    """``BaseResolver.resolve`` for a loader without path resolvers (this one), the same
    tag for every node, without building a list per scalar: called for each of the
    hundreds of thousands of scalars of a big day's file."""
    if kind is yaml.ScalarNode:
        if implicit[0]:
            for tag, regexp in _BY_FIRST.get(value[:1], _WILDCARD):
                if regexp.match(value):
                    return str(tag)
        return str(self.DEFAULT_SCALAR_TAG)
    if kind is yaml.SequenceNode:
        return str(self.DEFAULT_SEQUENCE_TAG)
    return str(self.DEFAULT_MAPPING_TAG)


assert not _Loader.yaml_path_resolvers  # what _resolve leaves out
_Loader.resolve = _resolve
_Loader.add_constructor(_INT_TAG, _no_base_60(yaml.SafeLoader.construct_yaml_int))
_Loader.add_constructor(_FLOAT_TAG, _no_base_60(yaml.SafeLoader.construct_yaml_float))


def _load_yaml(text: str) -> Any:
    loader = _Loader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


#: Half a surrogate pair: a JSON escape no text may hold alone.
_SURROGATE = re.compile("[\ud800-\udfff]")


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {key!r} given twice")
        out[key] = value
    return out


@contextmanager
def collector_paused() -> Iterator[None]:
    """Python's cycle collector paused: reading makes hundreds of thousands of objects
    and no cycles, and each collection walks every object still alive, so on a big
    day's file the collections grew with the square of its size. It runs as before
    once the block ends (if it was on)."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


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
    if path.suffix.lower() == ".json":
        return parse_json(text, str(path))
    try:
        data = _load_yaml(text)
    except RecursionError:
        raise ModelError("", "nested too deeply to be an instance", str(path)) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        what = getattr(err, "problem", None) or "syntax error"
        raise ModelError("", f"not valid YAML: {where}{what}", str(path)) from None
    half = _half_surrogate(data)
    if half is not None:  # JSON's "\ud800": no UTF-8 file, workbook or database holds it
        raise ModelError(half, "holds half a surrogate pair (\\ud800 to \\udfff alone), "
                         "which is no character", str(path))  # fmt: skip
    return data


def parse_json(
    text: str | bytes, source: str, *, constants: bool = True, what: str = "an instance"
) -> Any:
    """JSON text read as instance files are: no key given twice, no nesting too deep,
    no text holding half a surrogate pair (which no UTF-8 file or database holds); with
    ``constants=False`` no ``NaN`` or ``Infinity`` either (not JSON, though Python
    writes them).

    Raises
    ------
    ModelError
        One line naming ``source`` (and the field, for half a surrogate pair).
    """
    hooks: dict[str, Any] = {"object_pairs_hook": _unique_keys}
    if not constants:
        hooks["parse_constant"] = _no_constant
    try:
        data = json.loads(text, **hooks)
    except json.JSONDecodeError as err:
        raise ModelError("", f"not valid JSON: line {err.lineno}: {err.msg}", source) from None
    except ValueError as err:  # a duplicate key, a constant
        raise ModelError("", f"not valid JSON: {err}", source) from None
    except RecursionError:
        raise ModelError("", f"nested too deeply to be {what}", source) from None
    half = _half_surrogate(data)
    if half is not None:
        raise ModelError(half, "holds half a surrogate pair (\\ud800 to \\udfff alone), "
                         "which is no character", source)  # fmt: skip
    return data


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON has")


def _half_surrogate(data: Any) -> str | None:
    """The field path of the first text (key or value) holding half a surrogate pair,
    or ``None``; walked without recursion, as a document may nest deeply."""
    stack: list[tuple[str, Any]] = [("", data)]
    while stack:
        where, value = stack.pop()
        if isinstance(value, str):
            if _SURROGATE.search(value):
                return where or "(the document)"
        elif isinstance(value, dict):
            for key, item in value.items():
                field = f"{where}.{key}" if where else str(key)
                if isinstance(key, str) and _SURROGATE.search(key):
                    return where or "(the document)"
                stack.append((field, item))
        elif isinstance(value, list):
            stack.extend((f"{where}[{i}]", item) for i, item in enumerate(value))
    return None
