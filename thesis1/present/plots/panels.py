"""The panels of a RUN1/RUN2 response — which traces share axes, their colours, legend, scale —
and :func:`draw_panel`, which draws one panel on a plotext figure (:func:`.figure.new_figure`;
any object with plotext's drawing methods).

THESIS1's GRAPH drew each state on its own axes; thesis1 draws one panel per kind of state —
displacements (m), velocities (m/s) and, for RUN2, the control effort (N) — one colour (and,
in plain text, one marker) per state.  Each panel is scaled to an SI prefix (µm, mm/s, kN) or a
power of ten, with at least two y ticks on a 1-2-5 grid (:func:`.ticks.axis_ticks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .ticks import axis_ticks, nice_ticks, scaled_unit
from .windows import clamp_window, visible_samples

__all__ = ["panels", "draw_panel", "thin_indices", "legend_entries", "panel_traces",
           "panel_scale", "panel_label", "plot_rows", "COLORS", "MONO_MARKERS",
           "LEGEND_SAMPLE"]

COLORS = ("red", "blue", "green", "orange", "magenta", "cyan", "yellow", "white")
#: Plain text has no colour: trace k of a panel is drawn with marker k.
MONO_MARKERS = ("braille", "•", "+", "x", "o", "*", "#", "%")
#: What each marker looks like in a legend.
LEGEND_SAMPLE = {"braille": "⠤⠤", "•": "••", "+": "++", "x": "xx", "o": "oo", "*": "**",
                 "#": "##", "%": "%%"}


def panels(response) -> list[str]:
    """The panels of a response: which groups of traces share axes."""
    units = set(response.state_units)
    out = ["displacement", "velocity"] if units == {"m", "m/s"} else ["states"]
    if response.u is not None:
        out.append("effort")
    if response.y is not None:
        out.append("output")
    if getattr(response, "estimation_error", None) is not None:     # RUN2 with an observer
        out.append("estimation error")
    return out


def thin_indices(values: np.ndarray, buckets: int) -> np.ndarray:
    """Which samples a plot ``buckets`` columns wide needs: in each column the smallest and the
    largest of every series (``values`` is samples × series), and the two ends.  A plot of
    5001 samples then draws as fast as one of a few hundred and still shows every peak."""
    values = np.asarray(values, dtype=float).reshape(len(values), -1)
    count = len(values)
    if count <= 4 * buckets:
        return np.arange(count)
    size = count // buckets
    body = values[: size * buckets].reshape(buckets, size, -1)
    offsets = (np.arange(buckets) * size)[:, None]
    keep = np.concatenate([(offsets + body.argmin(axis=1)).ravel(),
                           (offsets + body.argmax(axis=1)).ravel(),
                           np.arange(size * buckets, count), [0, count - 1]])
    return np.unique(keep)


@dataclass(frozen=True)
class _Trace:
    label: str
    values: np.ndarray
    color: str


def panel_traces(response, panel: str, states: Sequence[int] | None = None
                 ) -> tuple[list[_Trace], str, str]:
    """The traces of a panel, the quantity and the (unscaled) unit of its axis."""
    if panel == "effort":
        units = set(response.input_units or ("",))
        return ([_Trace(f"u{i + 1}", response.u[:, i], COLORS[i % len(COLORS)])
                 for i in range(response.u.shape[1])], "control effort",
                units.pop() if len(units) == 1 else "")
    if panel == "output":
        return ([_Trace(f"y{i + 1}", response.y[:, i], COLORS[i % len(COLORS)])
                 for i in range(response.y.shape[1])], "output", "")
    if panel == "estimation error":                  # e = x − x̂ of RUN2 with an observer
        e = response.estimation_error
        keep = [i for i in range(e.shape[1]) if states is None or i in states]
        units = {response.state_units[i] for i in keep}
        return ([_Trace(f"e({response.state_labels[i]})", e[:, i], COLORS[i % len(COLORS)])
                 for i in keep], "estimation error x − x̂",
                units.pop() if len(units) == 1 else "")
    wanted = {"displacement": "m", "velocity": "m/s"}.get(panel)
    rows = [_Trace(lab, response.x[:, i], COLORS[i % len(COLORS)]) for i, (lab, u) in
            enumerate(zip(response.state_labels, response.state_units))
            if (wanted is None or u == wanted) and (states is None or i in states)]
    units = {u for i, u in enumerate(response.state_units)
             if (wanted is None or u == wanted) and (states is None or i in states)}
    return rows, panel if wanted else "states", units.pop() if len(units) == 1 else ""


def legend_entries(response, panel: str, mono: bool = False,
                   states: Sequence[int] | None = None) -> list[tuple[str, str, str]]:
    """(label, colour, sample) of each trace of a panel, as the legend line shows it."""
    rows, _, _ = panel_traces(response, panel, states)
    out = [(tr.label, tr.color, LEGEND_SAMPLE[MONO_MARKERS[k % len(MONO_MARKERS)]]
            if mono else "━━") for k, tr in enumerate(rows)]
    if panel == "output" and response.reference is not None:
        out.append(("reference", "gray", "──"))
    return out


def panel_scale(response, rows: list[_Trace], window, unit: str) -> tuple[float, str]:
    """(factor, unit label) of a panel's axis: :func:`scaled_unit` of the largest value of
    ``rows`` inside ``window``."""
    idx = visible_samples(response, window)
    peak = 0.0
    for tr in rows:
        v = np.asarray(tr.values, dtype=float)[idx]
        v = v[np.isfinite(v)]
        if len(v):
            peak = max(peak, float(np.max(np.abs(v))))
    return scaled_unit(unit, peak)


def panel_label(response, panel: str, window: tuple[float, float] | None = None,
                states: Sequence[int] | None = None) -> str:
    """The axis label of a panel, as :func:`draw_panel` returns it (``displacement (µm)``),
    without drawing."""
    window = clamp_window(response, window)
    rows, quantity, unit = panel_traces(response, panel, states)
    _, label = panel_scale(response, rows, window, unit)
    return f"{quantity} ({label})" if label else quantity


def plot_rows(height: int, xlabel: bool, title: bool = False) -> int:
    """The rows of plotext's plotting area in a figure ``height`` rows tall: less its frame
    (2), the x tick labels (1), the x label and the title when shown."""
    return max(1, height - 3 - int(xlabel) - int(title))


def draw_panel(plt, response, panel: str, title: str | None = None,
               width: int | None = None, height: int | None = None,
               window: tuple[float, float] | None = None, mono: bool = False,
               states: Sequence[int] | None = None, xlabel: bool = True) -> str:
    """Draw one panel of a response on a plotext figure ``plt`` (``width`` × ``height``, as
    made by :func:`~thesis1.present.plots.figure.new_figure`) and return its axis label
    (``displacement (µm)``).

    Only the samples inside ``window`` (default :func:`~.windows.default_window`) are drawn,
    thinned to the smallest and largest of each trace per column of ``width``
    (:func:`thin_indices`).  No plotext legend: the caller shows :func:`legend_entries` beside
    the canvas.  ``mono`` draws trace k with marker k (:data:`MONO_MARKERS`) for text without
    colour; ``states`` keeps only those state indices (one direction of the rotor).  The y
    axis has at least two ticks whenever it has two rows.
    """
    window = clamp_window(response, window)
    rows, quantity, unit = panel_traces(response, panel, states)
    factor, label = panel_scale(response, rows, window, unit)
    idx = visible_samples(response, window)
    if width and rows and len(idx):
        idx = idx[thin_indices(np.column_stack([np.asarray(tr.values)[idx] for tr in rows]),
                               max(60, width))]
    tt = np.asarray(response.t, dtype=float)[idx].tolist()
    lo, hi = math.inf, -math.inf
    for k, tr in enumerate(rows):
        v = np.asarray(tr.values, dtype=float)[idx] * factor
        finite = v[np.isfinite(v)]
        if len(finite):
            lo, hi = min(lo, float(finite.min())), max(hi, float(finite.max()))
        plt.plot(tt, v.tolist(), color=tr.color,
                 marker=MONO_MARKERS[k % len(MONO_MARKERS)] if mono else "braille")
    if panel == "output" and response.reference is not None:
        for r in np.atleast_1d(np.asarray(response.reference, dtype=float)) * factor:
            plt.hline(float(r), "gray")
            lo, hi = min(lo, float(r)), max(hi, float(r))
    if not math.isfinite(lo):
        lo, hi = -1.0, 1.0
    if hi - lo <= 1e-12 * max(1.0, abs(hi)):
        pad = max(abs(hi) * 0.1, 1.0 if hi == 0 else 0.0)
        lo, hi = lo - pad, hi + pad
    pad = 0.04 * (hi - lo)
    lo, hi = lo - pad, hi + pad
    if lo < 0 < hi:
        plt.hline(0.0, "gray")
    rows = plot_rows(height or 16, xlabel, bool(title))
    yt, yl = axis_ticks(lo, hi, max(2, int(rows / 2.5)), rows)
    plt.ylim(lo, hi)
    if yt:
        plt.yticks(yt, yl)
    t0, t1 = window
    if t1 > t0:
        plt.xlim(t0, t1)
        xt, xlab = nice_ticks(t0, t1, max(2, (width or 100) // 12))
        if xt:
            plt.xticks(xt, xlab)
    if xlabel:
        plt.xlabel("time (s)")
    if title:
        plt.title(title)
    return f"{quantity} ({label})" if label else quantity
