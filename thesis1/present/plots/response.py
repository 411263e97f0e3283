"""A response's panels stacked into one text figure — for the batch listing, the files of
plotter output and ``thesis1 figures`` — in plain text (one marker per trace), in colour (ANSI)
or as an HTML page.  Each panel is its own plotext figure (:func:`.figure.figure_text`)."""

from __future__ import annotations

from typing import Iterable, Sequence

from .figure import Sketch, drawn_text
from .html import colored, html_page
from .panels import draw_panel, legend_entries, panels
from .windows import clamp_window, window_text

__all__ = ["response_figure", "response_ansi", "response_html", "legend_line", "PANEL_HEIGHT"]

#: Rows of one batch panel (the canvas, its frame and tick labels), enough to read a decay.
PANEL_HEIGHT = 16


def legend_line(label: str, entries: Iterable[tuple[str, str, str]], mono: bool) -> str:
    """`` displacement (µm):   ━━ x   ━━ y`` — the line above a panel (coloured unless
    ``mono``)."""
    parts = [f"{sample if mono else colored(sample, color)} {name}"
             for name, color, sample in entries]
    return f" {label}:   " + "   ".join(parts)


def _parts(response, width: int, panel_height: int, title: str | None,
           window: tuple[float, float] | None, mono: bool,
           states: Sequence[int] | None, names: Sequence[str] | None) -> list[str]:
    window = clamp_window(response, window)
    names = list(names or panels(response))
    head = window_text(response, window)
    out = [f" {title}, {head}" if title else f" {head}"]
    for i, name in enumerate(names):
        fig = Sketch(width, panel_height)
        label = draw_panel(fig, response, name, width=width, height=panel_height,
                           window=window, mono=mono, states=states,
                           xlabel=i == len(names) - 1)
        out.append(legend_line(label, legend_entries(response, name, mono, states), mono))
        out.append(fig.build())
    return out


def _panel_height(response, height: int | None, panel_height: int,
                  names: Sequence[str] | None) -> int:
    """Rows of each panel: ``height`` (the whole figure) shared by the panels, never fewer
    than 12; ``panel_height`` when it is None."""
    if height is None:
        return panel_height
    return max(12, (height - 1) // max(1, len(names or panels(response))) - 1)


def _text(response, width, height, title, window, panel_height, states, names,
          mono: bool) -> str:
    rows = _panel_height(response, height, panel_height, names)
    return drawn_text(lambda: _parts(response, width, rows, title, window, mono, states, names),
                      mono)


def response_figure(response, width: int = 100, height: int | None = None,
                    title: str | None = None, window: tuple[float, float] | None = None,
                    panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                    names: Sequence[str] | None = None) -> str:
    """The response's panels stacked, as plain text (one marker per trace).

    ``height`` (the whole figure, kept for older callers) is shared by the panels but never
    gives one fewer than 12 rows; ``panel_height`` is used when it is None.  ``window`` is
    (start, end) in seconds (default :func:`~.windows.default_window`); ``states`` and
    ``names`` pick the states and panels drawn.
    """
    return _text(response, width, height, title, window, panel_height, states, names, True)


def response_ansi(response, width: int = 100, height: int | None = None,
                  title: str | None = None, window: tuple[float, float] | None = None,
                  panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                  names: Sequence[str] | None = None) -> str:
    """:func:`response_figure` in colour (ANSI codes, one colour per trace)."""
    return _text(response, width, height, title, window, panel_height, states, names, False)


def response_html(response, width: int = 100, height: int | None = None,
                  title: str | None = None, window: tuple[float, float] | None = None,
                  panel_height: int = PANEL_HEIGHT, states: Sequence[int] | None = None,
                  names: Sequence[str] | None = None, caption: str | None = None) -> str:
    """The response's panels as an HTML page, in colour (arguments as
    :func:`response_figure`; ``caption`` is printed under the figure)."""
    return html_page(title or "thesis1", response_ansi(response, width, height, title, window,
                                                       panel_height, states, names), caption)
