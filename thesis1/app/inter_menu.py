"""The INTER menu: THESIS1's fifteen parameters, numbered, with their units and values, then
what THESIS1 fixed in its code (method, desired form, RUN1/RUN2 settings)."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual import events
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from .inter import MenuRow, keep_index

VALUE_WIDTH = 12        # the widest a value column gets (longer values end in …)
MIN_VALUE_WIDTH = 6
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
    return max([len(r.key) for r in rows if r.kind != "poles"] + [1])


def _value_lengths(rows: Sequence[MenuRow]) -> list[int]:
    """The lengths of the values that set the value column: INTER's numbers and switches
    (a pole list, a matrix, a RUN setting is long by nature and is cut, or gets the room its
    short label leaves)."""
    return [len(r.value) for r in rows
            if not r.beyond_inter and r.kind not in ("poles", "matrix")] or [3]


def columns(rows: Sequence[MenuRow], width: int) -> tuple[int, int, int, int]:
    """(key, label, value, unit) widths of a menu ``width`` cells wide."""
    key_w = _key_width(rows)
    unit_w = max([len(r.shown_unit) for r in rows] + [0])
    inter = _value_lengths(rows)
    value_w = max(MIN_VALUE_WIDTH, min(VALUE_WIDTH, max(inter), max(MIN_VALUE_WIDTH,
                                                                    width // 4)))
    label_w = max(4, width - key_w - value_w - unit_w - 3)
    return key_w, label_w, value_w, unit_w


def natural_width(rows: Sequence[MenuRow]) -> int:
    """The width at which every row shows its whole label."""
    if not rows:
        return 0
    key_w = _key_width(rows)
    unit_w = max(len(r.shown_unit) for r in rows)
    value_w = max(MIN_VALUE_WIDTH, min(VALUE_WIDTH, max(_value_lengths(rows))))
    return key_w + max(len(r.label) for r in rows) + value_w + unit_w + 3


def row_prompt(row: MenuRow, width: int, key_width: int, label_width: int, value_width: int,
               unit_width: int) -> Text:
    """One menu line: number, label (whole words), value, unit."""
    value_style = "bold"
    if row.is_toggle:
        value_style = "bold green" if row.value == "yes" else "dim"
    elif row.default:
        value_style = "italic"
    t = Text(no_wrap=True, overflow="ellipsis")
    t.append(row.key.rjust(key_width), style="bold")
    label_width -= max(0, len(row.key) - key_width)
    if row.beyond_inter or row.kind in ("poles", "matrix"):
        # long values (a pole list, a matrix, x0): the value gets what a short label leaves
        room = label_width + value_width
        shortest = row.labels[-1]
        label = next((lab for lab in row.labels if len(lab) + 1 + len(row.value) <= room),
                     shortest if len(shortest) <= label_width else fit_label(row, label_width))
        value_width = room - len(label)
        label_width = len(label)
    else:
        label = fit_label(row, label_width)
    t.append(" " + label.ljust(label_width) + " ")
    t.append(_fit(row.value, value_width).rjust(value_width), style=value_style)
    if unit_width:
        t.append(" " + _fit(row.shown_unit, unit_width).ljust(unit_width), style="italic")
    return t


class InterMenu(OptionList):
    """An option list of :class:`~thesis1.app.inter.MenuRow`; ↑/↓ move, enter edits.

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
        kw, lw, vw, uw = columns(rows, width)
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
            out.append(Option(row_prompt(r, width, kw, lw, vw, uw)))
            self._row_of_option.append(i)
        return out

    def _option_of_row(self, index: int) -> int:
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
            kw, lw, vw, uw = columns(rows, width)
            for i, (a, b) in enumerate(zip(rows, old_rows)):
                if a != b:
                    self.replace_option_prompt_at_index(self._option_of_row(i),
                                                        row_prompt(a, width, kw, lw, vw, uw))
        else:
            self.set_options(self._menu_options(rows, width))
        if self.rows:
            self.highlighted = self._option_of_row(keep_index(old_rows, old, self.rows))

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
        self.highlighted = self._option_of_row(index)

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
