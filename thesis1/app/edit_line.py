"""The edit line under the INTER menu: the prompt (INTER's own words and the unit), the value
being typed, and the reason it was refused."""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.message import Message
from textual.widgets import Input, Static
from textual.widgets.input import Selection

from .inter import MenuRow


class EditLine(Vertical):
    """Shown while a parameter is edited.  Enter submits, escape gives up.

    The input has the focus while editing: the value typed replaces the old one, which is
    selected when the edit starts.
    """

    DEFAULT_CSS = """
    EditLine { height: auto; display: none; }
    EditLine.-active { display: block; }
    EditLine #edit-prompt { height: auto; text-style: bold; }
    EditLine #edit-row { height: 1; }
    EditLine Input { margin: 0; width: 1fr; }
    EditLine #edit-unit { width: auto; padding: 0 0 0 1; text-style: italic; }
    EditLine #edit-error { height: auto; color: $error; text-style: bold; display: none; }
    EditLine #edit-error.-shown { display: block; }
    """

    BINDINGS = [Binding("escape", "cancel", "cancel edit", show=True,
                        tooltip="give up the edit; the old value stays")]

    class Submitted(Message):
        """Enter on the edit line: ``row`` is to get ``text``."""

        def __init__(self, row: MenuRow, text: str) -> None:
            super().__init__()
            self.row = row
            self.text = text

    class Cancelled(Message):
        """Escape: the edit was given up."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.row: MenuRow | None = None

    def compose(self) -> ComposeResult:
        yield Static(id="edit-prompt", markup=False)
        with Horizontal(id="edit-row"):
            yield Input(id="edit-input", compact=True, select_on_focus=False)
            yield Static(id="edit-unit", markup=False)
        yield Static(id="edit-error", markup=False)

    @property
    def input(self) -> Input:
        return self.query_one("#edit-input", Input)

    def start(self, row: MenuRow, extra: str = "") -> None:
        """Edit ``row``: its prompt, its value selected (typing replaces it, as INTER asked)."""
        self.row = row
        unit = row.shown_unit
        prompt = Text(f"{row.key}-" if row.key else "")
        prompt.append(f"ENTER THE {row.label}")
        if unit:
            prompt.append(f" ({unit})")
        if extra:
            prompt.append(f"\n{extra}", style="dim not bold")
        self.query_one("#edit-prompt", Static).update(prompt)
        self.query_one("#edit-unit", Static).update(unit)
        self.refuse(None)
        inp = self.input
        inp.value = row.edit_text
        inp.selection = Selection(0, len(row.edit_text))
        self.add_class("-active")

    def refuse(self, reason: str | None) -> None:
        """Show why the value was refused (the old value stays), or clear it."""
        err = self.query_one("#edit-error", Static)
        err.update(f"refused: {reason}" if reason else "")
        err.set_class(bool(reason), "-shown")

    @property
    def active(self) -> bool:
        return self.has_class("-active")

    @property
    def text(self) -> str:
        return self.input.value

    def stop(self) -> None:
        self.remove_class("-active")
        self.row = None

    @on(Input.Submitted)
    def _submitted(self, event: Input.Submitted) -> None:
        event.stop()
        if self.row is not None:
            self.post_message(self.Submitted(self.row, event.value))

    def action_cancel(self) -> None:
        self.stop()
        self.post_message(self.Cancelled())
