"""The output folder (``thesis1 run --out DIR``, the app's ``w`` and plotter output).

One write is one **set**: ``thesis1-report.txt``, ``thesis1-results.json``, the traces
``<stem>-run1.csv`` / ``-run2.csv`` of every run and, with plotter output on, the plots
``<stem>-run1.txt`` / ``.html`` (``.svg`` / ``.png`` with matplotlib); and
``.thesis1-manifest.json`` naming them.

* **Unique names** (:func:`run_stems`): a stem keeps the model name's letters and digits of any
  script (``Ротор``), everything else becomes ``-``; when two runs would share a file (``a/b``
  and ``a b``, ``III`` and ``III `` — compared as a case-insensitive file system would), the
  names the slug changed get a short hash of the name, ``a-b-5f3a1c``, and any stem still
  shared gets ``-2``, ``-3`` in file order.
* **All or nothing**: the set is written into a temporary folder ``DIR/.thesis1-*.tmp``, then
  moved into place under a lock on DIR, with signals held, every file that was replaced kept
  until the last one is in (and put back if one fails).  Files of the earlier set (the old
  manifest) that this set does not have are removed; nothing else in DIR is touched.
  Leftovers of killed runs (``.thesis1-*.tmp``) are removed by the next write.  On failure
  :class:`OutputError` says what DIR holds.
* **Modes**: a new file gets what ``open()`` gives (0666 less the umask, 0644 under umask 022);
  a replaced one keeps its mode.
* **Bounded memory**: the JSON and the CSVs are written a block of rows at a time (orjson per
  block); :func:`thesis1.cli.limits.check_output_size` refuses, before anything runs, a file
  whose traces would hold more than :data:`~thesis1.cli.limits.MAX_SAMPLE_VALUES` numbers.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import hashlib
import io
import os
import re
import shutil
import signal
import stat
import tempfile
import threading
import time
import unicodedata
from pathlib import Path
from typing import IO, Any, Callable, Iterator, Sequence

from ..io import atomic_write, create_new

__all__ = ["REPORT", "RESULTS", "MANIFEST", "OutputError", "slug",
           "run_stems", "atomic_write", "write_trace_csv", "write_outputs",
           "what_dir_holds"]

REPORT = "thesis1-report.txt"
RESULTS = "thesis1-results.json"
MANIFEST = ".thesis1-manifest.json"
_STAGING_PREFIX = ".thesis1-"
_STAGING_SUFFIX = ".tmp"
#: What a set may hold: the fixed files, and a stem's traces and plots.
_SET_FILE = re.compile(r"(thesis1-report\.txt|thesis1-results\.json|"
                       r"[^/\\]+-run[12]\.(csv|txt|html|svg|png))\Z")
#: Temporary files of earlier thesis1 versions (one per file): ``.III-set1-run1.csv.x1y2.tmp``.
_LEGACY_TMP = re.compile(r"\.(thesis1-report\.txt|thesis1-results\.json|.+-run[12]\."
                         r"(csv|txt|html|svg|png))\.[^.]+\.tmp\Z")

#: Longest stem, in UTF-8 bytes (a file name may have 255; the suffixes need ~20).
_MAX_STEM_BYTES = 120
#: Rows of a CSV are written in blocks of about this many numbers.
_CSV_CHUNK = 1 << 14


class OutputError(OSError):
    """Writing the set failed; ``strerror`` says why and what DIR holds now."""


# -- names -------------------------------------------------------------------------------------

def slug(text: str) -> str:
    """A file-name stem from ``text``: letters and digits of any script, ``_``, ``.`` and ``-``
    kept, every other run of characters ``-``; no leading or trailing ``-`` or ``.``; at most
    :data:`_MAX_STEM_BYTES` bytes; ``model`` when nothing is left."""
    s = re.sub(r"[^\w.-]+", "-", unicodedata.normalize("NFC", text)).strip("-.")
    while len(s.encode("utf-8")) > _MAX_STEM_BYTES:
        s = s[:-1]
    return s.rstrip("-.") or "model"


def _key(stem: str) -> str:
    """Two stems that name one file on a case-insensitive, normalising file system."""
    return unicodedata.normalize("NFC", stem).casefold()


def _short_hash(text: str) -> str:
    return hashlib.sha1(text.encode("utf-8", "surrogatepass")).hexdigest()[:6]


def run_stems(runs: Sequence[Any]) -> list[str]:
    """The file stem of each run, unique within the set (see the module's docstring).

    ``x`` with two pole sets gives ``x-set1`` and ``x-set2``; a model named ``x-set1`` beside
    it then gets ``x-set1-2``.
    """
    by_model: dict[int, list[Any]] = {}          # each model's runs, models in file order
    for r in runs:
        by_model.setdefault(id(r.model), []).append(r)
    models = [mine[0].model for mine in by_model.values()]
    stem = {id(m): slug(m.name) for m in models}

    def run_stem(r: Any) -> str:
        s = stem[id(r.model)]
        return s + (f"-set{r.pole_set}" if len(r.model.pole_sets) > 1 else "")

    def clashing() -> list[Any]:
        owner: dict[str, Any] = {}
        bad: list[Any] = []
        for r in runs:
            k = _key(run_stem(r))
            other = owner.setdefault(k, r.model)
            if other is not r.model:
                for m in (other, r.model):
                    if not any(m is b for b in bad):
                        bad.append(m)
        return bad

    for m in clashing():                          # a name the slug changed: its own hash
        if stem[id(m)] != m.name:
            stem[id(m)] = f"{stem[id(m)]}-{_short_hash(m.name)}"
    taken: set[str] = set()
    for m in models:                              # still shared: a counter, in file order
        mine = by_model[id(m)]
        base, k = stem[id(m)], 1
        while any(_key(run_stem(r)) in taken for r in mine):
            k += 1
            stem[id(m)] = f"{base}-{k}"
        taken.update(_key(run_stem(r)) for r in mine)
    return [run_stem(r) for r in runs]


# -- the traces as CSV -------------------------------------------------------------------------

def _csv_header(resp: Any) -> str:
    buf = io.StringIO()
    head = ["t"] + [f"{lab} ({u})" if u else lab
                    for lab, u in zip(resp.state_labels, resp.state_units)]
    if resp.u is not None:
        head += [f"u{i + 1}" for i in range(resp.u.shape[1])]
    csv.writer(buf, lineterminator="\n").writerow(head)
    return buf.getvalue()


def write_trace_csv(resp: Any, f: IO[bytes]) -> None:
    """A RUN1/RUN2 trace as CSV into the binary file ``f``: t, the states, the control effort;
    every sample, each number in its shortest round-trip form, a block of rows at a time."""
    import numpy as np
    import orjson

    f.write(_csv_header(resp).encode("utf-8"))
    t, x, u = resp.t, resp.x, resp.u
    n = x.shape[1]
    cols = 1 + n + (0 if u is None else u.shape[1])
    rows = max(1, _CSV_CHUNK // cols)
    for start in range(0, len(t), rows):
        stop = min(len(t), start + rows)
        block = np.empty((stop - start, cols))
        block[:, 0] = t[start:stop]
        block[:, 1:1 + n] = x[start:stop]
        if u is not None:
            block[:, 1 + n:] = u[start:stop]
        if np.isfinite(block).all():
            text = orjson.dumps(block, option=orjson.OPT_SERIALIZE_NUMPY)
            f.write(text[2:-2].replace(b"],[", b"\n"))
            f.write(b"\n")
        else:                                     # inf and nan spelled as Python does
            f.write("".join(",".join(map(repr, row)) + "\n"
                            for row in block.tolist()).encode("ascii"))


# -- the set -----------------------------------------------------------------------------------

def _read_manifest(out: Path) -> dict[str, Any] | None:
    import json

    try:
        doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    return doc


def what_dir_holds(out: str | Path) -> str:
    """What a failed write left: ``nothing was changed: DIR still holds the earlier set (N
    files, written T)`` (from its manifest), or ``nothing was written to DIR``."""
    out = Path(out)
    doc = _read_manifest(out)
    if doc is None:
        return f"nothing was written to {out}"
    when = doc.get("written")
    return (f"nothing was changed: {out} still holds the earlier set ({len(doc['files'])} files"
            + (f", written {when}" if isinstance(when, str) else "") + ")")


@contextlib.contextmanager
def _locked(fd: int, blocking: bool = True) -> Iterator[bool]:
    """flock on ``fd``; yields whether the lock was taken (no locking on systems without it)."""
    try:
        import fcntl
    except ImportError:                             # pragma: no cover - Windows
        yield True
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
    except BlockingIOError:
        yield False
        return
    except OSError:                                 # a file system without locks
        yield True
        return
    try:
        yield True
    finally:
        with contextlib.suppress(OSError):
            fcntl.flock(fd, fcntl.LOCK_UN)


@contextlib.contextmanager
def _dir_lock(out: Path) -> Iterator[None]:
    """DIR locked against other thesis1 writes (processes and threads); unlocked where a
    folder cannot be opened for reading."""
    try:
        fd = os.open(out, os.O_RDONLY)
    except OSError:
        yield
        return
    try:
        with _locked(fd):
            yield
    finally:
        os.close(fd)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT, SIGTERM and SIGHUP held back (delivered on exit) while the set is moved in."""
    held = {getattr(signal, s) for s in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, s)}
    if threading.current_thread() is not threading.main_thread() or \
            not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class _Staging:
    """``DIR/.thesis1-XXXX.tmp/``, locked while this write uses it (so that another write's
    clean-up leaves it alone)."""

    def __init__(self, out: Path):
        self.path = Path(tempfile.mkdtemp(prefix=_STAGING_PREFIX, suffix=_STAGING_SUFFIX,
                                          dir=out))
        try:
            self.fd: int | None = os.open(self.path, os.O_RDONLY)
        except OSError:                               # a folder cannot be opened here: unlocked
            self.fd = None
        self._lock = _locked(self.fd) if self.fd is not None else contextlib.nullcontext()
        self._lock.__enter__()

    def open(self, name: str) -> IO[bytes]:
        return os.fdopen(create_new(self.path / name), "wb")

    def remove(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)
        self._lock.__exit__(None, None, None)
        if self.fd is not None:
            os.close(self.fd)


def _clean_leftovers(out: Path) -> None:
    """Remove what killed writes left in DIR: unlocked ``.thesis1-*.tmp`` folders, and the
    one-file temporaries of earlier versions."""
    try:
        entries = list(os.scandir(out))
    except OSError:
        return
    for e in entries:
        name = e.name
        if name.startswith(_STAGING_PREFIX) and name.endswith(_STAGING_SUFFIX):
            if e.is_dir(follow_symlinks=False):
                try:
                    fd = os.open(e.path, os.O_RDONLY)
                except OSError:
                    continue
                try:
                    with _locked(fd, blocking=False) as free:
                        if free:
                            shutil.rmtree(e.path, ignore_errors=True)
                finally:
                    os.close(fd)
            elif e.is_file(follow_symlinks=False):
                with contextlib.suppress(OSError):
                    os.unlink(e.path)
        elif _LEGACY_TMP.match(name) and e.is_file(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.unlink(e.path)


def _check_targets(out: Path, names: Sequence[str]) -> None:
    """Refuse, before anything moves, a name that is a folder or another non-file in DIR."""
    for name in names:
        p = out / name
        try:
            st = os.lstat(p)
        except FileNotFoundError:
            continue
        if stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError(errno.EISDIR, f"{p} is a folder", str(p))
        if not (stat.S_ISREG(st.st_mode) or stat.S_ISLNK(st.st_mode)):
            raise OSError(errno.EEXIST, f"{p} is not a regular file", str(p))


def _commit(out: Path, staging: Path, names: Sequence[str]) -> None:
    """Move the staged files (and the manifest, last) into DIR, all or none; then remove the
    earlier set's files this one does not have."""
    old = _read_manifest(out)
    _check_targets(out, list(names) + [MANIFEST])
    backup = staging / ".replaced"
    backup.mkdir()
    moved: list[tuple[str, bool]] = []
    with _signals_held():
        try:
            for name in list(names) + [MANIFEST]:
                target, new = out / name, staging / name
                had = os.path.lexists(target)
                if had:
                    with contextlib.suppress(OSError):       # a replaced file keeps its mode
                        if not os.path.islink(target):
                            os.chmod(new, stat.S_IMODE(os.stat(target).st_mode))
                    try:
                        os.link(target, backup / name, follow_symlinks=False)
                    except OSError:                           # no hard links here: move it
                        os.rename(target, backup / name)
                moved.append((name, had))
                os.replace(new, target)
        except BaseException:
            for name, had in reversed(moved):
                with contextlib.suppress(OSError):
                    if had:
                        os.replace(backup / name, out / name)
                    elif (out / name).exists() and not (staging / name).exists():
                        os.unlink(out / name)
            raise
        keep = set(names)
        for name in (old or {}).get("files", []):
            if name not in keep and _SET_FILE.match(name) and "/" not in name:
                p = out / name
                if os.path.islink(p) or p.is_file():
                    with contextlib.suppress(OSError):
                        os.unlink(p)


def _writers(runs: Sequence[Any], source: str | None, plots: bool | None
             ) -> list[tuple[str, Callable[[IO[bytes]], None]]]:
    """(name, write(file)) of every file of the set, in order."""
    from .json import json_document, write_json
    from .text import iter_text

    def report(f: IO[bytes]) -> None:
        for part in iter_text(runs, plots=False):
            f.write(part.encode("utf-8"))

    out: list[tuple[str, Callable[[IO[bytes]], None]]] = [
        (REPORT, report),
        (RESULTS, lambda f: write_json(json_document(runs, source), f)),
    ]
    for r, stem in zip(runs, run_stems(runs)):
        for stage in ("RUN1", "RUN2"):
            if stage in r:
                out.append((f"{stem}-{stage.lower()}.csv",
                            lambda f, resp=r[stage]: write_trace_csv(resp, f)))
        if r.model.plotter_output if plots is None else plots:
            from .figures import response_figure_writers   # txt, html (+ svg, png)
            from .format import printable

            for stage in ("RUN1", "RUN2"):
                if stage in r:
                    title = printable(f"{stage} — model {r.label}")
                    out += response_figure_writers(r, stage, f"{stem}-{stage.lower()}", title)
    return out


def _manifest(names: Sequence[str], source: str | None) -> bytes:
    from .. import __version__
    from .json import dumps_bytes

    return dumps_bytes({"thesis1": __version__, "source": source,
                        "written": time.strftime("%Y-%m-%d %H:%M:%S"), "files": list(names)})


def write_outputs(runs: Sequence[Any], outdir: str | Path, source: str | None = None,
                  plots: bool | None = None) -> list[Path]:
    """Write the set of ``runs`` into ``outdir`` (see the module's docstring): the report
    (text and JSON), the traces (CSV) and, for models with plotter output on (INTER 15; or
    all when ``plots`` is True), the RUN1/RUN2 plots (text and HTML).

    Returns the paths written, each once.  Raises :class:`OutputError` (an OSError) saying
    what ``outdir`` holds when the set could not be written; KeyboardInterrupt while writing
    leaves ``outdir`` as it was.
    """
    out = Path(outdir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        with _dir_lock(out):
            _clean_leftovers(out)
            staging = _Staging(out)
    except OSError as e:
        raise OutputError(e.errno, f"{e.strerror or e}; {what_dir_holds(out)}",
                          e.filename) from None
    try:
        names: list[str] = []
        try:
            for name, write in _writers(runs, source, plots):
                with staging.open(name) as f:
                    write(f)
                names.append(name)
            with staging.open(MANIFEST) as f:
                f.write(_manifest(names, source))
            with _dir_lock(out):
                _commit(out, staging.path, names)
        except OSError as e:
            reason = e.strerror or str(e)
            raise OutputError(e.errno, f"{reason}; {what_dir_holds(out)}", e.filename) from None
    finally:
        staging.remove()
    return [out / name for name in names]
