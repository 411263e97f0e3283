"""The output folder's file-system protocol: one folder per write, made whole by one rename.

``DIR`` (``thesis1 run --out DIR``, the app's ``w``) holds::

    DIR/20261223-160501/     a finished set: regular files, never changed once it is there
    DIR/20261223-160733/     the next write's set (``-2``, ``-3`` … when a second is shared)
    DIR/latest               a plain text file: the newest set's folder name and a newline
    DIR/.thesis1-tmp-<pid>-<hex>-<host>/    a set being written (or a killed write's)

* **Whole sets, whatever the signal.**  A set is written into its ``.thesis1-tmp-…`` folder
  and renamed to its stamp when every file is closed: the rename is atomic (POSIX
  ``rename(2)``; on Linux ``renameat2(RENAME_NOREPLACE)``, so a folder that is there is never
  replaced), so a stamp folder is either absent or whole.  ``latest`` is then replaced by one
  ``rename(2)`` of a new file over it.  A reader who reads ``latest`` once and then its folder
  sees one whole set, the earlier or the new one, under TERM, HUP, INT or KILL at any moment:
  no set is changed or removed once it is in place.
* **No locks, no links.**  Two writes into one DIR each fill their own temporary folder and
  each take a stamp no one has (the rename refuses a taken one: the next suffix is tried), so
  both end whole without ``flock`` (NFS without lockd) and without symbolic links (vfat, SMB);
  ``latest`` names the one renamed last.
* **Only thesis1's own is removed**: a ``.thesis1-tmp-<pid>-<hex>-<host>`` entry of this host
  whose process is gone (a killed write).  Finished sets are the user's to keep or delete; a
  file or folder of the user's in DIR is never replaced, whatever its name.  A ``latest`` that
  is not thesis1's pointer is refused (:class:`PointerError`) before anything is written.
* **Modes**: folders are made with 0777 and files with 0666, less the umask (0755/0644 under
  umask 022, 0700/0600 under 077), as ``mkdir`` and ``open`` make them.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import socket
import stat
import sys
import time
from pathlib import Path
from typing import IO

from .io import atomic_write, create_new

__all__ = ["LATEST", "STAMP", "PointerError", "OutputSet", "read_latest", "latest_set",
           "check_pointer", "remove_leftovers", "temp_name"]

#: The pointer file naming the newest set.
LATEST = "latest"
#: The name of a finished set's folder.
STAMP = re.compile(r"\d{8}-\d{6}(-[1-9]\d{0,5})?\Z")
_TMP = ".thesis1-tmp-"
_LEFTOVER = re.compile(re.escape(_TMP) + r"(\d{1,10})-[0-9a-f]{12}-(.+)\Z")
_MAX_POINTER = 64                       # bytes: a stamp and a newline, with room to spare


class PointerError(OSError):
    """``DIR/latest`` is there and is not thesis1's pointer (bad input: the user's)."""


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9.-]", "_", socket.gethostname() or "host")[:64] or "host"


def temp_name() -> str:
    """A new name for a temporary entry of DIR: ``.thesis1-tmp-<pid>-<hex>-<host>``, what
    :func:`remove_leftovers` knows as this host's and removes once its process is gone (pass it
    to :func:`thesis1.io.atomic_write` for a file written whole into DIR)."""
    return f"{_TMP}{os.getpid()}-{os.urandom(6).hex()}-{_host()}"


# -- the pointer -----------------------------------------------------------------------------

def read_latest(out: str | Path) -> str | None:
    """The folder name ``DIR/latest`` holds, None when there is no ``latest``;
    :class:`PointerError` when ``latest`` is not thesis1's (a folder, a link, a file of other
    content)."""
    p = Path(out) / LATEST
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        return None
    what = ("a symbolic link" if stat.S_ISLNK(st.st_mode) else
            "a folder" if stat.S_ISDIR(st.st_mode) else
            None if stat.S_ISREG(st.st_mode) else "not a regular file")
    if what is not None:
        raise PointerError(errno.EEXIST, f"{p} is {what}, not thesis1's pointer to its newest "
                           f"set; rename or remove it", str(p))
    with open(p, "rb") as f:
        data = f.read(_MAX_POINTER + 1)
    name = data[:-1].decode("ascii", "replace") if data.endswith(b"\n") else None
    if name is None or len(data) > _MAX_POINTER or not STAMP.match(name):
        raise PointerError(errno.EEXIST, f"{p} is not thesis1's pointer to its newest set "
                           f"(one line, a folder name like 20261223-160501); rename or remove "
                           f"it", str(p))
    return name


def check_pointer(out: str | Path) -> None:
    """:class:`PointerError` if ``DIR/latest`` is there and is not thesis1's."""
    read_latest(out)


def latest_set(out: str | Path) -> Path | None:
    """The newest set's folder (what ``DIR/latest`` names, when it is there), or None."""
    try:
        name = read_latest(out)
    except OSError:
        return None
    if name is None:
        return None
    folder = Path(out) / name
    return folder if folder.is_dir() else None


# -- leftovers -------------------------------------------------------------------------------

def _gone(pid: int) -> bool:
    """Whether process ``pid`` of this host is gone (a live one, or one we may not signal,
    is not)."""
    if pid == os.getpid() or os.name != "posix":
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False
    return False


def remove_leftovers(out: str | Path) -> list[str]:
    """Remove what killed writes of this host left in DIR (their ``.thesis1-tmp-…`` folders
    and files, their process gone); return the names removed.  Nothing else is touched."""
    removed = []
    host = _host()
    try:
        entries = list(os.scandir(out))
    except OSError:
        return removed
    for e in entries:
        m = _LEFTOVER.match(e.name)
        if m is None or m.group(2) != host or not _gone(int(m.group(1))):
            continue
        with contextlib.suppress(OSError):
            if e.is_dir(follow_symlinks=False):
                shutil.rmtree(e.path)
            else:
                os.unlink(e.path)
            removed.append(e.name)
    return removed


# -- renaming into place -----------------------------------------------------------------------

_RENAME_NOREPLACE = 1
_renameat2 = None


def _rename_noreplace(src: Path, dst: Path) -> None:
    """``src`` → ``dst``, FileExistsError when ``dst`` is there.  Linux: ``renameat2`` with
    ``RENAME_NOREPLACE`` (atomic); elsewhere, or where the file system does not take the flag,
    ``rename(2)``, which refuses a non-empty folder and is preceded by a check for any other
    (only an empty folder made between the check and the rename could be replaced)."""
    global _renameat2
    if _renameat2 is None:
        _renameat2 = False
        if sys.platform.startswith("linux"):
            with contextlib.suppress(OSError, AttributeError):
                import ctypes

                libc = ctypes.CDLL(None, use_errno=True)
                f = libc.renameat2
                f.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                              ctypes.c_uint]
                f.restype = ctypes.c_int
                _renameat2 = f
    if _renameat2:
        import ctypes

        AT_FDCWD = -100
        if _renameat2(AT_FDCWD, os.fsencode(src), AT_FDCWD, os.fsencode(dst),
                      _RENAME_NOREPLACE) == 0:
            return
        err = ctypes.get_errno()
        if err in (errno.EEXIST, errno.ENOTEMPTY):
            raise FileExistsError(err, os.strerror(err), str(dst))
        if err not in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
            raise OSError(err, os.strerror(err), str(dst))
    if os.path.lexists(dst):
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), str(dst))
    try:
        os.rename(src, dst)
    except OSError as e:
        if e.errno in (errno.EEXIST, errno.ENOTEMPTY):
            raise FileExistsError(e.errno, e.strerror, str(dst)) from None
        raise


# -- one set ---------------------------------------------------------------------------------

class OutputSet:
    """One set written into ``DIR``: :meth:`open` its files, then :meth:`commit` (rename the
    folder into place, point ``latest`` at it) or :meth:`abort` (remove the folder).

    ``with OutputSet(out) as s: ...; s.commit()`` — a block left without :meth:`commit`
    aborts.  Raises OSError (a :class:`PointerError` for a ``latest`` not thesis1's).
    """

    def __init__(self, out: str | Path):
        self.out = Path(out)
        self.names: list[str] = []
        self.folder: Path | None = None
        self.done: Path | None = None
        self.out.mkdir(parents=True, exist_ok=True)       # 0777 less the umask
        check_pointer(self.out)
        remove_leftovers(self.out)
        while True:
            folder = self.out / temp_name()
            try:
                os.mkdir(folder, 0o777)
                break
            except FileExistsError:                      # pragma: no cover - 48 random bits
                continue
        self.folder = folder

    def open(self, name: str) -> IO[bytes]:
        """A new file ``name`` of the set, open for writing (binary)."""
        if self.folder is None or self.done is not None or "/" in name or name in ("", ".",
                                                                                    ".."):
            raise ValueError(f"cannot open {name!r} in this set")
        f = os.fdopen(create_new(self.folder / name), "wb")
        self.names.append(name)
        return f

    def commit(self) -> Path:
        """Rename the set into place as ``DIR/<stamp>`` and point ``DIR/latest`` at it; return
        the set's folder.  The files must be closed.  After the rename the set is whole and
        stays: a failure to update ``latest`` says so (the set is there, ``latest`` names the
        earlier one)."""
        assert self.folder is not None and self.done is None
        check_pointer(self.out)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        k = 1
        while True:
            final = self.out / (stamp if k == 1 else f"{stamp}-{k}")
            try:
                _rename_noreplace(self.folder, final)
                break
            except FileExistsError:
                k += 1
                if k > 999_999:                         # pragma: no cover
                    raise
        self.folder, self.done = None, final
        try:
            atomic_write(self.out / LATEST, final.name.encode("ascii") + b"\n",
                         temp_name=temp_name)
        except OSError as e:
            raise OSError(e.errno, f"{e.strerror or e}; the new set is whole in {final}, but "
                          f"{self.out / LATEST} still names the earlier one",
                          e.filename) from None
        return final

    def abort(self) -> None:
        """Remove the unfinished set (DIR as it was); nothing after :meth:`commit`."""
        if self.folder is not None:
            shutil.rmtree(self.folder, ignore_errors=True)
            self.folder = None

    def __enter__(self) -> "OutputSet":
        return self

    def __exit__(self, *exc) -> None:
        self.abort()
