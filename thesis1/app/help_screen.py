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


def binding_rows(app: App, nodes: Iterable[DOMNode]) -> list[tuple[str, str]]:
    """(keys, what they do) for every described binding of ``nodes``, in their order.

    A node's own bindings (its class's ``BINDINGS``) come first, in their order, then those
    it inherits.  Bindings with the same description (or tooltip) are one row: "n / →  next
    stage"; the longer ``tooltip`` is used when a binding has one.  A family of more than
    three keys is shown by its ``key_display`` ("1–15" for the ten digit bindings).
    """
    rows: dict[str, tuple[list[str], set[str]]] = {}
    for node in nodes:
        own = [b.key if isinstance(b, Binding) else b[0]
               for b in type(node).__dict__.get("BINDINGS", [])]
        order = {k.strip(): i for i, keys in enumerate(own) for k in keys.split(",")}
        found = [b for bindings in node._bindings.key_to_bindings.values() for b in bindings]
        found.sort(key=lambda b: order.get(b.key, len(order)))
        for b in found:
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
