"""Where the compiled kernels are kept, so they are compiled once per version, not once
per installation.

numba caches a compiled function beside its source and trusts it while the source's
modification time is unchanged; ``pip install`` writes new files, so every reinstall
(and every fresh virtual environment) compiled everything again, for up to a minute,
inside the first solve. yardopt's kernels are cached instead in one folder per user
(``YARDOPT_CACHE_DIR``, else ``$XDG_CACHE_HOME/yardopt``, else ``~/.cache/yardopt``),
named by module and by a hash of the kernel sources' contents: the same yardopt
compiles once, whichever copy of it runs, and two versions side by side (a release and
a checkout) each keep their own (sharing one folder, each overwrote the other's index,
so that switching compiled everything again, 60-80 s unannounced, as the marker below
still said compiled).

:func:`needs_compiling` tells whether a solver's kernels are already compiled (a
marker written once they are), so the first run can say what it is doing.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path
from typing import Any

#: Rough seconds each solver family's first compilation takes on the 2-core machine.
COMPILE_SECONDS = {"aco": 15, "fleet": 35, "exact": 50, "timing": 30}


def cache_dir() -> Path:
    """The folder compiled kernels (and their markers) are kept in."""
    chosen = os.environ.get("YARDOPT_CACHE_DIR")
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "yardopt"


def _source_hash(path: str) -> str:
    """The kernel file's contents and those of every compiled module it may call into
    or take constants from: numba freezes another module's globals and links other
    kernels' code into a cached function, so a change in any of them must recompile it
    (a stamp of the file alone kept stale constants and callees)."""
    digest = hashlib.sha256()
    for source in (Path(path), *_shared_kernel_sources()):
        digest.update(source.read_bytes())
    return digest.hexdigest()


@functools.cache
def _shared_kernel_sources() -> tuple[Path, ...]:
    """Every compiled module of yardopt and its solvers, and the component order they
    hold (read once per process)."""
    root = Path(__file__).resolve().parent.parent
    found = [*root.glob("yardopt/**/*kernels.py"), *root.glob("solvers/**/*kernels.py")]
    found += [root / "solvers" / "levels.py", root / "yardopt" / "objectives.py"]
    return tuple(sorted(p for p in found if p.is_file()))


def install() -> None:
    """Put yardopt's cache locator first in numba's list (before any kernel module is
    imported: numba picks the locator when it decorates a function)."""
    from numba.core import caching

    if getattr(caching, "_yardopt_locator", None) is not None:
        return

    class ContentLocator(caching.UserProvidedCacheLocator):  # type: ignore[misc]
        """Kernels of yardopt and its solvers: one folder per user, checked by content."""

        def __init__(self, py_func: Any, py_file: str) -> None:
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            module = getattr(py_func, "__module__", "") or Path(py_file).stem
            self._stamp = _source_hash(py_file)  # read once: the folder and the stamp
            self._cache_path = str(cache_dir() / "numba" / module / self._stamp[:16])

        def get_source_stamp(self) -> Any:
            return self._stamp

        @classmethod
        def from_function(cls, py_func: Any, py_file: str) -> Any:
            module = getattr(py_func, "__module__", "") or ""
            if not (module.startswith("yardopt.") or module.startswith("solvers.")):
                return None
            return caching._SourceFileBackedLocatorMixin.from_function.__func__(
                cls, py_func, py_file
            )

    caching.CacheImpl._locator_classes.insert(0, ContentLocator)
    caching._yardopt_locator = ContentLocator


def _marker(family: str) -> Path:
    digest = hashlib.sha256()
    for path in _shared_kernel_sources():  # what every family's kernels are stamped with
        digest.update(path.read_bytes())
    return cache_dir() / "compiled" / f"{family}-{digest.hexdigest()[:16]}"


def needs_compiling(family: str) -> bool:
    """Whether a solver family's kernels have not been compiled for this source yet."""
    return not _marker(family).exists()


def mark_compiled(family: str) -> None:
    """Remember that a family's kernels are compiled (best effort: a read-only cache
    only costs the notice next time)."""
    marker = _marker(family)
    try:
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.touch()
    except OSError:
        pass
