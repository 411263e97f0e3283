"""The INTER menu: THESIS1's fifteen parameters, numbered, with their units and values, then
what THESIS1 fixed in its code (method, desired form, RUN1/RUN2 settings)."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual import events
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from ..printable import printable
from .menu_rows import MenuRow, RowKind, keep_index

VALUE_WIDTH = 12        # how much of a long value (a pole list, x0) a wide menu shows
BEYOND_HEADING = "beyond INTER: method, RUN1, RUN2"


def _fit(text: str, width: int) -> str:
    if width <= 0:
        return ""
    return text if len(text) <= width else text[: max(0, width - 1)] + "…"


def fit_label(row: MenuRow, width: int) -> str:
    """The longest of the row's labels that fits ``width``; else the shortest cut after a
    whole word (never inside one) with …"""
    for label in row.labels:
        if len(label) <= width:
            return label
    short = row.labels[-1]
    words = short.split()
    out = ""
    for w in words:
        if len(out) + len(w) + (1 if out else 0) + 1 > width:
            break
        out = f"{out} {w}" if out else w
    return (out + "…") if out else _fit(short, width)


def _key_width(rows: Sequence[MenuRow]) -> int:
    """The key column: as wide as INTER's numbers ("15"); the one-list row's "9-12" spills
    into its own label, which is short."""
    return max([len(r.key) for r in rows if r.kind != RowKind.POLES] + [1])


def _flexible(row: MenuRow) -> bool:
    """A row whose value is long by nature (a pole list, a matrix, a RUN setting, a method):
    it is cut when it must be; INTER's numbers are not."""
    return row.beyond_inter or row.kind in (RowKind.POLES, RowKind.MATRIX)


def columns(rows: Sequence[MenuRow], width: int) -> tuple[int, int, int]:
    """(key, room, unit) widths of a menu ``width`` cells wide: ``room`` is what a row's label
    and value share (the label left, the value right-aligned against the unit)."""
    key_w = _key_width(rows)
    unit_w = max([len(r.shown_unit) for r in rows] + [0])
    room = width - key_w - 1 - (unit_w + 1 if unit_w else 0)
    return key_w, max(8, room), unit_w


def _outer(rows: Sequence[MenuRow], room: int) -> int:
    key_w = _key_width(rows)
    unit_w = max(len(r.shown_unit) for r in rows)
    return key_w + 1 + room + (unit_w + 1 if unit_w else 0)


def minimal_width(rows: Sequence[MenuRow]) -> int:
    """The narrowest width at which INTER's numbers show whole, each with at least the
    shortest label of its row (whole words)."""
    if not rows:
        return 0
    fixed = [r for r in rows if not _flexible(r)] or list(rows)
    return _outer(rows, max(len(r.labels[-1]) + 1 + len(r.value) for r in fixed))


def natural_width(rows: Sequence[MenuRow]) -> int:
    """The width at which every row shows its whole label (and a long value its first
    :data:`VALUE_WIDTH` characters)."""
    if not rows:
        return 0
    return _outer(rows, max(len(r.label) + 1 + min(len(r.value), VALUE_WIDTH) for r in rows))


def row_prompt(row: MenuRow, key_width: int, room: int, unit_width: int) -> Text:
    """One menu line: number, label (whole words), value, unit.

    The label is the longest of the row's labels that leaves its value whole; a number of
    INTER 1–15 is never cut (the label gives way, after a whole word), a long value (a pole
    list, x0) is cut with … when even the shortest label leaves too little."""
    value_style = "bold"
    if row.is_toggle:
        value_style = "bold green" if row.value == "yes" else "dim"
    elif row.default:
        value_style = "italic"
    room -= max(0, len(row.key) - key_width)
    value = printable(row.value)
    need = max(len(value), 3) if row.is_toggle else len(value)    # "yes" and "no" alike
    label = next((lab for lab in row.labels if len(lab) + 1 + need <= room), None)
    if label is None:
        shortest = row.labels[-1]
        if _flexible(row) and len(shortest) + 2 <= room:
            label = shortest
        else:
            label = fit_label(row, max(4, room - len(value) - 1))
        value = _fit(value, room - len(label) - 1)
    t = Text(no_wrap=True, overflow="ellipsis")
    t.append(row.key.rjust(key_width), style="bold")
    t.append(" " + label + " ")
    t.append(value.rjust(room - len(label) - 1), style=value_style)
    if unit_width:
        t.append(" " + _fit(row.shown_unit, unit_width).ljust(unit_width), style="italic")
    return t


class InterMenu(OptionList):
    """An option list of :class:`~thesis1.app.menu_rows.MenuRow`; ↑/↓ move, enter edits.

    The prompts are laid out for the menu's width (the Fortran's labels whole when wide,
    shorter labels of whole words when narrow) and re-laid when the width changes.  The rows
    beyond INTER's fifteen come after a heading line (which the highlight skips)."""

    DEFAULT_CSS = """
    InterMenu { border: none; padding: 0; }
    InterMenu:focus { border: none; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.rows: list[MenuRow] = []
        self._row_of_option: list[int | None] = []
        self._laid_width = 0

    def _width(self) -> int:
        return self.scrollable_content_region.width or 30

    def _menu_options(self, rows: Sequence[MenuRow], width: int) -> list[Option]:
        kw, room, uw = columns(rows, width)
        out: list[Option] = []
        self._row_of_option = []
        heading_done = False
        for i, r in enumerate(rows):
            if r.beyond_inter and not heading_done:
                heading_done = True
                heading = BEYOND_HEADING if len(BEYOND_HEADING) <= width else "beyond INTER"
                out.append(Option(Text(heading, style="dim italic", no_wrap=True),
                                  disabled=True))
                self._row_of_option.append(None)
            out.append(Option(row_prompt(r, kw, room, uw)))
            self._row_of_option.append(i)
        return out

    def option_of_row(self, index: int) -> int:
        return self._row_of_option.index(index)

    def show_rows(self, rows: Sequence[MenuRow], keep: int | None = None) -> None:
        """Replace the rows.  The highlight stays on the same row (by key), on the poles when
        rows 9–12 change shape, else on the same position; ``keep`` names the row index (of
        the old rows) to keep instead of the highlighted one."""
        old_rows = self.rows
        old = self.row_index if keep is None else keep
        same_shape = [(r.key, r.kind) for r in rows] == [(r.key, r.kind) for r in old_rows]
        width = self._width()
        self._laid_width = width
        self.rows = list(rows)
        if same_shape and self.option_count == len(self._row_of_option) and \
                columns(rows, width) == columns(old_rows, width):
            kw, room, uw = columns(rows, width)
            for i, (a, b) in enumerate(zip(rows, old_rows)):
                if a != b:
                    self._replace_prompt(self.option_of_row(i), row_prompt(a, kw, room, uw))
        else:
            self.set_options(self._menu_options(rows, width))
        if self.rows:
            self.highlighted = self.option_of_row(keep_index(old_rows, old, self.rows))

    def _replace_prompt(self, index: int, prompt: Text) -> None:
        """Give option ``index`` a new prompt (Textual's public way)."""
        self.replace_option_prompt_at_index(index, prompt)

    def on_resize(self, event: events.Resize) -> None:
        width = self._width()
        if width != self._laid_width and self.rows:
            self._laid_width = width
            keep = self.highlighted
            self.set_options(self._menu_options(self.rows, width))
            self.highlighted = keep
            self.scroll_to_highlight()

    @property
    def row_index(self) -> int | None:
        """The index (in :attr:`rows`) of the highlighted row."""
        h = self.highlighted
        if h is None or not 0 <= h < len(self._row_of_option):
            return None
        return self._row_of_option[h]

    @property
    def current_row(self) -> MenuRow | None:
        i = self.row_index
        return None if i is None or not self.rows else self.rows[i]

    def select_row(self, index: int) -> None:
        self.highlighted = self.option_of_row(index)

    def select_number(self, number: int) -> bool:
        """Highlight the row INTER numbers ``number``; False when there is none."""
        for i, row in enumerate(self.rows):
            if row.number == number:
                self.select_row(i)
                return True
        return False

    def select_field(self, field: str) -> bool:
        """Highlight the row that edits ``field`` ("clearance", "run2.dt", "method" …)."""
        for i, row in enumerate(self.rows):
            if row.field == field:
                self.select_row(i)
                return True
        return False
