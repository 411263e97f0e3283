"""What the Pilot tests share: running an async test, waiting for the app to settle, a
writable copy of the bundled models file (no Textual imported here)."""

from __future__ import annotations

import asyncio
import functools
import shutil

from tests.thesis_data import MODELS_TOML


def aio(test):
    """Run an async test in its own event loop (no pytest-asyncio needed)."""
    @functools.wraps(test)
    def wrapper(*args, **kwargs):
        return asyncio.run(test(*args, **kwargs))
    return wrapper


async def workers_done(app) -> None:
    """Until every worker the app runs now has ended — finished, failed or cancelled.
    (Textual's ``app.workers.wait_for_complete()`` raises WorkerCancelled when one of them was
    cancelled: a figure replaced by a newer one, a run by a new edit, which is the app working
    as meant; a worker that failed still raises WorkerFailed here.)"""
    from textual.worker import WorkerCancelled

    for worker in [w for w in app.workers if not w.is_finished]:
        try:
            await worker.wait()
        except WorkerCancelled:
            pass


async def settle(app, pilot) -> None:
    """Until the engine's workers are done and what they posted is shown (twice: a finished
    run starts the plot workers)."""
    await workers_done(app)
    await pilot.pause()
    await workers_done(app)
    await pilot.pause()


def copy_models(tmp_path, name="m.toml"):
    """The bundled models file copied to ``tmp_path`` (a file the app may save to)."""
    src = tmp_path / name
    shutil.copy(MODELS_TOML, src)
    return src


async def until(pilot, condition, seconds: float = 60.0, what: str = "the condition") -> None:
    """Let the app run (``pilot.pause()``, no fixed sleep) until ``condition()`` holds; a test
    failure, not a hang, when it does not within ``seconds``."""
    import time

    import pytest

    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"{what} did not happen within {seconds:g} s")
        await pilot.pause()


async def saved(pilot, app) -> None:
    """Until the save started (the app's save runs in a worker: thesis1.app.saving) has ended
    and what it said is shown (a notice, the conflict dialog)."""
    await until(pilot, lambda: not app.saving.running, what="the save")
    await pilot.pause()


async def edit_row(pilot, app, field: str, text: str) -> None:
    """Edit the menu row of ``field`` to ``text`` as a user would (the palette's "edit: …",
    the keys typed as a fast typist types them, enter) and wait for the run it starts."""
    from textual.widgets import Input

    app.screen.edit_field(field)
    await pilot.pause()
    assert app.screen.focused is app.screen.query_one("#edit-input", Input)
    await typed_and_settled(pilot, app, [*text, "enter"])


async def typed_and_settled(pilot, app, keys) -> None:
    """``keys`` typed in one burst (tests.app.app_helpers.typed_at_once: each key posted
    without waiting for the one before, as a fast typist or a paste sends them; Pilot.press
    waits twice for the process to look idle after every key), read by the widget they went
    to, and the run they started settled."""
    from tests.app.app_helpers import typed_at_once

    await typed_at_once(pilot, list(keys))
    await pilot.pause()
    await settle(app, pilot)


def big_robust_model(tmp_path, n=60, m=3):
    """A 60-state model with robust placement: Tits–Yang runs for many seconds in the engine's
    process (the long work the app must be able to end)."""
    import numpy as np

    rng = np.random.default_rng(1)
    A, B = rng.standard_normal((n, n)).round(3), rng.standard_normal((n, m)).round(3)

    def rows(M):
        return "[" + ", ".join("[" + ", ".join(repr(float(x)) for x in r) + "]"
                               for r in M) + "]"

    poles = [-(1 + 0.5 * k) for k in range(n)]
    src = tmp_path / "big.toml"
    src.write_text(f'[[model]]\nname = "big"\nA = {rows(A)}\nB = {rows(B)}\n'
                   f'poles = {poles}\nmethod = "robust"\n')
    return src


def terminated(exitcode: int | None) -> bool:
    """The engine's process was ended, not finished (0) nor failed by itself (1): by a signal
    (negative), or 255 — multiprocessing's forkserver reports that when the status pipe
    closes before the child's signal is written (popen_forkserver's EOF case)."""
    return exitcode is not None and (exitcode < 0 or exitcode == 255)


def model_table(text: str, name: str) -> str:
    """The ``[[model]]`` table of ``name`` in a models file's text (up to the next one)."""
    start = text.index(f'name = "{name}"')
    end = text.find("[[model]]", start)
    return text[start: end if end >= 0 else len(text)]


class Tmux:
    """The app in a real terminal: a tmux server of its own (``-L``), one window of ``size``
    running ``command``; :meth:`send` types keys (one ``send-keys``: one burst), :meth:`screen`
    reads what the terminal shows.  Skips the test when tmux is not installed."""

    def __init__(self, command: str, cwd, size=(120, 40), env: dict | None = None) -> None:
        import os
        import shutil
        import subprocess

        import pytest

        if shutil.which("tmux") is None:
            pytest.skip("tmux is not installed")
        import itertools

        Tmux.made = getattr(Tmux, "made", itertools.count())
        self.socket = f"thesis1-test-{os.getpid()}-{next(Tmux.made)}"
        self._run = subprocess.run
        full_env = {**os.environ, "TERM": "xterm-256color", **(env or {})}
        full_env.pop("TMUX", None)
        self.env = full_env
        w, h = size
        self.tmux("new-session", "-d", "-x", str(w), "-y", str(h), "-c", str(cwd),
                  command)
        self.tmux("set-option", "-g", "remain-on-exit", "on")

    def tmux(self, *args: str) -> str:
        return self._run(["tmux", "-L", self.socket, *args], check=True, capture_output=True,
                         text=True, env=self.env).stdout

    def send(self, *keys: str) -> None:
        """``keys`` in one ``send-keys`` (tmux key names: Enter, C-u, BSpace; text as is)."""
        self.tmux("send-keys", *keys)

    def screen(self) -> str:
        return self.tmux("capture-pane", "-p")

    def record(self, path) -> None:
        """From now on, every byte the program writes to the terminal is appended to
        ``path``."""
        import shlex

        self.tmux("pipe-pane", "-o", f"cat >> {shlex.quote(str(path))}")

    def status(self, seconds: float = 10.0) -> str:
        """The exit status of the program once it has ended ("signal N" when a signal ended
        it): waits until tmux has it."""
        import time

        deadline = time.monotonic() + seconds
        while True:
            status, sig = (self.tmux("display-message", "-p",
                                     "#{pane_dead_status}|#{pane_dead_signal}").strip()
                           .split("|"))
            if status or sig or time.monotonic() > deadline:
                return status or (f"signal {sig}" if sig else "")
            time.sleep(0.05)

    def pane_pid(self) -> int:
        return int(self.tmux("display-message", "-p", "#{pane_pid}").strip())

    def dead(self) -> bool:
        return self.tmux("display-message", "-p", "#{pane_dead}").strip() == "1"

    def wait_for(self, condition, seconds: float = 60.0, what: str = "the screen") -> str:
        """The screen once ``condition(screen)`` holds (polled); a test failure after
        ``seconds``."""
        import time

        import pytest

        deadline = time.monotonic() + seconds
        while True:
            text = self.screen()
            if condition(text):
                return text
            if time.monotonic() > deadline:
                pytest.fail(f"{what} did not show within {seconds:g} s; the screen:\n{text}")
            time.sleep(0.05)

    def close(self, seconds: float = 10.0) -> None:
        """Kill the tmux server — the program's terminal goes away — and wait, ``seconds`` at
        most, for the program to end (a deadline, not a speed: it ends in a fraction of a
        second).  One that outlives its terminal is killed (SIGKILL) and the test fails,
        saying which process and how long it ran on: a hang never passes unseen nor stays
        behind loading the machine.  Once the server is gone, a second call does nothing."""
        import os
        import signal
        import subprocess
        import time

        import pytest

        try:
            pid = self.pane_pid()
        except (subprocess.CalledProcessError, ValueError):
            pid = None                          # no server (closed before) or no pane
        started = _start_time(pid) if pid is not None else None
        subprocess.run(["tmux", "-L", self.socket, "kill-server"], check=False,
                       capture_output=True, env=self.env)
        if started is None:                     # it had ended and been reaped already
            return
        killed = time.monotonic()
        while _running(pid, started) and time.monotonic() - killed < seconds:
            time.sleep(0.05)
        if _running(pid, started):
            state = _proc_state(pid)
            os.kill(pid, signal.SIGKILL)
            pytest.fail(f"the program (pid {pid}, {state}) outlived its terminal: still "
                        f"running {time.monotonic() - killed:.1f} s after its tmux server "
                        f"was killed; killed with SIGKILL")


def _stat(pid: int) -> list[str] | None:
    """The fields of ``/proc/PID/stat`` after the command's name (state first), or None when
    there is no such process."""
    from pathlib import Path

    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def _start_time(pid: int) -> str | None:
    """When ``pid`` started (clock ticks since boot: another process that gets the same pid
    later differs), "" where there is no /proc, None when it is not running."""
    import os

    stat = _stat(pid)
    if stat is not None:
        return None if stat[0] == "Z" else stat[19]
    try:
        os.kill(pid, 0)
    except OSError:
        return None
    return ""


def _running(pid: int, started: str) -> bool:
    """Whether the process ``pid`` that started at ``started`` still runs (a zombie has
    ended)."""
    return _start_time(pid) == started


def _proc_state(pid: int) -> str:
    """``pid``'s state and what it waits in, as /proc tells ("state S, wchan futex_wait…")."""
    from pathlib import Path

    stat = _stat(pid)
    try:
        wchan = Path(f"/proc/{pid}/wchan").read_text().strip()
    except OSError:
        wchan = "?"
    return f"state {stat[0] if stat else '?'}, waiting in {wchan or '-'}"


_TOASTS: "weakref.WeakKeyDictionary" = None  # app → its toasts (set on first use)


def spy_toasts(app) -> list[str]:
    """The messages of the toasts ``app`` shows, kept as it shows and clears them — a spy on
    its public ``notify`` and ``clear_notifications`` (Textual's own list is private).  Call it
    before the app runs; :func:`toasts` gives the list again."""
    shown: list[str] = []
    notify, clear = app.notify, app.clear_notifications

    def spied_notify(message, *args, **kwargs):
        shown.append(str(message))
        return notify(message, *args, **kwargs)

    def spied_clear(*args, **kwargs):
        shown.clear()
        return clear(*args, **kwargs)

    import weakref

    global _TOASTS
    if _TOASTS is None:
        _TOASTS = weakref.WeakKeyDictionary()
    app.notify = spied_notify
    app.clear_notifications = spied_clear
    _TOASTS[app] = shown
    return shown


def toasts(app) -> list[str]:
    """The toasts' messages of an app given to :func:`spy_toasts`."""
    return _TOASTS[app]
