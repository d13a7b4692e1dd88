"""Safe files: inputs that are regular files, outputs written atomically (a temporary
file beside the target, then a rename)."""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from yardopt.errors import ModelError


def atomic_write(path: str | Path, content: str | bytes) -> None:
    """Write ``content`` to ``path`` so readers see the old file or the whole new one.

    The temporary file lives in the target's folder, so the final
    :func:`os.replace` is a rename on one file system and cannot be seen half done. A
    symbolic link is written through (the file it names is replaced, the link stays);
    what is not a regular file (a device, a pipe, a folder) is refused, as is a folder
    that does not exist.

    Raises
    ------
    ModelError
        If ``path`` cannot be a file written this way.
    OSError
        Naming ``path`` (never the temporary file) when writing fails.
    """
    given = Path(path)
    target = Path(os.path.realpath(given)) if given.is_symlink() else given
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        raise ModelError("", "is not a regular file (a device, a pipe or a folder)", str(given))
    if not target.parent.is_dir():
        raise ModelError("", f"the folder {target.parent} does not exist", str(given))
    data = content.encode("utf-8") if isinstance(content, str) else content
    tmp = ""
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
        # mkstemp makes the file private; give it the mode an ordinary open() would
        os.chmod(tmp, _default_mode())
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except OSError as err:
        if tmp:
            Path(tmp).unlink(missing_ok=True)
        raise OSError(err.errno, err.strerror, str(given)) from None
    except BaseException:
        if tmp:
            Path(tmp).unlink(missing_ok=True)
        raise


def regular_file(path: str | Path, field: str = "") -> Path:
    """``path`` if it is a regular file to read; a device, a pipe or a folder would hang
    a reader or feed it without end (``/dev/zero``, a FIFO), so it is refused.

    Raises
    ------
    ModelError
        Naming the file (and ``field``, the setting that named it).
    """
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise ModelError(field, "no such file", str(path)) from None
    except OSError as err:
        raise ModelError(field, f"cannot read: {err.strerror}", str(path)) from None
    if not stat.S_ISREG(mode):
        raise ModelError(field, "is not a regular file (a device, a pipe or a folder)", str(path))
    return path


def _default_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask
