"""Textual's command palette, made safe for keys typed faster than its search."""

from __future__ import annotations

from textual.command import CommandPalette
from textual.css.query import NoMatches


class Palette(CommandPalette):
    """The command palette (ctrl+p).

    Textual's palette gathers its hits in a worker; when enter or escape closes it before the
    worker is done (a fast typist, a paste), the worker's last update finds the list already
    gone and raises.  Here that update is dropped: the palette is closing anyway.
    """

    def _watch__list_visible(self) -> None:
        try:
            super()._watch__list_visible()
        except NoMatches:
            pass
