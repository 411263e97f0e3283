"""A bearing sweep (:class:`thesis1.analysis.sweep.Sweep`) as text, as a figure, as JSON data.

* :func:`sweep_table` — one line per value: the parameter, then Re λ, Im λ and ζ of each branch;
* :func:`sweep_figure` — two plotext panels: Re λ against the parameter, and the s-plane track;
* :func:`sweep_json` — the plain data of the JSON document (numpy arrays, which the JSON writer
  takes as they are; NaN, as ζ of λ = 0, is written as null);
* :func:`closed_loop_table`, :func:`closed_loop_figure`, :func:`closed_loop_json` — the same for
  ``--closed-loop`` (:class:`thesis1.analysis.sweep.ClosedLoopSweep`: the nominal K held while
  the parameter drifts), the open loop beside it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..findings import Stopped
from .findings import finding_json, finding_line, stopped_json
from .format import printable

__all__ = ["sweep_table", "sweep_figure", "sweep_json", "interrupted_line", "closed_loop_lines",
           "closed_loop_table", "closed_loop_figure", "closed_loop_json"]


def interrupted_line(result) -> str:
    """What an interrupted sweep says it holds: "sweep interrupted: k of N values computed"."""
    return f"sweep interrupted: {result.completed} of {result.requested} values computed"


def _branch_blocks(n: int, width: int | None, lead: int) -> list[range]:
    """The branches (36 columns each: Re, Im, ζ) in blocks that fit ``width`` after ``lead``
    columns (all in one when ``width`` is None)."""
    per = n if width is None else max(1, (width - lead) // 36)
    return [range(i, min(n, i + per)) for i in range(0, n, per)] or [range(0)]


def sweep_table(result, width: int | None = None) -> str:
    """One line per value: the parameter, then Re, Im and ζ of each branch — within
    ``width`` columns in blocks of branches, each block under its own header."""
    n = result.eigenvalues.shape[1] if result.eigenvalues.ndim == 2 else 0
    unit = f" ({result.unit})" if result.unit not in ("-", "") else ""
    head = [f"Model {printable(result.model)}: open-loop eigenvalues against "
            f"{result.param}{unit}"]
    lam, zeta = result.eigenvalues, result.zeta
    cells = np.empty((len(result.values), 1 + 3 * n))
    cells[:, 0] = result.values
    cells[:, 1::3], cells[:, 2::3], cells[:, 3::3] = lam.real, lam.imag, zeta
    for block in _branch_blocks(n, width, 15):
        cols = [f"{result.param:>14}"] + [f"{'Re λ' + str(i + 1):>13}{'Im λ' + str(i + 1):>13}"
                                          f"{'ζ' + str(i + 1):>9}" for i in block]
        head.append(" ".join(cols))
        row = "{:>14.6g} " + " ".join(["{:>13.6f}{:>13.6f}{:>9.5f}"] * len(block))
        keep = [0] + [1 + 3 * i + k for i in block for k in range(3)]
        head += [row.format(*r) for r in cells[:, keep].tolist()]
    if result.interrupted:
        head.append(f"(interrupted: {result.completed} of {result.requested} values computed)")
    return "\n".join(head) + "\n"


def _draw_re_lambda(panel, x: list, lam: np.ndarray, log: bool, title: str, xlabel: str) -> None:
    """One plotext panel of Re λ of each branch (columns of ``lam``) against the values ``x``."""
    from .plots import COLORS

    for i in range(lam.shape[1] if len(x) else 0):
        panel.plot(x, lam[:, i].real.tolist(), label=f"λ{i + 1}",
                   color=COLORS[i % len(COLORS)], marker="braille")
    if log:
        panel.xscale("log")
    panel.title(title)
    panel.xlabel(xlabel)
    panel.ylabel("Re λ (1/s)")


def sweep_figure(result, width: int = 100, height: int = 36, log: bool = False) -> str:
    """Two plotext panels as text: Re λ against the parameter, and the s-plane track.

    Long sweeps are drawn from at most 4 × ``width`` evenly spaced values (the table and the
    JSON keep them all)."""
    from .plots import COLORS, figure_text, uncolorize

    stride = max(1, -(-result.completed // (4 * width)))
    lam = result.eigenvalues[::stride]
    x = result.values[::stride].tolist()
    n = lam.shape[1] if len(x) else 0

    def draw(fig) -> None:
        fig.subplots(2, 1)
        _draw_re_lambda(fig.subplot(1, 1), x, lam, log,
                        f"Model {printable(result.model)}: Re λ against {result.param}",
                        f"{result.param} ({result.unit})")
        track = fig.subplot(2, 1)
        for i in range(n):
            track.plot(lam[:, i].real.tolist(), lam[:, i].imag.tolist(), label=f"λ{i + 1}",
                       color=COLORS[i % len(COLORS)], marker="braille")
        track.title("s-plane track")
        track.xlabel("Re λ (1/s)")
        track.ylabel("Im λ (rad/s)")

    return uncolorize(figure_text(draw, width, height))


def sweep_json(result) -> dict[str, Any]:
    """The sweep as JSON data: values (k,), eigenvalues (k, n, 2) as [re, im], ζ (k, n).

    The arrays are C-contiguous float64 numpy arrays; ζ is NaN (null) for λ = 0."""
    lam = result.eigenvalues
    return {"model": result.model, "param": result.param, "unit": result.unit,
            "requested": result.requested, "completed": result.completed,
            "interrupted": result.interrupted,
            "values": np.ascontiguousarray(result.values, dtype=float),
            "eigenvalues": np.ascontiguousarray(np.stack([lam.real, lam.imag], axis=-1),
                                                dtype=float),
            "zeta": np.ascontiguousarray(result.zeta, dtype=float)}


# -- the nominal K against drift (analysis.sweep.ClosedLoopSweep) -----------------------------

def closed_loop_lines(result) -> list[str]:
    """What the closed-loop sweep found, in sentences: K, the stable range, its ends."""
    ol = result.open_loop
    unit = "" if ol.unit in ("-", "") else f" {ol.unit}"
    K = "; ".join("[" + ", ".join(f"{v:.6g}" for v in row) + "]" for row in result.gain)
    out = [f"Model {printable(ol.model)}: K (f = K x, N/m and N s/m; {result.method}, pole set "
           f"{result.pole_set}) designed at {ol.param} = {result.nominal:.6g}{unit} and held: "
           f"K = {K}"]
    if result.design_error:
        out.append(f"WARNING: the nominal design itself failed COE: "
                   f"{printable(finding_line(result.design_error))}")
    if result.stable_range is None:
        out.append(f"the loop is unstable at every value swept ({ol.values.min():.6g} to "
                   f"{ol.values.max():.6g}{unit})")
    else:
        lo, hi = result.stable_range
        below, above = result.first_unstable
        ends = []
        ends.append(f"unstable from {below:.6g}{unit} down" if below is not None
                    else "stable to the lowest value swept")
        ends.append(f"unstable from {above:.6g}{unit} up" if above is not None
                    else "stable to the highest value swept")
        out.append(f"stable range of {ol.param}: {lo:.6g} to {hi:.6g}{unit} "
                   f"({'; '.join(ends)}; ends bisected between grid values)")
    return out


def closed_loop_table(result, width: int | None = None) -> str:
    """The sentences of :func:`closed_loop_lines`, then one line per value: the parameter, the
    loop's stability, and Re, Im and ζ of each closed-loop eigenvalue of A(p) + B K — within
    ``width`` columns in blocks of eigenvalues, each block under its own header."""
    ol = result.open_loop
    n = result.eigenvalues.shape[1] if result.eigenvalues.ndim == 2 else 0
    unit = f" ({ol.unit})" if ol.unit not in ("-", "") else ""
    head = closed_loop_lines(result)
    head.append(f"closed-loop eigenvalues of A + B K against {ol.param}{unit}")
    lam, zeta = result.eigenvalues, result.zeta
    for block in _branch_blocks(n, width, 22):
        cols = [f"{ol.param:>14}", "stable"] + [f"{'Re λ' + str(i + 1):>13}"
                                                f"{'Im λ' + str(i + 1):>13}{'ζ' + str(i + 1):>9}"
                                                for i in block]
        head.append(" ".join(cols))
        for v, s, row, z in zip(result.values.tolist(), result.stable.tolist(), lam, zeta):
            cells = " ".join(f"{row[i].real:>13.6f}{row[i].imag:>13.6f}{z[i]:>9.5f}"
                             for i in block)
            head.append(f"{v:>14.6g} {'yes' if s else 'NO':>6} {cells}")
    if ol.interrupted:
        head.append(f"(interrupted: {ol.completed} of {ol.requested} values computed)")
    return "\n".join(head) + "\n"


def closed_loop_figure(result, width: int = 100, height: int = 24, log: bool = False) -> str:
    """Two plotext panels side by side: Re λ of the closed loop A(p) + B K against the
    parameter, and Re λ of the open loop A(p) beside it."""
    from .plots import figure_text, uncolorize

    ol = result.open_loop
    stride = max(1, -(-ol.completed // (2 * width)))
    x = ol.values[::stride].tolist()
    panels = (("closed loop A + B K", result.eigenvalues[::stride]),
              ("open loop A", ol.eigenvalues[::stride]))

    def draw(fig) -> None:
        fig.subplots(1, 2)
        for col, (title, lam) in enumerate(panels, start=1):
            panel = fig.subplot(1, col)
            panel.theme("clear")
            _draw_re_lambda(panel, x, lam, log, f"Re λ, {title}", f"{ol.param} ({ol.unit})")

    return uncolorize(figure_text(draw, width, height))


def closed_loop_json(result) -> dict[str, Any]:
    """The open loop's :func:`sweep_json` and: ``gain`` (m × n, physical units),
    ``closed_loop_eigenvalues`` ([point][eigenvalue] as [re, im]), ``closed_loop_zeta``,
    ``closed_loop_stable`` ([point] bool), ``stable_range`` ([lo, hi] or null),
    ``first_unstable`` ([below, above], null where stable to the end), ``nominal``."""
    d = sweep_json(result.open_loop)
    lam = result.eigenvalues
    d.update({"gain": np.ascontiguousarray(result.gain, dtype=float),
              "method": result.method, "pole_set": result.pole_set,
              "nominal": result.nominal,
              "closed_loop_eigenvalues": np.ascontiguousarray(
                  np.stack([lam.real, lam.imag], axis=-1), dtype=float),
              "closed_loop_zeta": np.ascontiguousarray(result.zeta, dtype=float),
              "closed_loop_stable": [bool(s) for s in result.stable],
              "stable_range": None if result.stable_range is None
              else [float(result.stable_range[0]), float(result.stable_range[1])],
              "first_unstable": [None if v is None else float(v)
                                 for v in result.first_unstable],
              "design_error": None if result.design_error is None
              else stopped_json(result.design_error) if isinstance(result.design_error, Stopped)
              else finding_json(result.design_error)})
    return d
