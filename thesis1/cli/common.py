"""What several commands share: loading the models, checking --out before anything runs, the
width of the text."""

from __future__ import annotations

from typing import Sequence


def load(path: str, names: Sequence[str] = (), systems: bool = True):
    """The models of ``path`` named in ``names`` (all when empty), each once, in the order
    first named (``--model III --model III`` runs III once); `ModelError` otherwise.
    ``systems=False``: without the checks that need the numbers (their System not built,
    numpy not loaded: :func:`thesis1.model.build_model`)."""
    from ..model import load_models, select_models

    models = load_models(path, systems)
    return select_models(models, list(dict.fromkeys(names)), path)


class Verdict:
    """The rest of a file's check (:func:`complete`) in a child process, while this one goes
    on (:func:`check_elsewhere`); :meth:`wait` for its answer."""

    def __init__(self, pid: int, fd: int) -> None:
        self.pid, self.fd = pid, fd

    def wait(self):
        """None when every check passed; the first :class:`ModelError` when one did not;
        ``...`` when the child could not tell (anything else went wrong there: the caller
        checks the models itself, which raises what it raises)."""
        import os
        import pickle
        import signal

        chunks = []
        try:
            while chunk := os.read(self.fd, 1 << 16):
                chunks.append(chunk)
        except BaseException:               # ctrl-c, a signal: the answer is not wanted now
            os.kill(self.pid, signal.SIGKILL)
            raise
        finally:
            os.close(self.fd)
            os.waitpid(self.pid, 0)
        try:
            answer = pickle.loads(b"".join(chunks))
        except Exception:  # noqa: BLE001 — the child ended without answering
            return ...
        return answer if answer is None or isinstance(answer, Exception) else ...


def complete(models, path: str, names: Sequence[str] = ()) -> None:
    """What :func:`load` checks beyond ``load(path, systems=False)``, on its ``models``: each
    model's System (:func:`thesis1.model.complete_models`), then the names asked for; the
    first problem is the one :func:`load` raises for the file."""
    from ..model import complete_models, select_models

    complete_models(models, path)
    select_models(models, list(dict.fromkeys(names)), path)


def check_elsewhere(models, path: str, names: Sequence[str] = ()) -> Verdict | None:
    """Start :func:`complete` on ``models`` (read by ``load(path, systems=False)``: numpy, the
    Systems) in a forked child, which answers what it found through a pipe and ends; None
    where there is no fork or this process runs other threads (a fork of a threaded process
    may deadlock on a lock one of them held) — the caller then completes the check itself.

    The app's start uses it: the child checks on the other core while this process imports
    Textual; a bad file still stops everything, one line and exit 2, before any screen."""
    import os
    import signal
    import threading

    if not hasattr(os, "fork") or threading.active_count() != 1:
        return None
    read_end, write_end = os.pipe()
    # ctrl-c held back across the fork: the child must not take the parent's handler (its
    # "interrupted" line) before it sets its own
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        pid = os.fork()
    except OSError:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)
        os.close(read_end)
        os.close(write_end)
        return None
    if pid == 0:                                  # the child: check, answer, end
        try:
            os.close(read_end)
            signal.signal(signal.SIGINT, signal.SIG_DFL)  # ctrl-c ends it; the parent says so
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
            _child_answers(write_end, models, path, names)
        finally:
            os._exit(0)
    signal.pthread_sigmask(signal.SIG_SETMASK, held)
    os.close(write_end)
    return Verdict(pid, read_end)


def _child_answers(fd: int, models, path: str, names: Sequence[str]) -> None:
    import os
    import pickle
    import time

    from ..model import ModelError

    parent = os.getppid()

    def orphaned() -> None:                       # the parent gone: nobody waits for this
        while True:
            time.sleep(0.5)
            if os.getppid() != parent:
                os._exit(0)

    import threading

    threading.Thread(target=orphaned, daemon=True).start()
    try:
        complete(models, path, names)
        answer: object = None
    except ModelError as e:
        answer = e
    except BaseException:  # noqa: BLE001 — the parent checks the models itself and sees it
        answer = ...
    data = pickle.dumps(answer)
    try:
        while data:
            data = data[os.write(fd, data):]
    except OSError:
        pass


def check_out_dir(out: str) -> None:
    """Refuse an --out folder that cannot be written, or whose ``latest`` is not thesis1's
    pointer, before anything runs (`ModelError`)."""
    import os
    import tempfile
    from pathlib import Path

    from ..model import ModelError

    if out == "":
        raise ModelError("expected a folder name, got ''", field="--out")
    p = Path(out)
    for q in (p, *p.parents):           # mkdir would only say "File exists"
        if q.is_symlink() and not q.exists():
            what = "" if q == p else f"{q} "
            raise ModelError(f"{what}is a dangling symbolic link to {os.readlink(q)}",
                             field=f"--out {out}")
    for q in (p, *p.parents):           # mkdir would say "File exists" / "Not a directory"
        if q.exists() and not q.is_dir():
            what = "is" if q == p else f"is inside {q}, which is"
            raise ModelError(f"{what} a file, not a folder", field=f"--out {out}")
        if q.exists():
            break
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=p, prefix=".thesis1-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise ModelError(f"cannot write there: {e.strerror or e}", field=f"--out {out}") \
            from None
    from ..output_set import PointerError, check_pointer

    try:
        check_pointer(p)
    except PointerError as e:
        raise ModelError(e.strerror, field=f"--out {out}") from None


#: The narrowest and widest text ``--width`` (and COLUMNS) may ask for.
MIN_WIDTH, MAX_WIDTH = 40, 1000


def width_option(text: str) -> int:
    """``--width N``: a whole number of columns from MIN_WIDTH to MAX_WIDTH (argparse: exit 2
    with the value otherwise)."""
    import argparse

    try:
        n = int(text)
    except ValueError:
        n = None
    if n is None or not MIN_WIDTH <= n <= MAX_WIDTH:
        raise argparse.ArgumentTypeError(f"expected a whole number of columns from {MIN_WIDTH} "
                                         f"to {MAX_WIDTH}, got {text!r}")
    return n


def text_width(asked: int | None) -> int:
    """The columns the text may take: ``--width`` when given, else ``COLUMNS`` (a whole number
    within the bounds), else the terminal standard output is, else 80."""
    import os
    import sys

    if asked is not None:
        return asked
    env = os.environ.get("COLUMNS", "").strip()
    if env.isdigit() and MIN_WIDTH <= int(env) <= MAX_WIDTH:
        return int(env)
    try:
        stream = sys.__stdout__
        if stream is not None and stream.isatty():
            return max(MIN_WIDTH, min(MAX_WIDTH, os.get_terminal_size(stream.fileno()).columns))
    except (OSError, ValueError, AttributeError):
        pass
    return 80
