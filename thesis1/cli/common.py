"""What several commands share: loading the models, checking --out before anything runs, the
width of the text."""

from __future__ import annotations

from typing import Sequence


def load(path: str, names: Sequence[str] = ()):
    """The models of ``path`` named in ``names`` (all when empty), each once, in the order
    first named (``--model III --model III`` runs III once); `ModelError` otherwise."""
    from ..model import load_models, select_models

    models = load_models(path)
    return select_models(models, list(dict.fromkeys(names)), path)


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
