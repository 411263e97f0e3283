"""``thesis1 run FILE``: every stage (ABMAT … RUN2) on every model and pole set, in batch."""

from __future__ import annotations

from ..choices import DESIRED_FORMS, STATES
from .common import width_option


def add_arguments(p) -> None:
    """The options of ``thesis1 run``."""
    p.description = ("Run THESIS1's stages on every model and pole set of FILE and print the "
                     "results stage by stage (text) or as one JSON document.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", action="append", default=[], metavar="NAME",
                   help="only this model (repeatable)")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--out", metavar="DIR", help="also write the report (text, JSON), the traces "
                   "(CSV) and, for models with plotter output on, the plots into DIR")
    p.add_argument("--method", help="pole-placement method for every model (see `thesis1 "
                   "compare`); default: each model's own, else luenberger")
    p.add_argument("--desired-form", choices=DESIRED_FORMS, default=None,
                   help="DEIG's desired matrix for every model: THESIS1's one companion matrix "
                        "(eq. 2.71) or one companion block per controllability index "
                        "(far fewer digits lost); default: each model's own")
    p.add_argument("--states", choices=STATES, default=None,
                   help="the states of every rotor: x, x', y, y' in m, m/s, or eq. 3.14's "
                        "x/c, x'/(cω), y/c, y'/(cω) (inputs f/(M c ω²)); default: each "
                        "model's own; general systems keep theirs")
    p.add_argument("--no-plots", action="store_true",
                   help="leave the plots out of the text output")
    p.add_argument("--width", type=width_option, metavar="N",
                   help="columns of the text: plots, tables and the summary (default: "
                        "COLUMNS, else the terminal's, else 80)")


def _with_method(models, method: str, path: str):
    """Every model with ``method``, or a `ModelError` naming --method."""
    from ..model.schema import method_not_applicable
    from ..model import METHODS, ModelError, did_you_mean

    if method not in METHODS:
        raise ModelError(f"expected one of {', '.join(METHODS)}, got {method!r}"
                         f"{did_you_mean(method, METHODS)}",
                         field="--method")
    for m in models:                     # the model check's words, said of --method
        for poles in m.pole_sets:
            why = method_not_applicable(method, m.m, poles)
            if why is not None:
                raise ModelError(f"{method}: {why}; or select other models with --model",
                                 path=path, model=m.name, field="--method")
    return [m.with_values(method=method) for m in models]


def _with_states(models, states: str, path: str):
    """Every rotor in ``states`` (a general system has no physical scale: kept, with a note),
    or a `ModelError` naming --states (a rotor without k_s needs its reference_frequency)."""
    from ..model import ModelError
    from .errors import note

    out = []
    for m in models:
        if not m.is_rotor:
            if states == "nondimensional":
                note(f"--states: model {m.name!r} is not a rotor; it keeps its "
                     f"own states")
            out.append(m)
            continue
        try:
            out.append(m.with_values(states=states))
        except ModelError as e:
            raise ModelError(f"{e.field}: {e.message}", path=path, model=m.name,
                             field="--states") from None
    return out


def _blas_limit():
    """``one_blas_thread(model)``: a context holding OpenBLAS to one thread while the engine
    runs a model of at most ``SINGLE_THREAD_STATES`` states (threadpoolctl, as robust does).
    The engine's matrices are small: on a shared 2-core machine a second BLAS thread only
    waits for the core the other process holds (a 100-state run took 3× as long)."""
    import contextlib

    from threadpoolctl import ThreadpoolController

    from ..placement.robust import SINGLE_THREAD_STATES

    controller = ThreadpoolController()        # the loaded libraries, found once

    def one_blas_thread(model):
        if model.n > SINGLE_THREAD_STATES:
            return contextlib.nullcontext()
        return controller.limit(limits=1, user_api="blas")

    return one_blas_thread


class _Planned:
    """One run to come: its model and pole set (what the file stems depend on)."""

    __slots__ = ("model", "pole_set")

    def __init__(self, model, pole_set: int):
        self.model, self.pole_set = model, pole_set


def handle(args) -> int:
    """Check everything, then run model by model: each run is printed (text or JSON) and
    written into the --out set as it finishes, and let go (memory bounded by one run); the set
    is renamed into place at the end.  Exit 0 when every run passed COE, else 1."""
    import sys

    from .common import check_out_dir, load, text_width
    from .errors import EXIT_FAILED, EXIT_OK, ResourceError, emit, note, stdout_is_terminal

    models = load(args.file, args.model)
    if args.method is not None:
        models = _with_method(models, args.method, args.file)
    if args.desired_form is not None:
        models = [m.with_values(desired_form=args.desired_form) for m in models]
    if args.states is not None:
        models = _with_states(models, args.states, args.file)
    from .limits import check_output_size

    check_output_size(models, args.file, freq=True)   # what cannot be bounded: refused (exit 2)
    if args.out is not None:
        check_out_dir(args.out)

    # Only what this run's path uses is imported: the --out set's machinery (shutil, hashlib,
    # tempfile, csv) with --out, the listing for text, the JSON writer for json.
    if args.out is not None:
        from pathlib import Path

        from ..present.files import LATEST, OutputError, SetWriter, run_stems
    else:
        OutputError = ()                      # an except clause that catches nothing
    if args.format == "json":
        from ..present.json import JsonStream
    else:
        from ..present.text import run_text, summary_row, summary_text
    from ..stages import run
    from .progress import progress

    plan = [_Planned(m, i + 1) for m in models for i in range(len(m.pole_sets))]
    del models
    stems = run_stems(plan) if args.out is not None else None
    plots = False if args.no_plots else None
    width = text_width(getattr(args, "width", None))
    rows = []                                       # the summary's, one small row a run

    one_blas_thread = _blas_limit()

    def failed(e: OSError) -> ResourceError:
        return ResourceError(f"--out {args.out}: cannot write: {e.strerror or e}")

    writer = None
    try:
        writer = SetWriter(args.out, args.file, width=width) if args.out is not None else None
    except OutputError as e:
        raise failed(e) from None
    ok = True
    try:
        stream = JsonStream(sys.stdout, args.file) if args.format == "json" else None
        # a bar on stderr when it is a terminal and the listing does not go to the same one
        with progress(len(plan), "run", enabled=not stdout_is_terminal()) as bar:
            for k in range(len(plan)):
                item = plan[k]
                with one_blas_thread(item.model):
                    r = run(item.model, item.pole_set)
                ok = ok and r.ok
                stem = None if stems is None else stems[k]
                text = None if stream is not None else run_text(r, plots, width)
                if stream is None:
                    rows.append(summary_row(r))
                if writer is not None:              # the files first: a failure there
                    try:                            # leaves stdout without this run
                        writer.add(r, stem, listing=text if plots is False else None)
                    except OutputError as e:
                        raise failed(e) from None
                if stream is not None:
                    stream.add(r, stem)
                else:
                    emit(("\n" if k else "") + text)
                del r, item, text
                plan[k] = None                      # the run and its model are let go
                bar.advance(1)
        if stream is not None:
            stream.close()
            sys.stdout.flush()
        else:
            emit("\n" + summary_text(rows, width))
        if writer is not None:
            try:
                written = writer.commit()
            except OutputError as e:
                raise failed(e) from None
            note(f"wrote {len(written) + 1} files into {writer.folder} "
                 f"({Path(args.out) / LATEST} names it)")
    finally:
        if writer is not None:
            writer.abort()
    return EXIT_OK if ok else EXIT_FAILED
