"""FREQ's figures: Bode magnitude (dB) and phase, open and closed loop on one panel each, and
the unbalance amplitude against speed — drawn on a plotext-like figure object (the plotext
figure of :func:`thesis1.present.plots.new_figure`, or any object with ``plot``, ``xlim``, ``ylim``, ``xticks``,
``yticks``, ``xlabel``, ``title``), like :func:`thesis1.present.plots.draw_panel`.

The frequency axis is logarithmic: the curves are drawn against log₁₀ ω and the ticks are
labelled in rad/s at the decades (1-2-5 between them when fewer than two decades show), so the
same calls work on plotext and on thesis1's own canvas.

Nothing here computes a result: decibels, scaling and ticks are layout.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..stages.freq import Freq
from .format import printable

__all__ = ["draw_bode_magnitude", "draw_bode_phase", "draw_unbalance", "log_ticks",
           "bode_panels", "bode_text", "OPEN_COLOR", "CLOSED_COLOR", "PANEL_ROWS"]

OPEN_COLOR = "red"
CLOSED_COLOR = "blue"
PANEL_ROWS = 14
_MONO = {OPEN_COLOR: "•", CLOSED_COLOR: "+", "green": "x", "magenta": "o"}


def _tick_label(w: float) -> str:
    return f"{w:g}" if 1e-3 <= w < 1e5 else f"{w:.0e}".replace("e+0", "e").replace("e-0", "e-")


def log_ticks(lo: float, hi: float, room: int = 8) -> tuple[list[float], list[str]]:
    """Ticks for a log axis from ``lo`` to ``hi`` (> 0): positions in log₁₀ and their labels
    in the axis's unit — the decades, or 1-2-5 within them when fewer than two show; at most
    ``room`` ticks."""
    a, b = math.log10(lo), math.log10(hi)
    decades = [float(k) for k in range(math.ceil(a - 1e-12), math.floor(b + 1e-12) + 1)]
    steps = (1.0, 2.0, 5.0) if len(decades) < 2 else (1.0,)
    ticks = [math.log10(m) + d for d in range(math.floor(a) - 1, math.floor(b) + 2)
             for m in steps]
    ticks = [t for t in ticks if a - 1e-12 <= t <= b + 1e-12]
    while len(ticks) > room:
        ticks = ticks[::2]
    return ticks, [_tick_label(10 ** t) for t in ticks]


def _nice(lo: float, hi: float, count: int) -> list[float]:
    """Ticks on a 1-2-5 grid inside [lo, hi]: the coarsest step giving at least two, at most
    ``count`` + 1 (from ten times the span's decade down, so that a span of 513° still gets
    ticks: −250, 0, 250 — not plotext's own 381.7, 294.4)."""
    span = hi - lo
    if not span > 0:
        return [lo]
    mag = 10 ** math.floor(math.log10(span))
    best: list[float] = []
    for step in (m * mag for m in (10, 5, 2.5, 2, 1, 0.5, 0.25, 0.2, 0.1, 0.05, 0.025, 0.02,
                                   0.01)):
        first = math.ceil(lo / step - 1e-9) * step
        ticks = [first + k * step for k in range(int((hi - first) / step + 1e-9) + 1)]
        if len(ticks) > max(2, count) + 1:
            break
        best = ticks
        if len(ticks) >= max(2, count // 2 + 1):
            break
    return [0.0 if abs(t) < 1e-12 * span else t for t in best]


def _frame(plt, x_lo: float, x_hi: float, y_lo: float, y_hi: float, width: int, height: int,
           ylabel_ticks: int | None = None, xlabel: str | None = "ω (rad/s)") -> None:
    if not (math.isfinite(y_lo) and math.isfinite(y_hi)):
        y_lo, y_hi = -1.0, 1.0
    if y_hi - y_lo <= 1e-9 * max(1.0, abs(y_hi)):
        y_lo, y_hi = y_lo - 1.0, y_hi + 1.0
    pad = 0.05 * (y_hi - y_lo)
    y_lo, y_hi = y_lo - pad, y_hi + pad
    plt.xlim(math.log10(x_lo), math.log10(x_hi))
    xt, xl = log_ticks(x_lo, x_hi, max(2, width // 10))
    if xt:
        plt.xticks(xt, xl)
    plt.ylim(y_lo, y_hi)
    yt = _nice(y_lo, y_hi, ylabel_ticks or max(2, (height - 4) // 3))
    if len(yt) >= 2:
        plt.yticks(yt, [f"{v:g}" for v in yt])
    if xlabel:
        plt.xlabel(xlabel)


def _curve(plt, x: np.ndarray, y: np.ndarray, color: str, mono: bool) -> None:
    ok = np.isfinite(x) & np.isfinite(y)
    plt.plot(np.log10(x[ok]).tolist(), y[ok].tolist(), color=color,
             marker=_MONO.get(color, "•") if mono else "braille")


def _channel_label(freq: Freq, i: int, j: int) -> tuple[str, str]:
    out_unit = freq.output_units[i] if i < len(freq.output_units) else ""
    in_unit = freq.input_units[j] if j < len(freq.input_units) else ""
    unit = f"{out_unit}/{in_unit}" if out_unit and in_unit else (out_unit or in_unit)
    name = next((c.name for c in freq.channels if c.output == i and c.input == j), "")
    io = f"{printable(freq.output_labels[i])}/{printable(freq.input_labels[j])}"
    return f"{name} ({io})", unit


def _two_curves(plt, freq: Freq, open_: np.ndarray, closed: np.ndarray,
                fallback: tuple[float, float], width: int, height: int, mono: bool,
                title: str | None, xlabel: bool) -> None:
    """Open (red / ``•``) and closed loop (blue / ``+``) against log ω on one panel, framed
    on the finite range of both (``fallback`` when neither has a finite value)."""
    w = np.asarray(freq.omega, dtype=float)
    _curve(plt, w, open_, OPEN_COLOR, mono)
    _curve(plt, w, closed, CLOSED_COLOR, mono)
    both = np.concatenate([open_, closed])
    both = both[np.isfinite(both)]
    lo, hi = (float(both.min()), float(both.max())) if len(both) else fallback
    _frame(plt, float(w[0]), float(w[-1]), lo, hi, width, height,
           xlabel="ω (rad/s)" if xlabel else None)
    if title:
        plt.title(title)


def draw_bode_magnitude(plt, freq: Freq, i: int, j: int, width: int = 100,
                        height: int = PANEL_ROWS, mono: bool = False,
                        title: str | None = None, xlabel: bool = True) -> str:
    """|G_ij(jω)| in dB, open loop (red / ``•``) and closed loop (blue / ``+``) on one panel;
    returns the axis label (``|T32 (y/U_y)| (dB re 1 m/N)``)."""
    with np.errstate(divide="ignore"):
        o = 20 * np.log10(freq.open_magnitude[i, j])
        c = 20 * np.log10(freq.closed_magnitude[i, j])
    _two_curves(plt, freq, o, c, (-1.0, 1.0), width, height, mono, title, xlabel)
    name, unit = _channel_label(freq, i, j)
    return f"|{name}| (dB re 1 {unit})" if unit else f"|{name}| (dB)"


def draw_bode_phase(plt, freq: Freq, i: int, j: int, width: int = 100,
                    height: int = PANEL_ROWS, mono: bool = False,
                    title: str | None = None, xlabel: bool = True) -> str:
    """The phase of G_ij(jω) in degrees (unwrapped), open and closed loop on one panel."""
    _two_curves(plt, freq, freq.open_phase[i, j], freq.closed_phase[i, j], (-180.0, 180.0),
                width, height, mono, title, xlabel)
    name, _ = _channel_label(freq, i, j)
    return f"phase of {name} (deg)"


def _length_scale(peak: float) -> tuple[float, str]:
    for factor, unit in ((1.0, "m"), (1e3, "mm"), (1e6, "µm"), (1e9, "nm")):
        if peak * factor >= 1.0:
            return factor, unit
    return 1e9, "nm"


def draw_unbalance(plt, freq: Freq, direction: int = 0, width: int = 100,
                   height: int = PANEL_ROWS, mono: bool = False, title: str | None = None) -> str:
    """The unbalance amplitude of one direction (0: x, 1: y) against speed, open loop (red /
    ``•``) and closed loop (blue / ``+``), both axes logarithmic (the closed loop is orders of
    magnitude below the open loop's peak), in µm (or the SI prefix that fits both)."""
    u = freq.unbalance
    s = np.asarray(u.speed, dtype=float)
    both = np.concatenate([u.amplitude_open.ravel(), u.amplitude_closed.ravel()])
    both = both[np.isfinite(both) & (both > 0)]
    peak = float(both.max()) if len(both) else 1.0
    low = float(both.min()) if len(both) else peak / 10
    factor, unit = _length_scale(peak)
    for values, color in ((u.amplitude_open[direction], OPEN_COLOR),
                          (u.amplitude_closed[direction], CLOSED_COLOR)):
        v = np.asarray(values, dtype=float) * factor
        with np.errstate(divide="ignore", invalid="ignore"):
            _curve(plt, s, np.log10(v), color, mono)
    lo, hi = math.log10(low * factor), math.log10(peak * factor)
    if hi - lo < 1.0:
        lo, hi = lo - 0.5, hi + 0.5
    pad = 0.04 * (hi - lo)
    plt.xlim(math.log10(s[0]), math.log10(s[-1]))
    xt, xl = log_ticks(float(s[0]), float(s[-1]), max(2, width // 10))
    if xt:
        plt.xticks(xt, xl)
    plt.ylim(lo - pad, hi + pad)
    yt, yl = log_ticks(10 ** (lo - pad), 10 ** (hi + pad), max(2, (height - 4) // 2))
    if len(yt) >= 2:
        plt.yticks(yt, yl)
    plt.xlabel("Ω (rad/s)")
    if title:
        plt.title(title)
    return f"unbalance amplitude {'xy'[direction]} ({unit}, log)"


def _legend(entries: Sequence[tuple[str, str]], mono: bool) -> str:
    parts = []
    for name, color in entries:
        sample = _MONO.get(color, "•") * 2 if mono else "━━"
        parts.append(f"{sample} {name}" if mono else
                     f"\x1b[{ {'red': 31, 'blue': 34, 'green': 32, 'magenta': 35}[color] }m"
                     f"{sample}\x1b[0m {name}")
    return "   ".join(parts)


def _panel(draw, width: int, height: int) -> tuple[str, str]:
    """``draw(fig)`` on a figure of its own (a :class:`thesis1.present.plots.Sketch`: the
    text of a :func:`~thesis1.present.plots.new_figure`, each curve given only the points the
    panel can show): the label it returns and the built text."""
    from .plots import Sketch

    fig = Sketch(width, height)
    label = draw(fig)
    return label, fig.build()


def bode_panels(freq: Freq, width: int, mono: bool, rows: int = PANEL_ROWS) -> list[str]:
    """The lines of FREQ's figure, each panel on a plotext figure of its own: per shown
    channel its magnitude and its phase panel, then the unbalance panel (each with a legend
    line).  A value plotext cannot scale raises one of
    :data:`~thesis1.present.plots.PLOTEXT_FAILURES` (:func:`bode_text` says so in one line)."""
    from .freq import shown_channels

    loops = [("open loop", OPEN_COLOR), ("closed loop", CLOSED_COLOR)]
    out = []
    for i, j in shown_channels(freq):
        for draw in (draw_bode_magnitude, draw_bode_phase):
            label, text = _panel(lambda fig: draw(fig, freq, i, j, width=width, height=rows,
                                                  mono=mono), width, rows)
            out.append(f" {label}:   {_legend(loops, mono)}")
            out.append(text)
    if freq.unbalance is not None:
        for d in (0, 1):
            label, text = _panel(lambda fig: draw_unbalance(fig, freq, d, width=width,
                                                            height=rows + 2, mono=mono),
                                 width, rows + 2)
            out.append(f" {label}:   " + _legend(loops, mono))
            out.append(text)
    return out


def bode_text(freq: Freq, width: int = 100, mono: bool = True, title: str | None = None,
              rows: int = PANEL_ROWS) -> str:
    """FREQ's figure as text (plain markers when ``mono``, else ANSI colours); each panel on
    a figure of its own, so figures may be drawn in several threads at once."""
    from .plots import drawn_text

    head = [f" {title}"] if title else []
    return drawn_text(lambda: head + bode_panels(freq, width, mono, rows), mono=mono)


# -- thesis1 figures: the FREQ figure (text, HTML, and SVG/PNG with matplotlib) ---------------

from dataclasses import dataclass as _dataclass  # noqa: E402


@_dataclass(frozen=True)
class FreqPanel:
    """FREQ's figure in ``thesis1 figures``: Bode magnitude and phase of the shown channels,
    open against closed loop, and the unbalance amplitude when the model has one."""

    title: str
    freq: Freq


def freq_panel_text(panel: FreqPanel, width: int = 100, mono: bool = True) -> str:
    """The panel drawn with plotext (plain text, or ANSI colours when not ``mono``)."""
    return bode_text(panel.freq, width=width, mono=mono, title=panel.title)


def mpl_freq_figure(panel: FreqPanel, caption: str):
    """The panel as a matplotlib Figure (no pyplot): per shown channel a magnitude (dB) and a
    phase axes on a log ω axis, open and closed loop on each, then the unbalance amplitudes
    (µm) against speed."""
    from matplotlib.figure import Figure as MplFigure

    from .freq import shown_channels

    f = panel.freq
    pairs = shown_channels(f)
    rows = 2 * len(pairs) + (f.unbalance is not None)
    mf = MplFigure(figsize=(9, 2.4 * rows + 0.8), layout="constrained")
    axes = mf.subplots(rows, 1, squeeze=False).ravel()
    w = np.asarray(f.omega, dtype=float)
    k = 0
    for i, j in pairs:
        name, unit = _channel_label(f, i, j)
        with np.errstate(divide="ignore"):
            for mag, phase, label, color in (
                    (f.open_magnitude, f.open_phase, "open loop", "tab:red"),
                    (f.closed_magnitude, f.closed_phase, "closed loop", "tab:blue")):
                axes[k].semilogx(w, 20 * np.log10(mag[i, j]), color=color, label=label)
                axes[k + 1].semilogx(w, phase[i, j], color=color, label=label)
        axes[k].set_ylabel(f"|{name}| (dB re 1 {unit})" if unit else f"|{name}| (dB)")
        axes[k + 1].set_ylabel(f"phase of {name.split(' ')[0]} (deg)")
        for ax in axes[k:k + 2]:
            ax.set_xlabel("ω (rad/s)")
            ax.grid(True, which="both", lw=0.3)
            ax.legend(fontsize=8, frameon=False)
        k += 2
    if f.unbalance is not None:
        u = f.unbalance
        ax = axes[k]
        for values, label, color in ((u.amplitude_open[0], "x open", "tab:red"),
                                     (u.amplitude_open[1], "y open", "tab:orange"),
                                     (u.amplitude_closed[0], "x closed", "tab:blue"),
                                     (u.amplitude_closed[1], "y closed", "tab:cyan")):
            ax.loglog(u.speed, np.asarray(values) * 1e6, color=color, label=label)
        ax.set_xlabel("Ω (rad/s)")
        ax.set_ylabel(f"unbalance amplitude (µm), m·e = {u.mass_eccentricity:g} kg·m")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8, frameon=False)
    axes[0].set_title(panel.title, fontsize=10)
    mf.supxlabel(caption, fontsize=9, wrap=True)
    return mf
