"""``thesis1 compare FILE``: every pole-placement method that applies, side by side."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of ``thesis1 compare``."""
    p.description = ("Every pole-placement method that applies, side by side on each model: "
                     "K, ‖K‖, pole error, κ(V), peak effort, settling.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", action="append", default=[], metavar="NAME")
    p.add_argument("--pole-set", type=int, default=1, metavar="N")
    p.add_argument("--format", choices=("text", "json"), default="text")


def handle(args) -> int:
    """Load the models and compare (a `ModelError` is turned into exit 2 by the caller)."""
    from ..analysis.compare import compare_command
    from .common import load

    models = load(args.file, args.model)
    return compare_command(models, args)
