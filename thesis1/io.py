"""Files written whole: the bottom of thesis1's import graph (no numpy, nothing of thesis1).

:func:`atomic_write` writes one file so that it is either complete or not there (a temporary
file beside it, then a rename); :func:`create_new` opens a new file with the mode ``open()``
would give it.  The output folder's sets (:mod:`thesis1.present.files`) and the figures build
on them.
"""

from __future__ import annotations

import contextlib
import os
import stat
from pathlib import Path

__all__ = ["atomic_write", "create_new", "temp_beside"]


def create_new(path: str | Path) -> int:
    """A new file, opened for writing (a file descriptor), with the mode ``open()`` would give
    it: the kernel applies the umask to 0666 (0644 under umask 022).  FileExistsError if
    ``path`` exists."""
    return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0),
                   0o666)


def temp_beside(path: str | Path) -> tuple[Path, int]:
    """A new temporary file beside ``path`` (``.NAME.<hex>.tmp``, same folder, so a rename
    replaces ``path`` atomically), opened for writing: (its path, a file descriptor)."""
    path = Path(path)
    while True:
        tmp = path.parent / f".{path.name}.{os.urandom(6).hex()}.tmp"
        try:
            return tmp, create_new(tmp)
        except FileExistsError:                    # pragma: no cover - 48 random bits
            continue


def atomic_write(path: str | Path, data: str | bytes, *, durable: bool = False) -> None:
    """Write one file so that it is either complete or not there: a temporary file beside it,
    then a rename.  A new file gets what ``open()`` gives (0644 under umask 022); an existing
    one keeps its mode.  Text is written as UTF-8.

    ``durable`` (a file the user wrote: a models file): an existing file also keeps its group,
    where allowed, and the data reaches the disk (fsync) before the rename.
    """
    path = Path(path)
    try:
        old = os.stat(path)
    except FileNotFoundError:
        old = None
    tmp, fd = temp_beside(path)
    try:
        if old is not None:
            os.chmod(tmp, stat.S_IMODE(old.st_mode))
            if durable and hasattr(os, "fchown") and old.st_gid != os.fstat(fd).st_gid:
                with contextlib.suppress(OSError):
                    os.fchown(fd, -1, old.st_gid)
        with (os.fdopen(fd, "wb") if isinstance(data, bytes)
              else os.fdopen(fd, "w", encoding="utf-8", newline="")) as f:
            f.write(data)
            if durable:
                f.flush()
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
