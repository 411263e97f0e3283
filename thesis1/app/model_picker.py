"""`m`: pick another model of the file."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from ..model import Model
from ..printable import printable
from .dialog import Dialog


class ModelPicker(Dialog[str | None]):
    """The models of the file (edited ones marked •); enter picks, escape keeps the current."""

    BINDINGS = [Binding("escape", "dismiss_none", "cancel")]

    def __init__(self, models: Sequence[Model], current: str, edited: set[str]) -> None:
        super().__init__()
        self.models = list(models)
        self.current = current
        self.edited = edited

    def compose(self) -> ComposeResult:
        options = []
        for m in self.models:
            t = Text()
            t.append("• " if m.name in self.edited else "  ", style="bold yellow")
            t.append(printable(m.name), style="bold")
            kind = "rotor" if m.is_rotor else f"system n={m.n} m={m.m}"
            t.append(f"  ({kind}, {len(m.pole_sets)} pole set"
                     f"{'s' if len(m.pole_sets) > 1 else ''})", style="dim")
            if m.description:
                t.append(f"\n    {printable(m.description)}", style="italic")
            options.append(Option(t))
        with Vertical(id="picker-box"):
            yield Static("Models — enter picks, escape cancels", classes="modal-title")
            yield OptionList(*options, id="picker")

    def on_mount(self) -> None:
        picker = self.query_one("#picker", OptionList)
        names = [m.name for m in self.models]
        if self.current in names:
            picker.highlighted = names.index(self.current)
        picker.focus()

    @on(OptionList.OptionSelected)
    def _picked(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(self.models[event.option_index].name)

    def action_dismiss_none(self) -> None:
        self.dismiss(None)
