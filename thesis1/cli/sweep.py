"""``thesis1 sweep FILE``: open-loop eigenvalues against one bearing parameter."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of ``thesis1 sweep``."""
    p.description = ("The open-loop eigenvalues (and their ζ) of a rotor model against one "
                     "INTER parameter 1–8.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", required=True, metavar="NAME")
    p.add_argument("--param", required=True, metavar="P",
                   help="land_length, radius, clearance, attitude_angle, eccentricity, "
                        "spring_stiffness, mass or viscosity")
    p.add_argument("--from", dest="start", type=float, required=True, metavar="X")
    p.add_argument("--to", dest="stop", type=float, required=True, metavar="Y")
    p.add_argument("--steps", type=int, default=50, metavar="N")
    p.add_argument("--log", action="store_true", help="space the values logarithmically")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--closed-loop", action="store_true",
                   help="hold the K designed at the model's own values (its method and pole "
                        "set) and report the eigenvalues of A(p) + B K, their ζ and the range "
                        "over which the loop stays stable")
    p.add_argument("--pole-set", type=int, default=1, metavar="N",
                   help="with --closed-loop: the pole set K is designed for (default 1)")


#: Sweeps of at least this many values show a progress bar (when stderr is a terminal).
PROGRESS_THRESHOLD = 50


def handle(args) -> int:
    """Check the options, sweep, print the table and figure (or the JSON).

    Exit 0; bad input → a `ModelError` naming the file, the model and the option (exit 2 by
    the caller), nothing computed; Ctrl-C → what was computed is printed, then
    "sweep interrupted: k of N values computed" on stderr, exit 130.
    """
    from contextlib import nullcontext

    from ..analysis.sweep import (closed_loop_sweep, require_rotor, resolve_parameter, sweep,
                                  sweep_values)
    from ..model import ModelError
    from ..present.json import dumps
    from ..present.sweep import (closed_loop_figure, closed_loop_json, closed_loop_table,
                                 interrupted_line, sweep_figure, sweep_json, sweep_table)
    from .common import load
    from .errors import EXIT_INTERRUPTED, EXIT_OK, emit, say
    from .progress import progress

    model = load(args.file, [args.model])[0]

    def bad(field: str | None, message: str) -> ModelError:
        return ModelError(message, path=args.file, model=model.name, field=field)

    try:
        require_rotor(model)
    except ModelError as e:
        raise bad("--model", e.message) from None
    try:
        name = resolve_parameter(args.param)
    except ValueError as e:
        raise bad("--param", str(e)) from None
    try:
        values = sweep_values(args.start, args.stop, args.steps, bool(args.log))
    except ValueError as e:
        option, _, rest = str(e).partition(": ")
        raise bad(option if rest else None, rest or str(e)) from None
    for option, value in (("--from", args.start), ("--to", args.stop)):
        try:
            model.with_values(**{name: float(value)})
        except ModelError as e:
            raise bad(f"{option} {value:g}", f"{name} {e.message}") from None

    closed_loop = bool(getattr(args, "closed_loop", False))
    if closed_loop and not 1 <= args.pole_set <= len(model.pole_sets):
        raise bad("--pole-set", f"the model has {len(model.pole_sets)} pole set(s), not "
                                f"{args.pole_set}")
    from .limits import check_sweep_size

    check_sweep_size(model, len(values), args.file)      # the trace cap (issue 17, item 4)
    long_sweep = len(values) >= PROGRESS_THRESHOLD
    with progress(len(values), "sweep") if long_sweep else nullcontext() as bar:
        def advance(done: int, total: int) -> None:
            bar.advance(done - bar.completed)

        try:
            step = advance if bar is not None else None
            if closed_loop:
                held = closed_loop_sweep(model, name, values, args.pole_set, progress=step)
                result = held.open_loop
            else:
                result = sweep(model, name, values, progress=step)
        except ModelError as e:        # a value inside the range the model refuses
            raise e.located(args.file) from None
    if result.interrupted:
        say(interrupted_line(result))
    from .common import text_width

    width = text_width(None)               # COLUMNS, else the terminal's, else 80
    if closed_loop:
        if args.format == "json":
            text = dumps({"source": args.file, "sweep": closed_loop_json(held)})
        else:
            text = closed_loop_table(held, width)
            if result.completed >= 2:
                text += "\n" + closed_loop_figure(held, width, log=bool(args.log)) + "\n"
        emit(text)
        return EXIT_INTERRUPTED if result.interrupted else EXIT_OK
    if args.format == "json":
        text = dumps({"source": args.file, "sweep": sweep_json(result)})
    else:
        text = sweep_table(result, width)
        if result.completed >= 2:
            text += "\n" + sweep_figure(result, width, log=bool(args.log)) + "\n"
    emit(text)
    return EXIT_INTERRUPTED if result.interrupted else EXIT_OK
