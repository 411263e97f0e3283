"""The base of the app's dialogs: a modal screen that closes once and shows its own keys."""

from __future__ import annotations

from typing import TypeVar

from textual.await_complete import AwaitComplete
from textual.screen import ModalScreen
from textual.widgets import Footer

ResultType = TypeVar("ResultType")


class Dialog(ModalScreen[ResultType]):
    """A modal screen whose :meth:`dismiss` acts once, with a footer of its own keys.

    A second enter (key repeat, a paste) can arrive before the first dismissal has popped the
    screen; dismissing again would pop the screen below it.  Later calls are ignored.  The
    footer is the dialog's (the main screen's footer would list keys that do nothing here).
    """

    _dismissed = False

    def on_mount(self) -> None:
        self.mount(Footer(compact=True, show_command_palette=False))

    def dismiss(self, result: ResultType | None = None) -> AwaitComplete:
        if self._dismissed:
            return AwaitComplete()
        self._dismissed = True
        return super().dismiss(result)
