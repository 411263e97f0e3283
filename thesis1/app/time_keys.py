"""The time-axis keys of RUN1/RUN2's trace panels (``+`` ``-`` ``<`` ``>`` ``*``, see
:mod:`thesis1.app.trace_plot`): the bindings, what they do to the panels under a widget, and the
actions a screen inherits — without importing the plots (the first screen needs none)."""

from __future__ import annotations

from textual.binding import Binding

__all__ = ["TIME_BINDINGS", "TimeAxisKeys", "zoom_time", "pan_time", "toggle_whole_record"]

#: The time-axis keys (see :mod:`thesis1.app.trace_plot`'s docstring).
TIME_BINDINGS = [
    Binding("plus,equals_sign", "time_zoom(0.5)", "zoom in", key_display="+", show=False),
    Binding("minus", "time_zoom(2.0)", "zoom out", key_display="-", show=False),
    Binding("less_than_sign", "time_pan(-0.25)", "earlier", key_display="<", show=False),
    Binding("greater_than_sign", "time_pan(0.25)", "later", key_display=">", show=False),
    Binding("asterisk", "time_whole", "whole record", key_display="*", show=False),
]


# -- the time keys --------------------------------------------------------------------------

def _plots(root) -> list:
    """The trace panels under ``root`` (selected by their type's name: this module does not
    import them)."""
    return list(root.query("TracePlot"))


def _record(plot) -> tuple[float, float]:
    t = plot.response.t
    return (float(t[0]), float(t[-1])) if len(t) else (0.0, 0.0)


def zoom_time(root, factor: float) -> tuple[float, float] | None:
    """Scale the time window of every panel under ``root`` by ``factor`` (0.5 zooms in),
    keeping its start (capped at the record; never below 4 samples).  Returns the window."""
    plots = _plots(root)
    if not plots:
        return None
    lo, hi = plots[0].shown_window
    start, end = _record(plots[0])
    width = max((hi - lo) * factor, 4 * float(plots[0].response.dt or 0.0), 1e-12)
    new_lo, new_hi = lo, min(end, lo + width)
    if new_hi - new_lo < width:                       # at the end of the record: keep its end
        new_lo = max(start, new_hi - width)
    for p in plots:
        p.set_window((new_lo, new_hi))
    return new_lo, new_hi


def pan_time(root, fraction: float) -> tuple[float, float] | None:
    """Move the time window of every panel under ``root`` by ``fraction`` of its width,
    within the record.  Returns the window."""
    plots = _plots(root)
    if not plots:
        return None
    lo, hi = plots[0].shown_window
    start, end = _record(plots[0])
    width = hi - lo
    shift = fraction * width
    new_lo = min(max(start, lo + shift), max(start, end - width))
    for p in plots:
        p.set_window((new_lo, new_lo + width))
    return new_lo, new_lo + width


def toggle_whole_record(root) -> tuple[float, float] | None:
    """The whole record on every panel under ``root``; when it is already shown, back to the
    default window.  Returns the window."""
    plots = _plots(root)
    if not plots:
        return None
    whole = _record(plots[0])
    showing = plots[0].shown_window
    new = None if showing == whole and plots[0].window is not None else whole
    for p in plots:
        p.set_window(new)
    return plots[0].shown_window


class TimeAxisKeys:
    """Actions for :data:`TIME_BINDINGS`, for a Screen (or any widget) holding TracePlots."""

    def action_time_zoom(self, factor: float) -> None:
        zoom_time(self, factor)

    def action_time_pan(self, fraction: float) -> None:
        pan_time(self, fraction)

    def action_time_whole(self) -> None:
        toggle_whole_record(self)
