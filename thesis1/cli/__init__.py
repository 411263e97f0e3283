"""The ``thesis1`` command: one table of commands, argument parsing, exit codes.

    thesis1 [FILE] [--model NAME]          the terminal app (THESIS1's INTER menu and stages)
    thesis1 run FILE [--model NAME ...] [--format text|json] [--out DIR]
    thesis1 models FILE
    thesis1 compare FILE [--model NAME ...] [--format text|json]
    thesis1 sweep FILE --model NAME --param P --from X --to Y [--steps N] [--log]
    thesis1 export FILE [--model NAME] [--pole-set N] --to mat|python|json -o PATH

Each command is a module of this package with ``add_arguments(parser)`` and ``handle(args) ->
int``; :data:`COMMANDS` lists them and :func:`main` builds the parser of the one asked for.
Exit codes and failures are :mod:`thesis1.cli.errors`'s (0 ok, 1 a check failed, 2 bad input,
3 an I/O or resource failure, 130 interrupted).  Nothing numeric is imported until a command
needs it, so ``thesis1 --help`` is instant; batch commands never import textual.
"""

from __future__ import annotations

import sys


def _interrupted_early(signum, frame) -> None:
    """Ctrl-C before a command has started (while Python imports numpy, scipy, textual): one
    line and exit 130 at once — nothing has been written yet, nothing is to be undone."""
    import os

    try:
        os.write(2, b"thesis1: interrupted\n")
    except OSError:
        pass
    os._exit(130)


def _early_interrupts() -> object:
    """Ctrl-C is :func:`_interrupted_early` until the command itself runs; returns the handler
    to restore (None when SIGINT is not ours to take: ignored, or not the main thread)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    before = signal.getsignal(signal.SIGINT)
    if before is _interrupted_early:
        return signal.default_int_handler       # taken when the command imported this module
    if before is not signal.default_int_handler:
        return None                 # ignored (nohup, a background job) or someone else's
    signal.signal(signal.SIGINT, _interrupted_early)
    return before


def _is_the_command() -> bool:
    """Whether this process is the ``thesis1`` command (its console script is ``__main__``),
    not a program or a test that imports the package."""
    import os

    main_file = getattr(sys.modules.get("__main__"), "__file__", None) or ""
    return os.path.basename(main_file) == "thesis1"


if _is_the_command():           # from the first moment: the imports below take a while
    _early_interrupts()

import argparse  # noqa: E402
import importlib  # noqa: E402
from typing import Sequence  # noqa: E402

from .errors import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_IO, EXIT_OK, run_guarded  # noqa: E402

__all__ = ["main", "COMMANDS", "EXIT_OK", "EXIT_FAILED", "EXIT_BAD_INPUT", "EXIT_IO"]

#: (name, module of this package, one-line help); the app is the command line without a name.
COMMANDS: tuple[tuple[str, str, str], ...] = (
    ("run", "run", "run every stage (ABMAT … MARGINS) in batch, text or JSON"),
    ("models", "models", "list the models of a file"),
    ("compare", "compare", "compare the pole-placement methods on each model"),
    ("sweep", "sweep", "eigenvalues against a bearing parameter (open or closed loop)"),
    ("figures", "figures", "every figure of chapter 4 (text, HTML; SVG, PNG with matplotlib)"),
    ("export", "export", "one design as .mat, a python-control script or JSON (--to)"),
)
APP = ("app", "open the terminal app (default FILE: the bundled models)")

_USAGE = {"run": "FILE", "models": "FILE", "compare": "FILE", "sweep": "FILE ...",
          "figures": "[FILE] [--out DIR]", "export": "FILE -o PATH"}


def _description() -> str:
    rows = [("thesis1 [FILE] [--model NAME]", APP[1])]
    rows += [(f"thesis1 {name} {_USAGE.get(name, 'FILE')}", help_) for name, _, help_ in COMMANDS]
    width = max(len(r[0]) for r in rows)
    lines = "\n".join(f"  {u:<{width}}  {h}" for u, h in rows)
    return ("thesis1 — THESIS1 (1988): state-feedback pole placement for a rigid rotor on "
            "squeeze-film\nbearings by the multi-input controllable companion form, for any "
            f"(A, B).\n\ncommands:\n{lines}\n\n`thesis1 COMMAND --help` describes a command.")


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 and a one-line message for bad arguments."""

    def error(self, message: str):  # noqa: D401
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {message}\n")

    def _print_message(self, message, file=None):
        # argparse drops write errors: --help into a full stdout would exit 0 having said nothing.
        file = file or sys.stderr
        if not message or file is None:
            return
        try:
            file.write(message)
            file.flush()
        except OSError as e:
            if file is sys.stdout:
                from .errors import emit_failure

                self.exit(EXIT_IO, emit_failure(e))


def _glue_negative_values(args: list[str]) -> list[str]:
    """``--from -1e-3`` → ``--from=-1e-3``: argparse takes "-1e-3" for an option."""
    out: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("--from", "--to") and i + 1 < len(args) and args[i + 1].startswith("-"):
            try:
                float(args[i + 1])
            except ValueError:
                pass
            else:
                out.append(f"{a}={args[i + 1]}")
                i += 2
                continue
        out.append(a)
        i += 1
    return out


#: What the interpreter, numpy (OpenBLAS), scipy and orjson need of address space to start,
#: in bytes, measured (VmPeak after ``import numpy``: 99 MB with one BLAS thread, 140 MB with
#: two; each further thread ~41 MB, capped at the cores), with a margin for a small run.
_START_BYTES = 110 * 2**20
_BYTES_PER_BLAS_THREAD = 42 * 2**20


def _blas_threads() -> int:
    import os

    cores = os.cpu_count() or 1
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        try:
            return max(1, min(cores, int(os.environ[var])))
        except (KeyError, ValueError):
            continue
    return cores


def _address_space_refusal() -> str | None:
    """The line for an address-space limit (``ulimit -v``) too small for numpy to start, or
    None.  Below it OpenBLAS prints its own error and calls exit(1), or a thread cannot be
    created: nothing thesis1 could catch."""
    try:
        import resource
    except ImportError:                               # pragma: no cover - Windows
        return None
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft == resource.RLIM_INFINITY:
        return None
    threads = _blas_threads()
    need = _START_BYTES + _BYTES_PER_BLAS_THREAD * threads
    if soft >= need:
        return None
    return (f"out of memory: the address-space limit (ulimit -v) is {soft // 1024} kB; numpy "
            f"and OpenBLAS ({threads} thread{'s' if threads > 1 else ''}) need about "
            f"{need // 1024} kB to start"
            + ("; OPENBLAS_NUM_THREADS=1 needs less" if threads > 1 else ""))


def _hold_closed_descriptors() -> None:
    """/dev/null on a closed standard descriptor (``2>&-``), so that no file thesis1 opens
    takes its number (a C library writing to "stderr" would write into it).  sys.stdout and
    sys.stderr stay None: a closed stdout is still refused, a closed stderr still silent."""
    import os

    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            try:
                nfd = os.open(os.devnull, os.O_RDWR)
            except OSError:
                return
            if nfd != fd:
                os.dup2(nfd, fd)
                os.close(nfd)


def _interruptible(handle):
    """``handle`` with Ctrl-C a KeyboardInterrupt again (the command ends itself cleanly:
    a set of outputs kept whole, the app's terminal restored)."""
    import functools
    import signal

    @functools.wraps(handle)
    def wrapped(args):
        if signal.getsignal(signal.SIGINT) is _interrupted_early:
            signal.signal(signal.SIGINT, signal.default_int_handler)
        return handle(args)

    return wrapped


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` (default: ``sys.argv[1:]``), run the command, return its exit code.

    A MemoryError or a failed import (a memory limit, a broken install) anywhere, parsing and
    importing included, is one line and exit 3; never a traceback.  Ctrl-C at any moment is
    one line, ``thesis1: interrupted``, and exit 130."""
    restore = _early_interrupts()
    try:
        return _guarded_main(argv)
    except KeyboardInterrupt:
        from .errors import say

        say("interrupted")
        return 130
    except Exception as e:
        if not _interrupted(e):
            raise
        from .errors import say

        say("interrupted")
        return 130
    finally:
        if restore is not None:
            import signal

            signal.signal(signal.SIGINT, restore)


def _interrupted(error: BaseException) -> bool:
    """Whether ``error`` is a Ctrl-C in disguise: a KeyboardInterrupt among its causes.  Python
    3.11 wraps an exception raised while a class is being created (``__set_name__``: Textual's
    reactive attributes, as its widget modules are imported) in a RuntimeError, so a Ctrl-C
    that lands in such an import reaches the command as one."""
    seen: set[int] = set()
    e: BaseException | None = error
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return False


def _guarded_main(argv: Sequence[str] | None) -> int:
    from .errors import EXIT_IO, say

    try:
        return _main(argv)
    except MemoryError:
        say("out of memory")
        return EXIT_IO
    except ImportError as e:
        what = getattr(e, "name", None) or "a module"
        reason = " ".join(str(e).split())
        memory = any(w in reason for w in ("memory", "map segment", "allocate"))
        say(f"out of memory: cannot import {what}: {reason}" if memory
            else f"cannot import {what}: {reason}")
        return EXIT_IO


def _main(argv: Sequence[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    _hold_closed_descriptors()
    by_name = {name: module for name, module, _ in COMMANDS}
    if argv and argv[0] in by_name:
        name, rest = argv[0], _glue_negative_values(argv[1:])
        module = importlib.import_module(f".{by_name[name]}", __name__)
        parser = _Parser(prog=f"thesis1 {name}")
    else:
        name, rest = None, argv
        module = importlib.import_module(f".{APP[0]}", __name__)
        parser = _Parser(prog="thesis1", description=_description(),
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    module.add_arguments(parser)
    args = parser.parse_args(rest)
    if name is not None:
        refusal = _address_space_refusal()
        if refusal is not None:
            from .errors import say

            say(refusal)
            return EXIT_IO
    return run_guarded(_interruptible(module.handle), args, batch=name is not None)


if __name__ == "__main__":
    sys.exit(main())
