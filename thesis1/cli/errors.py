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


def say(message: str) -> None:
    """``thesis1: message`` on stderr; a closed or full stderr is not worth a traceback."""
    try:
        print(f"thesis1: {message}", file=sys.stderr, flush=True)
    except (OSError, ValueError, AttributeError):
        pass


def note(message: str) -> None:
    """A line on stderr as it is (``wrote …``), as quietly failing as :func:`say`."""
    try:
        print(message, file=sys.stderr, flush=True)
    except (OSError, ValueError, AttributeError):
        pass


def _silence_stdout() -> None:
    """Point file descriptor 1 at /dev/null, so the interpreter's last flush of what is left
    in sys.stdout's buffer cannot fail again (and print "Exception ignored ...")."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def _stdout_failed(e: OSError) -> ResourceError:
    _silence_stdout()
    return ResourceError(f"cannot write to standard output: {e.strerror or e}")


def stdout_open() -> None:
    """Raise `ResourceError` if there is no standard output (``thesis1 run FILE >&-``)."""
    if sys.stdout is None:
        raise ResourceError("standard output is closed")


def emit(text: str) -> None:
    """Write ``text`` to stdout and flush.  A reader that went away (broken pipe) drops the
    rest silently; anything else (disk full, closed) is a `ResourceError` (exit 3)."""
    stdout_open()
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
    except OSError as e:
        raise _stdout_failed(e) from None


def _final_flush() -> None:
    if sys.stdout is None:
        return
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
    except OSError as e:
        raise _stdout_failed(e) from None
    except ValueError:                # closed by the handler
        pass


def run_guarded(handler: Callable[[object], int], args) -> int:
    """Run one command's ``handle(args)`` and map every failure to its exit code and line."""
    from ..models import ModelError     # models imports nothing numeric

    try:
        code = handler(args)
        _final_flush()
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
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_OK
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        say(f"{where}{e.strerror or e}")
        return EXIT_IO
