"""plotext figures of RUN1/RUN2, shared by the batch mode (text and HTML files) and the app
(textual-plotext widgets, one per panel).

THESIS1's GRAPH drew each state on its own axes; thesis1 draws one panel per kind of state —
displacements (m), velocities (m/s) and, for RUN2, the control effort — one colour per state.
plotext must stay below 6: its 6.x releases dropped ``build`` and ``plot_size``.
"""

from __future__ import annotations

import os
import tempfile

__all__ = ["panels", "draw_panel", "response_figure", "response_html", "COLORS"]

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


def draw_panel(plt, response, panel: str, title: str | None = None) -> None:
    """Draw one panel of a response on a plotext-like object (the module or a widget's plt)."""
    rows, ylabel, t = _series(response, panel)
    tt = [float(v) for v in t]
    for k, (label, values, _unit) in enumerate(rows):
        color = COLORS[(response.state_labels.index(label) if label in response.state_labels
                        else k) % len(COLORS)]
        plt.plot(tt, [float(v) for v in values], label=label, color=color, marker="braille")
    plt.xlabel("time (s)")
    plt.ylabel(ylabel)
    if title:
        plt.title(title)


def _compose(plt, response, width: int, height: int, title: str | None) -> None:
    names = panels(response)
    plt.clf()
    plt.theme("clear")
    plt.plotsize(width, height)
    plt.subplots(len(names), 1)
    for i, name in enumerate(names, 1):
        plt.subplot(i, 1)
        plt.theme("clear")
        draw_panel(plt, response, name, title if i == 1 else None)


def response_figure(response, width: int = 100, height: int = 30,
                    title: str | None = None) -> str:
    """The response's panels stacked, as plain text."""
    import plotext as plt

    _compose(plt, response, width, height, title)
    text = plt.build()
    plt.clf()
    return plt.uncolorize(text) if hasattr(plt, "uncolorize") else text


def response_html(response, width: int = 100, height: int = 30, title: str | None = None) -> str:
    """The response's panels as an HTML page (plotext's save_fig, with colours)."""
    import plotext as plt

    _compose(plt, response, width, height, title)
    plt.build()
    fd, path = tempfile.mkstemp(suffix=".html")
    os.close(fd)
    try:
        plt.save_fig(path, keep_colors=True)
        with open(path, encoding="utf-8") as f:
            return f.read()
    finally:
        plt.clf()
        os.unlink(path)
