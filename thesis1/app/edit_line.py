"""The edit line under the INTER menu: the prompt (INTER's own words and the unit), the value
being typed, and the reason it was refused."""

from __future__ import annotations

from rich.text import Text
from textual import events, on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.message import Message
from textual.widgets import Input, Static
from textual.widgets.input import Selection

from .menu_rows import MenuRow

__all__ = ["EditLine", "EditInput", "INPUT_KEYS"]


def _input_keys() -> dict[str, str]:
    """Input's own editing keys (its public ``BINDINGS``): key → action, one key each."""
    keys: dict[str, str] = {}
    for b in Input.BINDINGS:
        binding = b if isinstance(b, Binding) else Binding(*b)
        for key in binding.key.split(","):
            keys.setdefault(key.strip(), binding.action)
    return keys


#: The keys the edit line edits with (Input's bindings: backspace, ctrl+u, ←, home, …), applied
#: by :meth:`EditInput.apply_key` in the order they arrive.  enter and escape are the edit
#: line's own (submit, give up).
INPUT_KEYS = {k: a for k, a in _input_keys().items() if k != "enter"}


class EditInput(Input):
    """The edit line's input: every key it edits with is applied in its key handler, in the
    order the keys came.

    Textual 8.2.8's Input inserts a printable key in its key handler but runs backspace, ctrl+u
    and the arrows through the binding chain, a round trip through the parents' queues that a
    printable key typed after it overtakes (Textual issue #6605): a burst of Backspace then
    ``600001`` became 60000.  Here both kinds are applied at once, through Input's public
    editing methods and actions.
    """

    async def apply_key(self, event: events.Key) -> bool:
        """Apply ``event`` to the text now; False when it is not an editing key."""
        if event.is_printable and event.character is not None:
            start, end = self.selection
            if start == end:
                self.insert_text_at_cursor(event.character)
            else:
                self.replace(event.character, *self.selection)
            return True
        action = INPUT_KEYS.get(event.key)
        if action is None:
            return False
        await self.run_action(action)
        return True

    def apply_paste(self, text: str) -> None:
        """A paste: its first line replaces the selection (as Input does)."""
        lines = text.splitlines()
        if lines:
            self.replace(lines[0], *self.selection)

    async def on_key(self, event: events.Key) -> None:
        """A key that reached the input by Textual's own forwarding: applied here, in order."""
        if await self.apply_key(event):
            event.prevent_default()
            event.stop()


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
            yield EditInput(id="edit-input", compact=True, select_on_focus=False)
            yield Static(id="edit-unit", markup=False)
        yield Static(id="edit-error", markup=False)

    @property
    def input(self) -> EditInput:
        return self.query_one("#edit-input", EditInput)

    async def take_key(self, event: events.Key) -> str | None:
        """A key while editing, applied now (the app hands each key here in the order it
        came): "submit" for enter, "cancel" for escape, "edited" for an editing key; None
        when the key is not the edit line's (the palette, quitting)."""
        if event.key == "enter":
            return "submit"
        if event.key == "escape":
            return "cancel"
        return "edited" if await self.input.apply_key(event) else None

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
