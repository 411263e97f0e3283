"""`q` with unsaved edits: quit anyway, save first, or stay."""

from __future__ import annotations

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, Static

from ..printable import printable
from .dialog import Dialog


class ConfirmQuit(Dialog[str]):
    """Dismisses with "quit", "save" or "stay"."""

    BINDINGS = [
        Binding("y", "choose('quit')", "quit without saving"),
        Binding("s", "choose('save')", "save, then quit"),
        Binding("n,escape", "choose('stay')", "stay"),
    ]

    def __init__(self, edited: list[str]) -> None:
        super().__init__()
        self.edited = edited

    def compose(self) -> ComposeResult:
        names = ", ".join(printable(n) for n in self.edited)
        who = f"Model {names} has" if len(self.edited) == 1 else f"Models {names} have"
        with Vertical(id="confirm-box"):
            yield Static("Unsaved edits", classes="modal-title")
            yield Static(f"{who} edits that are not saved.\nQuit without saving?",
                         markup=False, id="confirm-text")
            with Horizontal(id="confirm-buttons"):
                yield Button("y: quit", id="quit", variant="error", compact=True)
                yield Button("s: save & quit", id="save", variant="primary", compact=True)
                yield Button("n: stay", id="stay", compact=True)

    @on(Button.Pressed)
    def _pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id)

    def action_choose(self, choice: str) -> None:
        self.dismiss(choice)
