"""The figures: RUN1/RUN2 responses and the s-plane, drawn by one set of functions
(:func:`draw_panel`, :func:`draw_splane`) on plotext for what is written — the batch text
report, the files of plotter output and ``thesis1 figures`` (text, HTML) — and on
:class:`thesis1.present.canvas.Canvas` (the same calls, rasterised with numpy) for the app's
live panels, one widget per panel.

THESIS1's GRAPH drew each state on its own axes; thesis1 draws one panel per kind of state —
displacements (m), velocities (m/s) and, for RUN2, the control effort (N) — one colour (and,
in plain text, one marker) per state.  What the plots promise (issue 10, items 1–2):

* **the time window shows what moves**: by default a few times the slowest 2 % settling time
  of the propagated system (:attr:`Response.settling_time`, 4/|σ| as §4.1.1 reads it: EIGEN's
  poles for RUN1, COE's for RUN2), capped at the record, and named in the title
  ("0–12 s of 500 s"); the whole record stays in the JSON, the CSV and the tables;
* **the legend never covers data**: it is a line of its own above the canvas;
* **axes carry units and readable ticks**: each panel is scaled to an SI prefix (µm, mm/s, kN)
  or, without a unit, to a power of ten (×10⁻³), ticks on a 1-2-5 grid;
* **the s-plane** (the thesis's Fig. 4.1.1): open-loop eigenvalues ``x``, desired poles ``o``,
  achieved closed-loop poles ``+`` (``⊕`` where an achieved pole sits on its desired one),
  with a second, zoomed plane when the desired poles would crowd into a corner of the first.

Nothing here computes a result: the window, the scale and the ticks are layout.
plotext must stay below 6: its 6.x releases dropped ``build`` and ``plot_size``.
"""

from __future__ import annotations

import html
import math
import re
import threading
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

__all__ = ["panels", "draw_panel", "thin_indices", "response_figure", "response_ansi",
           "response_html", "splane_ansi", "drawn_text",
           "default_window", "window_text", "legend_entries", "scaled_unit", "nice_ticks",
           "axis_ticks", "clamp_window", "panel_traces", "panel_scale", "visible_samples",
           "splane_figure", "splane_html", "draw_splane", "splane_boxes", "pole_groups",
           "PoleGroup", "ansi_to_html", "COLORS", "MONO_MARKERS", "WINDOW_SETTLING_TIMES",
           "PANEL_HEIGHT"]

COLORS = ("red", "blue", "green", "orange", "magenta", "cyan", "yellow", "white")
#: Plain text has no colour: trace k of a panel is drawn with marker k.
MONO_MARKERS = ("braille", "•", "+", "x", "o", "*", "#", "%")
#: What each marker looks like in a legend.
_LEGEND_SAMPLE = {"braille": "⠤⠤", "•": "••", "+": "++", "x": "xx", "o": "oo", "*": "**",
                  "#": "##", "%": "%%"}
#: The default window is this many times the slowest settling time (capped at the record).
WINDOW_SETTLING_TIMES = 3.0
#: Rows of one batch panel (the canvas, its frame and tick labels), enough to read a decay.
PANEL_HEIGHT = 16


# -- numbers for axes -----------------------------------------------------------------------

_NICE = (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def nice_up(x: float) -> float:
    """The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k that is ≥ ``x`` (> 0)."""
    k = math.floor(math.log10(x))
    for m in _NICE:
        v = m * 10.0 ** k
        if v >= x * (1 - 1e-12):
            return float(f"{v:.12g}")
    return 10.0 ** (k + 1)                                 # pragma: no cover


def _step(span: float, count: int) -> float:
    """A 1-2-5 step giving at most about ``count`` intervals over ``span``."""
    raw = span / max(1, count)
    k = math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0 ** k >= raw * (1 - 1e-12):
            return m * 10.0 ** k
    return 10.0 ** (k + 1)                                 # pragma: no cover


def nice_ticks(lo: float, hi: float, count: int) -> tuple[list[float], list[str]]:
    """Ticks on a 1-2-5 grid within [lo, hi] (about ``count`` of them) and their labels,
    written with just the decimals the step needs (``0.5``, ``1``, ``-20``)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return [], []
    step = _step(hi - lo, count)
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    decimals = max(0, -math.floor(math.log10(step) + 1e-12))
    ticks, labels = [], []
    for i in range(first, last + 1):
        v = i * step
        ticks.append(v)
        text = f"{v:.{decimals}f}"
        labels.append("0" if float(text) == 0 else text)
    return ticks, labels


def axis_ticks(lo: float, hi: float, count: int, room: int) -> tuple[list[float], list[str]]:
    """:func:`nice_ticks` for an axis ``room`` characters long: about ``count`` of them, but at
    least two when the axis has room for them (a 1-2-5 step can leave only 0 on a symmetric
    axis: the s-plane's ±158 rad/s with 3 asked for gets a step of 200)."""
    ticks, labels = nice_ticks(lo, hi, count)
    while len(ticks) < 2 and count < room:
        count = min(room, 2 * count)
        ticks, labels = nice_ticks(lo, hi, count)
    return ticks, labels


_SI_UNITS = {"m", "m/s", "m/s²", "N", "N·m", "Nm", "s", "rad", "rad/s", "kg", "V", "A", "Pa",
             "W", "Hz"}
_PREFIX = {-12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def scaled_unit(unit: str, peak: float) -> tuple[float, str]:
    """(factor, label) that bring a panel whose largest |value| is ``peak`` (with the axis's
    10 % pad) into 1 … 1000: an SI prefix for an SI unit (``m`` at 3e-4 → 1e6, ``µm``), a
    power of ten otherwise or beyond pico … giga (``×10⁻³``, ``×10⁻⁴⁸ m``).  ``label`` is the
    unit as the axis shows it ('' for a bare number)."""
    unit = unit if unit not in ("-", None) else ""
    if not (math.isfinite(peak) and peak > 0):
        return 1.0, unit
    exp = int(math.floor(math.log10(1.1 * peak) / 3.0) * 3)    # 1.1: the axis is padded
    if exp == 0:
        return 1.0, unit
    if unit in _SI_UNITS and exp in _PREFIX:
        return 10.0 ** -exp, _PREFIX[exp] + unit
    power = f"×10{str(exp).translate(_SUPERSCRIPT)}"
    return 10.0 ** -exp, f"{power} {unit}".strip()


# -- the time window ------------------------------------------------------------------------

def default_window(response) -> tuple[float, float]:
    """The time window a response is drawn over by default: from its first sample to
    :data:`WINDOW_SETTLING_TIMES` × its slowest settling time (rounded up to a round number),
    capped at the record.  Without a finite settling time (a pole on or right of the
    imaginary axis), the whole record."""
    t = np.asarray(response.t, dtype=float)
    if not len(t):
        return 0.0, 0.0
    start, end = float(t[0]), float(t[-1])
    settle = getattr(response, "settling_time", None)
    if settle is None or not math.isfinite(settle) or settle <= 0:
        return start, end
    return start, min(end, start + nice_up(WINDOW_SETTLING_TIMES * settle))


def _g(v: float) -> str:
    return f"{v:.3g}" if abs(v) < 1e5 else f"{v:.4g}"


def window_text(response, window: tuple[float, float]) -> str:
    """``0–12 s of 500 s``, or ``0–0.3 s, the whole record``."""
    t = np.asarray(response.t, dtype=float)
    end = float(t[-1]) if len(t) else 0.0
    start = float(t[0]) if len(t) else 0.0
    lo, hi = window
    if lo <= start + 1e-12 * max(1.0, abs(end)) and hi >= end * (1 - 1e-12):
        return f"{_g(start)}–{_g(end)} s, the whole record"
    return f"{_g(lo)}–{_g(hi)} s of {_g(end - start)} s"


def clamp_window(response, window: tuple[float, float] | None) -> tuple[float, float]:
    """``window`` cut to the record (None: :func:`default_window`; a window outside the
    record: the whole record)."""
    t = np.asarray(response.t, dtype=float)
    if window is None or not len(t):
        return default_window(response)
    start, end = float(t[0]), float(t[-1])
    lo, hi = max(start, float(window[0])), min(end, float(window[1]))
    return (start, end) if hi <= lo else (lo, hi)


# -- the traces of a panel ------------------------------------------------------------------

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
    out = [(tr.label, tr.color, _LEGEND_SAMPLE[MONO_MARKERS[k % len(MONO_MARKERS)]]
            if mono else "━━") for k, tr in enumerate(rows)]
    if panel == "output" and response.reference is not None:
        out.append(("reference", "gray", "──"))
    return out


def visible_samples(response, window: tuple[float, float]) -> np.ndarray:
    """The indices of the samples inside ``window`` (its ends included)."""
    t = np.asarray(response.t, dtype=float)
    lo, hi = window
    tol = 1e-9 * max(1.0, abs(hi))
    return np.flatnonzero((t >= lo - tol) & (t <= hi + tol))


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


def draw_panel(plt, response, panel: str, title: str | None = None,
               width: int | None = None, height: int | None = None,
               window: tuple[float, float] | None = None, mono: bool = False,
               states: Sequence[int] | None = None, xlabel: bool = True) -> str:
    """Draw one panel of a response on a plotext-like object (the module or a widget's plt)
    and return its axis label (``displacement (µm)``).

    Only the samples inside ``window`` (default :func:`default_window`) are drawn, thinned
    to the smallest and largest of each trace per column of ``width`` (:func:`thin_indices`).
    No plotext legend: the caller shows :func:`legend_entries` beside the canvas.  ``mono``
    draws trace k with marker k (:data:`MONO_MARKERS`) for text without colour; ``states``
    keeps only those state indices (one direction of the rotor).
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
    rows_avail = (height or 16) - 4
    yt, yl = axis_ticks(lo, hi, max(3, int(rows_avail / 2.5)), max(3, rows_avail // 2))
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


def _reset(plt, width: int, height: int) -> None:
    """plotext's figure cleared, for a plot ``width`` × ``height``."""
    plt.main()              # back to the master figure: clf() clears only the active subplot
    plt.clf()
    plt.theme("clear")
    plt.limitsize(False)    # the size asked for, not the terminal's
    plt.plotsize(width, height)


def _figure_parts(response, width: int, panel_height: int, title: str | None,
                  window: tuple[float, float] | None, mono: bool,
                  states: Sequence[int] | None, names: Sequence[str] | None
                  ) -> list[str]:
    """The lines of a response figure: its title, then per panel a legend line and the
    canvas (ANSI colours unless ``mono``).  Runs under :data:`_PLOTEXT_LOCK`."""
    import plotext as plt

    window = clamp_window(response, window)
    names = list(names or panels(response))
    head = window_text(response, window)
    out = [f" {title}, {head}" if title else f" {head}"]
    for i, name in enumerate(names):
        _reset(plt, width, panel_height)
        label = draw_panel(plt, response, name, width=width, height=panel_height,
                           window=window, mono=mono, states=states,
                           xlabel=i == len(names) - 1)
        out.append(_legend_line(label, legend_entries(response, name, mono, states), mono))
        out.append(plt.build())
        plt.clf()
    return out


def _legend_line(label: str, entries: Iterable[tuple[str, str, str]], mono: bool) -> str:
    parts = []
    for name, color, sample in entries:
        parts.append(f"{sample} {name}" if mono else f"{_ansi(color)}{sample}\x1b[0m {name}")
    return f" {label}:   " + "   ".join(parts)


def _panel_height(response, height: int | None, panel_height: int,
                  names: Sequence[str] | None) -> int:
    """Rows of each panel: ``height`` (the whole figure) shared by the panels, never fewer
    than 12; ``panel_height`` when it is None."""
    if height is None:
        return panel_height
    return max(12, (height - 1) // max(1, len(names or panels(response))) - 1)


def response_figure(response, width: int = 100, height: int | None = None,
                    title: str | None = None, window: tuple[float, float] | None = None,
                    panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                    names: Sequence[str] | None = None) -> str:
    """The response's panels stacked, as plain text (one marker per trace).

    ``height`` (the whole figure, kept for older callers) is shared by the panels but never
    gives one fewer than 12 rows; ``panel_height`` is used when it is None.  ``window`` is
    (start, end) in seconds (default :func:`default_window`); ``states`` and ``names`` pick
    the states and panels drawn.
    """
    rows = _panel_height(response, height, panel_height, names)
    return drawn_text(lambda: _figure_parts(response, width, rows, title, window, True,
                                            states, names), mono=True)


def response_ansi(response, width: int = 100, height: int | None = None,
                  title: str | None = None, window: tuple[float, float] | None = None,
                  panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                  names: Sequence[str] | None = None) -> str:
    """:func:`response_figure` in colour (ANSI codes, one colour per trace)."""
    rows = _panel_height(response, height, panel_height, names)
    return drawn_text(lambda: _figure_parts(response, width, rows, title, window, False,
                                            states, names), mono=False)


#: plotext's module functions share one global figure: one thread at a time (the app writes
#: its outputs from worker threads).
_PLOTEXT_LOCK = threading.RLock()


#: What plotext raises on extreme values (its tick rounding computes 10 ** digits).
_PLOTEXT_FAILURES = (OverflowError, ValueError, ZeroDivisionError, IndexError)


def _not_drawn(e: Exception) -> str:
    return f" (figure not drawn: plotext cannot scale these values: {type(e).__name__}: {e})"


def drawn_text(build: Callable[[], Sequence[str]], mono: bool) -> str:
    """The lines ``build`` draws with plotext's module functions, joined, drawn under
    :data:`_PLOTEXT_LOCK` — without colour codes when ``mono`` — or one line saying the figure
    was not drawn when plotext cannot scale the values (e.g. 1e-300 or 1e99)."""
    with _PLOTEXT_LOCK:
        try:
            text = "\n".join(build())
        except _PLOTEXT_FAILURES as e:
            return _not_drawn(e)
    return _uncolorize(text) if mono else text


def response_html(response, width: int = 100, height: int | None = None,
                  title: str | None = None, window: tuple[float, float] | None = None,
                  panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                  names: Sequence[str] | None = None, caption: str | None = None) -> str:
    """The response's panels as an HTML page, in colour (arguments as
    :func:`response_figure`; ``caption`` is printed under the figure)."""
    return html_page(title or "thesis1", response_ansi(response, width, height, title, window,
                                                       panel_height, states, names), caption)


# -- ANSI text to HTML ----------------------------------------------------------------------

_ANSI = re.compile(r"\x1b\[([0-9;]*)m")
_BASIC = ("#000000", "#cd0000", "#00cd00", "#cdcd00", "#0000ee", "#cd00cd", "#00cdcd",
          "#e5e5e5", "#7f7f7f", "#ff0000", "#00ff00", "#ffff00", "#5c5cff", "#ff00ff",
          "#00ffff", "#ffffff")
_NAMED = {"red": 1, "green": 2, "yellow": 3, "blue": 4, "magenta": 5, "cyan": 6, "white": 7,
          "gray": 8, "orange": 208}


def _ansi(color: str) -> str:
    code = _NAMED.get(color, 7)
    return f"\x1b[38;5;{code}m"


def _xterm(n: int) -> str:
    if n < 16:
        return _BASIC[n]
    if n < 232:
        n -= 16
        steps = (0, 95, 135, 175, 215, 255)
        return "#%02x%02x%02x" % (steps[n // 36], steps[(n // 6) % 6], steps[n % 6])
    g = 8 + 10 * (n - 232)
    return "#%02x%02x%02x" % (g, g, g)


def _uncolorize(text: str) -> str:
    return _ANSI.sub("", text)


def ansi_to_html(text: str) -> str:
    """Text with ANSI colour codes (what plotext builds) as HTML spans (foreground colour and
    bold only; a background is dropped, so a page reads on white)."""
    out: list[str] = []
    color: str | None = None
    bold = False
    pos = 0

    def emit(chunk: str) -> None:
        if not chunk:
            return
        esc = html.escape(chunk)
        style = ";".join(s for s in (f"color:{color}" if color else "",
                                     "font-weight:bold" if bold else "") if s)
        out.append(f'<span style="{style}">{esc}</span>' if style else esc)

    for m in _ANSI.finditer(text):
        emit(text[pos:m.start()])
        pos = m.end()
        codes = [int(c) if c else 0 for c in m.group(1).split(";")]
        i = 0
        while i < len(codes):
            c = codes[i]
            if c == 0:
                color, bold = None, False
            elif c == 1:
                bold = True
            elif c == 22:
                bold = False
            elif c == 39:
                color = None
            elif 30 <= c <= 37:
                color = _BASIC[c - 30]
            elif 90 <= c <= 97:
                color = _BASIC[c - 90 + 8]
            elif c in (38, 48) and i + 1 < len(codes):
                if codes[i + 1] == 5 and i + 2 < len(codes):
                    if c == 38:
                        color = _xterm(codes[i + 2])
                    i += 2
                elif codes[i + 1] == 2 and i + 4 < len(codes):
                    if c == 38:
                        color = "#%02x%02x%02x" % tuple(codes[i + 2:i + 5])
                    i += 4
            i += 1
    emit(text[pos:])
    return "".join(out)


def html_page(title: str, ansi_text: str, caption: str | None = None) -> str:
    """A standalone HTML page holding ``ansi_text`` in a <pre> (its colours kept)."""
    cap = f"<p class=\"caption\">{html.escape(caption)}</p>\n" if caption else ""
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n"
            "<style>body{background:#fff;color:#000;font-family:sans-serif}"
            "pre{font-family:'DejaVu Sans Mono',Menlo,Consolas,monospace;font-size:12px;"
            "line-height:1.15}.caption{font-style:italic}</style></head><body>\n"
            f"<pre>{ansi_to_html(ansi_text)}</pre>\n{cap}</body></html>\n")


# -- the s-plane ----------------------------------------------------------------------------

@dataclass(frozen=True)
class PoleGroup:
    """Points of one kind on the s-plane: a legend label, a marker and a colour."""

    label: str
    points: tuple[complex, ...]
    marker: str
    color: str


#: Markers of the s-plane: a pole is an x, as in any root-locus plot.
OPEN_MARKER, DESIRED_MARKER, ACHIEVED_MARKER, ON_DESIRED_MARKER = "x", "o", "+", "⊕"


def pole_groups(value) -> list[PoleGroup]:
    """The groups of an :class:`~thesis1.poles.SPlane`: open loop ``x``, desired ``o``,
    achieved ``+`` (each may be empty)."""
    return [PoleGroup("open loop", tuple(value.open_loop), OPEN_MARKER, "red"),
            PoleGroup("desired", tuple(value.desired), DESIRED_MARKER, "green"),
            PoleGroup("achieved", tuple(value.achieved), ACHIEVED_MARKER, "blue")]


Box = tuple[float, float, float, float]          # re_lo, re_hi, im_lo, im_hi


def _box(points: Sequence[complex]) -> Box:
    """A box holding ``points`` and the origin (the imaginary axis stays in view)."""
    re = [p.real for p in points if math.isfinite(p.real)] + [0.0]
    im = [abs(p.imag) for p in points if math.isfinite(p.imag)] + [0.0]
    lo, hi = min(re), max(re)
    span = hi - lo
    top = max(im)
    if span == 0:
        span = top or 1.0
    if top == 0:
        top = 0.25 * span
    pad = 0.08 * span
    return lo - pad, hi + pad, -1.12 * top, 1.12 * top


def splane_boxes(groups: Sequence[PoleGroup]) -> list[tuple[str, Box]]:
    """The planes drawn: the whole one, and a zoom on the desired and achieved poles when on
    the whole plane they would fill less than an eighth of its width or height."""
    every = [complex(p) for g in groups for p in g.points]
    full = _box(every)
    out = [("", full)]
    focus = [complex(p) for g in groups if g.marker in (DESIRED_MARKER, ACHIEVED_MARKER)
             for p in g.points]
    if focus and len(focus) < len(every):
        zoom = _box(focus)
        if (zoom[1] - zoom[0]) < (full[1] - full[0]) / 8 or \
                (zoom[3] - zoom[2]) < (full[3] - full[2]) / 8:
            out.append(("near the desired poles", zoom))
    return out


def _inside(p: complex, box: Box) -> bool:
    return box[0] <= p.real <= box[1] and box[2] <= p.imag <= box[3]


def draw_splane(plt, groups: Sequence[PoleGroup], box: Box, width: int, height: int,
                title: str | None = None) -> list[tuple[str, str, str]]:
    """Draw ``groups`` on the s-plane ``box`` (Re s across, Im s up) with the imaginary and
    real axes, and return the legend entries (label, colour, marker) of what was drawn.

    An achieved pole whose desired one falls in the same character cell is drawn once, as
    ``⊕``.
    """
    cols = max(10, width - 10)
    rows = max(4, height - 4)
    cell_re = (box[1] - box[0]) / cols
    cell_im = (box[3] - box[2]) / rows
    desired = [complex(p) for g in groups if g.marker == DESIRED_MARKER for p in g.points
               if _inside(complex(p), box)]
    achieved = [complex(p) for g in groups if g.marker == ACHIEVED_MARKER for p in g.points
                if _inside(complex(p), box)]

    def same_cell(a: complex, b: complex) -> bool:
        return abs(a.real - b.real) < cell_re / 2 and abs(a.imag - b.imag) < cell_im / 2

    on_desired = [a for a in achieved if any(same_cell(a, d) for d in desired)]
    alone = {DESIRED_MARKER: [d for d in desired if not any(same_cell(a, d) for a in achieved)],
             ACHIEVED_MARKER: [a for a in achieved if a not in on_desired]}
    drawn: list[tuple[str, str, str]] = []
    plt.vline(0.0, "gray")
    plt.hline(0.0, "gray")
    for g in groups:
        pts = alone.get(g.marker, [complex(p) for p in g.points if _inside(complex(p), box)])
        if pts:
            plt.scatter([p.real for p in pts], [p.imag for p in pts], marker=g.marker,
                        color=g.color)
            drawn.append((g.label, g.color, g.marker))
    if on_desired:
        plt.scatter([p.real for p in on_desired], [p.imag for p in on_desired],
                    marker=ON_DESIRED_MARKER, color="blue")
        drawn.append(("achieved on desired", "blue", ON_DESIRED_MARKER))
    plt.xlim(box[0], box[1])
    plt.ylim(box[2], box[3])
    xt, xl = axis_ticks(box[0], box[1], max(2, width // 12), max(2, width // 6))
    yt, yl = axis_ticks(box[2], box[3], max(2, rows // 3), max(2, rows // 2))
    if xt:
        plt.xticks(xt, xl)
    if yt:
        plt.yticks(yt, yl)
    plt.xlabel("Re s (1/s)")
    if title:
        plt.title(title)
    return drawn


def _splane_parts(groups: Sequence[PoleGroup], width: int, height: int, title: str | None,
                  mono: bool) -> list[str]:
    import plotext as plt

    out = [f" {title}" if title else ""]
    for sub, box in splane_boxes(groups):
        _reset(plt, width, height)
        drawn = draw_splane(plt, groups, box, width, height)
        label = "Im s (rad/s)" + (f", {sub}" if sub else "")
        out.append(_legend_line(label, drawn, mono))
        out.append(plt.build())
        plt.clf()
    return out if title else out[1:]


def splane_figure(value, width: int = 100, height: int = 20, title: str | None = None,
                  groups: Sequence[PoleGroup] | None = None) -> str:
    """The s-plane of a :class:`~thesis1.poles.SPlane` (or of ``groups``) as plain text:
    open-loop eigenvalues ``x``, desired poles ``o``, achieved poles ``+`` (``⊕`` on their
    desired one), a legend line above each plane, and a zoomed plane near the desired poles
    when they would crowd the whole one."""
    groups = list(groups) if groups is not None else pole_groups(value)
    return drawn_text(lambda: _splane_parts(groups, width, height, title, True), mono=True)


def splane_ansi(value, width: int = 100, height: int = 20, title: str | None = None,
                groups: Sequence[PoleGroup] | None = None) -> str:
    """:func:`splane_figure` in colour (ANSI codes)."""
    groups = list(groups) if groups is not None else pole_groups(value)
    return drawn_text(lambda: _splane_parts(groups, width, height, title, False), mono=False)


def splane_html(value, width: int = 100, height: int = 20, title: str | None = None,
                groups: Sequence[PoleGroup] | None = None, caption: str | None = None) -> str:
    """:func:`splane_figure` as an HTML page, in colour."""
    return html_page(title or "s-plane", splane_ansi(value, width, height, title, groups),
                     caption)
