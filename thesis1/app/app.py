"""The thesis1 App: the session it shares with its screen, the notices, the save, signals and
quitting; its one screen is :class:`~thesis1.app.inter_screen.InterScreen`."""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import sys
import time
from pathlib import Path
from typing import Sequence

from textual import events
from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from ..model import Model
from ..printable import printable
from .engine import in_process, prepare
from .hangup import hangup_safe
from .inter_screen import InterScreen
from .saving import SaveFlow
from .session import Session

__all__ = ["Thesis1App"]


def _stderr_is_terminal() -> bool:
    try:
        return os.isatty(2)
    except OSError:
        return False


class Thesis1App(App):
    """``Thesis1App(path, models, model_name=None)``: the app on the models of ``path``."""

    CSS_PATH = "thesis1.tcss"
    TITLE = "thesis1"
    BINDINGS = [
        Binding("ctrl+p", "command_palette", "palette", priority=True,
                tooltip="the command palette: a stage, a model, a method, the desired form, "
                        "a pole set, any parameter, the theme"),
        Binding("ctrl+q", "quit", "quit", show=False, priority=True,
                tooltip="quit (asks first when there are unsaved edits)"),
    ]

    def __init__(self, path: str, models: Sequence[Model], model_name: str | None = None,
                 outdir: str | Path = "thesis1-out") -> None:
        super().__init__()
        self.session = Session(path, models, model_name, outdir)
        # The engine's processes (multiprocessing's resource tracker: an interpreter started,
        # ~50 ms of CPU) are readied after the first frame (InterScreen); before the app runs
        # when a run in a process may come at once (a model of the file runs in one: the
        # warm-up) or when stderr is not the terminal (the tracker keeps the stderr it is
        # given; during the run it would be the terminal the app draws on).
        self.engine_ready = False
        if not _stderr_is_terminal() or any(in_process(m) for m in models):
            self.ready_engine()
        self.last_notice: tuple[str, int, float] | None = None
        self.lasting_until = 0.0
        self.saving = SaveFlow(self)

    def ready_engine(self) -> None:
        """:func:`~thesis1.app.engine.prepare`, once, with ``sys.stderr`` the process's own for
        the call (Textual's capture of it has no descriptor)."""
        if self.engine_ready:
            return
        with contextlib.redirect_stderr(sys.__stderr__):
            prepare()
        self.engine_ready = True

    # The session's state, by the names the app has always had (read by the tests).
    @property
    def path(self) -> str:
        return self.session.path

    @property
    def models(self) -> dict[str, Model]:
        return self.session.models

    @property
    def undo_stack(self) -> dict[str, list[Model]]:
        return self.session.undo_stack

    @property
    def outdir(self) -> Path:
        return self.session.outdir

    @property
    def current_model(self) -> Model:
        return self.session.model

    @property
    def pole_set(self) -> int:
        return self.session.pole_set

    @property
    def file_label(self) -> str:
        return self.session.file_label

    @property
    def outdir_label(self) -> str:
        return self.session.outdir_label

    def model_list(self) -> list[Model]:
        return self.session.model_list()

    def is_edited(self, name: str) -> bool:
        return self.session.is_edited(name)

    def edited_names(self) -> set[str]:
        return self.session.edited_names()

    def get_default_screen(self) -> Screen:
        return InterScreen()

    async def on_event(self, event: events.Event) -> None:
        """Keys and pastes for the main screen go to it one at a time, in the order they came
        (:meth:`InterScreen.take_input`); the rest as Textual routes them."""
        if isinstance(event, (events.Key, events.Paste)) and not event.is_forwarded:
            screen = self.screen
            try:
                taken = isinstance(screen, InterScreen) and await screen.take_input(event)
            except Exception as e:  # noqa: BLE001 — shown; the app and its edits stay
                self.notice(f"{type(e).__name__}: {e}", title="unexpected error",
                            severity="error", timeout=10)
                taken = True
            if taken:
                self.app_focus = True
                return
        await super().on_event(event)

    def on_load(self) -> None:
        """Before the terminal is touched: SIGTERM, SIGHUP and SIGINT end the app as q does —
        the engine's process ended, the terminal given back (Textual's driver leaves the
        alternate screen, turns the mouse off and the cursor on) — with exit status 128 + the
        signal.  A terminal that goes away ends it as SIGHUP does (:meth:`get_driver_class`)."""
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
            with contextlib.suppress(ValueError, RuntimeError, NotImplementedError):
                loop.add_signal_handler(sig, self.signalled, sig)

    def signalled(self, sig: int) -> None:
        if self.return_code is None:            # the first reason to end is the one told
            self.quit_now(return_code=128 + sig)

    def get_driver_class(self):
        """Textual's driver for the platform, made safe for a terminal that goes away: the
        app ends (129, as on SIGHUP) instead of hanging on writes to it
        (:mod:`thesis1.app.hangup`)."""
        return hangup_safe(super().get_driver_class())

    def on_mount(self) -> None:
        removed = self.session.leftovers_removed
        if removed:
            self.notice(f"removed what an interrupted save left: "
                        f"{', '.join(printable(p.name) for p in removed)}")

    def get_system_commands(self, screen: Screen):
        for command in super().get_system_commands(screen):
            if command.title not in ("Keys", "Quit"):    # our help lists every key; q asks
                yield command
        if isinstance(screen, InterScreen):
            yield SystemCommand("Help", "the keys of thesis1", screen.action_help)
            yield SystemCommand("Quit", "quit (asks first when there are unsaved edits)",
                                screen.action_request_quit)

    # -- notices ---------------------------------------------------------------------------


    def notice(self, message: str, *, title: str = "", severity: str = "information",
               timeout: float | None = None) -> None:
        """A short notice in a toast (over the menu, never over the stage panel); text from
        files in it is escaped.

        Routine notices (severity "information") replace the one before — unless a warning or
        an error is still shown — and the same notice again counts up ("… ×3")."""
        message = printable(message, keep_newlines=True)
        routine = severity == "information"
        now = time.monotonic()
        count = 1
        if routine and self.last_notice is not None:
            text, n, until = self.last_notice
            if text == message:
                count = n + 1
            if now >= self.lasting_until:
                self.clear_notifications()
        shown = message if count == 1 else f"{message} (×{count})"
        timeout = timeout if timeout is not None else (3 if routine else 8)
        if routine:
            self.last_notice = (message, count, now + timeout)
        else:
            self.lasting_until = max(self.lasting_until, now + timeout)
        self.notify(shown, title=printable(title), severity=severity, timeout=timeout,
                    markup=False)

    def clear_notice(self) -> None:
        """Take back the last routine notice (it is answered: the comparison is shown)."""
        if self.last_notice is not None and time.monotonic() >= self.lasting_until:
            self.clear_notifications()
        self.last_notice = None

    # -- files -----------------------------------------------------------------------------

    def save(self, target: str, then=None, resolve=None, shown=None) -> None:
        """Save the edits to ``target`` in a worker (:mod:`thesis1.app.saving`); say what was
        written.  An edited value that the file changed too is asked about first.
        ``then(ok)`` is called when the save is done or given up, ``shown(came)`` when the
        models changed by it (``came``: those whose values came from the file) are to be
        shown again — the screen that asked for the save passes its own."""
        self.saving.start(target, then, resolve, shown)

    # -- quitting --------------------------------------------------------------------------

    def quit_now(self, return_code: int = 0) -> None:
        """Quit: a computation still going is ended as its screen is unmounted (its process
        too: :meth:`InterScreen.on_unmount`)."""
        self.exit(return_code=return_code)

    async def action_quit(self) -> None:
        """ctrl+q asks first too, when there are unsaved edits (on the main screen: its own
        quit; over a dialog it quits now)."""
        if isinstance(self.screen, InterScreen):
            await self.run_action("screen.request_quit")
        else:
            self.quit_now()
