"""The JSON document of runs, written by orjson.

``{"thesis1": version, "file": source, "runs": [...]}``: one object per model and pole set, its
stages' JSON (:func:`thesis1.present.results.to_json`) as it is — numpy arrays included
(``OPT_SERIALIZE_NUMPY``), complex numbers as ``[re, im]``.

* **Layout**: compact (no spaces, no indentation), one trailing newline; ``jq .`` indents it.
* **Non-finite numbers**: NaN, inf and −inf are written ``null`` — in floats, numpy scalars and
  arrays alike — so the document is strict JSON (RFC 8259 has no NaN).  The values that can
  legitimately be infinite (a mode's time constant, its settling time) are also ``null``.
* **Streamed**: :class:`JsonStream` writes the document run by run, as the runs finish, so a
  file of many models is never held whole; its bytes are those of :func:`write_json` of
  :func:`json_document` of the same runs.
* **Bounded memory**: :func:`iter_json` writes a large array (more than :data:`CHUNK` numbers)
  in blocks of rows, each by orjson, so a long RUN2 never exists as one ``bytes``; the bytes
  are the same as one ``orjson.dumps`` of the whole document.
"""

from __future__ import annotations

from typing import IO, Any, Iterator, Sequence

import numpy as np
import orjson

from ..poles import complex_pair
from ..stages import STAGE_NAMES, Run
from .findings import finding_json, stopped_json
from .results import to_json

__all__ = ["OPTIONS", "CHUNK", "json_document", "run_to_json", "dumps", "dumps_bytes",
           "iter_json", "write_json", "JsonStream"]

#: orjson's options for every document thesis1 writes.
OPTIONS = orjson.OPT_SERIALIZE_NUMPY
#: An array of more numbers than this is written in blocks of rows of about this many numbers
#: (a block is ~20 bytes a number of JSON while it is written: 1 << 17 made the writer's
#: transient buffers 4× the traces of a 10⁵-step run; this keeps them near 1 MB).
CHUNK = 1 << 14


def _default(o: Any) -> Any:
    """What orjson does not take as it is: non-contiguous and complex arrays, complex numbers,
    numpy scalars of other kinds."""
    if isinstance(o, np.ndarray):
        if o.dtype.kind == "c":
            return np.ascontiguousarray(np.stack([o.real, o.imag], axis=-1))
        return np.ascontiguousarray(o)
    if isinstance(o, complex):
        return complex_pair(o)
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"{type(o).__name__} is not JSON serialisable")


def run_to_json(run: Run, stem: str | None = None) -> dict[str, Any]:
    """One run: the model, the pole set, ok, error (``{stage, code, message}`` or null), its
    warnings and notes (each ``{stage, code, severity, message, values}``) and every stage's JSON;
    with ``stem`` (a set written to a folder), the file stem of its traces and plots after
    the pole set."""
    head: dict[str, Any] = {"model": run.model.name, "pole_set": run.pole_set}
    if stem is not None:
        head["stem"] = stem
    return {
        **head,
        "poles": [complex_pair(p) for p in run.poles],
        "ok": run.ok,
        "error": stopped_json(run.error),
        "warnings": [finding_json(f) for f in run.warnings],
        "notes": [finding_json(f) for f in run.notes],
        "stages": {name: to_json(run[name]) for name in STAGE_NAMES if name in run},
    }


def json_document(runs: Sequence[Run], source: str | None = None) -> dict[str, Any]:
    """``{"thesis1": version, "file": source, "runs": [...]}``."""
    from .. import __version__

    return {"thesis1": __version__, "file": source, "runs": [run_to_json(r) for r in runs]}


def _large(o: Any, seen: dict[int, bool]) -> bool:
    """True when ``o`` holds an array of more than :data:`CHUNK` numbers; each dict and list
    is looked into once (``seen``: its id → the answer, for one :func:`iter_json` of a
    document), however deep it sits."""
    if isinstance(o, np.ndarray):
        return o.size > CHUNK
    if isinstance(o, (dict, list, tuple)):
        known = seen.get(id(o))
        if known is None:
            values = o.values() if isinstance(o, dict) else o
            known = seen[id(o)] = any(_large(v, seen) for v in values)
        return known
    return False


def _dump(o: Any) -> bytes:
    return orjson.dumps(o, option=OPTIONS, default=_default)


def iter_json(doc: Any, seen: dict[int, bool] | None = None) -> Iterator[bytes | memoryview]:
    """The compact JSON of ``doc`` in pieces: ``b"".join(iter_json(doc))`` is
    ``orjson.dumps(doc, option=OPTIONS, default=...)`` and a large array is written a block
    of rows at a time (no trailing newline).  (``seen``: what :func:`_large` found so far in
    this document.)"""
    seen = {} if seen is None else seen
    if not _large(doc, seen):
        yield _dump(doc)
    elif isinstance(doc, np.ndarray):
        a = doc if doc.dtype.kind != "c" else _default(doc)
        rows = max(1, CHUNK // max(1, a.size // max(1, a.shape[0])))
        yield b"["
        for start in range(0, a.shape[0], rows):
            if start:
                yield b","
            yield memoryview(_dump(np.ascontiguousarray(a[start:start + rows])))[1:-1]
        yield b"]"
    elif isinstance(doc, dict):
        yield b"{"
        for i, (k, v) in enumerate(doc.items()):
            yield (b"," if i else b"") + _dump(k) + b":"
            yield from iter_json(v, seen)
        yield b"}"
    else:
        yield b"["
        for i, v in enumerate(doc):
            if i:
                yield b","
            yield from iter_json(v, seen)
        yield b"]"


def dumps_bytes(doc: Any) -> bytes:
    """The document as UTF-8 bytes, with a trailing newline."""
    return _dump(doc) + b"\n"


def dumps(doc: Any) -> str:
    """The document as text, with a trailing newline."""
    return dumps_bytes(doc).decode("utf-8")


def write_json(doc: Any, stream: IO) -> None:
    """Write the document (and a trailing newline) to ``stream``, a block at a time: bytes
    to a binary stream, text to a text one (one with an ``encoding``, such as sys.stdout)."""
    text = hasattr(stream, "encoding")
    for piece in iter_json(doc):
        stream.write(str(piece, "utf-8") if text else piece)
    stream.write("\n" if text else b"\n")


class JsonStream:
    """The document ``{"thesis1": version, "file": source, "runs": [...]}`` written to
    ``stream`` run by run: :meth:`add` each run as it finishes, then :meth:`close` (which
    writes the closing brackets and the trailing newline; it does not close ``stream``).

    The bytes are exactly ``write_json(json_document(runs, source), stream)``'s (with
    ``stems``, each run carries its file stem, :func:`run_to_json`)."""

    def __init__(self, stream: IO, source: str | None = None):
        from .. import __version__

        self._stream = stream
        self._text = hasattr(stream, "encoding")
        self._count = 0
        self._started = False          # the head goes out with the first run (or at close)
        self._head = (b"{" + _dump("thesis1") + b":" + _dump(__version__) + b","
                      + _dump("file") + b":" + _dump(source) + b"," + _dump("runs") + b":[")

    def _write(self, piece: bytes | memoryview) -> None:
        self._stream.write(str(piece, "utf-8") if self._text else piece)

    def _start(self) -> None:
        if not self._started:
            self._started = True
            self._write(self._head)

    def add(self, run: Run, stem: str | None = None) -> None:
        """Write one run (its ``run_to_json``), a block at a time."""
        self._start()
        if self._count:
            self._write(b",")
        for piece in iter_json(run_to_json(run, stem)):
            self._write(piece)
        self._count += 1

    def close(self) -> None:
        """End the document: ``]}`` and the newline."""
        self._start()
        self._write(b"]}\n")
