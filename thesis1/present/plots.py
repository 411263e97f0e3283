"""plotext figures of RUN1/RUN2, shared by the batch mode (text and HTML files) and the app
(textual-plotext widgets, one per panel).

THESIS1's GRAPH drew each state on its own axes; thesis1 draws one panel per kind of state —
displacements (m), velocities (m/s) and, for RUN2, the control effort — one colour per state.
plotext must stay below 6: its 6.x releases dropped ``build`` and ``plot_size``.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
import threading

import numpy as np

__all__ = ["panels", "draw_panel", "thin_indices", "response_figure", "response_html", "COLORS"]

COLORS = ("red", "blue", "green", "orange", "magenta", "cyan", "yellow", "white")


def panels(response) -> list[str]:
    """The panels of a response: which groups of traces share axes."""
    units = set(response.state_units)
    out = ["displacement", "velocity"] if units == {"m", "m/s"} else ["states"]
    if response.u is not None:
        out.append("effort")
    if response.y is not None:
        out.append("output")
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


def _series(response, panel: str):
    """(label, values, unit) for each trace of a panel."""
    t = response.t
    if panel == "effort":
        return [(f"u{i + 1}", response.u[:, i], "") for i in range(response.u.shape[1])], \
            "control effort u", t
    if panel == "output":
        return [(f"y{i + 1}", response.y[:, i], "") for i in range(response.y.shape[1])], \
            "output y", t
    wanted = {"displacement": "m", "velocity": "m/s"}.get(panel)
    rows = [(lab, response.x[:, i], u) for i, (lab, u) in
            enumerate(zip(response.state_labels, response.state_units))
            if wanted is None or u == wanted]
    ylabel = {"displacement": "displacement (m)", "velocity": "velocity (m/s)"}.get(panel,
                                                                                   "states")
    return rows, ylabel, t


def draw_panel(plt, response, panel: str, title: str | None = None,
               width: int | None = None) -> None:
    """Draw one panel of a response on a plotext-like object (the module or a widget's plt).

    With ``width`` (the plot's columns) the panel's samples are first thinned to the smallest
    and largest of its own traces per column (:func:`thin_indices`): the same picture in a
    fraction of the drawing time.
    """
    rows, ylabel, t = _series(response, panel)
    idx = slice(None)
    if width and rows:
        idx = thin_indices(np.column_stack([values for _, values, _ in rows]), max(60, width))
    tt = np.asarray(t, dtype=float)[idx].tolist()
    for k, (label, values, _unit) in enumerate(rows):
        color = COLORS[(response.state_labels.index(label) if label in response.state_labels
                        else k) % len(COLORS)]
        plt.plot(tt, np.asarray(values, dtype=float)[idx].tolist(), label=label, color=color,
                 marker="braille")
    plt.xlabel("time (s)")
    plt.ylabel(ylabel)
    if title:
        plt.title(title)


def _compose(plt, response, width: int, height: int, title: str | None) -> None:
    names = panels(response)
    if hasattr(plt, "main"):
        plt.main()          # back to the master figure: clf() clears only the active subplot
    plt.clf()
    plt.theme("clear")
    if hasattr(plt, "limitsize"):
        plt.limitsize(False)          # the size asked for, not the terminal's
    plt.plotsize(width, height)
    plt.subplots(len(names), 1)
    for i, name in enumerate(names, 1):
        plt.subplot(i, 1)
        plt.theme("clear")
        draw_panel(plt, response, name, title if i == 1 else None, width=width)


def response_figure(response, width: int = 100, height: int = 30,
                    title: str | None = None) -> str:
    """The response's panels stacked, as plain text."""
    import plotext as plt

    with _PLOTEXT_LOCK:
        try:
            _compose(plt, response, width, height, title)
            text = plt.build()
        except _PLOTEXT_FAILURES as e:   # values plotext cannot scale (e.g. 1e-300 or 1e99)
            return _not_drawn(e)
        finally:
            plt.clf()
    return plt.uncolorize(text) if hasattr(plt, "uncolorize") else text


#: plotext's module functions share one global figure: one thread at a time (the app writes
#: its outputs from worker threads).
_PLOTEXT_LOCK = threading.RLock()


#: What plotext raises on extreme values (its tick rounding computes 10 ** digits).
_PLOTEXT_FAILURES = (OverflowError, ValueError, ZeroDivisionError, IndexError)


def _not_drawn(e: Exception) -> str:
    return f" (figure not drawn: plotext cannot scale these values: {type(e).__name__}: {e})"


def response_html(response, width: int = 100, height: int = 30, title: str | None = None) -> str:
    """The response's panels as an HTML page (plotext's save_fig, with colours)."""
    import plotext as plt

    with _PLOTEXT_LOCK:
        try:
            _compose(plt, response, width, height, title)
            plt.build()
        except _PLOTEXT_FAILURES as e:
            plt.clf()
            return f"<!DOCTYPE html>\n<html><body><pre>{_not_drawn(e)}</pre></body></html>\n"
        fd, path = tempfile.mkstemp(suffix=".html")
        os.close(fd)
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # plotext says "saved in …"
                plt.save_fig(path, keep_colors=True)
            with open(path, encoding="utf-8") as f:
                return f.read()
        finally:
            plt.clf()
            os.unlink(path)
