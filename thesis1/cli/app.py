"""``thesis1 [FILE] [--model NAME]``: the terminal app (THESIS1's INTER menu and stages)."""

from __future__ import annotations

import contextlib
import importlib
import os
import sys


def add_arguments(p) -> None:
    """The options of the app (the command line without a subcommand)."""
    p.add_argument("file", nargs="?", help="models file (TOML); default: the bundled "
                                           "data/models.toml")
    p.add_argument("--model", help="open on this model")
    from .. import __version__

    p.add_argument("--version", action="version", version=f"thesis1 {__version__}",
                   help="print the version and exit")


@contextlib.contextmanager
def terminal_on_stderr():
    """Textual draws on stderr.  When stderr is not the terminal (``thesis1 m.toml 2> log``),
    the app draws on the terminal all the same — stdout when it is one, else ``/dev/tty`` —
    and stderr is given back to the log when the app ends (what follows goes there)."""
    try:
        if os.isatty(2):
            yield
            return
    except OSError:
        pass
    opened = None
    if os.isatty(1):
        target = 1
    else:
        try:
            opened = target = os.open("/dev/tty", os.O_RDWR | os.O_NOCTTY)
        except OSError:
            yield                               # no terminal to draw on: as before
            return
    saved = os.dup(2)
    try:
        os.dup2(target, 2)
        yield
    finally:
        for stream in (sys.__stderr__, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        os.dup2(saved, 2)
        os.close(saved)
        if opened is not None:
            os.close(opened)


def handle(args) -> int:
    """Check the file and the model, then open the app on them; its exit code when it closes
    (0; 128 + the signal when a SIGTERM, SIGHUP or SIGINT ended it)."""
    from ..model import ModelError, bundled_models_path, select_models
    from .common import check_elsewhere, complete, load
    from .errors import EXIT_OK

    path = args.file or str(bundled_models_path())
    names = [args.model] if args.model else []
    # The fields of every model are read here without numpy; what needs the numbers (each
    # model's System) is checked in a child process while this one imports Textual, and the
    # app builds the Systems after its first frame (thesis1.model.with_system, by the
    # engine's worker).  A bad file or model name stops everything before any screen, with
    # the full check's message.
    try:
        models = load(path, systems=False)          # every model: the app lists them all
    except ModelError:
        models = None
    verdict = check_elsewhere(models, path, names) if models is not None else None
    answer = None
    if verdict is not None:
        if _has_terminal():                     # Textual, imported while the child checks
            importlib.import_module("thesis1.app.main")
        answer = verdict.wait()
        if isinstance(answer, ModelError):
            raise answer
    if models is None:                          # a field's problem: the full check says
        models = load(path)                     # which of the file's comes first
        select_models(models, names, path)
    elif verdict is None or answer is ...:      # no child, or it could not tell: here
        complete(models, path, names)
    if not _has_terminal():
        raise ModelError("the app needs a terminal; for batch output use `thesis1 run FILE`")
    from ..app.main import Thesis1App

    app = Thesis1App(path, models, model_name=args.model)
    with terminal_on_stderr():
        app.run()
    code = app.return_code or EXIT_OK
    if code > 128:                          # a signal ended it: say so, once the screen is back
        from .errors import say

        lost = sorted(app.session.edited_names())
        say(("interrupted" if code == 130 else f"ended by {_signal_name(code - 128)}")
            + (f"; unsaved edits lost: {', '.join(lost)}" if lost else ""))
    return code


def _has_terminal() -> bool:
    """Whether standard output or standard input is a terminal (the app draws on one)."""
    return (sys.stdout is not None and sys.stdout.isatty()) or (
        sys.stdin is not None and sys.stdin.isatty())


def _signal_name(number: int) -> str:
    import signal

    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"
