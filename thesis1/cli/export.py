"""``thesis1 export FILE``: one model's design (A, B, C, K, L, the poles) as a MATLAB file, a
standalone Python script or the run's JSON (:mod:`thesis1.present.export` writes the bytes)."""

from __future__ import annotations

FORMATS = ("mat", "python", "json")      # thesis1.present.export.FORMATS, without numpy


def add_arguments(p) -> None:
    """The options of ``thesis1 export``."""
    p.description = ("Write one model's design — A, B, C, K (and the observer's L), the "
                     "desired and achieved poles — as a MATLAB file (mat), a standalone "
                     "numpy + python-control script that prints the closed-loop poles "
                     "(python), or the run's JSON (json).")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", metavar="NAME", help="the model (needed when the file has more "
                                                   "than one)")
    p.add_argument("--pole-set", type=int, default=1, metavar="N")
    p.add_argument("--to", choices=FORMATS, required=True)
    p.add_argument("-o", "--output", required=True, metavar="PATH", help="the file to write")


def handle(args) -> int:
    """Load the model, run it, write the file (exit 0; exit 1 when a check of the run
    failed, the file written all the same); a run that stopped before COE has no design:
    exit 1, nothing written."""
    from ..io import atomic_write
    from ..model import ModelError
    from ..present.export import ExportError, export_bytes
    from ..stages import run
    from .common import load
    from .errors import EXIT_FAILED, EXIT_OK, say

    if args.output == "":
        raise ModelError("expected a file name, got ''", field="-o")
    models = load(args.file, [args.model] if args.model else [])
    if len(models) != 1:
        raise ModelError(f"the file has {len(models)} models: name one with --model",
                         path=args.file, field="--model")
    model = models[0]
    if not 1 <= args.pole_set <= len(model.pole_sets):
        raise ModelError(f"expected 1 to {len(model.pole_sets)}, got {args.pole_set}",
                         path=args.file, model=model.name, field="--pole-set")
    result = run(model, args.pole_set)
    try:
        data = export_bytes(result, args.to, args.file)
    except ExportError as e:
        from ..printable import printable

        say(f"{printable(args.file)}: model {printable(model.name)!r}: {printable(str(e))}")
        return EXIT_FAILED
    atomic_write(args.output, data)
    if not result.ok:                    # written, but as `thesis1 run` would: a check failed
        from ..printable import printable

        say(f"{printable(args.file)}: model {printable(model.name)!r}: exported to "
            f"{printable(args.output)}, but the run's check failed (thesis1 run says which)")
        return EXIT_FAILED
    return EXIT_OK
