"""Saving found values edited here that another program changed in the file too: keep mine,
take theirs, or cancel the save."""

from __future__ import annotations

from typing import Any, Sequence

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, Static

from ..model.merge import Conflict
from ..printable import printable
from .dialog import Dialog

__all__ = ["ConflictDialog", "conflict_lines"]


def _value(v: Any) -> str:
    return "(not set)" if v is None else printable(v)


def conflict_lines(conflicts: Sequence[Conflict]) -> str:
    """One line per conflict: model, key, what the app has, what the file now has."""
    return "\n".join(f"{printable(c.model)} {c.key}: mine {_value(c.mine)}, "
                     f"in the file now {_value(c.theirs)} (was {_value(c.base)})"
                     for c in conflicts)


class ConflictDialog(Dialog[str]):
    """Dismisses with "mine", "theirs" or "cancel"."""

    BINDINGS = [
        Binding("m", "choose('mine')", "keep mine"),
        Binding("t", "choose('theirs')", "take theirs"),
        Binding("escape,c", "choose('cancel')", "cancel the save"),
    ]

    def __init__(self, path: str, conflicts: Sequence[Conflict]) -> None:
        super().__init__()
        self.path = path
        self.conflicts = list(conflicts)

    def compose(self) -> ComposeResult:
        with Vertical(id="confirm-box"):
            yield Static("Changed in the file too", classes="modal-title")
            yield Static(f"{printable(self.path)} changed since it was loaded; these edited "
                         f"values changed there too:\n{conflict_lines(self.conflicts)}",
                         markup=False, id="confirm-text")
            with Horizontal(id="confirm-buttons"):
                yield Button("m: keep mine", id="mine", variant="primary", compact=True)
                yield Button("t: take theirs", id="theirs", compact=True)
                yield Button("c: cancel", id="cancel", compact=True)

    @on(Button.Pressed)
    def _pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id)

    def action_choose(self, choice: str) -> None:
        self.dismiss(choice)
