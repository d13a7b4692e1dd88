"""Compiled kernels are cached once per user and version, not once per installation."""

from __future__ import annotations

import os
import subprocess
import sys

from .conftest import ROOT

SCRIPT = """
import yardopt
from yardopt import kernel_cache
from yardopt.timing.interference_kernels import dispatch_kernel, realise_kernel
before = kernel_cache.needs_compiling("timing")
yardopt.api.prepare("nearest")
misses = sum(dispatch_kernel.stats.cache_misses.values()) + sum(
    realise_kernel.stats.cache_misses.values())
print(before, misses, kernel_cache.needs_compiling("timing"))
"""


def _run(cache: str) -> list[str]:
    env = dict(os.environ, YARDOPT_CACHE_DIR=cache)
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
        check=True, timeout=600,
    )  # fmt: skip
    return done.stdout.split()


def test_a_fresh_cache_compiles_once_and_the_next_run_does_not(tmp_path):
    first = _run(str(tmp_path))
    assert first[0] == "True" and int(first[1]) > 0 and first[2] == "False"
    assert any((tmp_path / "numba").iterdir())
    second = _run(str(tmp_path))
    assert second == ["False", "0", "False"]


def test_a_kernel_is_recompiled_when_a_module_it_takes_from_changes(tmp_path, monkeypatch):
    # numba freezes constants of other modules (the component order in solvers/levels.py)
    # and links the kernels it calls: their changes must change every kernel's stamp
    from yardopt import kernel_cache

    shared = {p.relative_to(ROOT).as_posix() for p in kernel_cache._shared_kernel_sources()}
    assert {"solvers/levels.py", "yardopt/objectives.py"} <= shared
    assert {"yardopt/timing/interference_kernels.py", "solvers/fleet_kernels.py"} <= shared
    kernel, callee = tmp_path / "a_kernels.py", tmp_path / "b_kernels.py"
    kernel.write_text("x = 1\n")
    callee.write_text("y = 1\n")
    monkeypatch.setattr(kernel_cache, "_shared_kernel_sources", lambda: (callee,))
    before = kernel_cache._source_hash(str(kernel))
    callee.write_text("y = 2\n")
    assert kernel_cache._source_hash(str(kernel)) != before


def test_two_versions_of_the_kernels_keep_apart(tmp_path, monkeypatch):
    """Each version of the sources has a folder of its own, so that two versions used
    in turn do not overwrite each other's compiled code."""
    from numba.core import caching

    from yardopt import kernel_cache
    from yardopt.timing import interference_kernels

    monkeypatch.setenv("YARDOPT_CACHE_DIR", str(tmp_path))
    kernel_cache.install()
    func = interference_kernels.realise_kernel.py_func
    source = interference_kernels.__file__
    locator = caching._yardopt_locator.from_function(func, source)
    folders = {locator.get_cache_path()}
    monkeypatch.setattr(kernel_cache, "_source_hash", lambda path: "f" * 64)
    folders.add(caching._yardopt_locator.from_function(func, source).get_cache_path())
    assert len(folders) == 2
    assert all(str(tmp_path) in f and "yardopt.timing.interference_kernels" in f for f in folders)
