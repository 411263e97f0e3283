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


def range_error(e) -> tuple[str | None, str]:
    """(the flag at fault or None, the message) of a
    :class:`~thesis1.analysis.sweep.SweepRangeError`, in the command line's words."""
    v = e.values
    if e.code == "too-few-steps":
        return "--steps", f"expected a whole number of at least 2, got {v['steps']!r}"
    if e.code == "too-many-steps":
        return "--steps", f"at most {v['limit']}, got {v['steps']}"
    if e.code == "not-finite":
        return None, "--from and --to must be finite"
    if e.code == "empty-range":
        return None, f"--from and --to are equal ({v['start']:g}): nothing to sweep"
    return None, f"--log needs positive --from and --to, got {v['start']:g} and {v['stop']:g}"


def _outputs(closed_loop: bool):
    """(to_json, table, figure) of the open-loop sweep or of the closed-loop one."""
    from ..present.sweep import (closed_loop_figure, closed_loop_json, closed_loop_table,
                                 sweep_figure, sweep_json, sweep_table)

    return ((closed_loop_json, closed_loop_table, closed_loop_figure) if closed_loop
            else (sweep_json, sweep_table, sweep_figure))


def handle(args) -> int:
    """Check the options, sweep, print the table and figure (or the JSON).

    Exit 0; bad input → a `ModelError` naming the file, the model and the option (exit 2 by
    the caller), nothing computed; Ctrl-C → what was computed is printed, then
    "sweep interrupted: k of N values computed" on stderr, exit 130.
    """
    from contextlib import nullcontext

    from ..analysis.sweep import (NoNominalGain, SweepRangeError, closed_loop_sweep,
                                  require_rotor, resolve_parameter, sweep, sweep_values)
    from ..present.findings import stopped_text
    from ..model import ModelError
    from ..present.json import dumps
    from ..present.sweep import interrupted_line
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
    except SweepRangeError as e:
        raise bad(*range_error(e)) from None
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

    check_sweep_size(model, len(values), args.file)      # the trace cap, before any work
    long_sweep = len(values) >= PROGRESS_THRESHOLD
    with progress(len(values), "sweep") if long_sweep else nullcontext() as bar:
        def advance(done: int, total: int) -> None:
            bar.advance(done - bar.completed)

        try:
            step = advance if bar is not None else None
            if closed_loop:
                shown = closed_loop_sweep(model, name, values, args.pole_set, progress=step)
                result = shown.open_loop
            else:
                shown = result = sweep(model, name, values, progress=step)
        except ModelError as e:        # a value inside the range the model refuses
            raise e.located(args.file) from None
        except NoNominalGain as e:     # the model's own design stops before GAIN
            raise bad(None, "no gain to hold" + (f": {stopped_text(e.stopped)}" if e.stopped
                                                 else "")) from None
    if result.interrupted:
        say(interrupted_line(result))
    from .common import text_width

    width = text_width(None)               # COLUMNS, else the terminal's, else 80
    to_json, table, figure = _outputs(closed_loop)
    if args.format == "json":
        text = dumps({"source": args.file, "sweep": to_json(shown)})
    else:
        text = table(shown, width)
        if result.completed >= 2:
            text += "\n" + figure(shown, width, log=bool(args.log)) + "\n"
    emit(text)
    return EXIT_INTERRUPTED if result.interrupted else EXIT_OK
