"""A design that leaves the tool: one run's A, B, C, K (and the observer's L) as a MATLAB file, a
standalone Python script, or the run's JSON — for ``thesis1 export`` and the app's export.

* ``mat`` (:func:`mat_data`, written by ``scipy.io.savemat``): A, B, C, D, K, L (only with an
  observer), desired_poles and achieved_poles (complex), state_labels, state_units,
  input_units, model, pole_set, method, convention ("u = K x + v: closed loop A + B K").
* ``python`` (:func:`python_script`): numpy and python-control; builds ``control.ss(A, B, C,
  D)``, the closed loop A + B K, and prints its poles (``repr``: every digit) — run as it is it
  prints COE's eigenvalues.  Every number is written by ``repr`` (exact round trip).
* ``json``: the run's document, as ``thesis1 run --format json`` writes it.

Nothing here computes: the matrices are the run's own (ABMAT, GAIN, OBS, COE).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..stages import Run

__all__ = ["FORMATS", "design", "mat_data", "python_script", "json_text", "export_bytes",
           "ExportError"]

#: The formats, in the order the command and the app offer them.
FORMATS: tuple[str, ...] = ("mat", "python", "json")
CONVENTION = "u = K x + v: closed loop A + B K"


class ExportError(ValueError):
    """The run has no design to export (it stopped before GAIN or COE)."""


def design(run: Run) -> dict[str, Any]:
    """The run's design as arrays and names (what every format writes)."""
    if run.error is not None and ("GAIN" not in run or "COE" not in run):
        raise ExportError(f"no design to export: the run stopped ({run.error})")
    s = run.system
    n, m = s.B.shape
    C = s.C if s.C is not None else np.eye(n)
    d: dict[str, Any] = {
        "model": run.model.name, "pole_set": run.pole_set, "method": run["GAIN"].method,
        "convention": CONVENTION,
        "A": np.asarray(s.A, float), "B": np.asarray(s.B, float), "C": np.asarray(C, float),
        "D": np.zeros((C.shape[0], m)), "K": np.asarray(run["GAIN"].K, float),
        "desired_poles": np.asarray(run["COE"].desired, complex),
        "achieved_poles": np.asarray(run["COE"].eigenvalues, complex),
        "state_labels": list(s.state_labels), "state_units": list(s.state_units),
        "input_units": list(s.input_units),
    }
    if "OBS" in run:
        d["L"] = np.asarray(run["OBS"].L, float)
    return d


def mat_data(run: Run) -> dict[str, Any]:
    """The dictionary ``scipy.io.savemat`` writes (names as cell arrays of strings)."""
    d = design(run)
    out = {}
    for k, v in d.items():
        if isinstance(v, list):
            arr = np.empty(len(v), dtype=object)
            arr[:] = v
            out[k] = arr
        else:
            out[k] = v
    return out


def _array(a: np.ndarray) -> str:
    rows = ",\n              ".join("[" + ", ".join(repr(float(x)) for x in row) + "]"
                                   for row in np.atleast_2d(a))
    return f"np.array([{rows}])"


def python_script(run: Run) -> str:
    """A standalone script (numpy, python-control) that rebuilds the design and prints the
    closed-loop poles, one ``re im`` pair a line, every digit."""
    from .format import printable

    d = design(run)
    name = printable(d["model"]).replace('"', "'").replace("\\", "/")
    lines = [
        '"""thesis1 export: model "%s", pole set %d, method %s.' % (name, d["pole_set"],
                                                                    d["method"]),
        "",
        f"Sign convention: {CONVENTION} (the lecture's u = -K x has K_lecture = -K).",
        "Run it as it is: it prints the closed-loop poles, one 're im' pair a line.",
        '"""',
        "import numpy as np",
        "import control",
        "",
        f"A = {_array(d['A'])}",
        f"B = {_array(d['B'])}",
        f"C = {_array(d['C'])}",
        f"D = np.zeros(({d['D'].shape[0]}, {d['D'].shape[1]}))",
        f"K = {_array(d['K'])}",
    ]
    if "L" in d:
        lines.append(f"L = {_array(d['L'])}          # the observer: A - L C")
    lines += [
        "",
        "plant = control.ss(A, B, C, D)",
        "closed_loop = control.ss(A + B @ K, B, C, D)       # from v to y",
    ]
    if "L" in d:
        lines += ["observer = control.ss(A - L @ C, np.hstack([B, L]), np.eye(A.shape[0]), 0)"]
    lines += [
        "",
        "if __name__ == '__main__':",
        "    poles = closed_loop.poles()",
        "    for p in sorted(poles, key=lambda z: (-z.real, -z.imag)):",
        "        print(repr(float(p.real)), repr(float(p.imag)))",
        "",
    ]
    return "\n".join(lines)


def json_text(run: Run, source: str | None = None) -> str:
    """The run's JSON document (as ``thesis1 run --format json`` of this run)."""
    from .json import dumps, json_document

    return dumps(json_document([run], source))


def export_bytes(run: Run, to: str, source: str | None = None) -> bytes:
    """The file's bytes in format ``to`` (one of :data:`FORMATS`)."""
    if to == "mat":
        import io

        import scipy.io

        buf = io.BytesIO()
        scipy.io.savemat(buf, mat_data(run), do_compression=True)
        return buf.getvalue()
    if to == "python":
        return python_script(run).encode()
    if to == "json":
        return json_text(run, source).encode()
    raise ValueError(f"unknown export format {to!r}; formats: {', '.join(FORMATS)}")
