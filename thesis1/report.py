"""Presenters of runs: the text listing (THESIS1's printout, stage by stage), the JSON document,
and the files of an output folder (written atomically).

Nothing here computes; it formats what the stages returned.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from .models import INTER_PARAMETERS, Model
from .stages import STAGE_NAMES, Run, Section

__all__ = ["fortran_e", "format_number", "format_matrix", "format_section", "stage_summary", "text_report",
           "json_document", "write_outputs", "atomic_write", "slug", "run_to_json"]

RULE = "-" * 52


def fortran_e(x: float, width: int = 15, digits: int = 8) -> str:
    """A number as Fortran's E15.8 writes it: 0.12345678E+03."""
    x = float(x)
    if not math.isfinite(x):
        return f"{x!s:>{width}}"
    if x == 0.0:
        body = f"0.{'0' * digits}E+00"
    else:
        exp = int(math.floor(math.log10(abs(x)))) + 1
        # 10.0 ** exp overflows past 1e308 and loses digits below 1e-300: scale in two steps
        mant = abs(x) / 10.0 ** exp if -300 < exp < 300 else \
            abs(x) / 10.0 ** (exp // 2) / 10.0 ** (exp - exp // 2)
        s = f"{mant:.{digits}f}"
        if s.startswith("1."):       # rounding reached 1.0
            exp += 1
            s = f"{mant / 10:.{digits}f}"
        body = f"{s}E{exp:+03d}"
        if x < 0:
            body = "-" + body
    return f"{body:>{width}}"


def format_matrix(a: np.ndarray, indent: str = " ") -> str:
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if a.size == 0:
        return indent + "(empty)"
    return "\n".join(indent + "".join(" " + fortran_e(v) for v in row) for row in a)


def _pole_text(poles: Iterable[complex]) -> str:
    out = []
    for p in poles:
        p = complex(p)
        out.append(f"{p.real:g}" if p.imag == 0 else f"{p.real:g}{p.imag:+g}j")
    return ", ".join(out)


def _eigen_table(values: Sequence[complex]) -> str:
    lines = [" EIGENVALUE NO          RE                IM"]
    for i, z in enumerate(values, 1):
        lines.append(f"{'':10}{i:2d}{complex(z).real:18.6f}{complex(z).imag:18.6f}")
    return "\n".join(lines)


def format_number(v: float, spec: str = ".4g") -> str:
    """A float for a table: "inf" and "-" (NaN) spelled out, else ``format(v, spec)``."""
    return "inf" if math.isinf(v) else ("-" if math.isnan(v) else format(v, spec))


_num = format_number


def _mode_table(modes) -> str:
    lines = [f" {'eigenvalue':>26} {'wn (rad/s)':>12} {'zeta':>8} {'T (s)':>10} "
             f"{'ts 2% (s)':>10}  direction"]
    for m in modes:
        z = m.eigenvalue
        ev = f"{z.real:.6g}" if z.imag == 0 else f"{z.real:.6g}{z.imag:+.6g}j"
        lines.append(f" {ev:>26} {_num(m.natural_frequency):>12} {_num(m.damping_ratio):>8} "
                     f"{_num(m.time_constant):>10} {_num(m.settling_time):>10}  {m.direction}")
    return "\n".join(lines)


def _crate_table(crate) -> str:
    m = len(crate.indices)
    head = "        " + "".join(f"{'b' + str(i + 1):>5}" for i in range(m))
    lines = [head]
    for j, row in enumerate(crate.cells):
        power = "I" if j == 0 else ("A" if j == 1 else f"A^{j}")
        lines.append(f" {power:>6} " + "".join(f"{c or '.':>5}" for c in row))
    lines.append(f" indices p = ({', '.join(map(str, crate.indices))}), "
                 f"n̄ = {crate.rank}")
    return "\n".join(lines)


def _trace_table(resp, max_rows: int = 50) -> str:
    t, x = resp.t, resp.x
    n = x.shape[1] if x.ndim == 2 else 0
    lines = ["      T " + "".join(f"{'X(' + str(i + 1) + ')':>16}" for i in range(n))]
    count = len(t)
    stride = max(1, math.ceil((count - 1) / max_rows)) if count > max_rows + 1 else 1
    idx = list(range(0, count, stride))
    if idx and idx[-1] != count - 1:
        idx.append(count - 1)
    for k in idx:
        lines.append(f"{t[k]:8.3f}" + "".join(" " + fortran_e(v) for v in x[k]))
    if stride > 1:
        lines.append(f" (every {stride}th of {count} samples shown; all of them are in the JSON "
                     f"and CSV output)")
    if resp.u is not None:
        lines.append(" peak control effort |u|: " +
                     ", ".join(f"u{i + 1} = {v:.6g}" for i, v in enumerate(resp.u_peak)))
    return "\n".join(lines)


def _coefficients(d: dict[str, float]) -> str:
    lines = ["        **POLAR COORDINATES**      **CARTASIAN COORDINATES**"]
    for polar, cart in (("crr", "cxx"), ("crs", "cxy"), ("csr", "cyx"), ("css", "cyy")):
        lines.append(f"       {polar.upper()}    {d[polar]:15.8f}        {cart.upper()}    "
                     f"{d[cart]:15.8f}")
    return "\n".join(lines)


def format_section(section: Section) -> str:
    """One section as THESIS1 printed it: the heading between rules, then the values."""
    head = f"        {RULE}\n        ***  {section.heading}  ***\n        {RULE}"
    kind, v = section.kind, section.value
    if kind == "matrix":
        body = format_matrix(v)
    elif kind == "eigenvalues":
        body = _eigen_table(v)
    elif kind == "modes":
        body = _mode_table(v)
    elif kind == "coefficients":
        body = _coefficients(v)
    elif kind == "crate":
        body = _crate_table(v)
    elif kind == "trace":
        body = _trace_table(v)
    else:
        body = " " + str(v)
    return f"{head}\n{body}"


def stage_summary(run: Run, stage: str) -> str:
    """One line saying what a stage found (used when numerical output is off, and by the app)."""
    if stage not in run:
        return f"{stage}: not reached" + (f" ({run.error})" if run.error else "")
    r = run[stage]
    if stage == "ABMAT":
        return f"ABMAT: A is {r.A.shape[0]}×{r.A.shape[1]}, B is {r.B.shape[0]}×{r.B.shape[1]}"
    if stage == "EIGEN":
        st = ", ".join(f"{k}: {_num(v, '.4g')} s" for k, v in r.settling_times.items())
        return (f"EIGEN: {_pole_text(r.eigenvalues)} — "
                f"{'stable' if r.stable else 'NOT stable'}; 2 % settling {st}")
    if stage in ("RUN1", "RUN2"):
        tail = ""
        if r.u is not None:
            tail = "; peak |u| " + ", ".join(f"{v:.4g}" for v in r.u_peak)
        over = f"; OVERFLOW at t = {r.trajectory.overflow_at:g} s" \
            if r.trajectory.overflow_at is not None else ""
        return (f"{stage}: {len(r.t)} samples, dt = {r.dt:g} s, x0 = "
                f"({', '.join(f'{v:.4g}' for v in r.x0)}){tail}{over}")
    if stage == "COM":
        s = f"COM: controllability indices ({', '.join(map(str, r.indices))}), rank {r.rank}"
        if not r.controllable:
            s += f" — partially controllable; uncontrollable: " \
                 f"{_pole_text(r.uncontrollable_eigenvalues)}"
        return s
    if stage == "TMAT":
        return f"TMAT: T is {r.T.shape[0]}×{r.T.shape[1]}, cond(T) = {r.condition_T:.3g}"
    if stage == "ATRA":
        return "ATRA: Â = T A T⁻¹ and B̂ = T B in companion form"
    if stage == "SEIG":
        return f"SEIG: rows k = ({', '.join(map(str, r.rows))}) of Â and B̂"
    if stage == "DEIG":
        return f"DEIG: desired poles {_pole_text(r.poles)}"
    if stage == "GAIN":
        return "GAIN: K = " + "; ".join("[" + ", ".join(f"{v:.6g}" for v in row) + "]"
                                        for row in r.K)
    if stage == "COE":
        return f"COE: {r.verdict}"
    return stage


def _parameters_block(model: Model, poles) -> str:
    lines = []
    if model.is_rotor:
        r = model.rotor
        for num, key, label, unit in INTER_PARAMETERS:
            v = getattr(r, key)
            u = r.angle_unit if key == "attitude_angle" else unit
            lines.append(f" {num:2d}-{label} : {v:g} {u}".rstrip())
        if r.film != "pi":
            lines.append(f"    film: {r.film} (eq. 3.5)")
    else:
        lines.append(f" system: n = {model.n} states, m = {model.m} inputs"
                     + (f", {len(model.C)} outputs" if model.C is not None else ""))
    lines.append(f"  desired poles : {_pole_text(poles)}")
    lines.append(f" 13-NUMERICAL OUTPUT : {'yes' if model.numerical_output else 'no'}")
    lines.append(f" 14-GRAPHICAL OUTPUT : {'yes' if model.graphical_output else 'no'}")
    lines.append(f" 15-PLOTTER OUTPUT : {'yes' if model.plotter_output else 'no'}")
    return "\n".join(lines)


def run_text(run: Run, plots: bool | None = None) -> str:
    """The listing of one run: parameters, then every stage under the Fortran headings."""
    model = run.model
    bar = "=" * 78
    out = [bar, f" MODEL {run.label}" + (f" — {model.description}" if model.description else ""),
           bar, _parameters_block(model, run.poles), ""]
    draw = model.graphical_output if plots is None else plots
    for stage in STAGE_NAMES:
        if stage not in run:
            break
        out.append(f" [{stage}]")
        if model.numerical_output:
            for section in run[stage].sections():
                out.append(format_section(section))
        else:
            out.append(" " + stage_summary(run, stage))
        if draw and stage in ("RUN1", "RUN2"):
            from .present.plots import response_figure

            out.append(response_figure(run[stage], width=100, height=28,
                                       title=f"{stage} — model {run.label}"))
        out.append("")
    if run.error:
        out.append(f" STOPPED: {run.error}")
    out.append(f" RESULT: {'ok' if run.ok else 'FAILED'}" +
               ("" if not run.warnings else " — " + " | ".join(run.warnings)))
    return "\n".join(out) + "\n"


def text_report(runs: Sequence[Run], plots: bool | None = None) -> str:
    """All runs as text, one after the other."""
    return "\n".join(run_text(r, plots) for r in runs)


def run_to_json(run: Run) -> dict[str, Any]:
    return {
        "model": run.model.name,
        "pole_set": run.pole_set,
        "poles": [[float(complex(p).real), float(complex(p).imag)] for p in run.poles],
        "ok": run.ok,
        "error": run.error,
        "warnings": run.warnings,
        "stages": {name: _plain(run[name].to_json()) for name in STAGE_NAMES if name in run},
    }


def _plain(o: Any) -> Any:
    """Arrays as lists (until the orjson writer takes them as they are)."""
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, dict):
        return {k: _plain(v) for k, v in o.items()}
    if isinstance(o, list):
        return [_plain(v) for v in o]
    return o


def json_document(runs: Sequence[Run], source: str | None = None) -> dict[str, Any]:
    """``{"runs": [...]}``: one object per model and pole set (complex numbers as [re, im])."""
    from . import __version__

    return {"thesis1": __version__, "file": source, "runs": [run_to_json(r) for r in runs]}


class _Unusual(Exception):
    """Something :func:`_encode` does not handle; :func:`dumps` falls back to ``json``."""


_ATOMS = {True: "true", False: "false", None: "null"}
_NON_FINITE = ("inf", "-inf", "nan")
_NUMERIC = (float, int, list)
_COMPACT = json.JSONEncoder(separators=(",", ":"), allow_nan=True, check_circular=False)


def _numeric_array(o: list, level: int) -> str | None:
    """A list of numbers, or of non-empty lists of numbers, laid out as ``indent=1`` would,
    by re-indenting the standard library's compact C encoding; None for anything else."""
    try:
        c = _COMPACT.encode(o)
    except (TypeError, ValueError):
        return None
    if '"' in c or "{" in c or "[]" in c or "true" in c or "false" in c:
        return None
    if "N" in c or "I" in c:                   # NaN, Infinity, -Infinity are written as null
        c = c.replace("-Infinity", "null").replace("Infinity", "null").replace("NaN", "null")
    i1 = "\n" + " " * (level + 1)
    close = "\n" + " " * level + "]"
    if not c.startswith("[["):
        if "[" in c[1:]:
            return None
        return "[" + i1 + c[1:-1].replace(",", "," + i1) + close
    body = c[2:-2].replace("],[", "\0")
    if "[" in body or "]" in body:
        return None
    i2 = "\n" + " " * (level + 2)
    body = body.replace(",", "," + i2).replace("\0", i1 + "]," + i1 + "[" + i2)
    return "[" + i1 + "[" + i2 + body + i1 + "]" + close


def _encode(o: Any, level: int, out: list[str]) -> None:
    """Append the JSON of ``o`` to ``out`` exactly as ``json.dumps(clean(o), indent=1)`` would
    write it at nesting ``level``, with a fast path for the long lists of floats (traces)."""
    t = type(o)
    if t is float:
        s = float.__repr__(o)
        out.append("null" if s in _NON_FINITE else s)
    elif t is str:
        out.append(json.encoder.encode_basestring_ascii(o))
    elif o is None or t is bool:
        out.append(_ATOMS[o])
    elif t is int:
        out.append(int.__repr__(o))
    elif t is list:
        if not o:
            out.append("[]")
            return
        inner = "\n" + " " * (level + 1)
        if type(o[0]) in _NUMERIC:
            text = _numeric_array(o, level)
            if text is not None:
                out.append(text)
                return
        out.append("[" + inner)
        first = True
        for v in o:
            if not first:
                out.append("," + inner)
            first = False
            _encode(v, level + 1, out)
        out.append("\n" + " " * level + "]")
    elif t is dict:
        if not o:
            out.append("{}")
            return
        inner = "\n" + " " * (level + 1)
        out.append("{" + inner)
        first = True
        for k, v in o.items():
            if type(k) is not str:
                raise _Unusual
            if not first:
                out.append("," + inner)
            first = False
            out.append(json.encoder.encode_basestring_ascii(k) + ": ")
            _encode(v, level + 1, out)
        out.append("\n" + " " * level + "}")
    elif isinstance(o, float):          # numpy.float64 and other float subclasses
        _encode(float(o), level, out)
    elif isinstance(o, int) and not isinstance(o, bool):
        out.append(int.__repr__(o))
    else:
        raise _Unusual


def dumps(doc: dict[str, Any]) -> str:
    """The JSON document as text (indent 1; NaN and infinities written as null)."""
    out: list[str] = []
    try:
        _encode(doc, 0, out)
    except _Unusual:
        return _dumps_json(doc)
    return "".join(out) + "\n"


def _dumps_json(doc: dict[str, Any]) -> str:
    """:func:`dumps` by the standard library, for documents with unusual types."""
    def clean(o):
        if isinstance(o, float) and not math.isfinite(o):
            return None
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items()}
        if isinstance(o, list):
            return [clean(v) for v in o]
        return o

    return json.dumps(clean(doc), indent=1, allow_nan=False) + "\n"


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-") or "model"


def atomic_write(path: Path, text: str) -> None:
    """Write a file so that it is either complete or not there: a temporary file, then rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _trace_csv(resp) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    n = resp.x.shape[1]
    head = ["t"] + [f"{lab} ({u})" if u else lab
                    for lab, u in zip(resp.state_labels, resp.state_units)]
    if resp.u is not None:
        head += [f"u{i + 1}" for i in range(resp.u.shape[1])]
    w.writerow(head)
    for k in range(len(resp.t)):
        row = [repr(float(resp.t[k]))] + [repr(float(v)) for v in resp.x[k, :n]]
        if resp.u is not None:
            row += [repr(float(v)) for v in resp.u[k]]
        w.writerow(row)
    return buf.getvalue()


def run_stem(run: Run) -> str:
    return slug(run.model.name) + (f"-set{run.pole_set}" if len(run.model.pole_sets) > 1 else "")


def write_outputs(runs: Sequence[Run], outdir: str | Path, source: str | None = None,
                  plots: bool | None = None) -> list[Path]:
    """Write the report (text and JSON), the traces (CSV) and, for models with plotter output
    on (INTER 15), the RUN1/RUN2 plots (text and HTML) into ``outdir``.  Every file is written
    atomically.  Returns the paths written."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []

    def put(name: str, text: str) -> None:
        p = out / name
        atomic_write(p, text)
        written.append(p)

    put("thesis1-report.txt", text_report(runs, plots=False))
    put("thesis1-results.json", dumps(json_document(runs, source)))
    for r in runs:
        stem = run_stem(r)
        for stage in ("RUN1", "RUN2"):
            if stage in r:
                put(f"{stem}-{stage.lower()}.csv", _trace_csv(r[stage]))
        if (r.model.plotter_output if plots is None else plots):
            from .present.plots import response_figure, response_html

            for stage in ("RUN1", "RUN2"):
                if stage in r:
                    title = f"{stage} — model {r.label}"
                    put(f"{stem}-{stage.lower()}.txt",
                        response_figure(r[stage], width=120, height=36, title=title) + "\n")
                    put(f"{stem}-{stage.lower()}.html",
                        response_html(r[stage], width=120, height=36, title=title))
    return written
