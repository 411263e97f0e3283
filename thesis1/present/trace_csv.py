"""RUN1/RUN2 traces as CSV: t, the states, the control effort; every sample, each number in its
shortest round-trip form (orjson's), written a block of rows at a time (bounded memory)."""

from __future__ import annotations

import csv
import io
from typing import IO, Any

__all__ = ["CSV_CHUNK", "write_trace_csv"]

#: Rows of a CSV are written in blocks of about this many numbers.
CSV_CHUNK = 1 << 14


def _csv_header(resp: Any) -> str:
    buf = io.StringIO()
    head = ["t"] + [f"{lab} ({u})" if u else lab
                    for lab, u in zip(resp.state_labels, resp.state_units)]
    if resp.u is not None:
        head += [f"u{i + 1}" for i in range(resp.u.shape[1])]
    csv.writer(buf, lineterminator="\n").writerow(head)
    return buf.getvalue()


def write_trace_csv(resp: Any, f: IO[bytes], chunk: int | None = None) -> None:
    """A RUN1/RUN2 trace as CSV into the binary file ``f``: t, the states, the control effort;
    every sample, each number in its shortest round-trip form, a block of about ``chunk``
    (default :data:`CSV_CHUNK`) numbers at a time."""
    import numpy as np
    import orjson

    f.write(_csv_header(resp).encode("utf-8"))
    t, x, u = resp.t, resp.x, resp.u
    n = x.shape[1]
    cols = 1 + n + (0 if u is None else u.shape[1])
    rows = max(1, (CSV_CHUNK if chunk is None else chunk) // cols)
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
