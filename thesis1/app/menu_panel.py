"""The left panel: the INTER menu of the model shown, its title, the detail of the highlighted
row and the edit line.  It shows rows and collects what the user typed; the screen applies it
(through the session) and decides what follows."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.message import Message
from textual.widgets import OptionList, Static

from ..printable import printable
from .edit_line import EditLine
from .inter import MenuRow
from .inter_menu import InterMenu

__all__ = ["MenuPanel"]


class MenuPanel(Vertical):
    """Title, :class:`InterMenu`, the highlighted row's detail, :class:`EditLine`."""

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

    def show(self, rows: Sequence[MenuRow], index: int | None = None) -> None:
        """The rows of the model shown; the highlight on row ``index`` (None: kept by key)."""
        menu = self.menu
        menu.show_rows(rows)
        if index is not None and rows:
            menu.select_row(min(index, len(rows) - 1))
        menu.scroll_to_highlight()
        self.show_detail()

    def title(self, name: str, file_label: str, edited: bool, pole_set: int, sets: int,
              wide: bool) -> None:
        t = Text(no_wrap=True, overflow="ellipsis")
        if wide:
            t.append(" INTER ", style="bold reverse")
        t.append(f" {printable(name)}", style="bold")
        t.append(f" · {printable(file_label)}", style="italic")
        if edited:
            t.append(" ● edited", style="bold yellow")
        if sets > 1:
            t.append(f" · set {pole_set}/{sets}")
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
        if row.kind == "plotter":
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
