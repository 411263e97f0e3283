"""The terminal driver made safe for a terminal that goes away (an SSH session dropped, a tmux
server killed): the app ends, with exit status 129 as a SIGHUP ends it, instead of hanging.

What happened without it (Textual's Linux driver): when a terminal hangs up, the kernel sends
its session leader SIGHUP *and* SIGCONT.  The driver takes any SIGCONT for the end of a
suspension (SIGTSTP) and starts its application mode again, over the one running: a second
output thread and a second input thread (a stray ``kill -CONT`` did the same).  On the hung-up terminal the new output thread dies at its
first write (EIO); its queue holds 30 writes, and the 31st — the start's own, a few frames,
the shutdown's last — blocks the app's thread for ever: the process outlived its terminal,
deaf to SIGTERM (the event loop that would handle it is the blocked thread).  The first
output thread dies the same way at its first write after a hang-up without SIGCONT, and the
31st write after that blocks as well.

:func:`hangup_safe` gives the driver class the app runs with, through Driver's public methods:

- after SIGCONT it resumes only what a suspension stopped, and only on a terminal still there;
- once the terminal is gone it writes nothing more and leaves its output thread alone at
  close, so that no write waits on a thread that has died;
- the first time it finds the terminal gone — at a write, or woken by the hang-up itself in
  a thread of its own that waits for it, for an app that writes nothing — it sends the
  process SIGHUP (unless the app is already ending), so that the app ends as a hang-up ends
  it whether the kernel's SIGHUP came or not (it goes to the session's leader: a shell that
  ignores it passes none on, and Textual's input thread, reading end-of-file from the
  hung-up terminal over and over, would spin for ever).  Nothing is saved: an edit not saved
  is lost, as on any signal.

Plain module: no Textual import (the base class is given).
"""

from __future__ import annotations

import os
import select
import signal
import sys
import threading

__all__ = ["hangup_safe", "is_terminal"]


def is_terminal(fd: int | None) -> bool:
    """Whether ``fd`` is a terminal that is still there (a hung-up one answers EIO)."""
    if fd is None:
        return False
    try:
        return os.isatty(fd)
    except OSError:
        return False


def _output_fd() -> int | None:
    """The descriptor Textual's driver draws on (``sys.__stderr__``'s)."""
    try:
        return sys.__stderr__.fileno()
    except (AttributeError, OSError, ValueError):
        return None


class HangupSafe:
    """What :func:`hangup_safe` puts over a Textual driver class (public methods only)."""

    def __init__(self, app, *args, **kwargs) -> None:
        super().__init__(app, *args, **kwargs)
        self.owner = app
        self.output_fd = _output_fd()
        self.on_terminal = is_terminal(self.output_fd)
        self.terminal_lost = False
        self.suspended = False
        self.watcher: threading.Thread | None = None

    def terminal_gone(self) -> bool:
        """Whether the terminal the app drew on has gone (checked each time until it has;
        the first time, the app is told by a SIGHUP)."""
        if not self.terminal_lost and self.on_terminal and not is_terminal(self.output_fd):
            self.terminal_lost = True
            if getattr(self.owner, "return_code", None) is None:   # not already ending
                os.kill(os.getpid(), signal.SIGHUP)
        return self.terminal_lost

    def watch_terminal(self) -> None:
        """Wait (in its own thread, without reading: the input thread reads) until the
        terminal hangs up — poll reports POLLHUP or POLLERR on it — then see it gone.  A wake
        on a terminal still there (poll does not work on macOS's terminals) ends the watch."""
        poller = select.poll()
        poller.register(self.output_fd, 0)          # no event asked: only a hang-up or error
        try:
            poller.poll()
        except OSError:
            return
        self.terminal_gone()

    def start_application_mode(self) -> None:
        super().start_application_mode()
        if self.on_terminal and self.watcher is None and hasattr(select, "poll"):
            self.watcher = threading.Thread(target=self.watch_terminal, daemon=True,
                                            name="thesis1-terminal-watch")
            self.watcher.start()

    def write(self, data: str) -> None:
        if not self.terminal_gone():
            super().write(data)

    def close(self) -> None:
        if not self.terminal_gone():
            super().close()

    def suspend_application_mode(self) -> None:
        super().suspend_application_mode()
        self.suspended = True

    def resume_application_mode(self) -> None:
        if self.suspended and not self.terminal_gone():
            self.suspended = False
            super().resume_application_mode()


def hangup_safe(driver_class: type) -> type:
    """``driver_class`` (the one Textual chose for the platform) with :class:`HangupSafe`
    over it."""
    return type(f"HangupSafe{driver_class.__name__}", (HangupSafe, driver_class), {})
