"""The command palette's thesis1 commands (ctrl+p): jump to a stage, open a model, choose the
placement method or DEIG's desired form, another pole set, undo, redo, revert, copy K, export
the design, sweep a bearing parameter with K held, edit any parameter."""

from __future__ import annotations

from functools import partial
from typing import Any, Callable, Iterator

from textual.command import DiscoveryHit, Hit, Hits, Provider

from ..model import DESIRED_FORMS, METHODS
from ..printable import printable

_FORM_HELP = {"companion": "DEIG's desired closed loop as one companion block (THESIS1)",
              "blocks": "DEIG's desired closed loop as one block per input"}


class InterCommands(Provider):
    """Commands of the main screen (the screen the palette was opened on)."""

    def _commands(self) -> Iterator[tuple[str, Callable[[], Any], str]]:
        screen: Any = self.screen
        app: Any = self.app
        if not hasattr(screen, "goto_stage"):
            return
        try:
            from ..placement import DESCRIPTIONS
        except ImportError:             # the palette works without the methods' words
            DESCRIPTIONS = {}
        model = screen.model
        for name in screen.names:
            yield f"stage: {name}", partial(screen.goto_stage, name), f"show {name}"
        for m in app.model_list():
            if m.name != model.name:
                yield (f"model: {printable(m.name)}", partial(screen.open_model, m.name),
                       printable(m.description) or "open this model of the file")
        for method in METHODS:
            if method != model.method:
                yield (f"method: {method}", partial(screen.set_value, "method", method),
                       DESCRIPTIONS.get(method, "use this placement method"))
        form = getattr(model, "desired_form", None)
        if form is not None:
            for f in DESIRED_FORMS:
                if f != form:
                    yield (f"desired form: {f}", partial(screen.set_value, "desired_form", f),
                           _FORM_HELP.get(f, "DEIG's desired form"))
        for k in range(1, len(model.pole_sets) + 1):
            if k != screen.pole_set:
                yield (f"pole set: {k}", partial(screen.goto_pole_set, k),
                       f"the model's pole set {k}")
        yield "undo", screen.action_undo, "the last edit of this model, undone (u)"
        yield "redo", screen.action_redo, "the edit last undone, again (U)"
        if app.is_edited(model.name):
            yield (f"revert: model {printable(model.name)}", screen.action_revert,
                   f"back to {printable(app.file_label)}, as read or last saved (u undoes it)")
        yield ("copy K as NumPy", partial(screen.action_copy_gain, "numpy"),
               "GAIN's K to the clipboard as np.array([...]), every digit (y)")
        yield ("copy K as MATLAB", partial(screen.action_copy_gain, "matlab"),
               "GAIN's K to the clipboard as [a b; c d], every digit")
        from .sweep_screen import design_commands
        yield from design_commands(screen)          # export, the closed-loop sweep
        for row in screen.menu_rows():
            if row.is_toggle:
                continue
            key = f"{row.key} " if row.key else ""
            yield (f"edit: {key}{row.label}", partial(screen.edit_field, row.field, row.kind),
                   f"now {printable(row.value)} {row.shown_unit}".rstrip())

    async def discover(self) -> Hits:
        for text, command, help_text in self._commands():
            yield DiscoveryHit(text, command, help=help_text)

    async def search(self, query: str) -> Hits:
        matcher = self.matcher(query)
        for text, command, help_text in self._commands():
            score = matcher.match(text)
            if score > 0:
                yield Hit(score, matcher.highlight(text), command, text=text, help=help_text)
