"""The base of the app's dialogs: a modal screen that closes once."""

from __future__ import annotations

from typing import TypeVar

from textual.await_complete import AwaitComplete
from textual.screen import ModalScreen

ResultType = TypeVar("ResultType")


class Dialog(ModalScreen[ResultType]):
    """A modal screen whose :meth:`dismiss` acts once.

    A second enter (key repeat, a paste) can arrive before the first dismissal has popped the
    screen; dismissing again would pop the screen below it.  Later calls are ignored.
    """

    _dismissed = False

    def dismiss(self, result: ResultType | None = None) -> AwaitComplete:
        if self._dismissed:
            return AwaitComplete()
        self._dismissed = True
        return super().dismiss(result)
