"""The JSON document of runs, written by orjson.

``{"thesis1": version, "file": source, "runs": [...]}``: one object per model and pole set, its
stages' JSON (:func:`thesis1.present.results.to_json`) as it is — numpy arrays included
(``OPT_SERIALIZE_NUMPY``), complex numbers as ``[re, im]``.

* **Layout**: compact (no spaces, no indentation), one trailing newline; ``jq .`` indents it.
* **Non-finite numbers**: NaN, inf and −inf are written ``null`` — in floats, numpy scalars and
  arrays alike — so the document is strict JSON (RFC 8259 has no NaN).  The values that can
  legitimately be infinite (a mode's time constant, its settling time) are also ``null``.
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
from .results import to_json

__all__ = ["OPTIONS", "CHUNK", "json_document", "run_to_json", "dumps", "dumps_bytes",
           "iter_json", "write_json"]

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


def run_to_json(run: Run) -> dict[str, Any]:
    """One run: the model, the pole set, ok, error, warnings and every stage's JSON."""
    return {
        "model": run.model.name,
        "pole_set": run.pole_set,
        "poles": [complex_pair(p) for p in run.poles],
        "ok": run.ok,
        "error": run.error,
        "warnings": run.warnings,
        "stages": {name: to_json(run[name]) for name in STAGE_NAMES if name in run},
    }


def json_document(runs: Sequence[Run], source: str | None = None) -> dict[str, Any]:
    """``{"thesis1": version, "file": source, "runs": [...]}``."""
    from .. import __version__

    return {"thesis1": __version__, "file": source, "runs": [run_to_json(r) for r in runs]}


def _large(o: Any) -> bool:
    """True when ``o`` holds an array of more than :data:`CHUNK` numbers."""
    if isinstance(o, np.ndarray):
        return o.size > CHUNK
    if isinstance(o, dict):
        return any(_large(v) for v in o.values())
    if isinstance(o, (list, tuple)):
        return any(_large(v) for v in o)
    return False


def _dump(o: Any) -> bytes:
    return orjson.dumps(o, option=OPTIONS, default=_default)


def iter_json(doc: Any) -> Iterator[bytes | memoryview]:
    """The compact JSON of ``doc`` in pieces: ``b"".join(iter_json(doc))`` is
    ``orjson.dumps(doc, option=OPTIONS, default=...)`` and a large array is written a block
    of rows at a time (no trailing newline)."""
    if not _large(doc):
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
            yield from iter_json(v)
        yield b"}"
    else:
        yield b"["
        for i, v in enumerate(doc):
            if i:
                yield b","
            yield from iter_json(v)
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
