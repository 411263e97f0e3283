"""The INTER menu: THESIS1's fifteen parameters, numbered, with their units and values."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual import events
from textual.widgets import OptionList

from .inter import MenuRow

VALUE_WIDTH = 12
UNIT_WIDTH = 6


def _fit(text: str, width: int) -> str:
    if width <= 0:
        return ""
    return text if len(text) <= width else text[: max(0, width - 1)] + "…"


def row_prompt(row: MenuRow, width: int, key_width: int, value_width: int) -> Text:
    """One menu line of exactly ``width`` cells: number, label (cut with …), value, unit."""
    label_width = max(4, width - key_width - value_width - UNIT_WIDTH - 3)
    value_style = "bold"
    if row.is_toggle:
        value_style = "bold green" if row.value == "yes" else "dim"
    t = Text(no_wrap=True, overflow="ellipsis")
    t.append(row.key.rjust(key_width), style="bold")
    t.append(" " + _fit(row.label, label_width).ljust(label_width) + " ")
    t.append(_fit(row.value, value_width).rjust(value_width), style=value_style)
    t.append(" " + _fit(row.unit, UNIT_WIDTH).ljust(UNIT_WIDTH), style="italic")
    return t


class InterMenu(OptionList):
    """An option list of :class:`~thesis1.app.inter.MenuRow`; ↑/↓ move, enter selects.

    The prompts are laid out for the menu's width (labels cut with … when narrow, whole when
    wide) and re-laid when the width changes."""

    DEFAULT_CSS = """
    InterMenu { height: auto; border: none; padding: 0; }
    InterMenu:focus { border: none; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.rows: list[MenuRow] = []
        self._laid_width = 0

    def _widths(self) -> tuple[int, int, int]:
        width = self.scrollable_content_region.width or 32
        value_width = min(VALUE_WIDTH, max([len(r.value) for r in self.rows] + [3]))
        key_width = max([len(r.key) for r in self.rows] + [1])
        return width, key_width, value_width

    def show_rows(self, rows: Sequence[MenuRow], keep: int | None = None) -> None:
        """Replace the rows, keeping the highlighted one (by position) where it can."""
        old = self.highlighted if keep is None else keep
        same_shape = [r.key for r in rows] == [r.key for r in self.rows]
        changed = [i for i, (a, b) in enumerate(zip(rows, self.rows)) if a != b]
        self.rows = list(rows)
        width, kw, vw = self._widths()
        self._laid_width = width
        if same_shape and self.option_count == len(rows):
            for i in changed:
                self.replace_option_prompt_at_index(i, row_prompt(rows[i], width, kw, vw))
        else:
            self.set_options([row_prompt(r, width, kw, vw) for r in rows])
        if self.rows:
            self.highlighted = min(old or 0, len(self.rows) - 1)

    def on_resize(self, event: events.Resize) -> None:
        width, kw, vw = self._widths()
        if width != self._laid_width and self.rows:
            self._laid_width = width
            keep = self.highlighted
            self.set_options([row_prompt(r, width, kw, vw) for r in self.rows])
            self.highlighted = keep

    @property
    def current_row(self) -> MenuRow | None:
        if self.highlighted is None or not self.rows:
            return None
        return self.rows[self.highlighted]

    def select_number(self, number: int) -> bool:
        """Highlight the row INTER numbers ``number``; False when there is none."""
        for i, row in enumerate(self.rows):
            if row.number == number:
                self.highlighted = i
                return True
        return False
