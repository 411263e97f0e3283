"""``thesis1 compare FILE``: every pole-placement method that applies, side by side."""

from __future__ import annotations

from ..choices import DESIRED_FORMS


def add_arguments(p) -> None:
    """The options of ``thesis1 compare``."""
    p.description = ("Every pole-placement method that applies, side by side on each model: "
                     "K, ‖K‖, pole error, κ(V), peak effort, settling.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", action="append", default=[], metavar="NAME")
    p.add_argument("--pole-set", type=int, default=1, metavar="N")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--desired-form", choices=DESIRED_FORMS, default=None,
                   help="THESIS1's method (luenberger) in this desired form only; default: "
                        "both, side by side")
    p.add_argument("--observer-speeds", type=_speeds, default=None, metavar="S1,S2,...",
                   help="compare observer speeds instead (observer poles = controller poles "
                        "× S; models with an output matrix C): ‖L‖, noise gains, settling")


def _speeds(text: str):
    """``--observer-speeds 2,5,10`` → (2.0, 5.0, 10.0); argparse reports a ValueError."""
    import argparse

    from ..analysis.measures import parse_speeds

    try:
        return parse_speeds(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def handle(args) -> int:
    """Load the models, check --pole-set against each, compare, print (exit 0).

    A pole set a model does not have is a `ModelError` naming the file, the model and
    --pole-set (exit 2 by the caller), before anything runs."""
    from ..analysis.compare import compare
    from ..model import ModelError
    from ..present.compare import compare_document, comparison_text
    from ..present.json import dumps
    from .common import load
    from .errors import EXIT_OK, emit

    models = load(args.file, args.model)
    pole_set = args.pole_set
    for model in models:
        if not 1 <= pole_set <= len(model.pole_sets):
            raise ModelError(f"expected 1 to {len(model.pole_sets)}, got {pole_set}",
                             path=args.file, model=model.name, field="--pole-set")
    from .limits import check_output_size

    check_output_size(models, args.file)     # each method's run holds one run's traces
    if args.observer_speeds is not None:
        from ..analysis.measures import observer_speeds_all
        from ..present.compare import speeds_document, speeds_text

        try:
            speeds = observer_speeds_all(models, args.observer_speeds, pole_set, args.file,
                                         named=bool(args.model))
        except ModelError as e:                      # no C: the option is what is at fault
            raise ModelError(e.message, path=e.path, model=e.model,
                             field="--observer-speeds") from None
        emit(dumps(speeds_document(speeds, args.file)) if args.format == "json"
             else "\n".join(speeds_text(c) for c in speeds))
        return EXIT_OK
    forms = DESIRED_FORMS if args.desired_form is None else (args.desired_form,)
    from .progress import progress

    comparisons = []
    with progress(len(models), "compare") as bar:       # on a terminal: robust takes a while
        for m in models:
            comparisons.append(compare(m, pole_set, desired_forms=forms))
            bar.advance(1)
    if args.format == "json":
        text = dumps(compare_document(comparisons, args.file))
    else:
        text = "\n".join(comparison_text(c) for c in comparisons)
    emit(text)
    return EXIT_OK
