"""Exit codes and the one place where failures become them.

=====  ================================================================================
code   meaning
=====  ================================================================================
0      it ran, and every check passed
1      it ran, and a check failed (COE's pole check)
2      bad input: a `ModelError` or a bad argument — one line ``thesis1: ...``, nothing run
3      an I/O or resource failure: standard output closed or full, --out not writable at
       write time, disk full, out of memory — one line ``thesis1: ...``
130    interrupted (Ctrl-C)
=====  ================================================================================

Standard output closed by its reader (``thesis1 run FILE | head``) is not a failure: the rest
of the output is dropped and the exit status is the command's own.  No traceback, ever.
"""

from __future__ import annotations

import os
import sys
from typing import Callable

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_IO = 3
EXIT_INTERRUPTED = 130


class ResourceError(Exception):
    """An I/O or resource failure that is not the input's fault (exit 3); str is the line."""


def _to_stderr(line: str) -> None:
    """``line`` and a newline on stderr, or nowhere: never on stdout (``print(file=None)``
    would write to stdout when stderr is closed, ``2>&-``), never a traceback."""
    from ..printable import printable

    stream = sys.stderr
    if stream is None:
        return
    try:
        stream.write(printable(line) + "\n")
        stream.flush()
    except (OSError, ValueError, AttributeError):
        pass


def say(message: str) -> None:
    """``thesis1: message`` on stderr (control characters escaped: one line stays one line);
    a closed or full stderr is not worth a traceback."""
    _to_stderr(f"thesis1: {message}")


def note(message: str) -> None:
    """A line on stderr (``wrote …``; control characters escaped), as quietly failing as
    :func:`say`."""
    _to_stderr(message)


def stdout_is_terminal() -> bool:
    """Whether standard output is a terminal (then a progress bar would draw over it)."""
    try:
        return sys.stdout is not None and sys.stdout.isatty()
    except (AttributeError, ValueError, OSError):
        return False


def _silence_stdout(stream) -> None:
    """Point ``stream``'s file descriptor at /dev/null, so the interpreter's last flush of what
    is left in its buffer cannot fail again (and print "Exception ignored ...")."""
    try:
        fd = stream.fileno()
    except (OSError, ValueError, AttributeError):     # not a file (a test's capture): no flush
        return                                       # at exit to worry about
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)
    except OSError:
        pass


class _GuardedStdout:
    """sys.stdout while a batch command runs: the one place where writing to standard output
    fails.  A reader that went away (broken pipe) drops the rest silently, so the command still
    returns its own exit code; anything else (disk full, EIO) is a `ResourceError` (exit 3).
    Everything else is the real stream's (isatty, fileno, encoding, buffer ...)."""

    def __init__(self, stream):
        self._stream = stream
        self._gone = False
        try:
            self._fd: int | None = stream.fileno()
        except (OSError, ValueError, AttributeError):     # not a file (a test's capture)
            self._fd = None

    def _guard(self, call, *args):
        if self._gone:
            return None
        try:
            return call(*args)
        except BrokenPipeError:
            self._gone = True
            _silence_stdout(self._stream)
        except OSError as e:
            self._gone = True
            _silence_stdout(self._stream)
            raise ResourceError(f"cannot write to standard output: {e.strerror or e}") \
                from None
        return None

    def _write_all(self, text: str) -> int:
        """``text`` to the file descriptor, every byte or an OSError: a buffered write that
        the kernel cut short (a file size limit, a full disk) is otherwise dropped without a
        word (CPython's BufferedWriter takes a short write of a large block as done)."""
        s = self._stream
        data = text.encode(getattr(s, "encoding", None) or "utf-8",
                           getattr(s, "errors", None) or "strict")
        s.flush()                                     # anything printed before, in order
        view = memoryview(data)
        while view:
            view = view[os.write(self._fd, view):]
        return len(text)

    def write(self, text: str):
        """Write ``text`` (see the class)."""
        if self._fd is None:
            return self._guard(self._stream.write, text)
        return self._guard(self._write_all, text)

    def writelines(self, lines) -> None:
        """Write each of ``lines``."""
        for line in lines:
            self.write(line)

    def flush(self) -> None:
        """Flush (see the class)."""
        self._guard(self._stream.flush)

    def __getattr__(self, name):
        return getattr(self._stream, name)


def stdout_open() -> None:
    """Raise `ResourceError` if there is no standard output (``thesis1 run FILE >&-``)."""
    if sys.stdout is None:
        raise ResourceError("standard output is closed")


def emit(text: str) -> None:
    """Write ``text`` to standard output and flush; failures as `_GuardedStdout` says."""
    stdout_open()
    out = sys.stdout if isinstance(sys.stdout, _GuardedStdout) else _GuardedStdout(sys.stdout)
    out.write(text)
    out.flush()


def emit_failure(e: OSError) -> str:
    """The line for standard output that cannot be written, with stdout silenced."""
    _silence_stdout(sys.stdout)
    return f"thesis1: cannot write to standard output: {e.strerror or e}\n"


def run_guarded(handler: Callable[[object], int], args, *, batch: bool = True) -> int:
    """Run one command's ``handle(args)`` and map every failure to its exit code and line.

    A batch command runs with sys.stdout guarded (`_GuardedStdout`) and refused when closed;
    the app keeps the real streams (Textual drives the terminal itself)."""
    real = sys.stdout
    try:
        from ..model import ModelError
        if batch:
            # What every batch command computes and writes with (--help has exited already;
            # the app loads numpy after its first frame), imported while Ctrl-C still ends
            # the process at once (cli._interrupted_early): a KeyboardInterrupt raised inside
            # a native module's initialisation — orjson's imports uuid and json from its C
            # init — crashed the process (SIGSEGV) once Ctrl-C had become one.
            import numpy  # noqa: F401
            import orjson  # noqa: F401
    except MemoryError:
        say("out of memory")
        return EXIT_IO
    except ImportError as e:
        say(f"out of memory or a broken install: cannot import {e.name or 'numpy'}: "
            f"{' '.join(str(e).split())}")
        return EXIT_IO

    try:
        if batch:
            stdout_open()
            sys.stdout = _GuardedStdout(real)
        code = handler(args)
        if sys.stdout is not None:
            sys.stdout.flush()
        return code
    except ModelError as e:
        say(str(e))
        return EXIT_BAD_INPUT
    except ResourceError as e:
        say(str(e))
        return EXIT_IO
    except KeyboardInterrupt:
        say("interrupted")
        return EXIT_INTERRUPTED
    except MemoryError:
        say("out of memory")
        return EXIT_IO
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        say(f"{where}{e.strerror or e}")
        return EXIT_IO
    finally:
        if batch:
            sys.stdout = real
