"""The output set: ``thesis1 run --out DIR``, the app's ``w`` and plotter output.

One write is one **set**: ``thesis1-report.txt``, ``thesis1-results.json``, the traces
``<stem>-run1.csv`` / ``-run2.csv`` of every run and, with plotter output on, the plots
``<stem>-run1.txt`` / ``.html`` (``.svg`` / ``.png`` with matplotlib); and
``.thesis1-manifest.json`` naming them and mapping each stem to its model and pole set.

**Whole sets under any signal, SIGKILL included.**  A set is written into a folder of its own,
``DIR/.thesis1-sets/<id>/``, and never changed once it is complete; it is switched in by one
atomic rename of the symbolic link ``DIR/current`` (→ ``.thesis1-sets/<id>``).  Nothing before
that rename is visible through ``current``, and the rename is the only step that changes what
``current`` names, so at every moment ``DIR/current`` is one complete set (the earlier one or
the new one) with its manifest inside.  No signal needs to be held: an interrupted or killed
write leaves an unfinished folder under ``.thesis1-sets``, which the next write removes.

* **Reading a set**: resolve ``DIR/current`` once (``realpath``) and read the manifest and the
  files from there; a set folder stays as it is until the write after the next one removes it
  (the set a write replaces is kept until the following write, for readers still in it).
* **Convenience names**: ``DIR/<name>`` for every file of the set (and ``DIR/`` + the
  manifest's name) is a symbolic link ``current/<name>``, so ``DIR/thesis1-report.txt`` is
  always the current set's report.  Each link resolves through ``current``, so each is a whole
  file of the current set; files read one by one through these names during a write can come
  from the two sides of the switch — read through ``current`` for one set.
* **Only thesis1's own is removed**: set folders under ``.thesis1-sets`` (not one another
  write is filling: those are locked), links ``current/<name>`` no longer in the set, and the
  files an earlier thesis1 wrote into DIR itself as its manifest names them.  Nothing else in
  DIR is touched (a folder of the user's named ``.thesis1-x.tmp`` included).
* **Modes**: a new file gets what ``open()`` gives (0666 less the umask, 0644 under umask
  022); a file of the earlier set's name keeps that file's mode.
* **Bounded memory**: :class:`SetWriter` takes the runs one at a time (:meth:`SetWriter.add`),
  writing the report, the JSON (:class:`~thesis1.present.json.JsonStream`), the traces and the
  plots of each as it comes; nothing of an earlier run is held.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import stat
import tempfile
import time
from pathlib import Path
from typing import IO, Any, Callable, Iterator, Sequence

from ..io import create_new
from .names import run_stems, stem_table

__all__ = ["REPORT", "RESULTS", "MANIFEST", "SETS", "CURRENT", "OutputError", "SetWriter",
           "write_outputs", "what_dir_holds", "current_set"]

REPORT = "thesis1-report.txt"
RESULTS = "thesis1-results.json"
MANIFEST = ".thesis1-manifest.json"
#: The folder of DIR holding the sets, and the link naming the current one.
SETS = ".thesis1-sets"
CURRENT = "current"
_LINK_PREFIX = CURRENT + "/"
#: What an earlier thesis1 wrote into DIR itself (named by its manifest there).
_SET_FILE = re.compile(r"(thesis1-report\.txt|thesis1-results\.json|"
                       r"[^/\\]+-run[12]\.(csv|txt|html|svg|png))\Z")


class OutputError(OSError):
    """Writing the set failed; ``strerror`` says why and what DIR holds now."""


# -- reading -----------------------------------------------------------------------------------

def _read_manifest(path: Path) -> dict[str, Any] | None:
    import json

    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    return doc


def current_set(out: str | Path) -> Path | None:
    """The folder of DIR's current set (``DIR/current`` resolved), or None."""
    link = Path(out) / CURRENT
    try:
        target = os.readlink(link)
    except OSError:
        return None
    if not target.startswith(SETS + "/"):
        return None
    return Path(out) / target


def what_dir_holds(out: str | Path) -> str:
    """What a failed write left: ``nothing was changed: DIR still holds the earlier set (N
    files, written T)`` (from its manifest), or ``nothing was written to DIR``."""
    out = Path(out)
    cur = current_set(out)
    doc = _read_manifest((cur if cur is not None else out) / MANIFEST)
    if doc is None:
        return f"nothing was written to {out}"
    when = doc.get("written")
    return (f"nothing was changed: {out} still holds the earlier set ({len(doc['files'])} files"
            + (f", written {when}" if isinstance(when, str) else "") + ")")


# -- locks -------------------------------------------------------------------------------------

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
    """DIR locked against other thesis1 writes (processes and threads) while sets are cleaned
    up or switched; unlocked where a folder cannot be opened for reading."""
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


# -- clean-up ----------------------------------------------------------------------------------

def _clean(out: Path, sets: Path) -> None:
    """Remove the set folders no write is filling (unlocked) but the current one."""
    cur = current_set(out)
    keep = cur.name if cur is not None else None
    try:
        entries = list(os.scandir(sets))
    except OSError:
        return
    for e in entries:
        if e.name == keep:
            continue
        if e.is_symlink() or not e.is_dir(follow_symlinks=False):
            if e.name.startswith(".link-"):              # a switch that was killed
                with contextlib.suppress(OSError):
                    os.unlink(e.path)
            continue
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


def _ours(p: Path) -> str | None:
    """The name ``p`` links to in the current set, when ``p`` is one of thesis1's links."""
    try:
        target = os.readlink(p)
    except OSError:
        return None
    return target[len(_LINK_PREFIX):] if target.startswith(_LINK_PREFIX) else None


def _check_targets(out: Path, names: Sequence[str]) -> None:
    """Refuse, before anything is switched, a name of the set (or ``current``) that is a folder
    or another non-file in DIR, or a ``current`` that is not thesis1's link."""
    c = out / CURRENT
    if os.path.lexists(c) and current_set(out) is None:
        raise OSError(errno.EEXIST, f"{c} is in the way (not thesis1's link to its current "
                      f"set); rename or remove it", str(c))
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


def _replace_link(out: Path, sets: Path, name: str, target: str) -> None:
    """``DIR/name`` → ``target``, by one rename of a new link over whatever is there."""
    while True:
        tmp = sets / f".link-{os.urandom(6).hex()}"
        try:
            os.symlink(target, tmp)
            break
        except FileExistsError:                      # pragma: no cover - 48 random bits
            continue
    try:
        os.replace(tmp, out / name)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


# -- the writer --------------------------------------------------------------------------------

class SetWriter:
    """One set written into ``outdir``, run by run.

    ``with SetWriter(outdir, source) as w: w.add(run, stem) ...; w.commit()`` — a block left
    without :meth:`commit` (an exception, an interrupt) removes the unfinished folder; DIR is
    as it was.  Every OSError is an :class:`OutputError` saying what DIR holds.

    Parameters
    ----------
    outdir : folder of the sets (created if missing)
    source : the models file named in the JSON and the manifest
    plots : draw RUN1/RUN2 into files for every run (True), none (False), or as each model's
        plotter output (INTER 15) says (None)
    """

    def __init__(self, outdir: str | Path, source: str | None = None,
                 plots: bool | None = None):
        self.out = Path(outdir)
        self.source = source
        self.plots = plots
        self.names: list[str] = []
        self._table: list[dict[str, Any]] = []
        self._report: IO[bytes] | None = None
        self._results: IO[bytes] | None = None
        self._json = None
        self._count = 0
        self._done = False
        self.folder: Path | None = None
        self._fd: int | None = None
        self._lock = contextlib.nullcontext()
        with self._failing():
            self.sets = self.out / SETS
            self.out.mkdir(parents=True, exist_ok=True)
            if os.path.islink(self.sets) or \
                    (os.path.lexists(self.sets) and not self.sets.is_dir()):
                raise OSError(errno.EEXIST, f"{self.sets} is in the way (not a folder); "
                              f"rename or remove it", str(self.sets))
            with _dir_lock(self.out):
                self.sets.mkdir(exist_ok=True)
                _clean(self.out, self.sets)
                stamp = time.strftime("%Y%m%d-%H%M%S-")
                self.folder = Path(tempfile.mkdtemp(prefix=stamp, dir=self.sets))
                try:
                    self._fd = os.open(self.folder, os.O_RDONLY)
                    self._lock = _locked(self._fd)
                except OSError:                        # cannot be opened here: unlocked
                    self._fd = None
                self._lock.__enter__()
            self._report = self._open(REPORT)
            self._results = self._open(RESULTS)
            from .json import JsonStream

            self._json = JsonStream(self._results, source)

    @contextlib.contextmanager
    def _failing(self) -> Iterator[None]:
        try:
            yield
        except OutputError:
            raise
        except OSError as e:
            reason = e.strerror or str(e)
            raise OutputError(e.errno, f"{reason}; {what_dir_holds(self.out)}",
                              e.filename) from None

    def _open(self, name: str) -> IO[bytes]:
        assert self.folder is not None
        f = os.fdopen(create_new(self.folder / name), "wb")
        self.names.append(name)
        return f

    def _file(self, name: str, write: Callable[[IO[bytes]], None]) -> None:
        with self._open(name) as f:
            write(f)

    def add(self, run: Any, stem: str, listing: str | None = None) -> None:
        """Write one run: its listing into the report, its JSON, its traces and plots.
        ``listing``: the run's ``run_text(run, plots=False)`` when the caller has it already
        (``thesis1 run --no-plots`` printed the same text)."""
        from .text import run_text
        from .trace_csv import write_trace_csv

        assert self._report is not None and self._json is not None
        with self._failing():
            if listing is None:
                listing = run_text(run, plots=False)
            self._report.write((("\n" if self._count else "") + listing).encode("utf-8"))
            self._json.add(run, stem)
            self._count += 1
            self._table.append(stem_table([run], [stem])[0])
            for stage in ("RUN1", "RUN2"):
                if stage in run:
                    self._file(f"{stem}-{stage.lower()}.csv",
                               lambda f, resp=run[stage]: write_trace_csv(resp, f))
            if run.model.plotter_output if self.plots is None else self.plots:
                from ..printable import printable
                from .figures import response_figure_writers   # txt, html (+ svg, png)

                for stage in ("RUN1", "RUN2"):
                    if stage in run:
                        title = printable(f"{stage} — model {run.label}")
                        for name, write in response_figure_writers(
                                run, stage, f"{stem}-{stage.lower()}", title):
                            self._file(name, write)

    def refuse_in_the_way(self, stems: Sequence[str]) -> None:
        """Before anything runs: an OutputError if a name the set will have (the report, the
        JSON, the manifest, ``current``, the traces of ``stems``) is a folder or another
        non-file in DIR — the same refusal :meth:`commit` would give at the end."""
        with self._failing():
            _check_targets(self.out, [REPORT, RESULTS, MANIFEST]
                           + [f"{s}-run{k}.csv" for s in stems for k in (1, 2)])

    def _manifest(self) -> bytes:
        from .. import __version__
        from .json import dumps_bytes

        return dumps_bytes({"thesis1": __version__, "source": self.source,
                            "written": time.strftime("%Y-%m-%d %H:%M:%S"),
                            "files": list(self.names), "runs": self._table})

    def commit(self) -> list[Path]:
        """Finish the files, write the manifest, switch ``DIR/current`` to this set, update
        DIR's links; return the paths written (``DIR/<name>``), each once."""
        assert self.folder is not None and self._report is not None and self._json is not None
        with self._failing():
            self._json.close()
            for f in (self._report, self._results):
                f.close()                      # a full disk or a file size limit: here
            with open(self.folder / MANIFEST, "xb") as f:
                f.write(self._manifest())
            with _dir_lock(self.out):
                self._switch()
        self._done = True
        self._release()
        return [self.out / name for name in self.names]

    def _switch(self) -> None:
        out, folder, names = self.out, self.folder, self.names
        assert folder is not None
        every = list(names) + [MANIFEST]
        _check_targets(out, every)
        old_cur = current_set(out)
        legacy = None if old_cur is not None else _read_manifest(out / MANIFEST)
        for name in every:                        # a file of the earlier set's name: its mode
            with contextlib.suppress(OSError):
                os.chmod(folder / name, stat.S_IMODE(os.stat(out / name).st_mode))
        keep = set(every)
        # DIR's names, before the switch: each a link through ``current``, so a name of both
        # sets keeps its link and a new one dangles until the switch (a regular file an
        # earlier version wrote is replaced after it, below)
        later = []
        for name in every:
            if _ours(out / name) == name:
                continue
            if os.path.lexists(out / name) and not os.path.islink(out / name):
                later.append(name)
            else:
                _replace_link(out, self.sets, name, _LINK_PREFIX + name)
        # THE commit point: one rename.  Everything after it is tidying up.
        _replace_link(out, self.sets, CURRENT, f"{SETS}/{folder.name}")
        try:
            for name in later:
                _replace_link(out, self.sets, name, _LINK_PREFIX + name)
        except OSError as e:
            raise OSError(e.errno, f"{e.strerror or e}; the new set is in {out / CURRENT}, "
                          f"but {out / name} is still the earlier file", e.filename) from None
        # the earlier set's names this one does not have: thesis1's links, and the files an
        # earlier version wrote into DIR as its manifest there names them
        with contextlib.suppress(OSError):
            for e in os.scandir(out):
                if e.name not in keep and e.is_symlink() and _ours(Path(e.path)) == e.name:
                    with contextlib.suppress(OSError):
                        os.unlink(e.path)
        if legacy is not None:
            for name in legacy["files"]:
                if name not in keep and _SET_FILE.match(name):
                    p = out / name
                    if not os.path.islink(p) and p.is_file():
                        with contextlib.suppress(OSError):
                            os.unlink(p)

    def _release(self) -> None:
        self._lock.__exit__(None, None, None)
        self._lock = contextlib.nullcontext()
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None

    def abort(self) -> None:
        """Give the set up: close its files and remove its folder (DIR as it was)."""
        for f in (self._report, self._results):
            if f is not None:
                with contextlib.suppress(OSError, ValueError):
                    f.close()
        cur = current_set(self.out)
        if not self._done and self.folder is not None and \
                (cur is None or cur.name != self.folder.name):   # not after the switch
            shutil.rmtree(self.folder, ignore_errors=True)
            self.folder = None
            self._release()
            with contextlib.suppress(OSError), _dir_lock(self.out):
                os.rmdir(self.sets)                # only when no other set is there
        self._release()

    def __enter__(self) -> "SetWriter":
        return self

    def __exit__(self, *exc) -> None:
        if not self._done:
            self.abort()


def write_outputs(runs: Sequence[Any], outdir: str | Path, source: str | None = None,
                  plots: bool | None = None) -> list[Path]:
    """Write the set of ``runs`` into ``outdir`` (see the module's docstring): the report
    (text and JSON), the traces (CSV) and, for models with plotter output on (INTER 15; or
    all when ``plots`` is True), the RUN1/RUN2 plots (text and HTML).

    Returns the paths written (``outdir/<name>``), each once.  Raises :class:`OutputError`
    (an OSError) saying what ``outdir`` holds when the set could not be written; an interrupt
    while writing leaves ``outdir`` as it was.
    """
    with SetWriter(outdir, source, plots) as w:
        for r, stem in zip(runs, run_stems(runs)):
            w.add(r, stem)
        return w.commit()
