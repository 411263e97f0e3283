"""What a run writes into its output set: the report, the JSON, the traces, the plots, the manifest.

One write (``thesis1 run --out DIR``, the app's ``w``, plotter output) is one **set**:
``thesis1-report.txt``, ``thesis1-results.json``, the traces ``<stem>-run1.csv`` / ``-run2.csv``
of every run and, with plotter output on, the plots ``<stem>-run1.txt`` / ``.html`` (``.svg`` /
``.png`` with matplotlib); and ``.thesis1-manifest.json`` naming them and mapping each stem to
its model and pole set.  Where and how the set is made whole (a folder ``DIR/<stamp>/`` renamed
into place, ``DIR/latest`` naming it) is :mod:`thesis1.output_set`'s; this module only says
which files a run gives.  Runs are taken one at a time (:meth:`SetWriter.add`) and written as
they come: nothing of an earlier run is held.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path
from typing import IO, Any, Callable, Iterator, Sequence

from ..output_set import LATEST, OutputSet, PointerError, latest_set
from .names import run_stems, stem_table

__all__ = ["REPORT", "RESULTS", "MANIFEST", "LATEST", "OutputError", "SetWriter",
           "write_outputs", "what_dir_holds", "latest_set"]

REPORT = "thesis1-report.txt"
RESULTS = "thesis1-results.json"
MANIFEST = ".thesis1-manifest.json"


class OutputError(OSError):
    """Writing the set failed; ``strerror`` says why and what DIR holds now."""


def _manifest_of(folder: Path) -> dict[str, Any] | None:
    import json

    try:
        doc = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = doc.get("files") if isinstance(doc, dict) else None
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    return doc


def what_dir_holds(out: str | Path) -> str:
    """What a failed write left: ``nothing was changed: DIR/latest still names <stamp> (N
    files, written T)`` (from that set's manifest), or ``nothing was written to DIR``."""
    out = Path(out)
    cur = latest_set(out)
    doc = None if cur is None else _manifest_of(cur)
    if cur is None or doc is None:
        return f"nothing was written to {out}"
    when = doc.get("written")
    return (f"nothing was changed: {out / LATEST} still names {cur.name} "
            f"({len(doc['files'])} files" + (f", written {when}" if isinstance(when, str)
                                             else "") + ")")


class SetWriter:
    """One set written into ``outdir``, run by run.

    ``with SetWriter(outdir, source) as w: w.add(run, stem) ...; w.commit()`` — a block left
    without :meth:`commit` (an exception, an interrupt) removes the unfinished set; DIR is as
    it was.  Every OSError is an :class:`OutputError` saying what DIR holds.

    Parameters
    ----------
    outdir : the output folder (created if missing)
    source : the models file named in the JSON and the manifest
    plots : draw RUN1/RUN2 into files for every run (True), none (False), or as each model's
        plotter output (INTER 15) says (None)
    width : the report's columns (None: the listing's 80)
    """

    def __init__(self, outdir: str | Path, source: str | None = None,
                 plots: bool | None = None, width: int | None = None):
        self.out = Path(outdir)
        self.width = width
        self.source = source
        self.plots = plots
        self.folder: Path | None = None          # the finished set, after commit
        self._table: list[dict[str, Any]] = []
        self._count = 0
        self._set: OutputSet | None = None
        self._stack = contextlib.ExitStack()     # the set (aborted unless committed), the files
        with self._failing():
            self._set = self._stack.enter_context(OutputSet(self.out))
            self._report = self._stack.enter_context(self._set.open(REPORT))
            self._results = self._stack.enter_context(self._set.open(RESULTS))
            from .json import JsonStream

            self._json = JsonStream(self._results, source)

    @property
    def names(self) -> list[str]:
        """The files of the set so far, in the order written."""
        return self._set.names

    @contextlib.contextmanager
    def _failing(self) -> Iterator[None]:
        try:
            yield
        except OutputError:
            raise
        except OSError as e:
            self.abort()
            reason = e.strerror or str(e)
            done = self._set is not None and self._set.done is not None
            if not (done or isinstance(e, PointerError)):     # those say what DIR holds
                reason = f"{reason}; {what_dir_holds(self.out)}"
            raise OutputError(e.errno, reason, e.filename) from None

    def _file(self, name: str, write: Callable[[IO[bytes]], None]) -> None:
        with self._set.open(name) as f:
            write(f)

    def add(self, run: Any, stem: str, listing: str | None = None) -> None:
        """Write one run: its listing into the report, its JSON, its traces and plots.
        ``listing``: the run's ``run_text(run, False, width)`` when the caller has it already
        (``thesis1 run --no-plots`` printed the same text)."""
        from .text import run_text
        from .trace_csv import write_trace_csv

        with self._failing():
            if listing is None:
                listing = run_text(run, False) if self.width is None else \
                    run_text(run, False, self.width)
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

    def _manifest(self, files: list[str]) -> bytes:
        from .. import __version__
        from .json import dumps_bytes

        return dumps_bytes({"thesis1": __version__, "source": self.source,
                            "written": time.strftime("%Y-%m-%d %H:%M:%S"),
                            "files": files, "runs": self._table})

    def commit(self) -> list[Path]:
        """Finish the files, write the manifest, rename the set into place (``DIR/<stamp>``,
        named by ``DIR/latest``); return the paths of its files, each once."""
        with self._failing():
            self._json.close()
            for f in (self._report, self._results):
                f.close()                      # a full disk or a file size limit: here
            files = list(self.names)
            with self._set.open(MANIFEST) as f:
                f.write(self._manifest(files))
            self.folder = self._set.commit()
        self._stack.close()
        return [self.folder / name for name in files]

    def abort(self) -> None:
        """Give the set up: close its files and remove its unfinished folder (DIR as it
        was); nothing once committed."""
        with contextlib.suppress(OSError, ValueError):
            self._stack.close()

    def __enter__(self) -> "SetWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.abort()


def write_outputs(runs: Sequence[Any], outdir: str | Path, source: str | None = None,
                  plots: bool | None = None) -> list[Path]:
    """Write the set of ``runs`` into ``outdir`` (see :mod:`thesis1.output_set`): the report
    (text and JSON), the traces (CSV) and, for models with plotter output on (INTER 15; or
    all when ``plots`` is True), the RUN1/RUN2 plots (text and HTML).

    Returns the paths written (``outdir/<stamp>/<name>``; the manifest is not among them),
    each once.  Raises :class:`OutputError` (an OSError) saying what ``outdir`` holds when the
    set could not be written; an interrupt while writing leaves ``outdir`` as it was.
    """
    with SetWriter(outdir, source, plots) as w:
        for r, stem in zip(runs, run_stems(runs)):
            w.add(r, stem)
        return w.commit()
