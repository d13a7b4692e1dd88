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
