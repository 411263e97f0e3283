"""The left panel: the INTER menu of the model shown, its title, the detail of the highlighted
row and the edit line.  It shows rows and collects what the user typed; the screen applies it
(through the session) and decides what follows."""

from __future__ import annotations

from dataclasses import dataclass

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.message import Message
from textual.reactive import var
from textual.widgets import OptionList, Static

from ..printable import printable
from .edit_line import EditLine
from .inter_menu import InterMenu
from .menu_rows import MenuRow, RowKind

__all__ = ["MenuPanel", "Heading"]


@dataclass(frozen=True)
class Heading:
    """The menu's title: the model, the file, whether it is edited, its pole set of how many,
    and whether there is room for " INTER "."""

    name: str = ""
    file_label: str = ""
    edited: bool = False
    pole_set: int = 1
    sets: int = 1
    wide: bool = False


class MenuPanel(Vertical):
    """Title, :class:`InterMenu`, the highlighted row's detail, :class:`EditLine`.

    ``rows`` and ``heading`` are reactive and bound from the screen (``data_bind``): the
    screen assigns the model's rows and title, the panel shows them (the highlight kept on
    the same row by key)."""

    #: The INTER menu of the model shown.
    rows: var[tuple[MenuRow, ...]] = var(tuple, init=False)
    #: The title over it.
    heading: var[Heading] = var(Heading, init=False)

    class EditRequested(Message):
        """Enter (or a click) on the highlighted row: ``row`` is to be edited or switched."""

        def __init__(self, row: MenuRow) -> None:
            super().__init__()
            self.row = row

    class Highlighted(Message):
        """The highlight moved to ``row``."""

        def __init__(self, row: MenuRow | None) -> None:
            super().__init__()
            self.row = row

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.outdir_label = "thesis1-out/"

    def compose(self) -> ComposeResult:
        yield Static(id="menu-title", markup=False)
        yield InterMenu(id="menu")
        yield Static(id="detail", markup=False)
        yield EditLine(id="edit")

    @property
    def menu(self) -> InterMenu:
        return self.query_one(InterMenu)

    @property
    def edit_line(self) -> EditLine:
        return self.query_one(EditLine)

    @property
    def current_row(self) -> MenuRow | None:
        return self.menu.current_row

    def watch_rows(self, rows: tuple[MenuRow, ...]) -> None:
        menu = self.menu
        menu.show_rows(rows)
        menu.scroll_to_highlight()
        self.show_detail()

    def select_row(self, index: int) -> None:
        """The highlight on row ``index`` of the rows shown."""
        if self.rows:
            self.menu.select_row(min(index, len(self.rows) - 1))
            self.menu.scroll_to_highlight()
            self.show_detail()

    def watch_heading(self, h: Heading) -> None:
        t = Text(no_wrap=True, overflow="ellipsis")
        if h.wide:
            t.append(" INTER ", style="bold reverse")
        t.append(f" {printable(h.name)}", style="bold")
        t.append(f" · {printable(h.file_label)}", style="italic")
        if h.edited:
            t.append(" ● edited", style="bold yellow")
        if h.sets > 1:
            t.append(f" · set {h.pole_set}/{h.sets}")
        self.query_one("#menu-title", Static).update(t)

    def show_detail(self, refusal: str | None = None) -> None:
        row = self.current_row
        detail = self.query_one("#detail", Static)
        if row is None:
            detail.update("")
            return
        t = Text()
        t.append(f"{row.key}-" if row.key else "", style="bold")
        t.append(row.label, style="bold")
        t.append(f" = {printable(row.value)}")
        if row.shown_unit:
            t.append(f" {row.shown_unit}")
        if row.kind == RowKind.PLOTTER:
            t.append(f"\nwrites to {printable(self.outdir_label)}", style="italic")
        if row.hint:
            t.append(f"\n{printable(row.hint)}", style="dim")
        hint = "enter: switch" if row.is_toggle else "enter: edit"
        t.append(f"  ({hint})", style="dim")
        if refusal:
            t.append(f"\nrefused: {printable(refusal)}", style="bold red")
        detail.update(t)

    # -- editing ----------------------------------------------------------------------------

    @property
    def editing(self) -> bool:
        return self.edit_line.active

    def start_edit(self, row: MenuRow, extra: str = "") -> None:
        self.query_one("#detail", Static).display = False
        self.edit_line.start(row, extra)
        self.screen.set_focus(self.edit_line.input)        # now: the next key is typed
        self.menu.scroll_to_highlight()

    def end_edit(self) -> None:
        self.edit_line.stop()
        self.query_one("#detail", Static).display = True
        self.screen.set_focus(self.menu)
        self.show_detail()

    def refuse(self, reason: str) -> None:
        """Say why the value was refused: on the edit line when editing, else in the detail."""
        if self.editing:
            self.edit_line.refuse(printable(reason))
        else:
            self.show_detail(refusal=reason)

    @on(OptionList.OptionSelected, "#menu")
    def _selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        row = self.current_row
        if row is not None:
            self.post_message(self.EditRequested(row))

    @on(OptionList.OptionHighlighted, "#menu")
    def _highlighted(self, event: OptionList.OptionHighlighted) -> None:
        event.stop()
        self.show_detail()
        self.post_message(self.Highlighted(self.current_row))
