"""`?`: the keys, listed from the bindings themselves (what the footer shows, and the rest)."""

from __future__ import annotations

import dataclasses
from typing import Iterable, Sequence

from rich.table import Table
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.dom import DOMNode
from textual.widgets import Static

from .dialog import Dialog


def own_bindings(node: DOMNode) -> list[Binding]:
    """The bindings thesis1 itself gives ``node``: the ``BINDINGS`` of its classes that are
    thesis1's (never Textual's own, such as "Focus Previous" or "Copy selected text"), the
    class's own first, in their order."""
    out: list[Binding] = []
    for cls in type(node).__mro__:
        if not cls.__module__.startswith("thesis1."):
            continue
        for b in cls.__dict__.get("BINDINGS", []):
            binding = b if isinstance(b, Binding) else Binding(*b)
            for key in binding.key.split(","):
                out.append(dataclasses.replace(binding, key=key.strip()))
    return out


def binding_rows(app: App, nodes: Iterable[DOMNode]) -> list[tuple[str, str]]:
    """(keys, what they do) for every described binding thesis1 gives ``nodes``, in order.

    Bindings with the same description (or tooltip) are one row: "n / →  next stage"; the
    longer ``tooltip`` is used when a binding has one.  A family of more than three keys is
    shown by its ``key_display`` ("1–15" for the ten digit bindings).
    """
    rows: dict[str, tuple[list[str], set[str]]] = {}
    for node in nodes:
        for b in own_bindings(node):
            what = b.tooltip or b.description
            if not what:
                continue
            actual = app.get_key_display(dataclasses.replace(b, key_display=None))
            keys, displays = rows.setdefault(what, ([], set()))
            if actual not in keys:
                keys.append(actual)
            if b.key_display:
                displays.add(b.key_display)
    out = []
    for what, (keys, displays) in rows.items():
        if len(keys) > 3 and len(displays) == 1:
            keys = list(displays)
        out.append((" / ".join(keys), what))
    return out


class HelpScreen(Dialog[None]):
    """Lists the keys; escape, `q` or `?` closes it."""

    BINDINGS = [Binding("escape,q,question_mark", "close", "close", show=True)]

    def __init__(self, keys: Sequence[tuple[str, str]], intro: str = "") -> None:
        super().__init__()
        self.keys = list(keys)
        self.intro = intro

    def compose(self) -> ComposeResult:
        table = Table.grid(padding=(0, 2))
        table.add_column(style="bold", no_wrap=True)
        table.add_column()
        for key, what in self.keys:
            table.add_row(key, what)
        with VerticalScroll(id="help-box"):
            yield Static("thesis1 — keys", classes="modal-title")
            if self.intro:
                yield Static(self.intro, classes="note", markup=False)
            yield Static(table)

    def action_close(self) -> None:
        self.dismiss(None)
