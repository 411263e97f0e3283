"""A comparison of the methods (:class:`thesis1.analysis.compare.Comparison`) as text and JSON.

* :func:`comparison_text` — the aligned table, the best value of each column marked ``*``, then
  each method's K, the notes and the methods that do not apply (``thesis1 compare`` and the
  app's comparison view);
* :func:`comparison_json` — one comparison as JSON data; :func:`compare_document` the document
  of ``thesis1 compare --format json`` (NaN and infinities as null);
* :func:`speeds_text` and :func:`speeds_document` — the observer speeds of
  ``thesis1 compare --observer-speeds`` (:func:`thesis1.analysis.measures.observer_speeds`).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..analysis.compare import COLUMNS
from ..numbers import pole_text
from ..poles import complex_pair
from .findings import finding_line, findings_json, stopped_json
from .format import format_number, printable
from .stage_json import as_lists
from .results import to_json

__all__ = ["comparison_text", "comparison_json", "compare_document"]


def comparison_text(c) -> str:
    """An aligned table, the best value of each column marked ``*``, then K and the notes."""
    head = [f"Model {printable(c.model)}, pole set {c.pole_set}: desired poles "
            f"{pole_text(c.poles)}"]
    if not c.rows:
        head.append("  no method applies")
    else:
        header = ["method"] + list(COLUMNS.values())
        table = [header]
        for r in c.rows:
            cells = [r.label]
            for col in COLUMNS:
                spec = ".2e" if col in ("max_pole_error", "kappa_V") else ".6g"
                cells.append(format_number(getattr(r, col), spec)
                             + (" *" if c.is_best(r, col) else "  "))
            table.append(cells)
        widths = [max(len(row[i]) for row in table) for i in range(len(header))]
        for k, row in enumerate(table):
            line = "  " + row[0].ljust(widths[0]) + "".join(
                "  " + cell.rjust(w) for cell, w in zip(row[1:], widths[1:]))
            head.append(line.rstrip())
            if k == 0:
                head.append("  " + "-" * (sum(widths) + 2 * (len(widths) - 1)))
        head.append("  * best of the column (among methods within 10 % of the poles, with a "
                    "stable loop whose RUN2 did not overflow).")
        head.append("  settling: the latest of the states' own settling times, each state "
                    "within 2 % of its own peak for good (RUN2; no unit outweighs another)")
        flagged = [r for r in c.rows if r.overflowed]
        if flagged:
            head.append("  RUN2 overflowed (never starred): "
                        + ", ".join(r.label for r in flagged))
        partial = [r for r in c.rows if r.placed_poles]
        for r in partial:
            head.append(f"  {r.label}: places p = {len(r.placed_poles)} poles, "
                        f"{pole_text(r.placed_poles)} (the slowest of the set; §2.2)")
        head.append("")
        head.append("  K (u = K x + v):")
        name_w = max(len(r.label) for r in c.rows)
        for r in c.rows:
            for i, krow in enumerate(np.atleast_2d(r.K)):
                label = r.label if i == 0 else ""
                head.append(f"    {label:<{name_w}}  [" + "  ".join(
                    f"{v:>12.6g}" for v in krow) + "]")
        notes = [(r.label, n) for r in c.rows for n in r.notes]
        if notes:
            head.append("")
            head.append("  notes:")
            head += [f"    {m}: {finding_line(n)}" for m, n in notes]
    if c.skipped:
        head.append("")
        head.append("  not applicable:")
        head += [f"    {m}: {finding_line(why)}" for m, why in c.skipped.items()]
    return "\n".join(head) + "\n"


def _finite(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def comparison_json(c) -> dict[str, Any]:
    """One comparison as plain JSON data (non-finite numbers as None)."""
    rows = [{"method": r.method, "desired_form": r.desired_form, "K": as_lists(r.K),
             **{col: _finite(getattr(r, col)) for col in COLUMNS}, "notes": findings_json(r.notes),
             "overflowed": r.overflowed, "stable": r.stable,
             "settling_per_state": [_finite(v) for v in r.settling_per_state],
             **({"placed_poles": [complex_pair(z) for z in r.placed_poles]}
                if r.placed_poles else {})}
            for r in c.rows]
    return {"model": c.model, "pole_set": c.pole_set,
            "poles": [complex_pair(p) for p in c.poles],
            "columns": dict(COLUMNS), "rows": rows, "best": c.best,
            "skipped": {k: stopped_json(v) for k, v in c.skipped.items()}}


def compare_document(comparisons: Sequence, source: str | None = None) -> dict[str, Any]:
    """The document of ``thesis1 compare --format json``: the file, the methods (name → what
    it is), one entry per comparison."""
    from ..placement import DESCRIPTIONS

    return {"source": source, "methods": dict(DESCRIPTIONS),
            "comparisons": [comparison_json(c) for c in comparisons]}


def speeds_text(c) -> str:
    """An observer-speed comparison (:class:`thesis1.analysis.measures.SpeedComparison`) as a
    table, then each row's notes and the speeds not run."""
    num = format_number
    lines = [f" MODEL {printable(c.model)} (pole set {c.pole_set}): controller poles "
             f"{pole_text(c.poles)}",
             f" {'speed':>8} {'‖L‖':>11} {'noise DC':>11} {'noise H2':>11} "
             f"{'estimate ts':>12} {'response ts':>12} {'peak |u|':>11}  status"]
    for r in c.rows:
        lines.append(f" {r.label:>8} {num(r.norm_L):>11} {num(r.noise_dc):>11} "
                     f"{num(r.noise_h2):>11} {num(r.estimate_settling):>12} "
                     f"{num(r.response_settling):>12} {num(r.u_peak):>11}  {r.status}")
    lines.append(" speed none: state feedback with x measured; ts in s (2 %), estimate "
                 "from x̂(0) = 0")
    for r in c.rows:
        for note in r.notes:
            lines.append(f"   {r.label}: {finding_line(note)}")
    for s, why in c.skipped.items():
        lines.append(f"   speed {s:g}: not run — {finding_line(why)}")
    return "\n".join(lines) + "\n"


def speeds_document(comparisons: Sequence[Any], source: str | None = None) -> dict[str, Any]:
    """The JSON document of ``thesis1 compare --observer-speeds … --format json``."""
    from .. import __version__

    return {"thesis1": __version__, "file": source,
            "observer_speeds": [to_json(c) for c in comparisons]}
