"""The app's save: the pipeline (:func:`thesis1.model.store.save_edits`) run in a worker
thread, so that the screen answers keys while a large file is saved; its progress and its end
said in notices; a value both changed asked about (keep mine, take theirs, cancel).

The edits are taken when the save starts; a model edited again while it is being saved keeps
that edit (:meth:`thesis1.app.session.Session.saved_as`).  One save at a time: `s` while one
is under way says so.  Whatever goes wrong is said in a notice and the app stays up.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Mapping

from ..model import ModelError
from .session import is_bundled, shown_path

if TYPE_CHECKING:                   # the save machinery (tomlkit): imported by a save
    from ..model.store import SaveConflict, Saved

__all__ = ["SaveFlow", "progress_text"]

#: What the notice says of each step of the pipeline.
STEPS = {"reading": "reading the file", "merging": "merging the edits",
         "checking": "checking the {total:,} models", "writing": "writing"}


def progress_text(where: str, step: str, done: int, total: int) -> str:
    """The progress notice: ``saving ./m.toml: checking the 2,000 models…``."""
    return f"saving {where}: {STEPS.get(step, step).format(total=total)}…"


class SaveFlow:
    """The save of one app, start to end."""

    def __init__(self, app) -> None:
        self.app = app
        self.worker = None
        #: The last progress step the worker reported (tests wait on it).
        self.step: str | None = None

    @property
    def running(self) -> bool:
        return self.worker is not None

    def start(self, target: str, then: Callable[[bool], None] | None = None,
              resolve: Mapping[tuple[str, str], str] | None = None,
              shown: Callable[[list[str]], None] | None = None) -> None:
        """Save the session's edits into ``target`` in a worker; ``then(ok)`` when the save
        is done or given up; ``shown(came)`` (on the event loop) when it ended, ``came``
        naming the models whose values came from the file (the screen shows them)."""
        if self.running:
            self.app.notice("a save is under way: wait for it to end", severity="warning")
            if then is not None:
                then(False)
            return
        session = self.app.session
        edits = session.edits()
        before = session.path
        where = shown_path(target)
        self.step = None
        self.app.notice(progress_text(where, "reading", 0, 1))

        def work() -> None:
            from ..model.store import SaveConflict

            try:
                saved = session.write(edits, target, resolve, progress)
            except SaveConflict as e:
                self._later(self._conflict, target, then, e, shown)
            except ModelError as e:
                self._later(self._failed, str(e), then)
            except Exception as e:  # noqa: BLE001 - said, and the app stays up
                self._later(self._failed, f"{where}: not saved: {type(e).__name__}: {e}; "
                                          f"the file is as it was", then)
            else:
                self._later(self._done, saved, edits, target, before, then, shown)

        def progress(step: str, done: int, total: int) -> None:
            if step != self.step:
                self.step = step
                self._later(self.app.notice, progress_text(where, step, done, total))

        self.worker = self.app.run_worker(work, name="save", group="save", thread=True,
                                          exit_on_error=False)

    def _later(self, function, *args) -> None:
        """Run ``function(*args)`` on the event loop, from the worker (nothing once the app
        has ended)."""
        with contextlib.suppress(RuntimeError):
            self.app.call_from_thread(function, *args)

    def _conflict(self, target: str, then, error: SaveConflict, shown) -> None:
        self.worker = None
        conflicts = error.conflicts

        def answered(choice: str | None) -> None:
            if choice in ("mine", "theirs"):
                self.start(target, then, {(c.model, c.key): choice for c in conflicts}, shown)
            else:
                self.app.notice("not saved: the file is as the other program left it",
                                title="not saved")
                if then is not None:
                    then(False)

        from .conflict_dialog import ConflictDialog

        self.app.push_screen(ConflictDialog(shown_path(target), conflicts), answered)

    def _failed(self, message: str, then) -> None:
        self.worker = None
        self.app.notice(message, title="not saved", severity="error", timeout=10)
        if then is not None:
            then(False)

    def _done(self, saved: Saved, edits, target: str, before: str, then, shown) -> None:
        self.worker = None
        came = self.app.session.saved_as(saved, edits, target)
        where = shown_path(saved.path)
        what = f"wrote {saved.summary()}"
        if came:
            what += f"; the file's other changes came in ({', '.join(came)})"
        if Path(saved.path).resolve() != Path(before).resolve():
            kept = "the bundled models" if is_bundled(before) else Path(before).name
            self.app.notice(f"saved to {where}: {what}; now editing {where} ({kept} "
                            f"unchanged)", timeout=6)
        else:
            self.app.notice(f"saved to {where}: {what}", timeout=6)
        if shown is not None:
            shown(came)
        if then is not None:
            then(True)
