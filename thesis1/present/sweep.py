"""A bearing sweep (:class:`thesis1.analysis.sweep.Sweep`) as text, as a figure, as JSON data.

* :func:`sweep_table` — one line per value: the parameter, then Re λ, Im λ and ζ of each branch;
* :func:`sweep_figure` — two plotext panels: Re λ against the parameter, and the s-plane track;
* :func:`sweep_json` — the plain data of the JSON document (numpy arrays, which the JSON writer
  takes as they are; NaN, as ζ of λ = 0, is written as null).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .format import printable

__all__ = ["sweep_table", "sweep_figure", "sweep_json", "interrupted_line"]


def interrupted_line(result) -> str:
    """What an interrupted sweep says it holds: "sweep interrupted: k of N values computed"."""
    return f"sweep interrupted: {result.completed} of {result.requested} values computed"


def sweep_table(result) -> str:
    """One line per value: the parameter, then Re, Im and ζ of each branch."""
    n = result.eigenvalues.shape[1] if result.eigenvalues.ndim == 2 else 0
    unit = f" ({result.unit})" if result.unit not in ("-", "") else ""
    head = [f"Model {printable(result.model)}: open-loop eigenvalues against "
            f"{result.param}{unit}"]
    cols = [f"{result.param:>14}"] + [f"{'Re λ' + str(i + 1):>13}{'Im λ' + str(i + 1):>13}"
                                      f"{'ζ' + str(i + 1):>9}" for i in range(n)]
    head.append(" ".join(cols))
    row = "{:>14.6g} " + " ".join(["{:>13.6f}{:>13.6f}{:>9.5f}"] * n)
    lam, zeta = result.eigenvalues, result.zeta
    cells = np.empty((len(result.values), 1 + 3 * n))
    cells[:, 0] = result.values
    cells[:, 1::3], cells[:, 2::3], cells[:, 3::3] = lam.real, lam.imag, zeta
    head += [row.format(*r) for r in cells.tolist()]
    if result.interrupted:
        head.append(f"(interrupted: {result.completed} of {result.requested} values computed)")
    return "\n".join(head) + "\n"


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
        top = fig.subplot(1, 1)
        for i in range(n):
            top.plot(x, lam[:, i].real.tolist(), label=f"λ{i + 1}",
                     color=COLORS[i % len(COLORS)], marker="braille")
        if log:
            top.xscale("log")
        top.title(f"Model {printable(result.model)}: Re λ against {result.param}")
        top.xlabel(f"{result.param} ({result.unit})")
        top.ylabel("Re λ (1/s)")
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
