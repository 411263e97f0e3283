"""Files replaced whole or not at all: the bottom of thesis1's import graph (no numpy, nothing of
thesis1).

:func:`atomic_write` is thesis1's one writer of a file: a temporary file beside it, written
and (``durable``) flushed to the disk, then renamed over it, so that a reader, a full disk or
a kill sees the old file or the new one, never a cut one.  ``keep_owner`` (a file the user
wrote: a models file) keeps its owner and group too and refuses, before anything is written
(:class:`Unsafe`), where that cannot be guaranteed: a folder that takes no new file, a file of
another owner, a file with other names (hard links).  ``before_replace`` is called with the
temporary file written, just before the rename (a caller re-reads the file there and may
give up: :class:`Changed`).

Around it: :func:`create_new` (a new file with the mode ``open()`` gives), :func:`temp_beside`
(the temporary file and its name), :func:`remove_leftovers` (what a killed write left),
:func:`folder_lock` (an advisory lock on the folder while a file in it is saved: two thesis1
saves of one file take turns) and :func:`keep_line_endings` (each line's own ending, CRLF, LF
or CR, kept through an edit, in linear time).  The output folder's sets
(:mod:`thesis1.present.files`), the figures and the models file (:mod:`thesis1.model.store`)
build on them.
"""

from __future__ import annotations

import bisect
import contextlib
import difflib
import errno
import os
import re
import stat
import time
from pathlib import Path
from typing import Callable, Iterator, Sequence

__all__ = ["atomic_write", "create_new", "temp_beside", "remove_leftovers", "leftover_pattern",
           "folder_lock", "keep_line_endings", "split_lines", "Unsafe", "Changed", "Locked"]


class Unsafe(OSError):
    """The file cannot be replaced whole, keeping what it is (owner, names): nothing was
    written.  ``folder`` is the folder that is named in the reason."""

    def __init__(self, reason: str, folder: Path) -> None:
        super().__init__(reason)
        self.reason = reason
        self.folder = folder

    def __str__(self) -> str:
        return self.reason


class Changed(Exception):
    """Raised by a ``before_replace`` check: the file changed while it was being written;
    nothing was written (the temporary file is removed)."""


class Locked(OSError):
    """Another program held the folder's save lock for longer than the wait allowed."""


def create_new(path: str | Path) -> int:
    """A new file, opened for writing (a file descriptor), with the mode ``open()`` would give
    it: the kernel applies the umask to 0666 (0644 under umask 022).  FileExistsError if
    ``path`` exists."""
    return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0),
                   0o666)


def temp_beside(path: str | Path,
                temp_name: Callable[[], str] | None = None) -> tuple[Path, int]:
    """A new temporary file beside ``path`` (same folder, so a rename replaces ``path``
    atomically), opened for writing: (its path, a file descriptor).  Its name is
    ``.NAME.<hex>.tmp``, or ``temp_name()`` (a new name each call) for a caller whose own sweep
    of leftovers knows its names (:mod:`thesis1.output_set`)."""
    path = Path(path)
    while True:
        tmp = path.parent / (f".{path.name}.{os.urandom(6).hex()}.tmp" if temp_name is None
                             else temp_name())
        try:
            return tmp, create_new(tmp)
        except FileExistsError:                    # pragma: no cover - 48 random bits
            continue


def leftover_pattern(path: Path) -> "re.Pattern[str]":
    """How :func:`temp_beside` names a temporary file of ``path``: ``.m.toml.<hex>.tmp``."""
    return re.compile(re.escape(f".{path.name}.") + r"[0-9a-f]{8,32}\.tmp")


def remove_leftovers(path: str | Path) -> list[Path]:
    """Delete what a killed write left beside ``path`` (``.m.toml.<hex>.tmp``); the paths
    removed.  Nothing while a save in that folder holds its lock (:func:`folder_lock`): its
    temporary file is not a leftover."""
    path = Path(os.path.realpath(path))
    pattern = leftover_pattern(path)
    removed: list[Path] = []
    try:
        with folder_lock(path, wait=0):
            entries = list(path.parent.iterdir())
            for entry in entries:
                if pattern.fullmatch(entry.name) and entry.is_file() and not entry.is_symlink():
                    with contextlib.suppress(OSError):
                        entry.unlink()
                        removed.append(entry)
    except (Locked, OSError):
        pass
    return removed


def _is_root() -> bool:
    return hasattr(os, "geteuid") and os.geteuid() == 0


def _refuse_unsafe(real: Path, old: os.stat_result | None) -> None:
    """:class:`Unsafe` when ``real`` cannot be replaced whole keeping its owner and names."""
    folder = real.parent
    if not os.access(folder, os.W_OK | os.X_OK):
        raise Unsafe(f"the folder {folder} does not let this user create a file in it, and a "
                     f"save writes a new file there and renames it over this one (so that a "
                     f"full disk or a kill never leaves it cut): not written", folder)
    if old is None:
        return
    if hasattr(os, "geteuid") and old.st_uid != os.geteuid() and not _is_root():
        raise Unsafe(f"belongs to another user (uid {old.st_uid}), and a save in the folder "
                     f"{folder} would make it this user's: not written", folder)
    if old.st_nlink > 1:
        raise Unsafe(f"has {old.st_nlink} names (hard links) in the folder {folder} or beside "
                     f"it, and a save replaces this name only: not written", folder)


def atomic_write(path: str | Path, data: str | bytes, *, durable: bool = False,
                 keep_owner: bool = False,
                 before_replace: Callable[[], None] | None = None,
                 temp_name: Callable[[], str] | None = None) -> Path:
    """Write one file so that it is either complete or not there: a temporary file beside it,
    then a rename.  A new file gets what ``open()`` gives (0644 under umask 022); an existing
    one keeps its mode.  Text is written as UTF-8, as it stands (no newline translation).  A
    symbolic link is followed: its target is replaced, the link stays.  Returns the path
    written.

    ``durable``: the data reaches the disk (fsync of the file, then of the folder) before and
    after the rename.  ``keep_owner`` (a file the user wrote): an existing file keeps its
    owner and group as well; :class:`Unsafe` before anything is written where it cannot (see
    the module).  ``before_replace()`` runs with the temporary file complete, just before the
    rename; what it raises (:class:`Changed`) cancels the write.  ``temp_name()`` names the
    temporary file (default ``.NAME.<hex>.tmp``, :func:`temp_beside`).  On any error the file
    is as it was and the temporary file is removed; a write killed half-way leaves it, for the
    caller's sweep (:func:`remove_leftovers`, :func:`thesis1.output_set.remove_leftovers`).
    """
    real = Path(os.path.realpath(path))
    try:
        old = os.stat(real)
    except FileNotFoundError:
        old = None
    if keep_owner:
        _refuse_unsafe(real, old)
    try:
        tmp, fd = temp_beside(real, temp_name)
    except PermissionError as e:
        raise Unsafe(f"the folder {real.parent} takes no new file ({e.strerror}), and a save "
                     f"writes a new file there and renames it over this one: not written",
                     real.parent) from None
    try:
        if old is not None:
            if hasattr(os, "fchmod"):
                os.fchmod(fd, stat.S_IMODE(old.st_mode))
            else:                                    # pragma: no cover - Windows
                os.chmod(tmp, stat.S_IMODE(old.st_mode))
            if (durable or keep_owner) and hasattr(os, "fchown"):
                st = os.fstat(fd)
                uid = old.st_uid if keep_owner and _is_root() else -1
                if (uid != -1 and uid != st.st_uid) or old.st_gid != st.st_gid:
                    try:
                        os.fchown(fd, uid, old.st_gid)
                    except OSError:
                        if keep_owner:
                            raise Unsafe(f"its group (gid {old.st_gid}) cannot be kept by this "
                                         f"user in the folder {real.parent}: not written",
                                         real.parent) from None
                    if old.st_mode & (stat.S_ISUID | stat.S_ISGID):
                        os.fchmod(fd, stat.S_IMODE(old.st_mode))   # chown clears them
        with os.fdopen(fd, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
            if durable:
                f.flush()
                os.fsync(f.fileno())
        if before_replace is not None:
            before_replace()
        os.replace(tmp, real)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    if durable:
        _sync_folder(real.parent)
    return real


def _sync_folder(folder: Path) -> None:
    """fsync a folder (the rename reaches the disk); nothing where folders cannot be opened."""
    with contextlib.suppress(OSError, AttributeError):
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def folder_lock(path: str | Path, wait: float = 30.0) -> Iterator[bool]:
    """An advisory lock (``flock``) on the folder of ``path`` while a file in it is saved:
    thesis1's saves of files in one folder take turns.  Yields whether the lock is held
    (False where the system has no ``flock`` on folders: NFS without it, Windows); raises
    :class:`Locked` after ``wait`` seconds of another holder.  The lock takes no file of its
    own, so nothing is left beside the file."""
    try:
        import fcntl
    except ImportError:                              # pragma: no cover - Windows
        yield False
        return
    folder = Path(os.path.realpath(path)).parent
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        yield False
        return
    try:
        held = False
        deadline = time.monotonic() + wait
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                held = True
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    raise Locked(errno.EWOULDBLOCK,
                                 f"another program has been saving in {folder} for "
                                 f"{wait:g} s") from None
                time.sleep(0.02)
            except OSError:
                break                                # no flock here: saved without it
        yield held
    finally:
        os.close(fd)                                 # closing releases the lock


# -- line endings ---------------------------------------------------------------------------

_ENDING = re.compile(r"(\r\n|\r|\n)")


def split_lines(raw: str) -> list[tuple[str, str]]:
    """``raw`` as (line, ending) pairs: the ending is ``"\\r\\n"``, ``"\\r"``, ``"\\n"`` or
    ``""`` (a last line without one).  Only these three end a line (not str.splitlines's
    form feed, U+2028 …)."""
    parts = _ENDING.split(raw)
    out = [(parts[i], parts[i + 1]) for i in range(0, len(parts) - 1, 2)]
    if parts[-1]:
        out.append((parts[-1], ""))
    return out


#: A stretch of lines between two anchors is aligned by difflib only when it is this small
#: (lines × lines); a larger one, with no line unique in it, is taken line by line.  This keeps
#: the alignment linear: difflib's work on a stretch is at most √LIMIT times its length.
LIMIT = 40_000


def _matches(a: Sequence[str], b: Sequence[str]) -> list[tuple[int, int]]:
    """Pairs (i, j) of equal lines a[i] == b[j], in order: common ends trimmed, then lines
    unique in both stretches taken as anchors (the longest increasing run of them, as patience
    diff does), the stretches between anchors aligned the same way, a small one without
    anchors by difflib.  Linear in the lines for a file with a few edits (a diff of the whole
    file by difflib is quadratic: 60,000 lines took 24 s)."""
    out: list[tuple[int, int]] = []
    # A stretch to align (alo, ahi, blo, bhi, depth) or a pair already known (i, j), in the
    # order they are to be output (the top of the stack first).
    stack: list[tuple[int, ...]] = [(0, len(a), 0, len(b), 0)]
    while stack:
        item = stack.pop()
        if len(item) == 2:
            out.append((item[0], item[1]))
            continue
        alo, ahi, blo, bhi, depth = item
        while alo < ahi and blo < bhi and a[alo] == b[blo]:
            out.append((alo, blo))
            alo, blo = alo + 1, blo + 1
        tail = []                                             # the common end, last first
        while alo < ahi and blo < bhi and a[ahi - 1] == b[bhi - 1]:
            ahi, bhi = ahi - 1, bhi - 1
            tail.append((ahi, bhi))
        anchors = _anchors(a, b, alo, ahi, blo, bhi) if alo < ahi and blo < bhi \
            and depth < 8 else []
        if anchors:
            todo: list[tuple[int, ...]] = []
            i0, j0 = alo, blo
            for i, j in anchors:
                todo += [(i0, i, j0, j, depth + 1), (i, j)]
                i0, j0 = i + 1, j + 1
            todo.append((i0, ahi, j0, bhi, depth + 1))
            stack.extend(tail)
            stack.extend(reversed(todo))
            continue
        if alo < ahi and blo < bhi and (ahi - alo) * (bhi - blo) <= LIMIT:
            sm = difflib.SequenceMatcher(None, a[alo:ahi], b[blo:bhi], autojunk=False)
            for i, j, n in sm.get_matching_blocks():
                out.extend((alo + i + k, blo + j + k) for k in range(n))
        out.extend(reversed(tail))
    return out


def _anchors(a: Sequence[str], b: Sequence[str], alo: int, ahi: int, blo: int,
             bhi: int) -> list[tuple[int, int]]:
    """Lines that occur once in a[alo:ahi] and once in b[blo:bhi], paired, and of those the
    longest run increasing in both (patience sorting, n log n)."""
    count: dict[str, list[int]] = {}
    for i in range(alo, ahi):
        c = count.setdefault(a[i], [0, 0, i, 0])
        c[0] += 1
    for j in range(blo, bhi):
        c = count.get(b[j])
        if c is not None:
            c[1] += 1
            c[3] = j
    pairs = sorted((c[2], c[3]) for c in count.values() if c[0] == 1 and c[1] == 1)
    if not pairs:
        return []
    tops: list[int] = []                 # the smallest j ending a run of each length
    at: list[int] = []                   # which pair that is
    back = [-1] * len(pairs)
    for k, (_, j) in enumerate(pairs):
        n = bisect.bisect_left(tops, j)
        if n == len(tops):
            tops.append(j)
            at.append(k)
        else:
            tops[n], at[n] = j, k
        back[k] = at[n - 1] if n else -1
    run, k = [], at[-1]
    while k != -1:
        run.append(pairs[k])
        k = back[k]
    return run[::-1]


def keep_line_endings(original: str, out: str) -> str:
    """``out`` (an edit of ``original``, with LF endings) with the line endings of
    ``original`` kept: a line that was there keeps its own ending (CRLF, LF or CR; mixed stay
    mixed); a changed line gets the ending of the line it replaces, a new one the file's most
    common ending.  ``original`` with LF endings only: ``out`` as it is."""
    old = split_lines(original)
    ends = [e for _, e in old if e]
    if all(e == "\n" for e in ends):
        return out
    common = max(("\r\n", "\r", "\n"), key=ends.count)          # ties: CRLF, then CR
    new = out.split("\n")
    last_open = new[-1] != ""                                   # out ends without a newline
    if not last_open:
        new.pop()
    bare = [line for line, _ in old]
    pairs = _matches(bare, new)
    result: list[str] = []
    prev_i, prev_j = -1, -1
    for i, j in pairs + [(len(bare), len(new))]:
        for k in range(prev_j + 1, j):                           # changed or new lines
            near = prev_i + 1 + (k - prev_j - 1)
            end = old[near][1] if near < i and old[near][1] else common
            result.append(new[k] + end)
        if j < len(new):
            result.append(new[j] + (old[i][1] or common))
        prev_i, prev_j = i, j
    if last_open and result:
        result[-1] = new[-1]
    for k in range(1, len(result)):
        if result[k] == "\n" and result[k - 1].endswith("\r"):
            result[k] = "\r"            # an empty line after a CR: "\r\n" would join them
    return "".join(result)
