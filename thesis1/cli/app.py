"""``thesis1 [FILE] [--model NAME]``: the terminal app (THESIS1's INTER menu and stages)."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of the app (the command line without a subcommand)."""
    p.add_argument("file", nargs="?", help="models file (TOML); default: the bundled "
                                           "data/models.toml")
    p.add_argument("--model", help="open on this model")
    from .. import __version__

    p.add_argument("--version", action="version", version=f"thesis1 {__version__}",
                   help="print the version and exit")


def handle(args) -> int:
    """Check the file and the model, then open the app on them; exit 0 when it closes."""
    import sys

    from ..model import ModelError, bundled_models_path
    from .common import load
    from .errors import EXIT_OK

    path = args.file or str(bundled_models_path())
    models = load(path)
    if args.model:
        from ..model import select_models

        select_models(models, [args.model], path)
    if not (sys.stdout is not None and sys.stdout.isatty()) and not (
            sys.stdin is not None and sys.stdin.isatty()):
        raise ModelError("the app needs a terminal; for batch output use `thesis1 run FILE`")
    from ..app.main import Thesis1App

    Thesis1App(path, models, model_name=args.model).run()
    return EXIT_OK
