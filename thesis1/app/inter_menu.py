"""The INTER menu: THESIS1's fifteen parameters, numbered, with their units and values."""

from __future__ import annotations

from typing import Sequence

from rich.table import Table
from rich.text import Text
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from .inter import MenuRow

VALUE_WIDTH = 12
UNIT_WIDTH = 6


def _prompt(row: MenuRow, key_width: int, value_width: int) -> Table:
    grid = Table.grid(expand=True, padding=(0, 1, 0, 0))
    grid.add_column(width=key_width, justify="right", no_wrap=True)
    grid.add_column(ratio=1, no_wrap=True, overflow="ellipsis")
    grid.add_column(width=value_width, justify="right", no_wrap=True, overflow="ellipsis")
    grid.add_column(width=UNIT_WIDTH, no_wrap=True, overflow="ellipsis")
    value_style = "bold"
    if row.is_toggle:
        value_style = "bold green" if row.value == "yes" else "dim"
    grid.add_row(Text(row.key, style="bold"), Text(row.label), Text(row.value, style=value_style),
                 Text(row.unit, style="italic"))
    return grid


class InterMenu(OptionList):
    """An option list of :class:`~thesis1.app.inter.MenuRow`; ↑/↓ move, enter selects."""

    DEFAULT_CSS = """
    InterMenu { height: auto; border: none; padding: 0; }
    InterMenu:focus { border: none; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.rows: list[MenuRow] = []

    def show_rows(self, rows: Sequence[MenuRow], keep: int | None = None) -> None:
        """Replace the rows, keeping the highlighted one (by position) where it can."""
        old = self.highlighted if keep is None else keep
        self.rows = list(rows)
        width = min(VALUE_WIDTH, max([len(r.value) for r in rows] + [3]))
        key_width = max([len(r.key) for r in rows] + [1])
        self.set_options([Option(_prompt(r, key_width, width), id=f"row-{i}")
                          for i, r in enumerate(rows)])
        if self.rows:
            self.highlighted = min(old or 0, len(self.rows) - 1)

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
