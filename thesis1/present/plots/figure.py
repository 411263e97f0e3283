"""plotext figures, one object per panel — the only place thesis1 makes a plotext figure.

plotext 5.x has no public way to make a figure of one's own: every module function
(``plotext.plot``, ``plotext.build`` …) draws on the one global figure ``plotext._global.figure``,
and ``plotext.subplots``/``plotext.subplot`` only split that same global figure (their sub-figures
share its master, its size and its "active" pointer).  Two panels drawn at once — the app draws in
worker threads, the batch writes its files — would draw on each other, so the old code held a
module lock around every figure.  :func:`new_figure` instead makes an independent figure from
``plotext._figure._figure_class``, the class behind the global figure (what textual-plotext does
for its widget), and turns off its terminal-size limit (``_limit_size``, what the public
``plotext.limitsize(False)`` does on the global one).  Those two private names are used here and
nowhere else; ``tests/present/test_plot_figure.py`` fails loudly if they change, and plotext is
pinned to ``>=5.3.2,<5.4`` (pyproject) so an upgrade is a deliberate step.  Everything after
:func:`new_figure` is the figure's public drawing methods (``plot``, ``scatter``, ``hline``,
``xlim``, ``yticks``, ``build`` …), the same names as plotext's module functions.
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

__all__ = ["new_figure", "figure_text", "drawn_text", "PLOTEXT_FAILURES", "not_drawn",
           "PLOTEXT_VERSIONS"]

#: The plotext releases :func:`new_figure` is written for (the pin in pyproject).
PLOTEXT_VERSIONS = ("5.3.2", "5.4")

#: What plotext raises on extreme values (its tick rounding computes 10 ** digits).
PLOTEXT_FAILURES = (OverflowError, ValueError, ZeroDivisionError, IndexError)


def new_figure(width: int, height: int) -> Any:
    """A new plotext figure of its own, ``width`` × ``height`` characters (not limited to the
    terminal's size), in the ``clear`` theme (no background, so it reads on any terminal and
    page).  It shares nothing with plotext's global figure or with any other figure, so
    figures may be drawn in several threads at once.

    The one use of plotext's private ``_figure._figure_class`` and ``_limit_size`` (see the
    module's docstring for why)."""
    from plotext._figure import _figure_class

    fig = _figure_class()
    fig._limit_size(False, False)
    fig.plot_size(int(width), int(height))
    fig.theme("clear")
    return fig


def not_drawn(e: Exception) -> str:
    """The line shown in place of a figure plotext cannot scale."""
    return f" (figure not drawn: plotext cannot scale these values: {type(e).__name__}: {e})"


def figure_text(draw: Callable[[Any], None], width: int, height: int) -> str:
    """``draw`` called on a :func:`new_figure` of ``width`` × ``height``, built: its text with
    ANSI colour codes, or :func:`not_drawn`'s line when plotext cannot scale the values (e.g.
    1e-300 or 1e99)."""
    try:
        fig = new_figure(width, height)
        draw(fig)
        return fig.build()
    except PLOTEXT_FAILURES as e:
        return not_drawn(e)


def drawn_text(build: Callable[[], Sequence[str]], mono: bool) -> str:
    """The lines ``build`` returns — each figure in them drawn on a :func:`new_figure` of its
    own and built — joined; without colour codes when ``mono``; or :func:`not_drawn`'s line
    when plotext cannot scale the values.  (No lock: figures share nothing.)"""
    from .html import uncolorize

    try:
        text = "\n".join(build())
    except PLOTEXT_FAILURES as e:
        return not_drawn(e)
    return uncolorize(text) if mono else text
