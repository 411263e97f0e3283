"""``thesis1 models FILE``: the models of a file, one line each."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of ``thesis1 models``."""
    p.description = "List the models of FILE."
    p.add_argument("file", help="models file (TOML)")


def handle(args) -> int:
    """Print name, kind, n, m, the number of pole sets and the description; exit 0."""
    from ..printable import printable
    from .common import load
    from .errors import EXIT_OK, emit

    lines = [f"{'name':<20} {'kind':<7} {'n':>2} {'m':>2} {'pole sets':>9}  description"]
    for m in load(args.file):
        kind = "rotor" if m.is_rotor else "system"
        lines.append(f"{printable(m.name):<20} {kind:<7} {m.n:>2} {m.m:>2} "
                     f"{len(m.pole_sets):>9}  {printable(m.description)}")
    emit("\n".join(lines) + "\n")
    return EXIT_OK
