"""`c`: the comparison of the pole-placement methods (:func:`thesis1.analysis.compare.compare`),
its table as ``thesis1 compare`` prints it, and the methods to apply to the model."""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import ScrollableContainer, Vertical
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from ..printable import printable
from .dialog import Dialog


class CompareScreen(Dialog[dict | None]):
    """Shows the comparison's text (rows never wrap: ←/→ scroll it sideways) and lists its
    rows; enter applies the highlighted one to the model (dismisses with the model keys it
    sets, e.g. ``{"method": "robust", "desired_form": "companion"}``), escape closes."""

    BINDINGS = [
        Binding("escape,q,c", "close", "close"),
        Binding("left", "scroll_table(-8)", "scroll", key_display="←", priority=True,
                group=Binding.Group("scroll"), tooltip="scroll the table left"),
        Binding("right", "scroll_table(8)", "scroll", key_display="→", priority=True,
                group=Binding.Group("scroll"), tooltip="scroll the table right"),
        Binding("pageup", "page_table(-1)", "page", show=False),
        Binding("pagedown", "page_table(1)", "page", show=False),
    ]

    def __init__(self, title: str, text: str,
                 choices: list[tuple[str, dict]] | None = None,
                 current: str | None = None) -> None:
        """``choices``: (row label, the model keys that give that row); ``current``: the label
        of the row the model is on now."""
        super().__init__()
        self.title_text = title
        self.text = text
        self.choices = list(choices or [])
        self.methods = [label for label, _ in self.choices]
        self.current = current

    def compose(self) -> ComposeResult:
        with Vertical(id="compare-box"):
            yield Static(printable(self.title_text), classes="modal-title", markup=False)
            with ScrollableContainer(id="compare-table"):
                text = printable(self.text.rstrip("\n"), keep_newlines=True)
                yield Static(Text(text, no_wrap=True, overflow="ignore"),
                             id="compare-text")
            if self.methods:
                yield Static("enter: apply to the model · escape: close", classes="note",
                             markup=False)
                options = []
                for i, m in enumerate(self.methods):
                    t = Text(f"  {m}", style="bold" if m == self.current else "")
                    if m == self.current:
                        t.append("  (the model's now)", style="dim")
                    options.append(Option(t, id=str(i)))
                yield OptionList(*options, id="compare-methods")

    def on_mount(self) -> None:
        if self.methods:
            methods = self.query_one("#compare-methods", OptionList)
            methods.highlighted = (self.methods.index(self.current)
                                   if self.current in self.methods else 0)
            methods.focus()

    @on(OptionList.OptionSelected, "#compare-methods")
    def _apply(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        self.dismiss(dict(self.choices[int(event.option.id)][1]))

    def action_scroll_table(self, cells: int) -> None:
        table = self.query_one("#compare-table", ScrollableContainer)
        table.scroll_relative(x=cells, animate=False)

    def action_page_table(self, pages: int) -> None:
        table = self.query_one("#compare-table", ScrollableContainer)
        table.scroll_relative(y=pages * max(1, table.size.height - 1), animate=False)

    def action_close(self) -> None:
        self.dismiss(None)
